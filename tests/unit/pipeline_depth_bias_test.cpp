// Depth bias, depth clamp and the depth bounds test, through the public API, against the
// Vulkan formulas: o = m * slopeFactor + r * constantFactor (m the exact maximum slope,
// r = 2^-16 for D16, 2^-24 for D24, 2^(e - 23) for float depth with e the exponent of the
// triangle's largest depth), dbclamp; only triangles are biased. Depth clamp renders what
// near/far clipping would cut, with depth clamped to the viewport's range. Depth bounds
// discard by the stored depth, inclusive, before any stencil update.
#include <gtest/gtest.h>

#include <cmath>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// The full target as two triangles whose NDC depth is z(x, y) = z0 + gx * x + gy * y
/// (window pixels; orthographic w = 1, so window depth equals NDC depth).
std::vector<Vertex> plane(double z0, double gx = 0.0, double gy = 0.0) {
  const auto v = [&](double x, double y) { return Vertex{windowToClip(x, y, kW, kH, z0 + gx * x + gy * y), {}}; };
  return {v(0, 0), v(0, kH), v(kW, kH), v(0, 0), v(kW, kH), v(kW, 0)};
}

PipelineState biased(float constant, float slope, float clamp) {
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Always};
  s.depthBias = {true, constant, clamp, slope};
  return s;
}

struct FormatInfo {
  Format format;
  double unitMax;  ///< 2^n - 1 for UNORM, 0 for float
  double r;        ///< the UNORM resolvable difference (float: computed per triangle)
};
const FormatInfo kFormats[] = {{Format::D16_UNORM, 65535.0, std::ldexp(1.0, -16)},
                               {Format::D24_UNORM_S8_UINT, 16777215.0, std::ldexp(1.0, -24)},
                               {Format::D32_FLOAT, 0.0, 0.0},
                               {Format::D32_FLOAT_S8_UINT, 0.0, 0.0}};

/// r of a float depth attachment for a primitive whose largest depth is zMax.
double floatR(double zMax) { return std::ldexp(1.0, std::ilogb(static_cast<float>(zMax)) - 23); }

/// Checks a stored depth against the exact expected window depth: UNORM formats must hold
/// the nearest unit (within `unitSlack` for interpolation rounding), float within `ulps`.
void expectDepth(const FormatInfo& f, float got, double want, double unitSlack, int ulps, const std::string& what) {
  want = std::clamp(want, 0.0, 1.0);
  if (f.unitMax > 0.0) {
    const double gotUnits = std::nearbyint(static_cast<double>(got) * f.unitMax);
    EXPECT_LE(std::fabs(gotUnits - want * f.unitMax), 0.5 + unitSlack) << what << " got " << got << " want " << want;
  } else {
    const double ulp = std::ldexp(1.0, std::ilogb(static_cast<float>(want)) - 23);
    EXPECT_LE(std::fabs(got - want), ulps * ulp) << what << " got " << got << " want " << want;
  }
}

TEST(PipelineDepthBias, ConstantFactorShiftsByTheResolvableDifference) {
  for (const FormatInfo& f : kFormats)
    for (double z0 : {0.3, 0.6})
      for (float constant : {1.0f, 16.0f, -3.0f}) {
        const Frame fr = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, f.format), biased(constant, 0, 0),
                                      IdShader{}, plane(z0));
        const double zf = static_cast<float>(z0);  // the depth as the vertices carry it
        const double r = f.unitMax > 0.0 ? f.r : floatR(zf);
        const double want = zf + constant * r;
        // A flat plane interpolates exactly: no slack beyond the final rounding.
        for (int y = 0; y < kH; y += 7)
          for (int x = 0; x < kW; x += 7)
            expectDepth(f, fr.depthAt(x, y), want, 1e-6, 0,
                        std::string(formatName(f.format)) + " z0 " + std::to_string(z0) + " c " + std::to_string(constant));
      }
}

TEST(PipelineDepthBias, FloatResolvableDifferenceFollowsTheLargestExponent) {
  // Two flat triangles at 0.3 (e = -2) and a third vertex at 0.6 (e = -1): r doubles.
  const double zLow = static_cast<float>(0.3), rLow = std::ldexp(1.0, -25), rHigh = std::ldexp(1.0, -24);
  EXPECT_EQ(floatR(zLow), rLow);
  EXPECT_EQ(floatR(0.6), rHigh);
  const Frame fr = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), biased(64, 0, 0),
                                IdShader{}, plane(0.3, 0.3 / kW, 0.0));
  // z rises from 0.3 to 0.6 across x, so the triangles reach e = -1 (z >= 0.5 at x >= 42.7).
  const double zAt = 0.3 + 0.3 / kW * 10.5;
  EXPECT_NEAR(fr.depthAt(10, 5), zAt + 64 * rHigh, 4e-7);
  EXPECT_GT(std::fabs(fr.depthAt(10, 5) - (zAt + 64 * rLow)), 1e-6);
}

TEST(PipelineDepthBias, SlopeFactorUsesTheExactMaximumSlope) {
  // z = 0.25 + x / 512 + y / 256: m = sqrt(1/512^2 + 1/256^2), which differs from the
  // allowed max(|dz/dx|, |dz/dy|) approximation by 60 D16 units at slope factor 2.
  const double gx = 1.0 / 512, gy = 1.0 / 256, m = std::sqrt(gx * gx + gy * gy);
  for (const FormatInfo& f : kFormats)
    for (float slope : {2.0f, -1.5f}) {
      const Frame fr = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, f.format), biased(0, slope, 0),
                                    IdShader{}, plane(0.25, gx, gy));
      for (int y = 0; y < kH; y += 5)
        for (int x = 0; x < kW; x += 5) {
          const double z = 0.25 + gx * (x + 0.5) + gy * (y + 0.5);
          expectDepth(f, fr.depthAt(x, y), z + slope * m, 1.5, 8,
                      std::string(formatName(f.format)) + " at " + std::to_string(x) + "," + std::to_string(y));
        }
    }
}

TEST(PipelineDepthBias, ClampLimitsTheBiasBothWays) {
  const FormatInfo& f = kFormats[0];  // D16: r = 2^-16
  struct Case {
    float constant, clamp;
    double want;  ///< the bias o
  };
  const Case cases[] = {{1000, 1.0f / 1024, 1.0 / 1024},   {-1000, -1.0f / 1024, -1.0 / 1024},
                        {1000, 0.0f, 1000 * f.r},          {1000, std::nanf(""), 1000 * f.r},
                        {2, 1.0f / 1024, 2 * f.r},         {-1000, 1.0f / 1024, -1000 * f.r}};
  for (const Case& c : cases) {
    const Frame fr = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, f.format), biased(c.constant, 0, c.clamp),
                                  IdShader{}, plane(0.5));
    expectDepth(f, fr.depthAt(20, 20), 0.5 + c.want, 1e-6, 0,
                "constant " + std::to_string(c.constant) + " clamp " + std::to_string(c.clamp));
  }
}

TEST(PipelineDepthBias, OnlyEnabledTrianglesAreBiased) {
  // Disabled: no bias. Lines and points: no bias even when enabled (Vulkan biases polygons).
  PipelineState off = biased(1000, 4, 0);
  off.depthBias.enable = false;
  const Frame fOff = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), off, IdShader{},
                                  plane(0.5));
  EXPECT_EQ(fOff.depthAt(9, 9), 0.5f);
  PipelineState lines = biased(1000, 4, 0), points = biased(1000, 4, 0);
  lines.topology = Topology::LineList;
  points.topology = Topology::PointList;
  const std::vector<Vertex> line = {{windowToClip(2.0, 10.5, kW, kH, 0.5), {}}, {windowToClip(60.0, 10.5, kW, kH, 0.5), {}}};
  const std::vector<Vertex> point = {{windowToClip(30.5, 30.5, kW, kH, 0.5), {}}};
  const Frame fl = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), lines, IdShader{}, line);
  const Frame fp = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), points, IdShader{}, point);
  EXPECT_EQ(fl.depthAt(20, 10), 0.5f);
  EXPECT_EQ(fp.depthAt(30, 30), 0.5f);
}

// --- depth clamp --------------------------------------------------------------------------------

TEST(PipelineDepthClamp, TrianglesCrossingNearAndFarRenderClampedInsteadOfClipped) {
  // z runs from -0.5 at x = 0 to 1.5 at x = 64: near/far clipping keeps 16 <= x < 48; with
  // depth clamp every pixel is drawn, its depth clamped to the viewport's range.
  for (bool clampOn : {false, true})
    for (auto [minDepth, maxDepth] : {std::pair{0.0f, 1.0f}, std::pair{0.2f, 0.8f}}) {
      PipelineState s = standardState();
      s.depth = {true, true, CompareOp::Always};
      s.depthClampEnable = clampOn;
      s.viewport = Viewport{0, 0, kW, kH, minDepth, maxDepth};
      const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, IdShader{},
                                   plane(-0.5, 2.0 / kW));
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const double z = -0.5 + 2.0 / kW * (x + 0.5);
          const bool drawn = clampOn || (x >= 16 && x < 48);
          ASSERT_EQ(f.at(x, y).x != 0.0f, drawn) << "clamp " << clampOn << " at " << x << "," << y;
          const double window = minDepth + (maxDepth - minDepth) * z;
          const double want = drawn ? std::clamp(window, double(minDepth), double(maxDepth)) : 1.0;
          ASSERT_NEAR(f.depthAt(x, y), want, 1e-6) << "clamp " << clampOn << " at " << x << "," << y;
        }
    }
}

TEST(PipelineDepthClamp, TrianglesWhollyBeyondNearOrFarAreKept) {
  // Every vertex outside the same depth plane: culled without depth clamp, drawn at the
  // viewport's nearest or farthest depth with it.
  for (const double z : {-0.5, 1.5}) {
    const std::vector<Vertex> tri = {{windowToClip(4.0, 4.0, kW, kH, z), {}},
                                     {windowToClip(60.0, 4.0, kW, kH, z), {}},
                                     {windowToClip(4.0, 60.0, kW, kH, z), {}}};
    for (bool clampOn : {false, true}) {
      PipelineState s = standardState();
      s.depth = {true, true, CompareOp::Always};
      s.depthClampEnable = clampOn;
      const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), s, IdShader{}, tri);
      EXPECT_EQ(f.at(10, 10).x != 0.0f, clampOn) << "z " << z << " clamp " << clampOn;
      if (clampOn) {
        EXPECT_EQ(f.depthAt(10, 10), z < 0 ? 0.0f : 1.0f) << "z " << z;
      }
      EXPECT_EQ(f.total().primitivesCulled, clampOn ? 0u : 1u) << "z " << z << " clamp " << clampOn;
    }
  }
}

TEST(PipelineDepthClamp, LinesAndPointsBeyondNearAndFarAreKept) {
  PipelineState lines = standardState(Topology::LineList), points = standardState(Topology::PointList);
  for (PipelineState* s : {&lines, &points}) {
    s->depth = {true, true, CompareOp::Always};
    s->depthClampEnable = true;
  }
  const std::vector<Vertex> line = {{windowToClip(2.0, 10.5, kW, kH, -0.5), {}}, {windowToClip(60.0, 10.5, kW, kH, 1.5), {}}};
  const std::vector<Vertex> point = {{windowToClip(30.5, 30.5, kW, kH, -2.0), {}}};
  const Frame fl = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), lines, IdShader{}, line);
  const Frame fp = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), points, IdShader{}, point);
  EXPECT_NE(fl.at(3, 10).x, 0.0f);
  EXPECT_EQ(fl.depthAt(3, 10), 0.0f);
  EXPECT_NE(fl.at(58, 10).x, 0.0f);
  EXPECT_EQ(fl.depthAt(58, 10), 1.0f);
  EXPECT_NE(fp.at(30, 30).x, 0.0f);
  EXPECT_EQ(fp.depthAt(30, 30), 0.0f);
  lines.depthClampEnable = points.depthClampEnable = false;
  EXPECT_EQ(drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), points, IdShader{}, point)
                .countNot(vec4{0, 0, 0, 0}),
            0);
}

// --- depth bounds -------------------------------------------------------------------------------

TEST(PipelineDepthBounds, DiscardsByTheStoredDepthBeforeStencilUpdates) {
  // Left half stored at 0.3, right half at 0.7; then a full-screen draw (depth test off,
  // stencil REPLACE 1) with bounds [0.2, 0.5]: only the left half is drawn and marked.
  for (const FormatInfo& f : kFormats) {
    Device& device = sharedDevice();
    PipelineState first = standardState();
    first.depth = {true, true, CompareOp::Always};
    PipelineState second = standardState();
    second.depthBounds = {true, 0.2f, 0.5f};
    second.stencil.testEnable = true;
    second.stencil.front.passOp = StencilOp::Replace;
    second.stencil.front.reference = 1;
    second.stencil.back = second.stencil.front;
    const Pipeline<IdShader> pa = device.createPipeline<IdShader>(first, IdShader{1.0f});
    const Pipeline<IdShader> pb = device.createPipeline<IdShader>(second, IdShader{2.0f});
    std::vector<Vertex> halves;
    for (double z : {0.3, 0.7}) {
      const double x0 = z < 0.5 ? 0 : 32, x1 = x0 + 32;
      const vec4 a = windowToClip(x0, 0, kW, kH, z), b = windowToClip(x1, 0, kW, kH, z),
                 c = windowToClip(x1, kH, kW, kH, z), d = windowToClip(x0, kH, kW, kH, z);
      for (const vec4& p : {a, d, c, a, c, b}) halves.push_back({p, {}});
    }
    const Buffer va = Buffer::fromVector(halves), vb = Buffer::fromVector(plane(0.9));
    Image color(Format::RGBA32_FLOAT, kW, kH), depth(f.format, kW, kH);
    ClearValues clear;
    clear.color[0] = vec4{0, 0, 0, 0};
    clear.depth = 1.0f;
    clear.stencil = 0;
    CommandBuffer cb;
    cb.beginRendering(RenderTarget::of(&color, &depth), clear);
    cb.bindPipeline(pa);
    cb.bindVertexBuffer(0, va);
    cb.draw(12);
    cb.bindPipeline(pb);
    cb.bindVertexBuffer(0, vb);
    cb.draw(6);
    cb.endRendering();
    device.queue().submit(cb).wait();
    for (int y = 0; y < kH; y += 3)
      for (int x = 0; x < kW; x += 3) {
        const bool inside = x < 32;
        ASSERT_EQ(color.readColor(x, y).y, inside ? 2.0f : 1.0f) << formatName(f.format) << " " << x << "," << y;
        if (hasStencil(f.format)) {
          ASSERT_EQ(depth.readStencil(x, y), inside ? 1 : 0) << formatName(f.format);
        }
      }
  }
}

TEST(PipelineDepthBounds, BoundsAreInclusiveOnTheStoredValue) {
  // The stored D16 value for 0.3 is u / 65535: bounds equal to it pass, one float step
  // above it fails.
  for (const FormatInfo& f : {kFormats[0], kFormats[2]}) {
    Image probe(f.format, 1, 1);
    probe.clearDepth(0.3f);
    const float stored = probe.readDepth(0, 0);
    for (auto [lo, hi, pass] : {std::tuple{stored, stored, true}, std::tuple{std::nextafter(stored, 1.0f), 1.0f, false},
                                std::tuple{0.0f, std::nextafter(stored, 0.0f), false}}) {
      PipelineState s = standardState();
      s.depthBounds = {true, lo, hi};
      TargetSpec spec = TargetSpec::sized(8, 8, f.format);
      spec.clearDepth = 0.3f;
      const Frame fr = drawVertices(sharedDevice(), spec, s, IdShader{1.0f}, {{windowToClip(0, 0, 8, 8, 0.9), {}},
                                                                              {windowToClip(0, 8, 8, 8, 0.9), {}},
                                                                              {windowToClip(8, 0, 8, 8, 0.9), {}}});
      EXPECT_EQ(fr.at(1, 1).y == 1.0f, pass) << formatName(f.format) << " [" << lo << ", " << hi << "]";
    }
  }
}

TEST(PipelineDepthBounds, InvalidBoundsAndBiasAreRejected) {
  Device& device = sharedDevice();
  PipelineState s = standardState();
  s.depthBounds = {true, -0.1f, 1.0f};
  EXPECT_THROW(device.createPipeline<IdShader>(s), ApiError);
  s.depthBounds = {true, 0.0f, std::nanf("")};
  EXPECT_THROW(device.createPipeline<IdShader>(s), ApiError);
  s = standardState();
  s.depthBias = {true, std::nanf(""), 0.0f, 0.0f};
  EXPECT_THROW(device.createPipeline<IdShader>(s), ApiError);
  s.depthBias = {true, 0.0f, 0.0f, INFINITY};
  EXPECT_THROW(device.createPipeline<IdShader>(s), ApiError);
  s.depthBias = {true, 1.0f, std::nanf(""), 1.0f};  // NaN clamp means "no clamp"
  EXPECT_NO_THROW(device.createPipeline<IdShader>(s));
}

}  // namespace
}  // namespace softgpu::ptest
