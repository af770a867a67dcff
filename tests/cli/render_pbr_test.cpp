// End-to-end tests of the default PBR shading of `softgpu render SCENE.gltf`: every shared
// sample renders a finite, non-trivial image; --env reads a small Radiance .hdr the test
// writes; bad --exposure, --tone-map and --env values fail naming the option and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

namespace fs = std::filesystem;

constexpr int kUsageError = 2;

fs::path sample(const std::string& name) { return fs::path(SOFTGPU_SHARED_MODELS) / "gltf" / name; }

#define REQUIRE_SCENES()                                                                                   \
  do {                                                                                                     \
    if (!fs::exists(sample("Box/Box.gltf"))) GTEST_SKIP() << "no shared models at " SOFTGPU_SHARED_MODELS; \
  } while (0)

using RenderPbr = CliTest;

/// A 4 x 2 uncompressed Radiance image, every texel the same RGBE value.
std::string uniformHdr(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t e) {
  std::string s = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n";
  for (int i = 0; i < 8; ++i) s += {static_cast<char>(r), static_cast<char>(g), static_cast<char>(b), static_cast<char>(e)};
  return s;
}

std::size_t distinctColors(const RgbImage& image) {
  std::vector<std::uint32_t> seen;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      const std::uint32_t c = p[0] << 16 | p[1] << 8 | p[2];
      if (std::find(seen.begin(), seen.end(), c) == seen.end()) seen.push_back(c);
      if (seen.size() > 64) return seen.size();
    }
  return seen.size();
}

TEST_F(RenderPbr, EverySharedSampleRendersWithTheDefaultPbrShading) {
  REQUIRE_SCENES();
  for (const char* model : {"Box/Box.gltf", "BoxTextured/BoxTextured.gltf", "DamagedHelmet/DamagedHelmet.gltf"}) {
    const RunResult r = run({"render", sample(model).string(), "--size", "96x64", "--stats", "-o", "out.png"});
    ASSERT_EQ(r.exitCode, 0) << model << ": " << r.err;
    EXPECT_NE(r.out.find("\"shading\":\"pbr\""), std::string::npos) << r.out;
    const RgbImage image = readPng(dir / "out.png");
    ASSERT_EQ(image.width, 96);
    ASSERT_EQ(image.height, 64);
    // Lit by the sky: a good part of the image is covered and shaded (the box: one color per face).
    EXPECT_GT(image.countNot(0, 0, 0), 96u * 64u / 20u) << model << " is (almost) all background";
    EXPECT_GT(distinctColors(image), 3u) << model << " is flat";
  }
}

TEST_F(RenderPbr, EnvironmentFileExposureAndToneMapChangeTheImage) {
  REQUIRE_SCENES();
  writeFile(dir / "gray.hdr", uniformHdr(128, 128, 128, 128));  // radiance 0.5 everywhere
  const std::string box = sample("Box/Box.gltf").string();
  const auto render = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args{"render", box, "--size", "64x64", "--env", "gray.hdr", "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(dir / out);
  };
  const RgbImage base = render({}, "a.png");
  const RgbImage brighter = render({"--exposure", "4"}, "b.png");
  const RgbImage linear = render({"--tone-map", "none"}, "c.png");
  ASSERT_FALSE(base.empty());
  ASSERT_FALSE(brighter.empty());
  ASSERT_FALSE(linear.empty());
  const std::uint8_t* a = base.at(32, 32);
  const std::uint8_t* b = brighter.at(32, 32);
  EXPECT_GT(base.countNot(0, 0, 0), 64u * 64u / 10u);
  EXPECT_GT(b[0] + b[1] + b[2], a[0] + a[1] + a[2] + 30) << "exposure 4 should brighten the box";
  EXPECT_NE(base.rgb, linear.rgb) << "the tone curve should change the image";
  // Any shading but pbr ignores the environment options, so they are refused with it.
  const RunResult phong = run({"render", box, "--shading", "phong", "--exposure", "2", "-o", "p.png"});
  EXPECT_EQ(phong.exitCode, kUsageError);
  EXPECT_NE(phong.err.find("--exposure"), std::string::npos) << phong.err;
  EXPECT_FALSE(fs::exists(dir / "p.png"));
}

struct BadPbr {
  const char* label;
  std::vector<std::string> options;
  std::string mentions;
};
void PrintTo(const BadPbr& c, std::ostream* out) { *out << c.label; }

class RenderPbrErrors : public CliTest, public ::testing::WithParamInterface<BadPbr> {};

TEST_P(RenderPbrErrors, FailNamingTheOptionAndWriteNothing) {
  REQUIRE_SCENES();
  std::vector<std::string> args{"render", sample("Box/Box.gltf").string(), "--size", "16x16", "-o", "out.png"};
  args.insert(args.end(), GetParam().options.begin(), GetParam().options.end());
  const RunResult r = run(args);
  EXPECT_EQ(r.exitCode, kUsageError) << r.err;
  EXPECT_NE(r.err.find(GetParam().mentions), std::string::npos) << r.err;
  EXPECT_TRUE(listDirectory(dir).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Options, RenderPbrErrors,
    ::testing::Values(BadPbr{"exposure_zero", {"--exposure", "0"}, "--exposure"},
                      BadPbr{"exposure_negative", {"--exposure", "-1"}, "--exposure"},
                      BadPbr{"exposure_nan", {"--exposure", "nan"}, "--exposure"},
                      BadPbr{"exposure_inf", {"--exposure", "inf"}, "--exposure"},
                      BadPbr{"tone_map_word", {"--tone-map", "filmic"}, "--tone-map"},
                      BadPbr{"env_missing", {"--env", "nowhere.hdr"}, "nowhere.hdr"},
                      BadPbr{"pbr_for_obj_option", {"--shading", "bogus"}, "--shading"}),
    [](const auto& info) { return std::string(info.param.label); });

TEST_F(RenderPbr, PbrAndItsOptionsAreForScenesOnly) {
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {"--shading", "pbr"}, {"--exposure", "2"}, {"--tone-map", "aces"}, {"--env", "x.hdr"}}) {
    std::vector<std::string> args{"render", "cube", "--size", "16x16", "-o", "o.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, kUsageError) << extra[0] << ": " << r.err;
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
    EXPECT_TRUE(listDirectory(dir).empty());
  }
}

}  // namespace
}  // namespace softgpu::clitest
