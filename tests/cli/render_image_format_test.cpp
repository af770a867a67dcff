// End-to-end tests of `softgpu render`'s output formats: the extension of -o chooses PNG or
// EXR, --png-bits 16 writes 16-bit PNG, and any other extension is a usage error that leaves
// no file. The outputs are read back with the library's loader and compared with the 8-bit
// PNG of the same frame (the color target holds 8-bit values, so all three must agree exactly).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli_harness.hpp"
#include "softgpu/io/image_file.hpp"

namespace softgpu::clitest {
namespace {

constexpr int kUsageError = 2;

std::vector<std::string> renderTo(const std::string& output, std::vector<std::string> more = {}) {
  std::vector<std::string> args{"render", "cube", "--size", "40x30", "--threads", "1", "-o", output};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST_F(CliTest, ExrAndSixteenBitPngHoldTheSameFrameAsThePng) {
  for (const auto& args : {renderTo("a.png"), renderTo("a.exr"), renderTo("b.png", {"--png-bits", "16"})}) {
    const RunResult r = run(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"a.exr", "a.png", "b.png"}));
  const Image png = loadImage(dir / "a.png");
  const Image exr = loadImage(dir / "a.exr");
  const Image png16 = loadImage(dir / "b.png");
  ASSERT_EQ(exr.format(), Format::RGBA32_FLOAT);
  ASSERT_EQ(png16.format(), Format::RGBA32_FLOAT);
  ASSERT_EQ(exr.width(), 40);
  ASSERT_EQ(exr.height(), 30);
  std::size_t lit = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const vec4 expected = png.readColor(x, y);
      lit += expected.x + expected.y + expected.z > 0.0f;
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(exr.readColor(x, y)[c], expected[c]) << x << "," << y;
        EXPECT_EQ(png16.readColor(x, y)[c], expected[c]) << x << "," << y;  // v * 257 / 65535 = v / 255
      }
      EXPECT_EQ(exr.readColor(x, y).w, 1.0f);  // RGB only: alpha reads as 1
    }
  EXPECT_GT(lit, 0u);
}

TEST_F(CliTest, UnknownOutputExtensionIsAUsageErrorNamingIt) {
  for (const std::string output : {"a.jpg", "a.tiff", "noextension"}) {
    const RunResult r = run(renderTo(output));
    EXPECT_EQ(r.exitCode, kUsageError) << output;
    EXPECT_NE(r.err.find(output), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(".png, .exr"), std::string::npos) << r.err;
  }
  const RunResult bits = run(renderTo("a.png", {"--png-bits", "12"}));
  EXPECT_EQ(bits.exitCode, kUsageError);
  EXPECT_NE(bits.err.find("--png-bits"), std::string::npos) << bits.err;
  EXPECT_TRUE(listDirectory(dir).empty());
}

}  // namespace
}  // namespace softgpu::clitest
