// End-to-end tests of `softgpu render --blend off|alpha|additive --opacity A`: two
// overlapping clip-space triangles (tests/data/cli/overlap_pair.obj) blended in face order,
// checked against the blend equation with 8-bit rounding after each triangle; the depth test
// still rejects a hidden face; id mode adds ids with additive blending; bad values fail.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

// Pixels of a 64x64 image well inside each region of overlap_pair.obj (the centers' NDC
// coordinates are (x + 0.5) / 32 - 1 and 1 - (y + 0.5) / 32).
constexpr std::array<int, 2> kOnlyA{16, 48}, kOnlyB{48, 16}, kBoth{32, 32}, kNeither{1, 1};

std::array<int, 3> rgbAt(const RgbImage& image, std::array<int, 2> p) {
  const std::uint8_t* c = image.at(p[0], p[1]);
  return {c[0], c[1], c[2]};
}

class BlendCliTest : public CliTest {
 protected:
  RgbImage render(std::vector<std::string> extra) {
    std::vector<std::string> args{"render", dataFile("overlap_pair.obj"), "--clip-space", "--size", "64x64", "-o",
                                  "out.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(dir / "out.png");
  }
};

TEST_F(BlendCliTest, AlphaBlendsEachFaceOverTheOneBefore) {
  // Red with alpha 0.4 over blue: 0.4 r + 0.6 d, rounded to 8 bits after each face:
  // once (102, 0, 153); twice r = 0.4 + 0.6 * 102/255 = 0.64 -> 163, b = 0.6 * 153/255 = 0.36 -> 92.
  const RgbImage image = render({"--shading", "unlit", "--color", "1,0,0", "--background", "0,0,1", "--blend",
                                 "alpha", "--opacity", "0.4", "--depth-test", "off"});
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(rgbAt(image, kOnlyA), (std::array<int, 3>{102, 0, 153}));
  EXPECT_EQ(rgbAt(image, kOnlyB), (std::array<int, 3>{102, 0, 153}));
  EXPECT_EQ(rgbAt(image, kBoth), (std::array<int, 3>{163, 0, 92}));
  EXPECT_EQ(rgbAt(image, kNeither), (std::array<int, 3>{0, 0, 255}));
}

TEST_F(BlendCliTest, DepthTestStillRejectsTheFaceBehind) {
  // Face B lies behind A: with the depth test on (the default) it does not blend where A is.
  const RgbImage image = render({"--shading", "unlit", "--color", "1,0,0", "--background", "0,0,1", "--blend",
                                 "alpha", "--opacity", "0.4"});
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(rgbAt(image, kBoth), (std::array<int, 3>{102, 0, 153}));
  EXPECT_EQ(rgbAt(image, kOnlyB), (std::array<int, 3>{102, 0, 153}));
}

TEST_F(BlendCliTest, AdditiveAddsColorsAndIds) {
  // one, one: 0.2 and 0.6 per face onto a 0.25 blue background.
  const RgbImage unlit = render({"--shading", "unlit", "--color", "0.2,0.6,0", "--background", "0,0,0.25",
                                 "--blend", "additive", "--depth-test", "off"});
  ASSERT_FALSE(unlit.empty());
  EXPECT_EQ(rgbAt(unlit, kOnlyA), (std::array<int, 3>{51, 153, 64}));
  EXPECT_EQ(rgbAt(unlit, kBoth), (std::array<int, 3>{102, 255, 64}));
  // Ids 1 and 2 (face index + 1) add to 3 where both faces are; opacity does not scale color.
  const RgbImage id = render({"--shading", "id", "--blend", "additive", "--opacity", "0.3", "--depth-test", "off"});
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(rgbAt(id, kOnlyA), (std::array<int, 3>{0, 0, 1}));
  EXPECT_EQ(rgbAt(id, kOnlyB), (std::array<int, 3>{0, 0, 2}));
  EXPECT_EQ(rgbAt(id, kBoth), (std::array<int, 3>{0, 0, 3}));
  EXPECT_EQ(rgbAt(id, kNeither), (std::array<int, 3>{0, 0, 0}));
}

TEST_F(BlendCliTest, OffAndOpacityOneWriteTheLastFace) {
  const RgbImage off = render({"--shading", "id", "--depth-test", "off", "--opacity", "0.5"});
  ASSERT_FALSE(off.empty());
  EXPECT_EQ(rgbAt(off, kBoth), (std::array<int, 3>{0, 0, 2}));
  const RgbImage opaque = render({"--shading", "id", "--depth-test", "off", "--blend", "alpha", "--opacity", "1"});
  EXPECT_EQ(opaque.rgb, off.rgb);
}

TEST_F(BlendCliTest, BadValuesAreUsageErrorsNamingTheOption) {
  for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{
           {"--blend", "multiply"}, {"--opacity", "1.5"}, {"--opacity", "-0.1"}, {"--opacity", "nan"},
           {"--opacity", "half"}}) {
    const RunResult r = run({"render", "cube", "--size", "16x16", "-o", "bad.png", option, value});
    EXPECT_EQ(r.exitCode, 2) << option << " " << value;
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
    EXPECT_TRUE(listDirectory(dir).empty()) << option << " " << value;
  }
}

}  // namespace
}  // namespace softgpu::clitest
