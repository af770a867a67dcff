// End-to-end tests of what `softgpu render` writes when it succeeds: the default scene, every
// shading mode, exact id images of a clip-space triangle, the depth file and the output names.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

TEST_F(CliTest, DefaultSceneWritesTeapotPngFramedInTheMiddle) {
  const RunResult r = run({"render"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "wrote teapot.png (1280x720)\n");
  EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"teapot.png"});

  const RgbImage image = readPng(dir / "teapot.png");
  ASSERT_EQ(image.width, 1280);
  ASSERT_EQ(image.height, 720);
  // The framed teapot covers a good part of the picture but not all of it.
  const std::size_t covered = image.countNot(0, 0, 0);
  EXPECT_GT(covered, image.rgb.size() / 3 / 20);
  EXPECT_LT(covered, image.rgb.size() / 3 / 2);
  // The camera looks at the bounding box center, which lies inside the teapot's body.
  for (int y = 350; y <= 370; ++y)
    for (int x = 630; x <= 650; ++x) {
      const std::uint8_t* p = image.at(x, y);
      ASSERT_GT(p[0] + p[1] + p[2], 0) << "pixel " << x << "," << y << " is background";
    }
  // The corners show the background.
  for (const auto& [x, y] : std::array<std::array<int, 2>, 4>{{{0, 0}, {1279, 0}, {0, 719}, {1279, 719}}}) {
    const std::uint8_t* p = image.at(x, y);
    EXPECT_EQ(p[0] + p[1] + p[2], 0) << "corner " << x << "," << y;
  }
}

class ShadingModeTest : public CliTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(ShadingModeTest, RendersANonEmptyImage) {
  const std::string mode = GetParam();
  const RunResult r = run({"render", "teapot", "--shading", mode, "--size", "160x90", "-o", mode + ".png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + mode + ".png (160x90)\n");
  const RgbImage image = readPng(dir / (mode + ".png"));
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 90);
  EXPECT_GT(image.countNot(0, 0, 0), 160u * 90u / 20u);
}

INSTANTIATE_TEST_SUITE_P(AllModes, ShadingModeTest,
                         ::testing::Values("phong", "gouraud", "flat", "unlit", "normal", "depth", "id"));

TEST_F(CliTest, BackgroundAndColorOptionsReachTheImage) {
  const RunResult r = run({"render", "cube", "--shading", "unlit", "--color", "1,0,0", "--background", "0,0,1",
                           "--size", "64x64", "-o", "c.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage image = readPng(dir / "c.png");
  ASSERT_FALSE(image.empty());
  const std::uint8_t* corner = image.at(0, 0);
  EXPECT_EQ(corner[0], 0);
  EXPECT_EQ(corner[1], 0);
  EXPECT_EQ(corner[2], 255);
  const std::uint8_t* center = image.at(32, 32);
  EXPECT_EQ(center[0], 255);
  EXPECT_EQ(center[1], 0);
  EXPECT_EQ(center[2], 0);
}

/// The corners of tests/data/cli/clip_triangle.obj in NDC (y up, as in clip space).
constexpr std::array<std::array<double, 2>, 3> kClipTriangle{{{-0.7, -0.55}, {0.61, -0.63}, {-0.23, 0.81}}};

TEST_F(CliTest, IdModeGivesIdOneExactlyInsideAClipSpaceTriangle) {
  constexpr int kSize = 64;
  const RunResult r = run({"render", dataFile("clip_triangle.obj"), "--clip-space", "--shading", "id", "--size",
                           "64x64", "-o", "id.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage image = readPng(dir / "id.png");
  ASSERT_EQ(image.width, kSize);
  ASSERT_EQ(image.height, kSize);

  int inside = 0, outside = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      // The pixel center in NDC: window y grows downwards, clip y upwards.
      const double px = (x + 0.5) / kSize * 2.0 - 1.0;
      const double py = 1.0 - (y + 0.5) / kSize * 2.0;
      // Signed distances to the three edges in pixels, positive inside the CCW triangle.
      double nearest = INFINITY;
      bool in = true;
      for (int i = 0; i < 3; ++i) {
        const auto& a = kClipTriangle[i];
        const auto& b = kClipTriangle[(i + 1) % 3];
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        const double distance = (ex * (py - a[1]) - ey * (px - a[0])) / std::hypot(ex, ey) * (kSize / 2.0);
        nearest = std::min(nearest, std::abs(distance));
        in = in && distance > 0.0;
      }
      // Centers within 1/20 px of an edge depend on the 1/256 px vertex snap and the fill rule.
      if (nearest < 0.05) continue;
      const std::uint8_t* p = image.at(x, y);
      const int id = p[0] << 16 | p[1] << 8 | p[2];
      EXPECT_EQ(id, in ? 1 : 0) << "pixel " << x << "," << y;
      (in ? inside : outside) += 1;
    }
  // About 930 of the 4096 pixel centers lie inside.
  EXPECT_GT(inside, 900);
  EXPECT_GT(outside, 3000);
}

// --msaa 4: a white unlit triangle resolves to the levels k/4 of 255 (0, 64, 128, 191, 255),
// differs from the 1-sample image only within a pixel of an edge, and has partial pixels there.
TEST_F(CliTest, MsaaResolvesEdgesToSampleFractions) {
  constexpr int kSize = 64;
  const auto render = [&](const std::string& msaa) {
    const RunResult r = run({"render", dataFile("clip_triangle.obj"), "--clip-space", "--shading", "unlit", "--size",
                             "64x64", "--msaa", msaa, "-o", "msaa" + msaa + ".png"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(dir / ("msaa" + msaa + ".png"));
  };
  const RgbImage one = render("1"), four = render("4");
  ASSERT_EQ(four.width, kSize);
  int partial = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double px = (x + 0.5) / kSize * 2.0 - 1.0, py = 1.0 - (y + 0.5) / kSize * 2.0;
      double nearest = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const auto& a = kClipTriangle[i];
        const auto& b = kClipTriangle[(i + 1) % 3];
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        nearest = std::min(nearest, std::abs((ex * (py - a[1]) - ey * (px - a[0])) / std::hypot(ex, ey) * (kSize / 2.0)));
      }
      const int v = four.at(x, y)[0];
      EXPECT_TRUE(v == 0 || v == 64 || v == 128 || v == 191 || v == 255) << "pixel " << x << "," << y << ": " << v;
      // Samples lie within the pixel, at most 0.71 px from its center.
      if (nearest > 0.75) {
        EXPECT_EQ(v, one.at(x, y)[0]) << "pixel " << x << "," << y;
      }
      partial += v > 0 && v < 255;
    }
  EXPECT_GT(partial, 40);
}

TEST_F(CliTest, ClipSpaceFourthComponentIsW) {
  const auto render = [this](const std::string& model, const std::string& out) {
    const RunResult r =
        run({"render", dataFile(model), "--clip-space", "--shading", "id", "--size", "64x64", "-o", out});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  };
  render("clip_triangle.obj", "w1.png");
  render("clip_triangle_w2.obj", "w2.png");
  const RgbImage w1 = readPng(dir / "w1.png"), w2 = readPng(dir / "w2.png");
  ASSERT_FALSE(w1.empty());
  EXPECT_GT(w1.countNot(0, 0, 0), 900u);
  EXPECT_EQ(w1.rgb, w2.rgb);
}

TEST_F(CliTest, DepthOutWritesWindowDepthOfEveryPixel) {
  constexpr int kWidth = 160, kHeight = 90;
  const RunResult r =
      run({"render", "--shading", "depth", "--size", "160x90", "-o", "d.png", "--depth-out", "depth.f32"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"d.png", "depth.f32"}));

  const std::string bytes = readFile(dir / "depth.f32");
  ASSERT_EQ(bytes.size(), std::size_t{kWidth} * kHeight * sizeof(float));
  std::vector<float> depth(std::size_t{kWidth} * kHeight);
  std::memcpy(depth.data(), bytes.data(), bytes.size());  // little-endian, as this machine
  const RgbImage preview = readPng(dir / "d.png");
  ASSERT_EQ(preview.width, kWidth);

  std::size_t covered = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const float z = depth[std::size_t(y) * kWidth + x];
      if (z == 1.0f) continue;  // the cleared background
      ++covered;
      ASSERT_GT(z, 0.0f) << x << "," << y;
      ASSERT_LT(z, 1.0f) << x << "," << y;
      // Row 0 is the top in both files: where the depth is covered, so is the preview.
      const std::uint8_t* p = preview.at(x, y);
      EXPECT_GT(p[0] + p[1] + p[2], 0) << x << "," << y;
    }
  EXPECT_GT(covered, std::size_t{kWidth} * kHeight / 20);
  EXPECT_EQ(depth[0], 1.0f);                       // top-left corner: background
  EXPECT_LT(depth[45 * kWidth + 80], 1.0f);        // the middle: the teapot
}

TEST_F(CliTest, DefaultOutputIsTheModelNameInTheCurrentDirectory) {
  const RunResult builtin = run({"render", "cube", "--size", "32x32"});
  ASSERT_EQ(builtin.exitCode, 0) << builtin.err;
  EXPECT_EQ(builtin.out, "wrote cube.png (32x32)\n");
  const RunResult file = run({"render", dataFile("tetrahedron.obj"), "--size", "32x32"});
  ASSERT_EQ(file.exitCode, 0) << file.err;
  EXPECT_EQ(file.out, "wrote tetrahedron.png (32x32)\n");
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"cube.png", "tetrahedron.png"}));
  EXPECT_GT(readPng(dir / "tetrahedron.png").countNot(0, 0, 0), 0u);
}

TEST_F(CliTest, ExistingFileWinsOverABuiltinName) {
  // A file called "cube" in the working directory is loaded, not the built-in cube.
  writeFile(dir / "cube", readFile(dataFile("tetrahedron.obj")));
  const RunResult fromFile = run({"render", "cube", "--size", "48x48", "--shading", "id", "-o", "file.png"});
  ASSERT_EQ(fromFile.exitCode, 0) << fromFile.err;
  std::filesystem::remove(dir / "cube");
  const RunResult builtin = run({"render", "cube", "--size", "48x48", "--shading", "id", "-o", "builtin.png"});
  ASSERT_EQ(builtin.exitCode, 0) << builtin.err;
  EXPECT_NE(readPng(dir / "file.png").rgb, readPng(dir / "builtin.png").rgb);
}

TEST_F(CliTest, OutputReplacesAnExistingFile) {
  writeFile(dir / "out.png", "old contents");
  const RunResult r = run({"render", "cube", "--size", "32x32", "-o", "out.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readPng(dir / "out.png").width, 32);
  EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"out.png"});
}

TEST_F(CliTest, CameraOptionsOverrideTheFraming) {
  const RunResult framed = run({"render", "cube", "--size", "64x64", "--shading", "id", "-o", "framed.png"});
  ASSERT_EQ(framed.exitCode, 0) << framed.err;
  // Looking away from the cube shows only background.
  const RunResult away = run({"render", "cube", "--size", "64x64", "--shading", "id", "--target", "0,0,10",
                              "-o", "away.png"});
  ASSERT_EQ(away.exitCode, 0) << away.err;
  EXPECT_GT(readPng(dir / "framed.png").countNot(0, 0, 0), 0u);
  EXPECT_EQ(readPng(dir / "away.png").countNot(0, 0, 0), 0u);
}

TEST_F(CliTest, DepthTestOffDrawsInFaceOrder) {
  const RunResult on = run({"render", "--size", "160x90", "--shading", "id", "-o", "on.png"});
  const RunResult off = run({"render", "--size", "160x90", "--shading", "id", "--depth-test", "off", "-o", "off.png"});
  ASSERT_EQ(on.exitCode, 0) << on.err;
  ASSERT_EQ(off.exitCode, 0) << off.err;
  // Without the test a later triangle overwrites a nearer earlier one: the teapot's far side
  // (drawn after the near side in places) shows through.
  const RgbImage a = readPng(dir / "on.png"), b = readPng(dir / "off.png");
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_NE(a.rgb, b.rgb);
  EXPECT_EQ(a.countNot(0, 0, 0), b.countNot(0, 0, 0));  // the same pixels are covered
}

TEST_F(CliTest, ThreadCountDoesNotChangeTheImage) {
  const RunResult one = run({"render", "--size", "200x120", "--threads", "1", "-o", "one.png"});
  const RunResult two = run({"render", "--size", "200x120", "--threads", "2", "-o", "two.png"});
  ASSERT_EQ(one.exitCode, 0) << one.err;
  ASSERT_EQ(two.exitCode, 0) << two.err;
  EXPECT_EQ(readFile(dir / "one.png"), readFile(dir / "two.png"));
}

TEST_F(CliTest, HiddenSurfaceRemovalDoesNotChangeTheImage) {
  for (const char* shading : {"phong", "id", "depth"}) {
    const RunResult on = run({"render", "--size", "200x120", "--shading", shading, "-o", "on.png"});
    const RunResult off = run({"render", "--size", "200x120", "--shading", shading, "--hidden-surface-removal", "off",
                               "-o", "off.png"});
    ASSERT_EQ(on.exitCode, 0) << on.err;
    ASSERT_EQ(off.exitCode, 0) << off.err;
    EXPECT_EQ(readFile(dir / "on.png"), readFile(dir / "off.png")) << shading;
  }
}

TEST_F(CliTest, HelpAndVersion) {
  const RunResult help = run({"--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_NE(help.out.find("render"), std::string::npos) << help.out;
  const RunResult renderHelp = run({"render", "--help"});
  EXPECT_EQ(renderHelp.exitCode, 0);
  for (const char* option : {"--size", "--eye", "--shading", "--depth-out", "--stats", "--clip-space"})
    EXPECT_NE(renderHelp.out.find(option), std::string::npos) << option;
  const RunResult version = run({"--version"});
  EXPECT_EQ(version.exitCode, 0);
  EXPECT_EQ(version.out.rfind("softgpu ", 0), 0u) << version.out;
  EXPECT_TRUE(listDirectory(dir).empty());
}

}  // namespace
}  // namespace softgpu::clitest
