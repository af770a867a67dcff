// Multisampling through the public API: images with sample planes, per-sample coverage of
// triangles at the standard sample locations (against a test-side point-in-triangle with
// the top-left rule on the 1/256 grid), the resolved edge of a half-plane against its exact
// area, per-sample depth, sample shading, the sample mask, alpha to coverage, resolve modes,
// validation, and bit-identical output for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/builtin_models.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

using ptest::Vertex;

constexpr int kCounts[] = {1, 2, 4, 8, 16};

/// Color 0 = the uniform `color`.
struct ConstantShader {
  template <class F> struct Varyings {};
  vec4 color{1.0f};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(color.x), F(color.y), F(color.z), F(color.w)};
  }
};

/// Color 0 = (sampleId, samplePosition, fragCoord.x).
struct SampleInfoShader {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {F(static_cast<float>(in.sampleId)), F(in.samplePosition.x), F(in.samplePosition.y), in.fragCoord.x};
  }
};

/// Color 0 = attribute 1 interpolated (noperspective) at the shading position.
struct VaryingShader {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  static constexpr std::array<Interpolation, 4> interpolation{Interpolation::NoPerspective, Interpolation::NoPerspective,
                                                              Interpolation::NoPerspective, Interpolation::NoPerspective};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.varyings.value;
  }
};

PipelineState multisampleState(int samples) {
  PipelineState s = ptest::standardState();
  s.multisample.rasterizationSamples = samples;
  return s;
}

/// One triangle covering the whole w x h target at window depth z (one, so that no pixel
/// is shaded twice along a shared edge).
std::vector<Vertex> fullScreen(int w, int h, double z = 0.5, vec4 attribute = {}) {
  const auto p = [&](double x, double y) { return Vertex{ptest::windowToClip(x, y, w, h, z), attribute}; };
  return {p(0, 0), p(2 * w + 2, 0), p(0, 2 * h + 2)};
}

/// Records one pass into `color` (cleared to 0) and optional `depth` (cleared to 1).
Fence renderInto(Device& device, Image& color, Image* depth, const std::function<void(CommandBuffer&)>& record,
                 CommandBuffer& cb) {
  ClearValues clear;
  clear.color[0] = vec4{0.0f};
  clear.depth = 1.0f;
  cb.beginRendering(RenderTarget::of(&color, depth), clear);
  record(cb);
  cb.endRendering();
  return device.queue().submit(cb);
}

template <Shader S>
Image drawMultisampled(int samples, int w, int h, const PipelineState& state, const S& shader,
                       const std::vector<Vertex>& vertices, Format format = Format::RGBA32_FLOAT,
                       PipelineStatistics* stats = nullptr) {
  Device& device = ptest::sharedDevice();
  Image color(format, w, h, samples);
  const Pipeline<S> pipeline = device.createPipeline<S>(state, shader);
  const Buffer buffer = Buffer::fromVector(vertices);
  CommandBuffer cb;
  const Fence fence = renderInto(device, color, nullptr, [&](CommandBuffer& c) {
    c.bindPipeline(pipeline);
    c.bindVertexBuffer(0, buffer);
    c.draw(static_cast<std::uint32_t>(vertices.size()));
  }, cb);
  fence.wait();
  if (stats) *stats = fence.drawStatistics().at(0);
  return color;
}

Image resolved(const Image& source, ResolveMode mode = ResolveMode::Average) {
  Image out(source.format(), source.width(), source.height());
  CommandBuffer cb;
  cb.resolveImage(source, out, mode);
  ptest::sharedDevice().queue().submit(cb).wait();
  return out;
}

// --- the test-side reference: point in triangle with the top-left rule -------------------

std::int64_t cross(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t px, std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}
int sign(std::int64_t v) { return (v > 0) - (v < 0); }

/// Whether the point (sx, sy) in 1/256 px is covered: strictly inside all edges, or on an
/// edge that is a top edge (horizontal, the third vertex below) or a left edge (the third
/// vertex to its right), as Vulkan 28.7.1 words the rule (y down).
bool coversPoint(const ptest::SnappedTriangle& t, std::int64_t sx, std::int64_t sy) {
  if (cross(t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2]) == 0) return false;
  for (int e = 0; e < 3; ++e) {
    const int a = e, b = (e + 1) % 3, c = (e + 2) % 3;
    const int sideC = sign(cross(t.x[a], t.y[a], t.x[b], t.y[b], t.x[c], t.y[c]));
    const int sideS = sign(cross(t.x[a], t.y[a], t.x[b], t.y[b], sx, sy));
    if (sideS == sideC) continue;
    if (sideS != 0) return false;
    const std::int64_t dy = t.y[b] - t.y[a];
    const bool top = dy == 0 && t.y[c] > t.y[a];
    const std::int64_t right = (t.x[c] - t.x[a]) * dy - (t.y[c] - t.y[a]) * (t.x[b] - t.x[a]);
    const bool left = dy != 0 && sign(right) == sign(dy);
    if (!(top || left)) return false;
  }
  return true;
}

/// Sample s of pixel (x, y) in 1/256 px: the standard position, which is a multiple of 1/16.
std::array<std::int64_t, 2> samplePoint(int samples, int s, int x, int y) {
  const vec2 p = standardSamplePosition(samples, s);
  return {256 * std::int64_t{x} + std::llround(p.x * 256.0f), 256 * std::int64_t{y} + std::llround(p.y * 256.0f)};
}

// --- images ------------------------------------------------------------------------------

TEST(MultisampleImage, RejectsBadSampleCountsAndIndices) {
  for (const int bad : {0, 3, 5, 32, -1}) EXPECT_THROW(Image(Format::RGBA8_UNORM, 4, 4, bad), ApiError) << bad;
  Image image(Format::RGBA8_UNORM, 4, 4, 4);
  EXPECT_EQ(image.samples(), 4);
  EXPECT_THROW(image.readColor(0, 0, 4), ApiError);
  EXPECT_THROW(image.readRGBA8(-1), ApiError);
  EXPECT_THROW(standardSamplePosition(3, 0), ApiError);
  EXPECT_THROW(standardSamplePosition(4, 4), ApiError);
}

TEST(MultisampleImage, ClearFillsEverySampleAndPlanesAreIndependent) {
  Image image(Format::RGBA32_FLOAT, 5, 3, 8);
  image.clear({0.25f, 0.5f, 0.75f, 1.0f});
  for (int s = 0; s < 8; ++s)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) EXPECT_EQ(image.readColor(x, y, s).y, 0.5f);
  encodeColor(image.format(), {1.0f, 0.0f, 0.0f, 0.0f}, image.texel(4, 2, 3));
  EXPECT_EQ(image.readColor(4, 2, 3).x, 1.0f);
  EXPECT_EQ(image.readColor(4, 2, 2).x, 0.25f);
  EXPECT_EQ(image.readColor(0, 0, 4).x, 0.25f);
}

TEST(MultisampleImage, StandardLocationsAreDistinctSixteenthsInThePixel) {
  // Vulkan 28.4: 4 samples at (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875).
  EXPECT_EQ(standardSamplePosition(4, 1).x, 0.875f);
  EXPECT_EQ(standardSamplePosition(4, 1).y, 0.375f);
  EXPECT_EQ(standardSamplePosition(1, 0).x, 0.5f);
  for (const int n : kCounts)
    for (int i = 0; i < n; ++i) {
      const vec2 p = standardSamplePosition(n, i);
      EXPECT_TRUE(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f);
      EXPECT_EQ(p.x * 16.0f, std::floor(p.x * 16.0f));
      for (int j = 0; j < i; ++j) {
        const vec2 q = standardSamplePosition(n, j);
        EXPECT_FALSE(p.x == q.x && p.y == q.y) << n << " samples: " << i << " and " << j;
      }
    }
}

// --- coverage ----------------------------------------------------------------------------

TEST(MultisampleCoverage, RandomTrianglesMatchThePointInTriangleReferencePerSample) {
  constexpr int kW = 40, kH = 24;
  Device& device = ptest::sharedDevice();
  ptest::Rng rng(4242);
  for (const int samples : {2, 4, 8, 16}) {
    std::vector<ptest::WindowTriangle> triangles;
    for (int i = 0; i < 24; ++i)
      triangles.push_back({{ptest::randomGridPoint(rng, -6, 46), ptest::randomGridPoint(rng, -6, 30),
                            ptest::randomGridPoint(rng, -6, 46)}});
    // Small ones, where edge cases of the fill rule at sample positions are dense.
    for (int i = 0; i < 24; ++i) {
      const dvec2 c = ptest::randomGridPoint(rng, 2, 20);
      triangles.push_back({{c, c + ptest::randomGridPoint(rng, -2, 2), c + ptest::randomGridPoint(rng, -2, 2)}});
    }
    // Axis-aligned edges on sample rows and columns exercise the top-left rule per sample.
    triangles.push_back({{dvec2{3.375, 2.125}, dvec2{3.375, 20.625}, dvec2{30.875, 2.125}}});
    triangles.push_back({{dvec2{30.875, 20.625}, dvec2{30.875, 2.125}, dvec2{3.375, 20.625}}});
    // A huge one: its edge values do not fit the 32-bit lanes.
    triangles.push_back({{dvec2{-9000.5, -7000.25}, dvec2{8000.75, 12.5}, dvec2{-3000.125, 9000.0}}});

    const std::vector<Vertex> vertices = ptest::toVertices(triangles, kW, kH);
    const Buffer buffer = Buffer::fromVector(vertices);
    const Pipeline<ConstantShader> pipeline = device.createPipeline<ConstantShader>(multisampleState(samples));
    std::vector<std::unique_ptr<Image>> images;
    CommandBuffer cb;
    ClearValues clear;
    clear.color[0] = vec4{0.0f};
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      images.push_back(std::make_unique<Image>(Format::RGBA8_UNORM, kW, kH, samples));
      cb.beginRendering(RenderTarget::of(images.back().get()), clear);
      cb.bindPipeline(pipeline);
      cb.bindVertexBuffer(0, buffer);
      cb.draw(3, 1, static_cast<std::uint32_t>(3 * t));
      cb.endRendering();
    }
    device.queue().submit(cb).wait();
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const ptest::SnappedTriangle snapped = ptest::snap(triangles[t]);
      int mismatches = 0;
      for (int s = 0; s < samples; ++s)
        for (int y = 0; y < kH; ++y)
          for (int x = 0; x < kW; ++x) {
            const auto p = samplePoint(samples, s, x, y);
            const bool want = coversPoint(snapped, p[0], p[1]);
            const bool got = images[t]->texel(x, y, s)[0] != std::byte{0};
            if (want != got && ++mismatches <= 4)
              ADD_FAILURE() << samples << " samples, triangle " << t << ", pixel (" << x << "," << y << ") sample " << s
                            << ": got " << got << " want " << want;
          }
      EXPECT_EQ(mismatches, 0) << samples << " samples, triangle " << t;
    }
  }
}

TEST(MultisampleCoverage, LinesAndPointsCoverAllSamplesOfTheirPixels) {
  constexpr int kW = 32, kH = 32;
  std::vector<Vertex> lines;
  const auto at = [&](double x, double y) { return Vertex{ptest::windowToClip(x, y, kW, kH), {}}; };
  lines = {at(1.3, 2.7), at(29.6, 19.2), at(4.1, 30.5), at(9.9, 1.25)};
  std::vector<Vertex> points = {at(5.5, 5.5), at(20.25, 11.75), at(30.0, 30.0)};
  for (const auto& [topology, vertices] :
       {std::pair{Topology::LineList, lines}, std::pair{Topology::PointList, points}}) {
    PipelineState single = ptest::standardState(topology);
    single.pointSize = 3.0f;
    const Image one = drawMultisampled(1, kW, kH, single, ConstantShader{}, vertices, Format::RGBA8_UNORM);
    PipelineState multi = single;
    multi.multisample.rasterizationSamples = 4;
    const Image four = drawMultisampled(4, kW, kH, multi, ConstantShader{}, vertices, Format::RGBA8_UNORM);
    int covered = 0;
    for (int s = 0; s < 4; ++s) EXPECT_EQ(four.readRGBA8(s), one.readRGBA8()) << "sample " << s;
    for (std::uint8_t v : one.readRGBA8()) covered += v != 0;
    EXPECT_GT(covered, 0);
  }
}

/// Area of the unit pixel square at (px, py) where a*x + b*y + c >= 0 (double, by clipping).
double halfPlaneArea(double a, double b, double c, int px, int py) {
  std::vector<dvec2> poly = {{double(px), double(py)}, {px + 1.0, double(py)}, {px + 1.0, py + 1.0}, {double(px), py + 1.0}};
  std::vector<dvec2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const dvec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const double fp = a * p.x + b * p.y + c, fq = a * q.x + b * q.y + c;
    if (fp >= 0) out.push_back(p);
    if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  double area = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const dvec2 p = out[i], q = out[(i + 1) % out.size()];
    area += p.x * q.y - q.x * p.y;
  }
  return std::abs(area) * 0.5;
}

// The resolved edge of a half-plane against its exact area per pixel. Bound: every standard
// pattern puts exactly one sample in each of the N column strips of width 1/N (and each row
// strip), so a strip the edge misses contributes no error and a strip it crosses at most 1/N.
// An edge whose x changes by |m| per pixel row meets at most ceil(|m| N) + 2 strips (closed
// ends), hence |resolved - area| <= (ceil(|m| N) + 2) / N, plus float rounding of the average.
TEST(MultisampleCoverage, ResolvedHalfPlaneEdgeMatchesItsExactArea) {
  constexpr int kW = 64, kH = 16;
  struct Edge {
    dvec2 p0, p1;  // on the 1/256 grid; the interior is to the right (+x)
  };
  // A nearly vertical edge (|m| = 0.0234, crossing x = 30 at y = 0) and one at |m| = 0.6.
  const Edge edges[] = {{{-63.75, -4000.0}, {-63.75 + 187.5, 4000.0}}, {{10.0, -40.0}, {10.0 + 0.6 * 100.0, 60.0}}};
  for (const Edge& edge : edges) {
    const double m = std::abs((edge.p1.x - edge.p0.x) / (edge.p1.y - edge.p0.y));
    // a x + b y + c >= 0 on the interior (right of the downward edge in y-down coordinates).
    const double a = edge.p1.y - edge.p0.y, b = edge.p0.x - edge.p1.x;
    const double c = -(a * edge.p0.x + b * edge.p0.y);
    const dvec2 far{edge.p0.x + 8000.0, edge.p0.y};
    const std::vector<Vertex> vertices = ptest::toVertices(std::vector<ptest::WindowTriangle>{{{edge.p0, edge.p1, far}}}, kW, kH);
    double previousMean = 1.0;
    for (const int samples : kCounts) {
      const Image multisampled = drawMultisampled(samples, kW, kH, multisampleState(samples), ConstantShader{}, vertices);
      const Image result = samples > 1 ? resolved(multisampled) : multisampled;
      const double bound = (std::ceil(m * samples) + 2.0) / samples + 1e-6;
      double sum = 0;
      int edgePixels = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const double area = halfPlaneArea(a, b, c, x, y);
          const double got = result.readColor(x, y).x;
          EXPECT_LE(std::abs(got - area), bound) << samples << " samples, pixel " << x << "," << y;
          if (area > 0.0 && area < 1.0) {
            sum += std::abs(got - area);
            ++edgePixels;
          }
        }
      ASSERT_GT(edgePixels, kH / 2);
      const double mean = sum / edgePixels;
      if (samples == 1 || samples == 4 || samples == 16) {
        EXPECT_LT(mean, previousMean) << samples << " samples, slope " << m;
        previousMean = mean;
      }
    }
  }
}

// --- fragment stage ------------------------------------------------------------------------

// Two planes crossing: A rises along x, B is flat; per sample the nearer one wins, so each
// sample plane shows the closed-form visibility at that sample's own depth.
TEST(MultisampleDepth, IntersectingPlanesResolvePerSample) {
  constexpr int kW = 32, kH = 8;
  Device& device = ptest::sharedDevice();
  for (const int samples : {4, 8}) {
    // A: window depth zA(x) = 0.2 + 0.6 x / 32 (z in [0, 1] with NDC depth = window depth).
    const auto zA = [](double x) { return 0.2 + 0.6 * x / kW; };
    const double zB = zA(16.515625);  // the planes cross inside pixel 16, away from every sample
    std::vector<Vertex> vertices;
    const auto at = [&](double x, double y, double z) { return Vertex{ptest::windowToClip(x, y, kW, kH, z), {}}; };
    for (double y0 : {0.0}) {
      vertices.insert(vertices.end(), {at(0, y0, zA(0)), at(kW, y0, zA(kW)), at(0, kH, zA(0)), at(kW, y0, zA(kW)),
                                       at(kW, kH, zA(kW)), at(0, kH, zA(0))});
    }
    const std::vector<Vertex> flat = fullScreen(kW, kH, zB);
    vertices.insert(vertices.end(), flat.begin(), flat.end());
    vertices.insert(vertices.end(), flat.begin(), flat.end());  // pad to 6 vertices
    PipelineState state = multisampleState(samples);
    state.depth = {true, true, CompareOp::Less};
    const Pipeline<ConstantShader> red = device.createPipeline<ConstantShader>(state, ConstantShader{{1, 0, 0, 1}});
    const Pipeline<ConstantShader> green = device.createPipeline<ConstantShader>(state, ConstantShader{{0, 1, 0, 1}});
    const Buffer buffer = Buffer::fromVector(vertices);
    Image color(Format::RGBA32_FLOAT, kW, kH, samples), depth(Format::D32_FLOAT, kW, kH, samples);
    CommandBuffer cb;
    renderInto(device, color, &depth, [&](CommandBuffer& c) {
      c.bindVertexBuffer(0, buffer);
      c.bindPipeline(red);
      c.draw(6, 1, 0);
      c.bindPipeline(green);
      c.draw(6, 1, 6);
    }, cb).wait();
    const Image average = resolved(color);
    const Image nearest = resolved(depth, ResolveMode::Min);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        int green = 0;
        double nearestDepth = 1.0;
        for (int s = 0; s < samples; ++s) {
          const double sx = x + standardSamplePosition(samples, s).x;
          const bool greenWins = zB < zA(sx);
          green += greenWins;
          nearestDepth = std::min(nearestDepth, std::min(zB, zA(sx)));
          EXPECT_EQ(color.readColor(x, y, s).y, greenWins ? 1.0f : 0.0f) << x << "," << y << " sample " << s;
          EXPECT_NEAR(depth.readDepth(x, y, s), std::min(zB, zA(sx)), 1e-6);
        }
        EXPECT_FLOAT_EQ(average.readColor(x, y).y, static_cast<float>(green) / samples) << x << "," << y;
        EXPECT_NEAR(nearest.readDepth(x, y), nearestDepth, 1e-6);
        if (x == 16) {
          EXPECT_TRUE(green > 0 && green < samples) << "the crossing pixel mixes both planes";
        }
      }
  }
}

TEST(MultisampleShading, PerPixelByDefaultPerSampleWithSampleShading) {
  constexpr int kW = 16, kH = 8;
  for (const int samples : {2, 4, 16}) {
    PipelineStatistics stats;
    PipelineState state = multisampleState(samples);
    const Image perPixel =
        drawMultisampled(samples, kW, kH, state, SampleInfoShader{}, fullScreen(kW, kH), Format::RGBA32_FLOAT, &stats);
    EXPECT_EQ(stats.fragmentsShaded, std::uint64_t{kW * kH});
    state.multisample.sampleShadingEnable = true;
    state.multisample.minSampleShading = 1.0f;
    const Image perSample =
        drawMultisampled(samples, kW, kH, state, SampleInfoShader{}, fullScreen(kW, kH), Format::RGBA32_FLOAT, &stats);
    EXPECT_EQ(stats.fragmentsShaded, std::uint64_t{kW * kH} * samples);
    // A rate of one invocation per pixel is per-pixel shading.
    state.multisample.minSampleShading = 1.0f / samples;
    drawMultisampled(samples, kW, kH, state, SampleInfoShader{}, fullScreen(kW, kH), Format::RGBA32_FLOAT, &stats);
    EXPECT_EQ(stats.fragmentsShaded, std::uint64_t{kW * kH});
    for (int s = 0; s < samples; ++s) {
      const vec2 pos = standardSamplePosition(samples, s);
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const vec4 a = perPixel.readColor(x, y, s), b = perSample.readColor(x, y, s);
          EXPECT_EQ(a, (vec4{0.0f, 0.5f, 0.5f, x + 0.5f}));
          EXPECT_EQ(b, (vec4{static_cast<float>(s), pos.x, pos.y, x + pos.x})) << samples << " samples, sample " << s;
        }
    }
  }
}

TEST(MultisampleShading, SampleShadingInterpolatesAtTheSample) {
  constexpr int kW = 16, kH = 4;
  // attribute = window x along the target (noperspective): the varying reads the shading x.
  std::vector<Vertex> v = fullScreen(kW, kH);
  for (Vertex& vert : v) vert.attribute = {(vert.position.x + 1.0f) * 0.5f * kW, 0.0f, 0.0f, 1.0f};
  PipelineState state = multisampleState(4);
  state.multisample.sampleShadingEnable = true;
  const Image image = drawMultisampled(4, kW, kH, state, VaryingShader{}, v);
  for (int s = 0; s < 4; ++s)
    for (int x = 0; x < kW; ++x)
      EXPECT_NEAR(image.readColor(x, 1, s).x, x + standardSamplePosition(4, s).x, 1e-4) << x << " sample " << s;
}

TEST(MultisampleCoverage, SampleMaskKeepsOnlyItsSamples) {
  constexpr int kW = 8, kH = 8;
  for (const int samples : {1, 4, 8}) {
    PipelineState state = multisampleState(samples);
    state.multisample.sampleMask = 0b10100101u;
    const Image image = drawMultisampled(samples, kW, kH, state, ConstantShader{}, fullScreen(kW, kH));
    for (int s = 0; s < samples; ++s)
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
          EXPECT_EQ(image.readColor(x, y, s).x, ((state.multisample.sampleMask >> s) & 1) ? 1.0f : 0.0f)
              << samples << " samples, sample " << s;
  }
}

TEST(MultisampleCoverage, AlphaToCoverageKeepsTheFirstRoundedAlphaTimesNSamples) {
  constexpr int kW = 4, kH = 4;
  for (const int samples : {1, 2, 4, 8, 16}) {
    for (const float alpha : {0.0f, 0.1f, 0.26f, 0.5f, 0.74f, 0.9f, 1.0f, 1.5f, -0.5f}) {
      PipelineState state = multisampleState(samples);
      state.multisample.alphaToCoverageEnable = true;
      const Image image =
          drawMultisampled(samples, kW, kH, state, ConstantShader{{1, 1, 1, alpha}}, fullScreen(kW, kH));
      const int keep = static_cast<int>(std::floor(std::clamp(alpha, 0.0f, 1.0f) * samples + 0.5f));
      for (int s = 0; s < samples; ++s)
        EXPECT_EQ(image.readColor(1, 2, s).x, s < keep ? 1.0f : 0.0f)
            << samples << " samples, alpha " << alpha << ", sample " << s;
    }
  }
}

// --- resolve ---------------------------------------------------------------------------------

TEST(MultisampleResolve, ColorAveragesAndDepthModes) {
  constexpr int kW = 37, kH = 21, kN = 4;
  ptest::Rng rng(7);
  Image rgba(Format::RGBA8_UNORM, kW, kH, kN), srgb(Format::RGBA8_SRGB, kW, kH, kN), depth(Format::D32_FLOAT, kW, kH, kN);
  for (int s = 0; s < kN; ++s)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        for (int c = 0; c < 4; ++c) {
          rgba.texel(x, y, s)[c] = static_cast<std::byte>(rng.range(0, 255));
          srgb.texel(x, y, s)[c] = static_cast<std::byte>(rng.range(0, 255));
        }
        encodeDepth(depth.format(), static_cast<float>(rng.unit()), depth.texel(x, y, s));
      }
  const Image avg = resolved(rgba), zero = resolved(rgba, ResolveMode::SampleZero), lin = resolved(srgb);
  const Image dMin = resolved(depth, ResolveMode::Min), dMax = resolved(depth, ResolveMode::Max);
  const Image dAvg = resolved(depth, ResolveMode::Average), dZero = resolved(depth, ResolveMode::SampleZero);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      for (int c = 0; c < 4; ++c) {
        double sum = 0;
        for (int s = 0; s < kN; ++s) sum += static_cast<int>(rgba.texel(x, y, s)[c]);
        const double want = std::nearbyint(sum / kN);  // ties to even, as encodeColor rounds
        EXPECT_EQ(static_cast<int>(avg.texel(x, y)[c]), static_cast<int>(want));
        EXPECT_EQ(zero.texel(x, y)[c], rgba.texel(x, y, 0)[c]);
      }
      vec4 linear{0.0f};
      for (int s = 0; s < kN; ++s) linear = linear + srgb.readColor(x, y, s);
      std::byte want[4];
      encodeColor(Format::RGBA8_SRGB, linear / static_cast<float>(kN), want);
      for (int c = 0; c < 4; ++c) EXPECT_EQ(lin.texel(x, y)[c], want[c]) << "sRGB averages in linear space";
      float lo = 1, hi = 0, sum = 0;
      for (int s = 0; s < kN; ++s) {
        const float d = depth.readDepth(x, y, s);
        lo = std::min(lo, d), hi = std::max(hi, d), sum += d;
      }
      EXPECT_EQ(dMin.readDepth(x, y), lo);
      EXPECT_EQ(dMax.readDepth(x, y), hi);
      EXPECT_FLOAT_EQ(dAvg.readDepth(x, y), sum / kN);
      EXPECT_EQ(dZero.readDepth(x, y), depth.readDepth(x, y, 0));
    }
}

TEST(MultisampleResolve, RejectsBadResolves) {
  Image ms(Format::RGBA8_UNORM, 8, 8, 4), one(Format::RGBA8_UNORM, 8, 8), small(Format::RGBA8_UNORM, 4, 8);
  Image other(Format::RGBA32_FLOAT, 8, 8), ms2(Format::RGBA8_UNORM, 8, 8, 2);
  CommandBuffer cb;
  EXPECT_THROW(cb.resolveImage(one, one), ApiError);
  EXPECT_THROW(cb.resolveImage(ms, ms2), ApiError);
  EXPECT_THROW(cb.resolveImage(ms, small), ApiError);
  EXPECT_THROW(cb.resolveImage(ms, other), ApiError);
  EXPECT_THROW(cb.resolveImage(ms, one, ResolveMode::Min), ApiError);
  EXPECT_THROW(cb.resolveImage(ms, one, static_cast<ResolveMode>(9)), ApiError);
  cb.beginRendering(RenderTarget::of(&ms));
  EXPECT_THROW(cb.resolveImage(ms, one), ApiError);
}

TEST(MultisampleValidation, SampleCountsMustAgree) {
  Device& device = ptest::sharedDevice();
  PipelineState bad = ptest::standardState();
  bad.multisample.rasterizationSamples = 3;
  EXPECT_THROW(device.createPipeline<ConstantShader>(bad), ApiError);
  bad.multisample.rasterizationSamples = 4;
  bad.multisample.minSampleShading = 1.5f;
  EXPECT_THROW(device.createPipeline<ConstantShader>(bad), ApiError);

  const Pipeline<ConstantShader> four = device.createPipeline<ConstantShader>(multisampleState(4));
  Image single(Format::RGBA8_UNORM, 8, 8), multi(Format::RGBA8_UNORM, 8, 8, 4), depth2(Format::D32_FLOAT, 8, 8, 2);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&single));
  cb.bindPipeline(four);
  EXPECT_THROW(cb.draw(3), ApiError);
  cb.reset();
  cb.beginRendering(RenderTarget::of(&multi, &depth2));
  cb.endRendering();
  EXPECT_THROW(device.queue().submit(cb).wait(), ApiError);
}

// --- determinism ---------------------------------------------------------------------------

TEST(MultisampleDeterminism, BitIdenticalForAnyThreadCount) {
  const Mesh mesh = makeTeapot(6);
  const auto render = [&](int threads, int samples) {
    Device device(DeviceOptions{.threads = threads, .tileSize = 32});
    MeshRenderSettings settings;
    settings.width = 200;
    settings.height = 120;
    settings.samples = samples;
    settings.shading = ShadingMode::Unlit;
    settings.camera = frameBounds(computeBounds(mesh));
    MeshRenderer renderer(device, mesh, settings);
    renderer.renderFrame();
    return renderer.color().readRGBA8();
  };
  const std::vector<std::uint8_t> one = render(1, 4);
  EXPECT_EQ(render(3, 4), one);
  EXPECT_EQ(render(2, 16), render(1, 16));
  // Unlit white on black: 4x MSAA leaves only the levels k/4 (resolved to 0, 64, 128, 191,
  // 255), and some edge pixels get the partial ones.
  int partial = 0;
  for (std::size_t i = 0; i < one.size(); i += 4) {
    EXPECT_TRUE(one[i] == 0 || one[i] == 64 || one[i] == 128 || one[i] == 191 || one[i] == 255) << int(one[i]);
    partial += one[i] > 0 && one[i] < 255;
  }
  EXPECT_GT(partial, 0);
}

}  // namespace
}  // namespace softgpu
