// End-to-end tests of `softgpu render --texture`: the texture mode shows the texture upright
// (OBJ v = 0 = the image's bottom row) with every --filter and --wrap name, phong and gouraud
// use it, and each bad combination is an error naming the option or file.
#include <gtest/gtest.h>

#include <stb/stb_image_write.h>

#include <fstream>
#include <string>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

/// A 2x2 PNG: top row red, green; bottom row blue, white.
void writeQuadrantTexture(const std::filesystem::path& path) {
  const std::uint8_t rgb[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  ASSERT_NE(stbi_write_png(path.c_str(), 2, 2, 3, rgb, 6), 0);
}

// The built-in plane seen from above with -z up: u runs right, v up the screen.
const std::vector<std::string> kTopView = {"render", "plane", "--eye", "0,2,0", "--target", "0,0,0", "--up", "0,0,-1",
                                           "--size", "64x64"};

std::vector<std::string> withArgs(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

class TextureFilterNames : public CliTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(TextureFilterNames, TextureModeShowsTheImageUpright) {
  writeQuadrantTexture(dir / "t.png");
  const RunResult r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "t.png", "--filter", GetParam(),
                                              "--wrap", "clamp", "-o", "out.png"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage image = readPng(dir / "out.png");
  ASSERT_EQ(image.width, 64);
  const auto expectColor = [&](int x, int y, int red, int green, int blue) {
    const std::uint8_t* p = image.at(x, y);
    // Near a texel center linear filters mix in a few percent of the neighbours.
    EXPECT_NEAR(p[0], red, 24) << x << "," << y;
    EXPECT_NEAR(p[1], green, 24) << x << "," << y;
    EXPECT_NEAR(p[2], blue, 24) << x << "," << y;
  };
  // Quadrant centers (the plane spans about pixels 13..51): near the texel centers of the
  // 2x2 texture, where every filter gives (about) the texel itself.
  expectColor(22, 22, 255, 0, 0);
  expectColor(41, 22, 0, 255, 0);
  expectColor(22, 41, 0, 0, 255);
  expectColor(41, 41, 255, 255, 255);
  expectColor(2, 2, 0, 0, 0);  // background
}

INSTANTIATE_TEST_SUITE_P(Filters, TextureFilterNames, ::testing::Values("nearest", "linear", "trilinear", "aniso16"));

TEST_F(CliTest, TheModelsMapKdIsItsTexture) {
  // A unit quad in the xz plane with texture coordinates and a material whose map_Kd is the
  // quadrant texture: --shading texture needs no --texture, and shows it upright.
  writeQuadrantTexture(dir / "t.png");
  {
    std::ofstream mtl(dir / "quad.mtl");
    mtl << "newmtl painted\nKd 1 1 1\nmap_Kd t.png\n";
    std::ofstream obj(dir / "quad.obj");
    obj << "mtllib quad.mtl\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\n"
           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3 4/4\n";
  }
  std::vector<std::string> args = kTopView;
  args[1] = "quad.obj";
  const RunResult r = run(withArgs(args, {"--shading", "texture", "--filter", "nearest", "-o", "out.png"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage image = readPng(dir / "out.png");
  const std::uint8_t* topLeft = image.at(22, 22);
  const std::uint8_t* bottomLeft = image.at(22, 41);
  EXPECT_EQ(topLeft[0], 255);
  EXPECT_EQ(topLeft[1], 0);
  EXPECT_EQ(bottomLeft[2], 255);
  EXPECT_EQ(bottomLeft[0], 0);
}

TEST_F(CliTest, WrapNamesAndLitModesWithATexture) {
  writeQuadrantTexture(dir / "t.png");
  for (const char* wrap : {"repeat", "clamp", "mirror"}) {
    const RunResult r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "t.png", "--wrap", wrap, "-o",
                                                std::string(wrap) + ".png"}));
    EXPECT_EQ(r.exitCode, 0) << wrap << ": " << r.err;
  }
  for (const char* mode : {"phong", "gouraud"}) {
    const RunResult r = run(withArgs(kTopView, {"--shading", mode, "--texture", "t.png", "-o", std::string(mode) + ".png"}));
    ASSERT_EQ(r.exitCode, 0) << mode << ": " << r.err;
    // The lit plane keeps the texture's hue in each quadrant: red stays red (trilinear mixes
    // in a few percent of the green and blue neighbours).
    const RgbImage image = readPng(dir / (std::string(mode) + ".png"));
    const std::uint8_t* p = image.at(22, 22);
    EXPECT_GT(p[0], 40) << mode;
    EXPECT_LT(p[1], 16) << mode;
    EXPECT_LT(p[2], 16) << mode;
  }
}

TEST_F(CliTest, TextureErrorsNameTheOptionOrFile) {
  writeQuadrantTexture(dir / "t.png");
  RunResult r = run(withArgs(kTopView, {"--shading", "texture"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--texture"), std::string::npos) << r.err;

  r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "missing.png"}));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;

  writeFile(dir / "garbage.png", "not a png at all");
  r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "garbage.png"}));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("garbage.png"), std::string::npos) << r.err;

  r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "t.png", "--filter", "bicubic"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--filter"), std::string::npos) << r.err;

  r = run(withArgs(kTopView, {"--shading", "texture", "--texture", "t.png", "--wrap", "border"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--wrap"), std::string::npos) << r.err;

  r = run({"render", dataFile("tetrahedron.obj").string(), "--shading", "texture", "--texture", "t.png"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("texture coordinates"), std::string::npos) << r.err;
  EXPECT_TRUE(listDirectory(dir) == std::vector<std::string>({"garbage.png", "t.png"}));
}

}  // namespace
}  // namespace softgpu::clitest
