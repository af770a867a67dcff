// Hidden surface removal and Hi-Z: both only skip work whose result could not be seen, so
// the image and depth must be the same bit for bit with hidden surface removal on and off,
// for any thread count and tile size, with early- and late-tested shaders, write masks and
// every compare op mixed in one pass; and the work they save must show in the statistics.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 160, kH = 96;

/// Color from the primitive id and an attribute: every primitive paints its own values.
struct ColorShader {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  float tag = 0.0f;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.value.x + F(tag), in.varyings.value.y, F(static_cast<float>(in.primitiveId)),
                    in.fragCoord.z};
  }
};

/// Discards a checkerboard: tested late, it is always shaded at once (never deferred).
struct CheckerDiscardShader : ColorShader {
  static constexpr bool mayDiscard = true;
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    ColorShader::fragment(in, out);
    out.discard(floor(in.fragCoord.x * 0.25f) == floor(in.fragCoord.y * 0.25f));
  }
};

std::vector<Vertex> randomTriangles(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> x(-40, kW + 40), y(-40, kH + 40), z(0.05, 0.95), a(0, 1);
  std::vector<Vertex> v;
  for (int i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) {
      const double w = 1 + a(rng);
      v.push_back({windowToClip(x(rng), y(rng), kW, kH, z(rng), w), vec4(float(a(rng)), float(a(rng)), 0, 0)});
    }
  return v;
}

struct Scene {
  std::vector<Buffer> buffers;
  std::vector<std::uint32_t> counts;
};

/// Seven draws of random triangles with different depth states, shaders and write masks.
Frame renderScene(Device& device, std::uint32_t seed) {
  std::mt19937 rng(seed);
  Scene scene;
  for (int d = 0; d < 7; ++d) {
    const auto v = randomTriangles(rng, 40);
    scene.buffers.push_back(Buffer::fromVector(v));
    scene.counts.push_back(static_cast<std::uint32_t>(v.size()));
  }
  const auto state = [](CompareOp op, bool write, std::uint8_t mask = RGBA) {
    PipelineState s = standardState();
    s.depth = {true, write, op};
    s.colorWriteMask[0] = mask;
    return s;
  };
  const Pipeline<ColorShader> less = device.createPipeline(state(CompareOp::Less, true), ColorShader{0.0f});
  const Pipeline<ColorShader> lessEqualNoWrite =
      device.createPipeline(state(CompareOp::LessOrEqual, false), ColorShader{1.0f});
  const Pipeline<ColorShader> greater = device.createPipeline(state(CompareOp::Greater, true), ColorShader{2.0f});
  const Pipeline<CheckerDiscardShader> discard =
      device.createPipeline(state(CompareOp::Less, true), CheckerDiscardShader{{3.0f}});
  const Pipeline<ColorShader> masked = device.createPipeline(state(CompareOp::Always, false, R | B), ColorShader{4.0f});
  const Pipeline<ColorShader> equal = device.createPipeline(state(CompareOp::GreaterOrEqual, true), ColorShader{5.0f});
  const PipelineBase* order[7] = {&less, &less, &lessEqualNoWrite, &discard, &greater, &masked, &equal};
  TargetSpec spec = TargetSpec::sized(kW, kH, Format::D32_FLOAT);
  spec.clearDepth = 0.6f;
  return runPass(device, spec, [&](CommandBuffer& cb) {
    for (int d = 0; d < 7; ++d) {
      cb.bindPipeline(*order[d]);
      cb.bindVertexBuffer(0, scene.buffers[d]);
      cb.draw(scene.counts[d]);
    }
  });
}

bool sameBits(const Frame& a, const Frame& b) {
  return a.color.size() == b.color.size() && a.depth.size() == b.depth.size() &&
         std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(vec4)) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0;
}

TEST(PipelineHiddenSurface, SameImageWithAndWithoutForAnyThreadsAndTiles) {
  Device reference(DeviceOptions{.threads = 1, .tileSize = 64, .hiddenSurfaceRemoval = false});
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Frame want = renderScene(reference, seed);
    for (const DeviceOptions& o : {DeviceOptions{.threads = 1, .tileSize = 64}, DeviceOptions{.threads = 3, .tileSize = 16},
                                   DeviceOptions{.threads = 2, .tileSize = 256}}) {
      Device device(o);
      const Frame got = renderScene(device, seed);
      EXPECT_TRUE(sameBits(got, want)) << "seed " << seed << ", " << o.threads << " threads, tiles " << o.tileSize;
      // The tests run in the same order either way; only shading is saved.
      ASSERT_EQ(got.drawStats.size(), want.drawStats.size());
      for (std::size_t d = 0; d < got.drawStats.size(); ++d) {
        EXPECT_EQ(got.drawStats[d].depthTestPasses, want.drawStats[d].depthTestPasses) << "draw " << d;
        EXPECT_LE(got.drawStats[d].fragmentsShaded, want.drawStats[d].fragmentsShaded) << "draw " << d;
      }
    }
  }
}

/// Appends two triangles covering the whole target, at depth zLeft on its left edge and zRight
/// on its right (a tilted plane when they differ), every vertex carrying `tag`.
void appendTargetQuad(std::vector<Vertex>& v, double zLeft, double zRight, float tag) {
  const vec4 a = windowToClip(0, 0, kW, kH, zLeft), b = windowToClip(kW, 0, kW, kH, zRight);
  const vec4 c = windowToClip(kW, kH, kW, kH, zRight), d = windowToClip(0, kH, kW, kH, zLeft);
  for (const vec4& p : {a, b, c, a, c, d}) v.push_back({p, vec4(tag, 0, 0, 0)});
}

/// `layers` full-target quads, the first at depth 0.9 and each next one nearer.
std::vector<Vertex> farToNearLayers(int layers) {
  std::vector<Vertex> v;
  for (int k = 0; k < layers; ++k) {
    const double z = 0.9 - 0.8 * k / layers;
    appendTargetQuad(v, z, z, float(k));
  }
  return v;
}

/// One pass of two draws from one vertex buffer: `first` draws its first `firstCount`
/// vertices, then `second` the `secondCount` after them.
Frame drawTwice(Device& device, const Buffer& buffer, const Pipeline<ColorShader>& first, std::uint32_t firstCount,
                const Pipeline<ColorShader>& second, std::uint32_t secondCount) {
  return runPass(device, TargetSpec::sized(kW, kH, Format::D32_FLOAT), [&](CommandBuffer& cb) {
    cb.bindPipeline(first);
    cb.bindVertexBuffer(0, buffer);
    cb.draw(firstCount);
    cb.bindPipeline(second);
    cb.draw(secondCount, 1, firstCount);
  });
}

TEST(PipelineHiddenSurface, OverdrawIsShadedOncePerPixel) {
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Less};
  const auto layers = farToNearLayers(8);
  Device on(DeviceOptions{.threads = 2});
  Device off(DeviceOptions{.threads = 2, .hiddenSurfaceRemoval = false});
  const Frame a = drawVertices(on, TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, ColorShader{}, layers);
  const Frame b = drawVertices(off, TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, ColorShader{}, layers);
  EXPECT_TRUE(sameBits(a, b));
  const std::uint64_t pixels = kW * kH;
  // Drawn far to near, every layer passes the depth test everywhere...
  EXPECT_EQ(a.total().depthTestPasses, 8 * pixels);
  EXPECT_EQ(b.total().fragmentsShaded, 8 * pixels);
  // ... and only the last is shaded.
  EXPECT_EQ(a.total().fragmentsShaded, pixels);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ASSERT_EQ(a.at(x, y).x, 7.0f) << x << "," << y;
}

TEST(PipelineHiddenSurface, BlendingAndMaskedWritesSeeTheColorsBeneath) {
  // A write-masked draw keeps the channels it does not write: those of the deferred layers
  // beneath must be shaded before it.
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Less};
  PipelineState maskedState = s;
  maskedState.depth = {true, false, CompareOp::Always};
  maskedState.colorWriteMask[0] = G;
  Device device(DeviceOptions{.threads = 2});
  const Pipeline<ColorShader> opaque = device.createPipeline(s, ColorShader{});
  const Pipeline<ColorShader> masked = device.createPipeline(maskedState, ColorShader{});
  const Buffer layers = Buffer::fromVector(farToNearLayers(3));
  // Layers 0 and 1 (layer 1 wins), then layer 2, which writes only green.
  const Frame f = drawTwice(device, layers, opaque, 12, masked, 6);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      ASSERT_EQ(f.at(x, y).x, 1.0f) << x << "," << y;  // red of layer 1 beneath
      ASSERT_EQ(f.at(x, y).y, 0.0f) << x << "," << y;  // green of layer 2 (attribute y = 0)
    }
  // Blending, likewise: layer 2's red (2) adds to layer 1's (1).
  PipelineState blendState = s;
  blendState.depth = {true, false, CompareOp::Always};
  blendState.colorBlend.attachments[0] = ColorBlendAttachment::additive();
  const Pipeline<ColorShader> additive = device.createPipeline(blendState, ColorShader{});
  const Frame g = drawTwice(device, layers, opaque, 12, additive, 6);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ASSERT_EQ(g.at(x, y).x, 3.0f) << x << "," << y;
}

TEST(PipelineHiddenSurface, HiZRejectsHiddenBlocksOfLargeTriangles) {
  // A near full-target quad, then a far one behind it: Hi-Z rejects the far one's blocks
  // before coverage, for Less and for reverse-Z's Greater.
  for (const CompareOp op : {CompareOp::Less, CompareOp::Greater}) {
    const bool reverse = op == CompareOp::Greater;
    PipelineState s = standardState();
    s.depth = {true, true, op};
    std::vector<Vertex> v;
    for (const double z : {reverse ? 0.7 : 0.3, reverse ? 0.3 : 0.7}) appendTargetQuad(v, z, z, z > 0.5 ? 1.0f : 2.0f);
    const Buffer buffer = Buffer::fromVector(v);
    Device device(DeviceOptions{.threads = 2, .hiddenSurfaceRemoval = false});
    const Pipeline<ColorShader> p = device.createPipeline(s, ColorShader{});
    TargetSpec spec = TargetSpec::sized(kW, kH, Format::D32_FLOAT);
    spec.clearDepth = reverse ? 0.0f : 1.0f;
    const Frame f = runPass(device, spec, [&](CommandBuffer& cb) {
      cb.bindPipeline(p);
      cb.bindVertexBuffer(0, buffer);
      cb.draw(6);
      cb.draw(6, 1, 6);
    });
    const float nearTag = reverse ? 1.0f : 2.0f;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) ASSERT_EQ(f.at(x, y).x, nearTag) << x << "," << y;
    EXPECT_EQ(f.drawStats[1].depthTestPasses, 0u);
    EXPECT_EQ(f.drawStats[1].fragmentsShaded, 0u);
    // Every block of the far quad: (kW / 8) * (kH / 8), some counted for both its triangles.
    EXPECT_GE(f.drawStats[1].hiZRejectedBlocks, std::uint64_t(kW / 8 * kH / 8));
    EXPECT_EQ(f.drawStats[0].hiZRejectedBlocks, 0u);
  }
}

TEST(PipelineHiddenSurface, HiZRejectsBehindTheClearedDepthAndKeepsWhatIsInFront) {
  // The first draw of a pass meets only the cleared depth (the blocks' range before any
  // write): a quad behind it is rejected block by block, one in front of it is drawn.
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Less};
  for (const double z : {0.7, 0.3}) {
    std::vector<Vertex> v;
    appendTargetQuad(v, z, z, 2.0f);
    Device device(DeviceOptions{.threads = 2, .hiddenSurfaceRemoval = false});
    TargetSpec spec = TargetSpec::sized(kW, kH, Format::D32_FLOAT);
    spec.clearDepth = 0.5f;
    const Frame f = drawVertices(device, spec, s, ColorShader{}, v);
    const bool behind = z > 0.5;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) ASSERT_EQ(f.at(x, y).x, behind ? 0.0f : 2.0f) << z << ": " << x << "," << y;
    if (behind) {
      EXPECT_EQ(f.total().depthTestPasses, 0u);
      EXPECT_GE(f.total().hiZRejectedBlocks, std::uint64_t(kW / 8 * kH / 8));
    } else {
      EXPECT_EQ(f.total().depthTestPasses, std::uint64_t(kW) * kH);
      EXPECT_EQ(f.total().hiZRejectedBlocks, 0u);
    }
  }
}

TEST(PipelineHiddenSurface, HiZKeepsWhatCrossesTheStoredDepth) {
  // A flat quad at 0.5, then a plane tilted in x from 0.3 to 0.7 over the whole target: it
  // is visible exactly where its depth is below 0.5. Blocks entirely behind are rejected.
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Less};
  std::vector<Vertex> v;
  appendTargetQuad(v, 0.5, 0.5, 1.0f);
  appendTargetQuad(v, 0.3, 0.7, 2.0f);
  Device device(DeviceOptions{.threads = 2, .hiddenSurfaceRemoval = false});
  const Frame f = drawVertices(device, TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, ColorShader{}, v);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double z = 0.3 + 0.4 * (x + 0.5) / kW;
      if (std::abs(z - 0.5) < 1e-4) continue;  // at the crossing, rounding decides
      ASSERT_EQ(f.at(x, y).x, z < 0.5 ? 2.0f : 1.0f) << x << "," << y;
    }
  EXPECT_GT(f.total().hiZRejectedBlocks, 0u);
}

TEST(PipelineHiddenSurface, HiZServesThePrimitivesShadedAtOnce) {
  // With hidden surface removal, a hidden opaque quad is deferred: its visibility pass finds
  // it hidden without asking Hi-Z. A blended quad is shaded at once, so Hi-Z rejects its
  // blocks behind the opaque one. Both leave the near quad's pixels.
  PipelineState opaque = standardState();
  opaque.depth = {true, true, CompareOp::Less};
  PipelineState blended = opaque;
  blended.colorBlend.attachments[0] = ColorBlendAttachment::additive();
  std::vector<Vertex> v;
  appendTargetQuad(v, 0.3, 0.3, 2.0f);
  appendTargetQuad(v, 0.7, 0.7, 1.0f);
  const Buffer buffer = Buffer::fromVector(v);
  Device device(DeviceOptions{.threads = 2});
  for (const bool blend : {false, true}) {
    const Pipeline<ColorShader> near = device.createPipeline(opaque, ColorShader{});
    const Pipeline<ColorShader> far = device.createPipeline(blend ? blended : opaque, ColorShader{});
    const Frame f = drawTwice(device, buffer, near, 6, far, 6);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) ASSERT_EQ(f.at(x, y).x, 2.0f) << "blend " << blend << " at " << x << "," << y;
    EXPECT_EQ(f.drawStats[1].depthTestPasses, 0u) << "blend " << blend;
    if (blend) {
      EXPECT_GE(f.drawStats[1].hiZRejectedBlocks, std::uint64_t(kW / 8 * kH / 8));
    } else {
      EXPECT_EQ(f.drawStats[1].hiZRejectedBlocks, 0u);
    }
  }
}

}  // namespace
}  // namespace softgpu::ptest
