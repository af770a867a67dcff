// End-to-end tests of per-material shading in `softgpu render`: a plane of four quads, one
// without material and three with MTL materials (a plain Kd, and two Kd with their own map_Kd),
// seen from straight above with the light along the view axis, so that the Blinn-Phong term
// saturates (c = 1) everywhere on the plane and each quad shows exactly its Kd times its texture.
#include <gtest/gtest.h>

#include <stb/stb_image_write.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

using Rgb = std::array<float, 3>;

/// A 2x2 PNG of one color: every filter and LOD reads exactly that color.
void writeSolidTexture(const std::filesystem::path& path, std::array<std::uint8_t, 3> c) {
  std::uint8_t rgb[12];
  for (int i = 0; i < 12; ++i) rgb[i] = c[i % 3];
  ASSERT_NE(stbi_write_png(path.c_str(), 2, 2, 3, rgb, 6), 0);
}

// The quads, in the xz plane (y = 0), as seen from +y with up -z (screen right = +x, screen
// up = -z): top left has no material, top right `red`, bottom left `warm` (map_Kd warm.png),
// bottom right `cool` (map_Kd cool.png, d 0.5). Faces before any usemtl have no material.
constexpr const char* kMtl =
    "newmtl red\nKd 0.8 0.2 0.1\n"
    "newmtl warm\nKd 1 0.5 1\nmap_Kd warm.png\n"
    "newmtl cool\nKd 0.5 1 1\nd 0.5\nmap_Kd cool.png\n";
constexpr const char* kObj =
    "mtllib plane.mtl\n"
    "v -1 0 -1\nv 0 0 -1\nv 1 0 -1\nv -1 0 0\nv 0 0 0\nv 1 0 0\nv -1 0 1\nv 0 0 1\nv 1 0 1\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\n"
    "f 4/1/1 5/2/1 2/3/1 1/4/1\n"  // top left, no material
    "usemtl red\nf 5/1/1 6/2/1 3/3/1 2/4/1\n"
    "usemtl warm\nf 7/1/1 8/2/1 5/3/1 4/4/1\n"
    "usemtl cool\nf 8/1/1 9/2/1 6/3/1 5/4/1\n";

constexpr Rgb kWarmTexel{200.0f, 100.0f, 40.0f}, kCoolTexel{20.0f, 220.0f, 120.0f};

class MaterialColors : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    writeFile(dir / "plane.mtl", kMtl);
    writeFile(dir / "plane.obj", kObj);
    writeSolidTexture(dir / "warm.png", {200, 100, 40});
    writeSolidTexture(dir / "cool.png", {20, 220, 120});
  }

  /// Renders plane.obj from (0, 5, 0): at that distance the view direction deviates at most
  /// 16 degrees from the normal, where 0.1 + 0.7 N.L + 0.3 (N.H)^32 >= 1, so lighting is 1.
  RgbImage render(const std::vector<std::string>& more) {
    std::vector<std::string> args = {"render", "plane.obj", "--eye", "0,5,0", "--target", "0,0,0", "--up", "0,0,-1",
                                     "--light", "0,0,1", "--size", "64x64", "--color", "0.25,0.5,0.75",
                                     "-o", "out.png"};
    args.insert(args.end(), more.begin(), more.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(dir / "out.png");
  }

  /// The quad centers are 0.5 from the axis: about 7.7 pixels from the image center.
  static void expectQuad(const RgbImage& image, int qx, int qy, Rgb expected, const char* what) {
    ASSERT_EQ(image.width, 64) << what;
    const int x = qx == 0 ? 24 : 40, y = qy == 0 ? 24 : 40;
    const std::uint8_t* p = image.at(x, y);
    for (int c = 0; c < 3; ++c)  // 1: the float product rounds to the nearest UNORM8 value
      EXPECT_NEAR(p[c], std::lround(expected[c]), 1) << what << " channel " << c << " at " << x << "," << y;
  }
};

Rgb times(Rgb kd, Rgb texel255, float scale = 1.0f) {
  return {kd[0] * texel255[0] * scale, kd[1] * texel255[1] * scale, kd[2] * texel255[2] * scale};
}
constexpr Rgb kWhite255{255.0f, 255.0f, 255.0f};

TEST_F(MaterialColors, EachMaterialDrawsWithItsKdTimesItsTexture) {
  for (const char* shading : {"phong", "gouraud", "flat"}) {
    const RgbImage image = render({"--shading", shading});
    expectQuad(image, 0, 0, times({0.25f, 0.5f, 0.75f}, kWhite255), shading);  // the --color
    expectQuad(image, 1, 0, times({0.8f, 0.2f, 0.1f}, kWhite255), shading);
    expectQuad(image, 0, 1, times({1.0f, 0.5f, 1.0f}, kWarmTexel), shading);
    expectQuad(image, 1, 1, times({0.5f, 1.0f, 1.0f}, kCoolTexel), shading);
    EXPECT_EQ(image.at(2, 2)[0], 0) << shading;  // background
  }
}

TEST_F(MaterialColors, TextureFileTexturesTheTrianglesWhoseMaterialNamesNone) {
  writeSolidTexture(dir / "extra.png", {255, 128, 0});
  const Rgb extra{255.0f, 128.0f, 0.0f};
  const RgbImage image = render({"--shading", "phong", "--texture", "extra.png"});
  expectQuad(image, 0, 0, times({0.25f, 0.5f, 0.75f}, extra), "no material");
  expectQuad(image, 1, 0, times({0.8f, 0.2f, 0.1f}, extra), "red");
  expectQuad(image, 0, 1, times({1.0f, 0.5f, 1.0f}, kWarmTexel), "warm keeps its map_Kd");
  expectQuad(image, 1, 1, times({0.5f, 1.0f, 1.0f}, kCoolTexel), "cool keeps its map_Kd");
}

TEST_F(MaterialColors, TextureModeShowsEachMaterialsTextureAndWhiteWithoutOne) {
  const RgbImage image = render({"--shading", "texture"});
  expectQuad(image, 0, 0, kWhite255, "no material");
  expectQuad(image, 1, 0, kWhite255, "red");
  expectQuad(image, 0, 1, kWarmTexel, "warm");
  expectQuad(image, 1, 1, kCoolTexel, "cool");
}

TEST_F(MaterialColors, OpacityDBlendsWithAlphaBlending) {
  // Over a black background alpha blending scales the color by the alpha: d 0.5 halves cool,
  // --opacity 0.8 scales every quad and multiplies cool's d.
  const RgbImage image = render({"--shading", "phong", "--blend", "alpha", "--opacity", "0.8"});
  expectQuad(image, 0, 0, times({0.25f, 0.5f, 0.75f}, kWhite255, 0.8f), "no material");
  expectQuad(image, 1, 0, times({0.8f, 0.2f, 0.1f}, kWhite255, 0.8f), "red");
  expectQuad(image, 0, 1, times({1.0f, 0.5f, 1.0f}, kWarmTexel, 0.8f), "warm");
  expectQuad(image, 1, 1, times({0.5f, 1.0f, 1.0f}, kCoolTexel, 0.4f), "cool");
}

TEST_F(MaterialColors, IdModeKeepsTheFileTriangleIndex) {
  // Materials do not change what id mode draws: triangle k (fan-split quads, file order) is k + 1.
  const RgbImage image = render({"--shading", "id"});
  ASSERT_EQ(image.width, 64);
  // Each quad fan-splits into 2 triangles; the quad centers lie on the split diagonal, so look
  // a few pixels off it, into each quad's second triangle (corners 0, 2, 3).
  const std::array<std::array<int, 2>, 4> points{{{21, 21}, {37, 21}, {21, 37}, {37, 37}}};
  for (int quad = 0; quad < 4; ++quad) {
    const std::uint8_t* p = image.at(points[quad][0], points[quad][1]);
    EXPECT_EQ(p[0], 0);
    EXPECT_EQ(p[1], 0);
    EXPECT_EQ(p[2], 2 * quad + 2) << "quad " << quad;
  }
}

TEST_F(CliTest, MaterialRunsDrawInFileOrder) {
  // Three coplanar squares with the depth test off: the last one drawn shows. Its material
  // (red) also colors the first, so drawing grouped by material would show green instead.
  writeFile(dir / "m.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  writeFile(dir / "m.obj",
            "mtllib m.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvn 0 1 0\n"
            "usemtl red\nf 4//1 3//1 2//1 1//1\nusemtl green\nf 4//1 3//1 2//1 1//1\nusemtl red\nf 4//1 3//1 2//1 1//1\n");
  const RunResult r = run({"render", "m.obj", "--eye", "0,5,0", "--target", "0,0,0", "--up", "0,0,-1", "--light",
                           "0,0,1", "--size", "32x32", "--depth-test", "off", "-o", "out.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage image = readPng(dir / "out.png");
  ASSERT_EQ(image.width, 32);
  EXPECT_EQ(image.at(16, 16)[0], 255);
  EXPECT_EQ(image.at(16, 16)[1], 0);
}

TEST_F(CliTest, MapKdWithoutTextureCoordinatesIsAWarningAndKdStillApplies) {
  writeSolidTexture(dir / "t.png", {10, 20, 30});
  writeFile(dir / "m.mtl", "newmtl red\nKd 1 0 0\nmap_Kd t.png\n");
  writeFile(dir / "m.obj",
            "mtllib m.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvn 0 1 0\nusemtl red\nf 4//1 3//1 2//1 1//1\n");
  const RunResult r = run({"render", "m.obj", "--eye", "0,5,0", "--target", "0,0,0", "--up", "0,0,-1", "--light",
                           "0,0,1", "--size", "32x32", "-o", "out.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("texture coordinates"), std::string::npos) << r.err;
  const RgbImage image = readPng(dir / "out.png");
  ASSERT_EQ(image.width, 32);
  EXPECT_EQ(image.at(16, 16)[0], 255);
  EXPECT_EQ(image.at(16, 16)[1], 0);
}

}  // namespace
}  // namespace softgpu::clitest
