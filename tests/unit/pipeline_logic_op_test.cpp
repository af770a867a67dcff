// Logic ops through real draws (Vulkan "Logical Operations"): all 16 ops against their
// truth tables, exhaustively over every pair of 8-bit source and destination values on
// RGBA8 UNORM (the lane path) and R8 UINT (the per-lane path), over 32-bit patterns on
// R32 UINT and over 10-bit codes on RGB10A2; the op replaces blending; float and sRGB
// attachments take the color unchanged; the write mask still applies.
#include <gtest/gtest.h>

#include "support/row_draws.hpp"

namespace softgpu::ptest {
namespace {

using Shader1 = UniformColorShader;

/// The truth table of each op, written from the names (VkLogicOp order).
std::uint32_t truthTable(int op, std::uint32_t s, std::uint32_t d) {
  switch (op) {
    case 0: return 0;                // CLEAR
    case 1: return s & d;            // AND
    case 2: return s & ~d;           // AND_REVERSE
    case 3: return s;                // COPY
    case 4: return ~s & d;           // AND_INVERTED
    case 5: return d;                // NO_OP
    case 6: return s ^ d;            // XOR
    case 7: return s | d;            // OR
    case 8: return ~(s | d);         // NOR
    case 9: return ~(s ^ d);         // EQUIVALENT
    case 10: return ~d;              // INVERT
    case 11: return s | ~d;          // OR_REVERSE
    case 12: return ~s;              // COPY_INVERTED
    case 13: return ~s | d;          // OR_INVERTED
    case 14: return ~(s & d);        // NAND
    case 15: return 0xffffffffu;     // SET
  }
  return 0;
}

PipelineState logicState(int op, bool blendToo = false) {
  PipelineState s = standardState();
  s.colorBlend.logicOpEnable = true;
  s.colorBlend.logicOp = static_cast<LogicOp>(op);
  if (blendToo) s.colorBlend.attachments[0] = ColorBlendAttachment::additive();
  return s;
}

/// 256 x 256 target: pixel (x, y) stores destination byte x in every channel (permuted per
/// channel), row y is drawn with source byte y.
void runByteGrid(Format format, int op) {
  const bool unorm = formatClass(format) == FormatClass::Unorm;
  const int channels = channelCount(format);
  // Channel ch sees source (y ^ kSalt[ch]) and destination (x ^ kSalt[ch]): still every pair.
  constexpr std::uint32_t kSalt[4] = {0x00, 0xa5, 0x3c, 0xff};
  Image image(format, 256, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int ch = 0; ch < channels; ++ch) image.texel(x, y)[ch] = std::byte(x ^ kSalt[ch]);
  const Pipeline<Shader1> pipeline = sharedDevice().createPipeline<Shader1>(logicState(op, true));
  std::vector<RowDraw<Shader1>> draws;
  for (int y = 0; y < 256; ++y) {
    Shader1 shader;
    for (int ch = 0; ch < 4; ++ch) {
      const float code = static_cast<float>(y ^ kSalt[ch]);
      shader.colors[0][ch] = unorm ? code / 255.0f : code;
    }
    draws.push_back({&pipeline, shader, y});
  }
  drawRows<Shader1>(sharedDevice(), image, draws);
  int mismatches = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int ch = 0; ch < channels; ++ch) {
        const std::uint32_t want = truthTable(op, y ^ kSalt[ch], x ^ kSalt[ch]) & 0xffu;
        const auto got = std::to_integer<std::uint32_t>(image.texel(x, y)[ch]);
        if (got != want && ++mismatches <= 5)
          ADD_FAILURE() << formatName(format) << " op " << op << " s " << (y ^ kSalt[ch]) << " d " << (x ^ kSalt[ch])
                        << " got " << got << " want " << want;
      }
  EXPECT_EQ(mismatches, 0) << formatName(format) << " op " << op;
}

TEST(LogicOps, EveryOpOverEveryBytePairOnRgba8Unorm) {
  for (int op = 0; op < 16; ++op) runByteGrid(Format::RGBA8_UNORM, op);
}

TEST(LogicOps, EveryOpOverEveryBytePairOnUintFormats) {
  for (int op = 0; op < 16; ++op) {
    runByteGrid(Format::R8_UINT, op);
    runByteGrid(Format::RGBA8_UINT, op);
  }
}

TEST(LogicOps, EveryOpOn32BitAnd10BitPatterns) {
  // R32_UINT: sources are integers a float holds exactly (24 significant bits anywhere in
  // the word); destinations arbitrary words.
  Rng rng(99);
  std::vector<std::uint32_t> sources, destinations;
  for (int i = 0; i < 32; ++i) {
    const auto top = static_cast<std::uint32_t>(rng.range(0, (1 << 24) - 1));
    sources.push_back(top << static_cast<int>(rng.range(0, 8)));
    destinations.push_back(static_cast<std::uint32_t>(rng.range(0, 0xffffffffll)));
  }
  sources.push_back(0xffffff00u);
  destinations.push_back(0x0f0f0f0fu);
  const int w = static_cast<int>(destinations.size()), h = static_cast<int>(sources.size());
  for (int op = 0; op < 16; ++op) {
    Image image(Format::R32_UINT, w, h);
    Image packed(Format::RGB10A2_UNORM, w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        std::memcpy(image.texel(x, y), &destinations[x], 4);
        std::memcpy(packed.texel(x, y), &destinations[x], 4);
      }
    const Pipeline<Shader1> pipeline = sharedDevice().createPipeline<Shader1>(logicState(op));
    std::vector<RowDraw<Shader1>> draws, packedDraws;
    for (int y = 0; y < h; ++y) {
      Shader1 shader;
      shader.colors[0] = {static_cast<float>(sources[y]), 0.0f, 0.0f, 0.0f};
      draws.push_back({&pipeline, shader, y});
      // RGB10A2: the source as UNORM codes taken from the pattern's fields.
      const std::uint32_t s = sources[y];
      shader.colors[0] = {float(s & 1023u) / 1023.0f, float((s >> 10) & 1023u) / 1023.0f,
                          float((s >> 20) & 1023u) / 1023.0f, float(s >> 30) / 3.0f};
      packedDraws.push_back({&pipeline, shader, y});
    }
    drawRows<Shader1>(sharedDevice(), image, draws);
    drawRows<Shader1>(sharedDevice(), packed, packedDraws);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::uint32_t want = truthTable(op, sources[y], destinations[x]);
        ASSERT_EQ(image.readUint(x, y)[0], want) << "op " << op << " s " << sources[y] << " d " << destinations[x];
        std::uint32_t got;
        std::memcpy(&got, packed.texel(x, y), 4);
        ASSERT_EQ(got, want) << "RGB10A2 op " << op;
      }
  }
}

TEST(LogicOps, FloatAndSrgbAttachmentsTakeTheColorUnchangedAndDoNotBlend) {
  for (Format format : {Format::RGBA32_FLOAT, Format::RGBA16_FLOAT, Format::RGBA8_SRGB, Format::R32_FLOAT}) {
    Image image(format, 8, 2);
    image.clear({0.25f, 0.5f, 0.75f, 1.0f});
    const Pipeline<Shader1> pipeline = sharedDevice().createPipeline<Shader1>(logicState(6 /* XOR */, true));
    Shader1 shader;
    shader.colors[0] = {0.125f, 0.375f, 0.625f, 0.5f};
    const RowDraw<Shader1> draw{&pipeline, shader, 0, 2};
    drawRows<Shader1>(sharedDevice(), image, std::span(&draw, 1));
    Image want(format, 1, 1);
    encodeColor(format, shader.colors[0], want.texel(0, 0));
    for (int x = 0; x < 8; ++x) EXPECT_EQ(image.readColor(x, 1), want.readColor(0, 0)) << formatName(format);
  }
}

TEST(LogicOps, WriteMaskApplies) {
  Image image(Format::RGBA8_UNORM, 8, 2);
  image.clear({0.0f, 0.0f, 0.0f, 0.0f});
  PipelineState state = logicState(15 /* SET */);
  state.colorWriteMask[0] = G | A;
  const Pipeline<Shader1> pipeline = sharedDevice().createPipeline<Shader1>(state);
  const RowDraw<Shader1> draw{&pipeline, Shader1{}, 0, 2};
  drawRows<Shader1>(sharedDevice(), image, std::span(&draw, 1));
  for (int x = 0; x < 8; ++x) EXPECT_EQ(image.readColor(x, 0), (vec4{0.0f, 1.0f, 0.0f, 1.0f}));
}

}  // namespace
}  // namespace softgpu::ptest
