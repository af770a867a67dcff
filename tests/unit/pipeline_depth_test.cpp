// The depth test, through the public API: the eight compare ops against masks computed
// from two overlapping rectangles at known depths (and the cleared depth where only one
// lies), depth writes on and off (and none when the test is off, Vulkan 28.8), D16 and D32F
// (the comparison happens at the attachment's precision), the viewport's minDepth/maxDepth
// mapping, shaders that write depth or discard (late depth test), and early depth rejecting
// hidden fragments before shading (fewer fragmentsShaded front to back than back to front).
#include <gtest/gtest.h>

#include <cmath>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Two triangles covering the rectangle [x0, x1] x [y0, y1] at NDC depth z.
std::vector<Vertex> rect(double x0, double y0, double x1, double y1, double z) {
  const vec4 a = windowToClip(x0, y0, kW, kH, z), b = windowToClip(x1, y0, kW, kH, z),
             c = windowToClip(x1, y1, kW, kH, z), d = windowToClip(x0, y1, kW, kH, z);
  return {{a, {}}, {b, {}}, {c, {}}, {a, {}}, {c, {}}, {d, {}}};
}
bool inRect(int x, int y, int x0, int y0, int x1, int y1) { return x >= x0 && x < x1 && y >= y0 && y < y1; }

// Rectangles with integer corners: pixel (x, y) is covered iff x0 <= x < x1, y0 <= y < y1.
constexpr int kAx0 = 8, kAy0 = 8, kAx1 = 40, kAy1 = 40;
constexpr int kBx0 = 24, kBy0 = 20, kBx1 = 56, kBy1 = 52;

PipelineState depthState(bool test, bool write, CompareOp op) {
  PipelineState s = standardState();
  s.depth = {test, write, op};
  return s;
}

/// A drawn first with `a` state and tag 1 at depth za, then B with `b` state and tag 2 at zb.
Frame drawAB(const PipelineState& a, double za, const PipelineState& b, double zb, Format depthFormat = Format::D32_FLOAT,
             float clearDepth = 1.0f) {
  Device& device = sharedDevice();
  const Pipeline<IdShader> pa = device.createPipeline<IdShader>(a, IdShader{1.0f});
  const Pipeline<IdShader> pb = device.createPipeline<IdShader>(b, IdShader{2.0f});
  const Buffer va = Buffer::fromVector(rect(kAx0, kAy0, kAx1, kAy1, za));
  const Buffer vb = Buffer::fromVector(rect(kBx0, kBy0, kBx1, kBy1, zb));
  TargetSpec spec = TargetSpec::sized(kW, kH, depthFormat);
  spec.clearDepth = clearDepth;
  return runPass(device, spec, [&](CommandBuffer& cb) {
    cb.bindPipeline(pa);
    cb.bindVertexBuffer(0, va);
    cb.draw(6);
    cb.bindPipeline(pb);
    cb.bindVertexBuffer(0, vb);
    cb.draw(6);
  });
}

bool compare(CompareOp op, double fragment, double stored) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return fragment < stored;
    case CompareOp::Equal: return fragment == stored;
    case CompareOp::LessOrEqual: return fragment <= stored;
    case CompareOp::Greater: return fragment > stored;
    case CompareOp::NotEqual: return fragment != stored;
    case CompareOp::GreaterOrEqual: return fragment >= stored;
    case CompareOp::Always: return true;
  }
  return false;
}

const CompareOp kOps[] = {CompareOp::Never,   CompareOp::Less,     CompareOp::Equal,          CompareOp::LessOrEqual,
                          CompareOp::Greater, CompareOp::NotEqual, CompareOp::GreaterOrEqual, CompareOp::Always};

TEST(PipelineDepth, EveryCompareOpAgainstExpectedMasks) {
  // A at 0.5 (written with Always), then B at 0.25, 0.5, 0.75 with the op under test, over
  // a depth buffer cleared to 0.625 (so that B also meets a stored value where A is not).
  const double za = 0.5, clear = 0.625;
  for (CompareOp op : kOps)
    for (double zb : {0.25, 0.5, 0.75}) {
      const Frame f = drawAB(depthState(true, true, CompareOp::Always), za, depthState(true, true, op), zb,
                             Format::D32_FLOAT, float(clear));
      int wrong = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
          const double stored = inA ? za : clear;
          const bool bWins = inB && compare(op, zb, stored);
          const float wantTag = bWins ? 2.0f : inA ? 1.0f : 0.0f;
          const float wantDepth = static_cast<float>(bWins ? zb : stored);
          if (f.at(x, y).y != wantTag || f.depthAt(x, y) != wantDepth) {
            if (++wrong <= 3)
              ADD_FAILURE() << "op " << int(op) << ", B at " << zb << ": pixel " << x << "," << y << " tag "
                            << f.at(x, y).y << " (want " << wantTag << "), depth " << f.depthAt(x, y) << " (want "
                            << wantDepth << ")";
          }
        }
      const std::uint64_t bArea = (kBx1 - kBx0) * (kBy1 - kBy0), overlap = (kAx1 - kBx0) * (kAy1 - kBy0);
      const std::uint64_t passes = (compare(op, zb, za) ? overlap : 0) + (compare(op, zb, clear) ? bArea - overlap : 0);
      EXPECT_EQ(f.drawStats[1].depthTestPasses, passes) << "op " << int(op) << ", B at " << zb;
    }
}

TEST(PipelineDepth, WriteDisabledKeepsTheStoredDepth) {
  // B passes Less in front of A but does not write: the depth buffer keeps A's 0.5 and the
  // clear value, while B's color lands.
  const Frame f = drawAB(depthState(true, true, CompareOp::Always), 0.5, depthState(true, false, CompareOp::Less), 0.25);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
      ASSERT_EQ(f.depthAt(x, y), inA ? 0.5f : 1.0f) << x << "," << y;
      ASSERT_EQ(f.at(x, y).y, inB ? 2.0f : inA ? 1.0f : 0.0f) << x << "," << y;
    }
}

TEST(PipelineDepth, NoDepthWritesWhenTheTestIsOff) {
  // Vulkan: depth writes are always disabled when depthTestEnable is false. A draws with
  // test off and write on: the buffer stays cleared, so B at 0.75 passes Less everywhere.
  const Frame f = drawAB(depthState(false, true, CompareOp::Less), 0.5, depthState(true, true, CompareOp::Less), 0.75);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
      ASSERT_EQ(f.depthAt(x, y), inB ? 0.75f : 1.0f) << x << "," << y;
      ASSERT_EQ(f.at(x, y).y, inB ? 2.0f : inA ? 1.0f : 0.0f) << x << "," << y;
    }
  EXPECT_EQ(f.drawStats[0].depthTestPasses, std::uint64_t((kAx1 - kAx0) * (kAy1 - kAy0)));
}

TEST(PipelineDepth, TestWithoutDepthAttachmentPassesEverything) {
  Device& device = sharedDevice();
  const Pipeline<IdShader> p = device.createPipeline<IdShader>(depthState(true, true, CompareOp::Never));
  const Buffer v = Buffer::fromVector(rect(kAx0, kAy0, kAx1, kAy1, 0.5));
  const Frame f = runPass(device, TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, v);
    cb.draw(6);
  });
  EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), (kAx1 - kAx0) * (kAy1 - kAy0));
}

TEST(PipelineDepth, OddSizedTargetsTouchOnlyCoveredTexels) {
  // 37 x 23 targets: a quad at the last column reaches one texel past the row. Drawing only
  // the last column (depth 0.25 over a cleared 1.0, Less) must leave column 0 of every row,
  // where a stray write of the quad's outer corner would land, untouched, for D32F and D16
  // depth and for RGBA8 and RGBA32F color.
  const int w = 37, h = 23;
  for (Format depthFormat : {Format::D32_FLOAT, Format::D16_UNORM})
    for (Format colorFormat : {Format::RGBA8_UNORM, Format::RGBA32_FLOAT}) {
      const std::vector<Vertex> column = {
          {windowToClip(36.0, -1.0, w, h, 0.25), {}}, {windowToClip(38.0, -1.0, w, h, 0.25), {}},
          {windowToClip(38.0, 25.0, w, h, 0.25), {}}, {windowToClip(36.0, -1.0, w, h, 0.25), {}},
          {windowToClip(38.0, 25.0, w, h, 0.25), {}}, {windowToClip(36.0, 25.0, w, h, 0.25), {}}};
      TargetSpec spec = TargetSpec::sized(w, h, depthFormat);
      spec.colorFormat = colorFormat;
      const Frame f = drawVertices(sharedDevice(), spec, depthState(true, true, CompareOp::Less), IdShader{}, column);
      const float quarter = depthFormat == Format::D16_UNORM ? 16384.0f / 65535.0f : 0.25f;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          ASSERT_EQ(f.depthAt(x, y), x == w - 1 ? quarter : 1.0f) << int(depthFormat) << " at " << x << "," << y;
          ASSERT_EQ(f.at(x, y).x != 0.0f, x == w - 1) << int(colorFormat) << " at " << x << "," << y;
        }
    }
}

TEST(PipelineDepth, D16ComparesAtItsPrecision) {
  // 0.5 and 0.5 + 1e-6 are one D16 code (32768 = round(0.5 * 65535)) but two floats.
  const double za = 0.5, zb = 0.5 + 1e-6;
  const Frame d16 = drawAB(depthState(true, true, CompareOp::Always), za, depthState(true, true, CompareOp::Equal), zb,
                           Format::D16_UNORM);
  const Frame d32 = drawAB(depthState(true, true, CompareOp::Always), za, depthState(true, true, CompareOp::Equal), zb,
                           Format::D32_FLOAT);
  const std::uint64_t overlap = (kAx1 - kBx0) * (kAy1 - kBy0);
  EXPECT_EQ(d16.drawStats[1].depthTestPasses, overlap);
  EXPECT_EQ(d32.drawStats[1].depthTestPasses, 0u);
  // Less with B at 0.5 + 1e-6 in front of A at 0.5 + 2e-6: a pass for D32F, not for D16
  // (both are code 32768).
  const Frame d16less = drawAB(depthState(true, true, CompareOp::Always), za + 2e-6,
                               depthState(true, true, CompareOp::Less), za + 1e-6, Format::D16_UNORM);
  const Frame d32less = drawAB(depthState(true, true, CompareOp::Always), za + 2e-6,
                               depthState(true, true, CompareOp::Less), za + 1e-6, Format::D32_FLOAT);
  EXPECT_EQ(d16less.drawStats[1].depthTestPasses, std::uint64_t((kBx1 - kBx0) * (kBy1 - kBy0)) - overlap);
  EXPECT_EQ(d32less.drawStats[1].depthTestPasses, std::uint64_t((kBx1 - kBx0) * (kBy1 - kBy0)));
  // D16 stores round(d * 65535) / 65535.
  const Frame f = drawAB(depthState(true, true, CompareOp::Always), 0.25, depthState(true, true, CompareOp::Less), 0.75,
                         Format::D16_UNORM);
  EXPECT_EQ(f.depthAt(kAx0, kAy0), 16384.0f / 65535.0f);            // 0.25 * 65535 = 16383.75
  EXPECT_EQ(f.depthAt(kBx1 - 1, kBy1 - 1), 49151.0f / 65535.0f);    // 0.75 * 65535 = 49151.25
}

TEST(PipelineDepth, ViewportDepthRangeMapsWindowDepth) {
  struct Case {
    float minDepth, maxDepth;
    double ndcZ, want;
  };
  const Case cases[] = {{0.0f, 1.0f, 0.25, 0.25}, {0.2f, 0.6f, 0.5, 0.4}, {0.2f, 0.6f, 0.0, 0.2},
                        {1.0f, 0.0f, 0.25, 0.75}, {0.5f, 0.5f, 0.9, 0.5}};
  for (const Case& c : cases) {
    PipelineState s = depthState(true, true, CompareOp::Always);
    s.viewport = Viewport{0, 0, float(kW), float(kH), c.minDepth, c.maxDepth};
    const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, IdShader{},
                                 rect(kAx0, kAy0, kAx1, kAy1, c.ndcZ));
    EXPECT_NEAR(f.depthAt(kAx0 + 3, kAy0 + 5), c.want, 1e-7) << c.minDepth << ".." << c.maxDepth << " z " << c.ndcZ;
    EXPECT_NEAR(f.at(kAx0 + 3, kAy0 + 5).z, c.want, 1e-7) << "fragCoord.z";
  }
  // GL depth range: window depth = (z_ndc + 1) / 2 mapped into [minDepth, maxDepth].
  PipelineState gl = depthState(true, true, CompareOp::Always);
  gl.clipDepthRange = ClipDepthRange::MinusOneToOne;
  gl.viewport = Viewport{0, 0, float(kW), float(kH), 0.2f, 0.6f};
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), gl, IdShader{},
                               rect(kAx0, kAy0, kAx1, kAy1, -0.5));
  EXPECT_NEAR(f.depthAt(kAx0, kAy0), 0.2 + 0.25 * 0.4, 1e-7);
}

/// Writes depth from a uniform: fragment depth = `depth`, ignoring the interpolated one.
struct DepthWritingShader {
  template <class F> struct Varyings {};
  static constexpr bool writesDepth = true;
  float depth = 0.0f;
  float tag = 3.0f;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(tag), in.fragCoord.z, F(1.0f)};
    out.depth = F(depth);
  }
};

/// Discards the pixels whose x + y is odd (a checkerboard of single pixels).
struct DiscardingShader {
  template <class F> struct Varyings {};
  static constexpr bool mayDiscard = true;
  float tag = 4.0f;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const F s = (in.fragCoord.x - F(0.5f)) + (in.fragCoord.y - F(0.5f));
    out.discard(s - F(2.0f) * floor(s * F(0.5f)) == F(1.0f));
    out.color[0] = {F(1.0f), F(tag), in.fragCoord.z, F(1.0f)};
  }
};

template <class S>
Frame drawAThen(const S& shader, const PipelineState& bState, double zb, int* aArea = nullptr) {
  Device& device = sharedDevice();
  const Pipeline<IdShader> pa = device.createPipeline<IdShader>(depthState(true, true, CompareOp::Always), IdShader{1.0f});
  const Pipeline<S> pb = device.createPipeline<S>(bState, shader);
  const Buffer va = Buffer::fromVector(rect(kAx0, kAy0, kAx1, kAy1, 0.5));
  const Buffer vb = Buffer::fromVector(rect(kBx0, kBy0, kBx1, kBy1, zb));
  if (aArea) *aArea = (kAx1 - kAx0) * (kAy1 - kAy0);
  return runPass(device, TargetSpec::sized(kW, kH, Format::D32_FLOAT), [&](CommandBuffer& cb) {
    cb.bindPipeline(pa);
    cb.bindVertexBuffer(0, va);
    cb.draw(6);
    cb.bindPipeline(pb);
    cb.bindVertexBuffer(0, vb);
    cb.draw(6);
  });
}

TEST(PipelineDepth, ShaderWrittenDepthIsTestedAndStored) {
  // B's interpolated depth is 0.9 (behind A), but the shader writes 0.1: it must pass Less
  // over A and store 0.1; a written 0.7 must lose over A and win over the clear value.
  for (float written : {0.1f, 0.7f}) {
    const Frame f = drawAThen(DepthWritingShader{written}, depthState(true, true, CompareOp::Less), 0.9);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
        const bool bWins = inB && written < (inA ? 0.5f : 1.0f);
        ASSERT_EQ(f.at(x, y).y, bWins ? 3.0f : inA ? 1.0f : 0.0f) << "written " << written << " at " << x << "," << y;
        ASSERT_EQ(f.depthAt(x, y), bWins ? written : inA ? 0.5f : 1.0f) << "written " << written << " at " << x << "," << y;
        if (bWins) {
          ASSERT_FLOAT_EQ(f.at(x, y).z, 0.9f) << "fragCoord.z is still the interpolated depth";
        }
      }
  }
  // The written depth is clamped to the viewport's depth range.
  PipelineState s = depthState(true, true, CompareOp::Always);
  s.viewport = Viewport{0, 0, float(kW), float(kH), 0.2f, 0.6f};
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, DepthWritingShader{0.95f},
                               rect(kAx0, kAy0, kAx1, kAy1, 0.5));
  EXPECT_EQ(f.depthAt(kAx0, kAy0), 0.6f);
}

TEST(PipelineDepth, DiscardedFragmentsWriteNeitherColorNorDepth) {
  int aArea = 0;
  const Frame f = drawAThen(DiscardingShader{}, depthState(true, true, CompareOp::Less), 0.25, &aArea);
  std::uint64_t kept = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
      const bool bWins = inB && (x + y) % 2 == 0;
      kept += bWins;
      ASSERT_EQ(f.at(x, y).y, bWins ? 4.0f : inA ? 1.0f : 0.0f) << x << "," << y;
      ASSERT_EQ(f.depthAt(x, y), bWins ? 0.25f : inA ? 0.5f : 1.0f) << x << "," << y;
    }
  // Late depth: every covered fragment is shaded, only kept ones pass.
  EXPECT_EQ(f.drawStats[1].fragmentsShaded, std::uint64_t((kBx1 - kBx0) * (kBy1 - kBy0)));
  EXPECT_EQ(f.drawStats[1].depthTestPasses, kept);
  // Discarded lanes are not tested either: behind A (at 0.75), none pass over A, and the
  // kept half passes over the clear value.
  const Frame behind = drawAThen(DiscardingShader{}, depthState(true, true, CompareOp::Less), 0.75);
  const std::uint64_t bArea = (kBx1 - kBx0) * (kBy1 - kBy0), overlap = (kAx1 - kBx0) * (kAy1 - kBy0);
  EXPECT_EQ(behind.drawStats[1].depthTestPasses, (bArea - overlap) / 2);
}

TEST(PipelineDepth, EarlyDepthRejectsHiddenFragmentsBeforeShading) {
  // The near rectangle A at 0.25 and the far one B at 0.75, drawn in both orders with Less.
  const std::uint64_t aArea = (kAx1 - kAx0) * (kAy1 - kAy0), bArea = (kBx1 - kBx0) * (kBy1 - kBy0);
  const std::uint64_t overlap = (kAx1 - kBx0) * (kAy1 - kBy0);
  // Without hidden surface removal, which would shade only A in both orders
  // (tests/unit/pipeline_hidden_surface_test.cpp).
  Device device(DeviceOptions{.threads = 2, .hiddenSurfaceRemoval = false});
  const PipelineState s = depthState(true, true, CompareOp::Less);
  const Buffer near = Buffer::fromVector(rect(kAx0, kAy0, kAx1, kAy1, 0.25));
  const Buffer far = Buffer::fromVector(rect(kBx0, kBy0, kBx1, kBy1, 0.75));
  const auto shaded = [&](const PipelineBase& p, bool frontToBack, bool checkImage) {
    const Frame f = runPass(device, TargetSpec::sized(kW, kH, Format::D32_FLOAT), [&](CommandBuffer& cb) {
      cb.bindPipeline(p);
      cb.bindVertexBuffer(0, frontToBack ? near : far);
      cb.draw(6);
      cb.bindVertexBuffer(0, frontToBack ? far : near);
      cb.draw(6);
    });
    // Whatever the order, the image is the same: A in front.
    for (int y = 0; y < kH && checkImage; ++y)
      for (int x = 0; x < kW; ++x) {
        const bool inA = inRect(x, y, kAx0, kAy0, kAx1, kAy1), inB = inRect(x, y, kBx0, kBy0, kBx1, kBy1);
        EXPECT_EQ(f.depthAt(x, y), inA ? 0.25f : inB ? 0.75f : 1.0f) << x << "," << y;
      }
    return f.total().fragmentsShaded;
  };
  const Pipeline<IdShader> early = device.createPipeline<IdShader>(s);
  EXPECT_EQ(shaded(early, true, true), aArea + bArea - overlap);
  EXPECT_EQ(shaded(early, false, true), aArea + bArea);
  // A shader that may discard is tested late: it is shaded everywhere in both orders.
  const Pipeline<DiscardingShader> late = device.createPipeline<DiscardingShader>(s);
  EXPECT_EQ(shaded(late, true, false), aArea + bArea);
  EXPECT_EQ(shaded(late, false, false), aArea + bArea);
}

}  // namespace
}  // namespace softgpu::ptest
