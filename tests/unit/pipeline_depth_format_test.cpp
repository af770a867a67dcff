// The depth/stencil formats, through the public API: texel layouts and round trips of
// D16, D24_UNORM_S8_UINT, D32_FLOAT and D32_FLOAT_S8_UINT (UNORM rounding to nearest against
// the exact d * (2^n - 1)), depth and stencil aspects written independently (image clears and
// pass clears of one aspect keep the other), stencil readback errors on formats without
// stencil, and depth compared at the attachment's precision in real draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

const Format kDepthFormats[] = {Format::D16_UNORM, Format::D24_UNORM_S8_UINT, Format::D32_FLOAT,
                                Format::D32_FLOAT_S8_UINT};

TEST(DepthFormats, SizesNamesAndAspects) {
  EXPECT_EQ(bytesPerTexel(Format::D16_UNORM), 2u);
  EXPECT_EQ(bytesPerTexel(Format::D24_UNORM_S8_UINT), 4u);
  EXPECT_EQ(bytesPerTexel(Format::D32_FLOAT), 4u);
  EXPECT_EQ(bytesPerTexel(Format::D32_FLOAT_S8_UINT), 8u);
  for (Format f : kDepthFormats) EXPECT_TRUE(isDepthFormat(f)) << formatName(f);
  EXPECT_FALSE(isDepthFormat(Format::RGBA8_UNORM));
  EXPECT_TRUE(hasStencil(Format::D24_UNORM_S8_UINT));
  EXPECT_TRUE(hasStencil(Format::D32_FLOAT_S8_UINT));
  EXPECT_FALSE(hasStencil(Format::D32_FLOAT));
  EXPECT_FALSE(hasStencil(Format::D16_UNORM));
  EXPECT_EQ(formatName(Format::D24_UNORM_S8_UINT), "D24_UNORM_S8_UINT");
  EXPECT_EQ(formatName(Format::D32_FLOAT_S8_UINT), "D32_FLOAT_S8_UINT");
}

TEST(DepthFormats, UnormDepthRoundsToNearestAndClamps) {
  for (auto [format, bits] : {std::pair{Format::D16_UNORM, 16}, std::pair{Format::D24_UNORM_S8_UINT, 24}}) {
    const double max = std::ldexp(1.0, bits) - 1.0;
    for (double units : {0.0, 1.0, 2.0, 12345.0, max / 3.0, max - 1.0, max}) {
      for (double frac : {-0.3, 0.0, 0.3}) {
        const double exact = std::floor(units) + frac;
        if (exact < 0.0 || exact > max) continue;
        const float depth = static_cast<float>(exact / max);
        std::byte texel[8]{};
        encodeDepth(format, depth, texel);
        // The nearest unit to the float actually encoded (exact in double).
        const double want = std::nearbyint(static_cast<double>(depth) * max);
        EXPECT_EQ(std::nearbyint(decodeDepth(format, texel) * max), want) << formatName(format) << " " << exact;
        EXPECT_EQ(decodeDepth(format, texel), static_cast<float>(want / max));
      }
    }
    std::byte texel[8]{};
    encodeDepth(format, -0.5f, texel);
    EXPECT_EQ(decodeDepth(format, texel), 0.0f);
    encodeDepth(format, 2.0f, texel);
    EXPECT_EQ(decodeDepth(format, texel), 1.0f);
    encodeDepth(format, std::nanf(""), texel);
    EXPECT_EQ(decodeDepth(format, texel), 0.0f);
  }
}

TEST(DepthFormats, TexelLayoutsAndIndependentAspects) {
  // D24S8: one little-endian word, depth in bits 0..23, stencil in 24..31.
  std::byte t[8]{};
  encodeDepth(Format::D24_UNORM_S8_UINT, 1.0f, t);
  encodeStencil(Format::D24_UNORM_S8_UINT, 0xa5, t);
  std::uint32_t word;
  std::memcpy(&word, t, 4);
  EXPECT_EQ(word, 0xa5ffffffu);
  encodeDepth(Format::D24_UNORM_S8_UINT, 0.0f, t);  // keeps the stencil
  std::memcpy(&word, t, 4);
  EXPECT_EQ(word, 0xa5000000u);
  EXPECT_EQ(decodeStencil(Format::D24_UNORM_S8_UINT, t), 0xa5);

  // D32S8: the float in bytes 0..3, the stencil in byte 4.
  std::byte u[8]{};
  encodeDepth(Format::D32_FLOAT_S8_UINT, 0.3f, u);
  encodeStencil(Format::D32_FLOAT_S8_UINT, 0x5a, u);
  float d;
  std::memcpy(&d, u, 4);
  EXPECT_EQ(d, 0.3f);
  EXPECT_EQ(std::to_integer<int>(u[4]), 0x5a);
  encodeStencil(Format::D32_FLOAT_S8_UINT, 7, u);
  EXPECT_EQ(decodeDepth(Format::D32_FLOAT_S8_UINT, u), 0.3f);
  EXPECT_EQ(decodeStencil(Format::D32_FLOAT_S8_UINT, u), 7);
}

TEST(DepthFormats, ImageClearsOfOneAspectKeepTheOther) {
  for (Format f : {Format::D24_UNORM_S8_UINT, Format::D32_FLOAT_S8_UINT}) {
    Image image(f, 5, 3);
    image.clearStencil(0x1c3);  // low 8 bits
    image.clearDepth(0.5f);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) {
        EXPECT_EQ(image.readStencil(x, y), 0xc3);
        EXPECT_NEAR(image.readDepth(x, y), 0.5f, 1e-7f);
      }
    image.clearStencil(9);
    EXPECT_NEAR(image.readDepth(4, 2), 0.5f, 1e-7f);
    EXPECT_EQ(image.readStencils(), std::vector<std::uint8_t>(15, 9));
  }
  Image depthOnly(Format::D32_FLOAT, 4, 4), color(Format::RGBA8_UNORM, 4, 4);
  EXPECT_THROW(depthOnly.clearStencil(1), ApiError);
  EXPECT_THROW((void)depthOnly.readStencil(0, 0), ApiError);
  EXPECT_THROW((void)Image(Format::D16_UNORM, 2, 2).readStencils(), ApiError);
  EXPECT_THROW(color.clearDepth(0.5f), ApiError);
}

TEST(DepthFormats, PassClearsEachAspectByItsOwnValue) {
  // Vulkan clears depth and stencil by separate load ops: a pass that clears only one
  // aspect loads the other.
  Device& device = sharedDevice();
  for (Format f : {Format::D24_UNORM_S8_UINT, Format::D32_FLOAT_S8_UINT}) {
    Image color(Format::RGBA8_UNORM, 70, 70), depth(f, 70, 70);  // more than one tile
    depth.clearDepth(0.25f);
    depth.clearStencil(17);
    for (int which = 0; which < 3; ++which) {
      ClearValues clear;
      if (which != 1) clear.depth = 0.75f;
      if (which != 0) clear.stencil = 0x142u;
      CommandBuffer cb;
      cb.beginRendering(RenderTarget::of(&color, &depth), clear);
      cb.endRendering();
      device.queue().submit(cb).wait();
      const float wantDepth = which == 1 ? 0.25f : 0.75f;
      const int wantStencil = which == 0 ? 17 : 0x42;
      for (int y = 0; y < 70; y += 23)
        for (int x = 0; x < 70; x += 23) {
          EXPECT_NEAR(depth.readDepth(x, y), wantDepth, 1e-7f) << formatName(f) << " case " << which;
          EXPECT_EQ(depth.readStencil(x, y), wantStencil) << formatName(f) << " case " << which;
        }
      depth.clearDepth(0.25f);
      depth.clearStencil(17);
    }
  }
}

TEST(DepthFormats, CombinedFormatsAreRejectedAsColorAttachments) {
  Device& device = sharedDevice();
  Image asColor(Format::D24_UNORM_S8_UINT, 8, 8);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&asColor));
  cb.endRendering();
  EXPECT_THROW(device.queue().submit(cb).wait(), ApiError);
}

TEST(DepthFormats, DepthIsComparedAtTheAttachmentsPrecision) {
  // A at depth a, then B (Equal) at a depth b != a that the format stores as the same value:
  // B passes exactly where the format cannot tell them apart; D32F always tells.
  Device& device = sharedDevice();
  for (Format f : kDepthFormats) {
    const bool unorm = f == Format::D16_UNORM || f == Format::D24_UNORM_S8_UINT;
    const double max = f == Format::D16_UNORM ? 65535.0 : 16777215.0;
    const double a = 1000.0 / max;                     // exactly unit 1000 (as near as float gets)
    const double bSame = (1000.0 + 0.25) / max;        // rounds to unit 1000
    const double bOther = (1000.0 + 0.75) / max;       // rounds to unit 1001
    for (double b : {bSame, bOther}) {
      PipelineState first = standardState(), second = standardState();
      first.depth = {true, true, CompareOp::Always};
      second.depth = {true, false, CompareOp::Equal};
      const Pipeline<IdShader> pa = device.createPipeline<IdShader>(first, IdShader{1.0f});
      const Pipeline<IdShader> pb = device.createPipeline<IdShader>(second, IdShader{2.0f});
      const auto quad = [](double z) {
        const vec4 p0 = windowToClip(0, 0, 16, 16, z), p1 = windowToClip(16, 0, 16, 16, z),
                   p2 = windowToClip(16, 16, 16, 16, z), p3 = windowToClip(0, 16, 16, 16, z);
        return std::vector<Vertex>{{p0, {}}, {p1, {}}, {p2, {}}, {p0, {}}, {p2, {}}, {p3, {}}};
      };
      const Buffer va = Buffer::fromVector(quad(a)), vb = Buffer::fromVector(quad(b));
      const Frame fr = runPass(device, TargetSpec::sized(16, 16, f), [&](CommandBuffer& cb) {
        cb.bindPipeline(pa);
        cb.bindVertexBuffer(0, va);
        cb.draw(6);
        cb.bindPipeline(pb);
        cb.bindVertexBuffer(0, vb);
        cb.draw(6);
      });
      const bool wantPass = unorm && b == bSame;
      EXPECT_EQ(fr.at(7, 7).y, wantPass ? 2.0f : 1.0f) << formatName(f) << " b " << b;
      if (unorm) {
        EXPECT_EQ(std::nearbyint(fr.depthAt(7, 7) * max), 1000.0) << formatName(f);
      }
    }
  }
}

}  // namespace
}  // namespace softgpu::ptest
