// Blending against llvmpipe: random overlapping triangles, each with its own flat color,
// drawn in order with lpref's two presets (--blend additive and alpha) into RGBA8, by softgpu
// and by llvmpipe through OSMesa, compared pixel by pixel.
//
// Tolerance policy, fixed up front:
// - additive (one, one) with colors that are multiples of 1/255: every sum is an exact code,
//   so the images must be identical (this checks coverage, order and the saturating add).
// - alpha (src_alpha, one_minus_src_alpha): llvmpipe blends RGBA8 in 8-bit fixed point (the
//   source and its alpha are first rounded to 8 bits, products rounded to 8 bits), softgpu in
//   float from the same stored codes, so each layer may differ by one code, and earlier
//   layers' differences shrink by (1 - alpha) <= 0.75 per layer on top: at most 1 / (1 - 0.75)
//   = 4 codes in theory. We require every channel within 2 codes and the mean within 0.25.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

#include "llvmpipe_reference.hpp"
#include "random_triangles.hpp"
#include "softgpu/softgpu.hpp"

namespace softgpu::oracle {
namespace {

struct FlatColorShader {
  template <class F> struct Varyings {
    vec4T<F> color;
  };
  static constexpr std::array<Interpolation, 4> interpolation{Interpolation::Flat, Interpolation::Flat,
                                                              Interpolation::Flat, Interpolation::Flat};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.varyings.color;
  }
};

struct ColoredScene {
  TriangleScene scene;
  std::vector<std::array<float, 4>> colors;  ///< one per vertex, the same for a triangle's three
};

/// Random triangles with colors of whole codes (k / 255) and alpha in [0.25, 0.75].
ColoredScene coloredScene(int width, int height, int count, std::uint32_t seed, int maxCode) {
  // De-indexed, so each triangle has vertices of its own to carry its color.
  const TriangleScene indexed = randomTriangles(width, height, count, seed);
  ColoredScene s;
  for (std::size_t i = 0; i < indexed.indices.size(); ++i) {
    s.scene.clipPositions.push_back(indexed.clipPositions[indexed.indices[i]]);
    s.scene.indices.push_back(static_cast<std::uint32_t>(i));
  }
  std::uint32_t state = seed * 2654435761u + 1u;
  const auto next = [&state](int n) {  // our own small generator: values in [0, n)
    state = state * 1664525u + 1013904223u;
    return static_cast<int>((state >> 8) % static_cast<std::uint32_t>(n));
  };
  std::vector<std::array<float, 4>> perTriangle(s.scene.triangleCount());
  for (auto& c : perTriangle)
    c = {next(maxCode + 1) / 255.0f, next(maxCode + 1) / 255.0f, next(maxCode + 1) / 255.0f,
         (64 + next(128)) / 255.0f};
  s.colors.resize(s.scene.clipPositions.size());
  for (std::size_t i = 0; i < s.scene.indices.size(); ++i) s.colors[i] = perTriangle[i / 3];
  return s;
}

std::vector<std::uint8_t> renderSoftgpu(const ColoredScene& s, int width, int height, const ColorBlendAttachment& blend,
                                        const vec4& clear) {
  struct VertexData {
    std::array<float, 4> position, color;
  };
  std::vector<VertexData> vertices;
  for (std::size_t i = 0; i < s.scene.clipPositions.size(); ++i) vertices.push_back({s.scene.clipPositions[i], s.colors[i]});
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(VertexData), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float4, 16}};
  state.colorBlend.attachments[0] = blend;
  Device device(DeviceOptions{.threads = 2});
  const Pipeline<FlatColorShader> pipeline = device.createPipeline<FlatColorShader>(state);
  const Buffer vb = Buffer::fromVector(vertices), ib = Buffer::fromVector(s.scene.indices);
  Image color(Format::RGBA8_UNORM, width, height);
  ClearValues clearValues;
  clearValues.color[0] = clear;
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color), clearValues);
  cb.bindPipeline(pipeline);
  cb.bindVertexBuffer(0, vb);
  cb.bindIndexBuffer(ib, IndexType::U32);
  cb.drawIndexed(static_cast<std::uint32_t>(s.scene.indices.size()));
  cb.endRendering();
  device.queue().submit(cb).wait();
  return color.readRGBA8();
}

// The scenes reach W/4 beyond the viewport: llvmpipe draws them into a canvas with that margin
// (128 + 2 * 64 = 256, a power of two, keeps window positions exact), so it clips nothing.
constexpr int kW = 128, kH = 128, kMargin = 64;
const vec4 kClear{0.1f, 0.2f, 0.3f, 0.0f};

TEST(BlendAgainstLlvmpipe, AdditiveIsIdentical) {
  LlvmpipeReference reference;
  // Codes up to 40 so a few layers stay below 255 and some saturate.
  const ColoredScene s = coloredScene(kW, kH, 120, 11, 40);
  const std::vector<std::uint8_t> ours = renderSoftgpu(s, kW, kH, ColorBlendAttachment::additive(), kClear);
  std::vector<std::uint8_t> theirs;
  try {
    theirs = reference.renderBlendedTriangles(s.scene.clipPositions, s.colors, s.scene.indices, kW, kH,
                                              {BlendPreset::Additive, {kClear.x, kClear.y, kClear.z, kClear.w}, kMargin});
  } catch (const OracleUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  ASSERT_EQ(ours.size(), theirs.size());
  int differing = 0, layered = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) differing += ours[i] != theirs[i];
  for (std::size_t i = 0; i < ours.size(); i += 4) layered += ours[i + 3] >= 192;  // alpha of 2+ layers (one is at most 191)
  EXPECT_EQ(differing, 0);
  EXPECT_GT(layered, 500);  // the scene really overlaps
}

TEST(BlendAgainstLlvmpipe, AlphaAgreesWithinTwoCodes) {
  LlvmpipeReference reference;
  const ColoredScene s = coloredScene(kW, kH, 120, 12, 255);
  const std::vector<std::uint8_t> ours = renderSoftgpu(s, kW, kH, ColorBlendAttachment::alpha(), kClear);
  std::vector<std::uint8_t> theirs;
  try {
    theirs = reference.renderBlendedTriangles(s.scene.clipPositions, s.colors, s.scene.indices, kW, kH,
                                              {BlendPreset::Alpha, {kClear.x, kClear.y, kClear.z, kClear.w}, kMargin});
  } catch (const OracleUnavailable& e) {
    GTEST_SKIP() << e.what();
  }
  ASSERT_EQ(ours.size(), theirs.size());
  int worst = 0;
  double total = 0.0;
  int changed = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const int d = std::abs(int(ours[i]) - int(theirs[i]));
    worst = std::max(worst, d);
    total += d;
  }
  for (std::size_t i = 0; i < ours.size(); i += 4) changed += ours[i + 3] != 0;
  std::cout << "alpha blending vs llvmpipe: largest difference " << worst << " codes, mean " << total / ours.size()
            << "\n";
  EXPECT_LE(worst, 2);
  EXPECT_LE(total / ours.size(), 0.25);
  EXPECT_GT(changed, kW * kH / 4);
}

}  // namespace
}  // namespace softgpu::oracle
