// Comparison (shadow) samplers: every compare op, nearest and 2x2 bilinear percentage-closer
// filtering (compare each texel, then filter the 0/1 results with the bilinear weights),
// border texels, D16 reference clamping and textureGatherCompare, against closed form.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

bool passes(CompareOp op, float ref, float d) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return ref < d;
    case CompareOp::Equal: return ref == d;
    case CompareOp::LessOrEqual: return ref <= d;
    case CompareOp::Greater: return ref > d;
    case CompareOp::NotEqual: return ref != d;
    case CompareOp::GreaterOrEqual: return ref >= d;
    case CompareOp::Always: return true;
  }
  return false;
}

constexpr std::array<CompareOp, 8> kOps = {CompareOp::Never,   CompareOp::Less,     CompareOp::Equal,
                                           CompareOp::LessOrEqual, CompareOp::Greater, CompareOp::NotEqual,
                                           CompareOp::GreaterOrEqual, CompareOp::Always};

Texture depthTexture(const std::array<float, 4>& d) {
  Texture t({.format = Format::D32_FLOAT, .width = 2, .height = 2});
  t.upload(0, 0, std::as_bytes(std::span(d)));
  return t;
}

SamplerState shadowSampler(CompareOp op, Filter filter) {
  SamplerState s;
  s.compareEnable = true;
  s.compareOp = op;
  s.magFilter = s.minFilter = filter;
  s.addressModeU = s.addressModeV = AddressMode::ClampToEdge;
  return s;
}

TEST(TextureCompare, BilinearPercentageCloserWeightsForEveryOp) {
  const std::array<float, 4> d = {0.2f, 0.5f, 0.5f, 0.8f};  // (0,0) (1,0) (0,1) (1,1)
  const Texture t = depthTexture(d);
  const float a = 0.3f, b = 0.6f;  // bilinear weights toward texel column 1 and row 1
  const vec2 p{(a + 0.5f) / 2.0f, (b + 0.5f) / 2.0f};
  const float w[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
  for (CompareOp op : kOps)
    for (float ref : {0.1f, 0.5f, 0.6f, 0.9f}) {
      const SampledTexture s(t, Sampler(shadowSampler(op, Filter::Linear)));
      float want = 0.0f;
      for (int i = 0; i < 4; ++i) want += passes(op, ref, d[i]) ? w[i] : 0.0f;
      EXPECT_NEAR(textureCompare(s, p, ref), want, 1e-6f) << "op " << int(op) << " ref " << ref;
      // Lanes agree, and so does the explicit-LOD form.
      const Lanes got = textureLodCompare(s, vec2T<Lanes>{Lanes(p.x), Lanes(p.y)}, Lanes(ref), Lanes(0.0f));
      EXPECT_NEAR(got[kLaneCount - 1], want, 1e-6f);
      // Nearest: the one texel containing the point, (0, 1) here.
      const SampledTexture n(t, Sampler(shadowSampler(op, Filter::Nearest)));
      EXPECT_EQ(textureCompare(n, p, ref), passes(op, ref, d[2]) ? 1.0f : 0.0f);
    }
}

TEST(TextureCompare, FilteringTheResultsIsNotFilteringTheDepths) {
  // Depths 0 and 1 side by side, reference 0.4, sampled halfway: compare-then-filter gives
  // 0.5 (one texel passes); filter-then-compare would compare 0.5 and give 1 or 0.
  const Texture t = depthTexture({0.0f, 1.0f, 0.0f, 1.0f});
  const SampledTexture s(t, Sampler(shadowSampler(CompareOp::Less, Filter::Linear)));
  EXPECT_NEAR(textureCompare(s, vec2{0.5f, 0.5f}, 0.4f), 0.5f, 1e-6f);
}

TEST(TextureCompare, BorderTexelsCompareTheBorderDepth) {
  const Texture t = depthTexture({0.5f, 0.5f, 0.5f, 0.5f});
  SamplerState st = shadowSampler(CompareOp::Less, Filter::Linear);
  st.addressModeU = st.addressModeV = AddressMode::ClampToBorder;
  st.borderColor = BorderColor::FloatOpaqueWhite;  // depth 1 outside
  const SampledTexture s(t, Sampler(st));
  // At the corner (0, 0): one quarter texel (0.7 < 0.5 fails), three quarters border (0.7 < 1).
  EXPECT_NEAR(textureCompare(s, vec2{0.0f, 0.0f}, 0.7f), 0.75f, 1e-6f);
}

TEST(TextureCompare, D16ClampsTheReferenceAndGatherReturnsEachResult) {
  Texture t({.format = Format::D16_UNORM, .width = 2, .height = 2});
  const std::uint16_t d[4] = {0, 65535, 32768, 65535};
  t.upload(0, 0, std::as_bytes(std::span(d)));
  const SampledTexture s(t, Sampler(shadowSampler(CompareOp::GreaterOrEqual, Filter::Nearest)));
  // A reference above 1 clamps to 1 for UNORM depth: 1 >= 1 passes.
  EXPECT_EQ(textureCompare(s, vec2{0.75f, 0.25f}, 1.5f), 1.0f);
  EXPECT_EQ(textureCompare(s, vec2{0.75f, 0.25f}, 0.9f), 0.0f);
  const vec4 g = textureGatherCompare(s, vec2{0.5f, 0.5f}, 0.6f);
  // Depths (i0,j1) = 32768/65535, (i1,j1) = 1, (i1,j0) = 1, (i0,j0) = 0; 0.6 >= depth.
  EXPECT_EQ(g.x, 1.0f);
  EXPECT_EQ(g.y, 0.0f);
  EXPECT_EQ(g.z, 0.0f);
  EXPECT_EQ(g.w, 1.0f);
}

}  // namespace
}  // namespace softgpu
