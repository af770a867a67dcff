// Varying interpolation, through the public API: perspective-correct interpolation checked
// on a checkerboard (computed from a uv varying in the fragment shader) on a floor slanted
// in depth against the closed form (the view ray of each pixel center intersected with the
// plane in double), also when the floor reaches behind the eye and is clipped;
// noperspective varyings equal the screen-linear interpolation and perspective ones the
// 1/w-weighted one, on the snapped triangle; per-component qualifiers; flat varyings take the
// provoking (first) vertex's value for lists, strips and fans (and lines), even when that
// vertex is clipped away; fragCoord is (pixel center, window depth, 1 / w_clip); draws whose
// setup records carry different planes (none, perspective, and noperspective ones) share
// tiles in one pass and each keeps its own.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

// --- the checkerboard ----------------------------------------------------------------------

constexpr int kChecks = 8;

/// color = (checker parity of uv in a kChecks x kChecks board, u, v, 1).
struct CheckerShader {
  template <class F> struct Varyings {
    vec2T<F> uv;
  };
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute2(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const F cells = floor(in.varyings.uv.x * F(float(kChecks))) + floor(in.varyings.uv.y * F(float(kChecks)));
    const F parity = cells - F(2.0f) * floor(cells * F(0.5f));
    out.color[0] = {parity, in.varyings.uv.x, in.varyings.uv.y, F(1.0f)};
  }
};

/// The camera: at the origin looking down -z, 1 rad vertical field of view, square aspect,
/// Vulkan depth with near 0.5, far 40.
constexpr double kNear = 0.5, kFar = 40.0;
const double kFocal = 1.0 / std::tan(0.5);
dvec4 project(const dvec3& v) {
  return {kFocal * v.x, kFocal * v.y, kFar / (kNear - kFar) * v.z + kNear * kFar / (kNear - kFar), -v.z};
}

/// The floor y = -1 for x in [-3, 3] and z in [z0, z1] (z0 > z1), u along +x, v along -z.
struct Floor {
  double z0, z1;
  dvec2 uvAt(const dvec3& p) const { return {(p.x + 3.0) / 6.0, (z0 - p.z) / (z0 - z1)}; }
  /// Where the view ray through NDC (nx, ny) meets y = -1, if in front of the eye.
  std::optional<dvec2> uvOfRay(double nx, double ny) const {
    if (ny >= 0) return std::nullopt;
    const double t = -kFocal / ny;  // the ray is t * (nx / f, ny / f, -1)
    return uvAt({nx * t / kFocal, -1.0, -t});
  }
  std::vector<Vertex> vertices() const {
    const dvec3 c[4] = {{-3, -1, z0}, {3, -1, z0}, {3, -1, z1}, {-3, -1, z1}};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    std::vector<Vertex> v;
    for (int i : order) {
      const dvec2 uv = uvAt(c[i]);
      v.push_back({vec4(project(c[i])), vec4(float(uv.x), float(uv.y), 0.0f, 0.0f)});
    }
    return v;
  }
};

double distanceToBoundary(double uv) {
  const double s = uv * kChecks;
  return std::abs(s - std::round(s)) / kChecks;
}

int checkerOf(dvec2 uv) {
  const int c = static_cast<int>(std::floor(uv.x * kChecks)) + static_cast<int>(std::floor(uv.y * kChecks));
  return ((c % 2) + 2) % 2;
}

void expectCheckerboardMatchesClosedForm(const Floor& floor, int size, bool expectClipped) {
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(size, size), standardState(), CheckerShader{},
                               floor.vertices());
  EXPECT_EQ(f.total().primitivesClipped, expectClipped ? 2u : 0u);
  const auto uvAtWindow = [&](double wx, double wy) {
    return floor.uvOfRay(2.0 * wx / size - 1.0, 1.0 - 2.0 * wy / size);
  };
  int checked = 0, background = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const vec4 got = f.at(x, y);
      const auto uv = uvAtWindow(x + 0.5, y + 0.5);
      const bool clearlyInside = uv && uv->x > 0.01 && uv->x < 0.99 && uv->y > 0.01 && uv->y < 0.99;
      const bool clearlyOutside = !uv || uv->x < -0.01 || uv->x > 1.01 || uv->y < -0.01 || uv->y > 1.01;
      if (clearlyOutside) {
        ASSERT_EQ(got.w, 0.0f) << "pixel " << x << "," << y << " is off the floor but drawn";
        ++background;
        continue;
      }
      if (!clearlyInside) continue;
      ASSERT_EQ(got.w, 1.0f) << "pixel " << x << "," << y << " is on the floor but not drawn";
      // The uv varying itself: within the effect of snapping (1/512 px per axis, allowed as
      // |gradient| / 256) plus float rounding.
      const auto ux = uvAtWindow(x + 1.0, y + 0.5), lx = uvAtWindow(x, y + 0.5);
      const auto uy = uvAtWindow(x + 0.5, y + 1.0), ly = uvAtWindow(x + 0.5, y);
      if (ux && lx && uy && ly) {
        const double gu = std::hypot(ux->x - lx->x, uy->x - ly->x), gv = std::hypot(ux->y - lx->y, uy->y - ly->y);
        EXPECT_NEAR(got.y, uv->x, gu / 256 + 1e-5) << "u at pixel " << x << "," << y;
        EXPECT_NEAR(got.z, uv->y, gv / 256 + 1e-5) << "v at pixel " << x << "," << y;
      }
      if (distanceToBoundary(uv->x) < 1e-3 || distanceToBoundary(uv->y) < 1e-3) continue;
      ASSERT_EQ(static_cast<int>(got.x), checkerOf(*uv))
          << "checker at pixel " << x << "," << y << " (closed-form uv " << uv->x << ", " << uv->y << "; got uv "
          << got.y << ", " << got.z << ")";
      ++checked;
    }
  EXPECT_GT(checked, size * size / 4);
  EXPECT_GT(background, size * size / 4);
}

TEST(PipelineInterpolation, PerspectiveCorrectCheckerboardOnASlantedFloor) {
  // From 1.5 to 12 units away: v changes 20 times faster per pixel at the far end than at
  // the near one, which affine interpolation would get wrong by whole checks.
  expectCheckerboardMatchesClosedForm(Floor{-1.5, -12.0}, 128, false);
}

TEST(PipelineInterpolation, PerspectiveCorrectCheckerboardOnAFloorCutByNear) {
  // The floor starts 2 units behind the eye: both triangles are cut at near, and the
  // visible part must still be the closed form's, checks and uv alike.
  expectCheckerboardMatchesClosedForm(Floor{2.0, -12.0}, 128, true);
}

// --- noperspective and perspective on the snapped triangle --------------------------------

constexpr int kW = 64, kH = 64;

struct SnappedWindowTriangle {
  dvec2 p[3];  ///< snapped window positions (pixels)
  double w[3];

  /// Screen-linear barycentrics at window point q.
  std::array<double, 3> linear(dvec2 q) const {
    const auto area = [](dvec2 a, dvec2 b, dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y); };
    const double total = area(p[0], p[1], p[2]);
    return {area(q, p[1], p[2]) / total, area(p[0], q, p[2]) / total, area(p[0], p[1], q) / total};
  }
  /// Perspective-correct barycentrics: linear ones weighted by 1/w and renormalized.
  std::array<double, 3> perspective(dvec2 q) const {
    const auto l = linear(q);
    const double s = l[0] / w[0] + l[1] / w[1] + l[2] / w[2];
    return {l[0] / w[0] / s, l[1] / w[1] / s, l[2] / w[2] / s};
  }
};

/// A triangle in window pixels (on the 1/256 grid) with per-vertex w (powers of two, so
/// the clip positions are exact) and attributes.
struct TestTriangle {
  dvec2 window[3];
  double w[3];
  vec4 attribute[3];
  double ndcZ[3] = {0.5, 0.5, 0.5};

  std::vector<Vertex> vertices() const {
    std::vector<Vertex> v;
    for (int i = 0; i < 3; ++i) v.push_back({windowToClip(window[i].x, window[i].y, kW, kH, ndcZ[i], w[i]), attribute[i]});
    return v;
  }
  SnappedWindowTriangle snapped() const {
    SnappedWindowTriangle s;
    for (int i = 0; i < 3; ++i) {
      s.p[i] = {snapToSubpixel(window[i].x) / 256.0, snapToSubpixel(window[i].y) / 256.0};
      s.w[i] = w[i];
    }
    return s;
  }
};

const TestTriangle kSlanted = {{dvec2{3.25, 4.5}, dvec2{60.0, 10.75}, dvec2{14.5, 61.25}},
                               {1.0, 8.0, 0.5},
                               {vec4{0, 0, 1, -2}, vec4{1, 0, 10, 3}, vec4{0, 1, -4, 100}},
                               {0.1, 0.9, 0.4}};

template <Interpolation I> Frame drawWith(const TestTriangle& t) {
  return drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), AttributeShaderT<I>{}, t.vertices());
}

vec4 weighted(const std::array<double, 3>& b, const vec4 (&a)[3]) {
  vec4 r;
  for (int ch = 0; ch < 4; ++ch) r[ch] = static_cast<float>(b[0] * a[0][ch] + b[1] * a[1][ch] + b[2] * a[2][ch]);
  return r;
}

void expectVec4Near(const vec4& got, const vec4& want, double relTol, const std::string& label) {
  for (int ch = 0; ch < 4; ++ch)
    ASSERT_NEAR(got[ch], want[ch], relTol * (1.0 + std::abs(want[ch]))) << label << " channel " << ch;
}

TEST(PipelineInterpolation, NoPerspectiveIsScreenLinearAndPerspectiveIsNot) {
  const SnappedWindowTriangle s = kSlanted.snapped();
  const Frame linear = drawWith<Interpolation::NoPerspective>(kSlanted);
  const Frame persp = drawWith<Interpolation::Perspective>(kSlanted);
  const Frame ids = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), IdShader{}, kSlanted.vertices());
  double largestDifference = 0;
  int covered = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (ids.at(x, y).x == 0.0f) continue;
      ++covered;
      const dvec2 q{x + 0.5, y + 0.5};
      const vec4 wantLinear = weighted(s.linear(q), kSlanted.attribute);
      const vec4 wantPersp = weighted(s.perspective(q), kSlanted.attribute);
      const std::string at = " at " + std::to_string(x) + "," + std::to_string(y);
      expectVec4Near(linear.at(x, y), wantLinear, 2e-5, "noperspective" + at);
      expectVec4Near(persp.at(x, y), wantPersp, 2e-5, "perspective" + at);
      largestDifference = std::max(largestDifference, double(std::abs(wantLinear.z - wantPersp.z)));
    }
  EXPECT_GT(covered, 1000);
  EXPECT_GT(largestDifference, 1.0) << "the scene must tell the two qualifiers apart";
}

/// Per-component qualifiers: the first two floats flat and noperspective, the rest (two)
/// perspective by default.
struct MixedShader {
  template <class F> struct Varyings {
    F flat, linear, persp0, persp1;
  };
  static constexpr std::array<Interpolation, 2> interpolation{Interpolation::Flat, Interpolation::NoPerspective};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    const vec4 a = in.attribute(1);
    return {a.x, a.y, a.z, a.w};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.flat, in.varyings.linear, in.varyings.persp0, in.varyings.persp1};
  }
};

TEST(PipelineInterpolation, QualifiersApplyPerComponent) {
  const SnappedWindowTriangle s = kSlanted.snapped();
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), MixedShader{}, kSlanted.vertices());
  const Frame ids = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), IdShader{}, kSlanted.vertices());
  int covered = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (ids.at(x, y).x == 0.0f) continue;
      ++covered;
      const dvec2 q{x + 0.5, y + 0.5};
      const vec4 l = weighted(s.linear(q), kSlanted.attribute), p = weighted(s.perspective(q), kSlanted.attribute);
      const vec4 want{kSlanted.attribute[0].x, l.y, p.z, p.w};
      expectVec4Near(f.at(x, y), want, 2e-5, "pixel " + std::to_string(x) + "," + std::to_string(y));
    }
  EXPECT_GT(covered, 1000);
}

// --- flat: the provoking vertex -------------------------------------------------------------

using FlatShader = AttributeShaderT<Interpolation::Flat>;

/// For each primitive id drawn, the flat value seen must be `expected(id)` everywhere.
void expectFlatValues(Topology topology, const std::vector<Vertex>& verts, const std::function<float(int)>& expected,
                      int primitives) {
  const Frame flat = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(topology), FlatShader{}, verts);
  const Frame ids = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(topology), IdShader{}, verts);
  std::vector<int> seen(primitives, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int id = static_cast<int>(ids.at(x, y).x) - 1;
      if (id < 0) continue;
      ASSERT_LT(id, primitives);
      ++seen[id];
      const vec4 v = flat.at(x, y);
      ASSERT_EQ(v.x, expected(id)) << "primitive " << id << " at " << x << "," << y;
      ASSERT_EQ(v.y, expected(id) * 10) << "primitive " << id << " at " << x << "," << y;
    }
  for (int id = 0; id < primitives; ++id) EXPECT_GT(seen[id], 0) << "primitive " << id << " was not drawn";
}

/// Vertex i has attribute (i + 1, 10 (i + 1), ...), so the value names the vertex.
Vertex numbered(int i, double x, double y) {
  return {windowToClip(x, y, kW, kH), vec4{float(i + 1), float(10 * (i + 1)), 0.0f, 1.0f}};
}

TEST(PipelineInterpolation, FlatTakesTheFirstVertexOfEachListTriangle) {
  std::vector<Vertex> v;
  // Four triangles in a row, each in a different vertex order.
  for (int t = 0; t < 4; ++t) {
    const double x0 = 2 + 15 * t;
    const dvec2 p[3] = {{x0, 4}, {x0 + 13, 20}, {x0 + 1, 40}};
    for (int k = 0; k < 3; ++k) {
      const dvec2 q = p[(k + t) % 3];
      v.push_back(numbered(3 * t + k, q.x, q.y));
    }
  }
  expectFlatValues(Topology::TriangleList, v, [](int id) { return float(3 * id + 1); }, 4);
}

TEST(PipelineInterpolation, FlatTakesVertexIOfStripTriangleI) {
  // A zigzag strip along x: triangle i is (i, i+1, i+2) or, for odd i, (i, i+2, i+1):
  // vertex i provokes either way.
  std::vector<Vertex> v;
  for (int i = 0; i < 10; ++i) v.push_back(numbered(i, 2 + 6.5 * i, i % 2 ? 50 : 6));
  expectFlatValues(Topology::TriangleStrip, v, [](int id) { return float(id + 1); }, 8);
}

TEST(PipelineInterpolation, FlatTakesVertexIPlusOneOfFanTriangleI) {
  // Fan triangle i is (i + 1, i + 2, 0), so vertex i + 1 provokes, not the center.
  std::vector<Vertex> v{numbered(0, 32, 32)};
  const dvec2 rim[7] = {{60, 32}, {50, 55}, {25, 60}, {5, 40}, {8, 12}, {30, 3}, {58, 10}};
  for (int i = 0; i < 7; ++i) v.push_back(numbered(i + 1, rim[i].x, rim[i].y));
  expectFlatValues(Topology::TriangleFan, v, [](int id) { return float(id + 2); }, 6);
}

TEST(PipelineInterpolation, FlatTakesTheFirstVertexOfEachLine) {
  std::vector<Vertex> list;
  for (int i = 0; i < 4; ++i) {
    list.push_back(numbered(2 * i, 3.5, 5.5 + 10 * i));
    list.push_back(numbered(2 * i + 1, 60.5, 9.5 + 10 * i));
  }
  expectFlatValues(Topology::LineList, list, [](int id) { return float(2 * id + 1); }, 4);
  std::vector<Vertex> strip;
  for (int i = 0; i < 5; ++i) strip.push_back(numbered(i, 3.5 + 14 * i, i % 2 ? 50.5 : 10.5));
  expectFlatValues(Topology::LineStrip, strip, [](int id) { return float(id + 1); }, 4);
}

TEST(PipelineInterpolation, FlatKeepsTheProvokingValueWhenItsVertexIsClipped) {
  // Vertex 0 is in front of near (z = -1): it is cut away, yet it still provokes.
  std::vector<Vertex> v = {numbered(0, 8, 8), numbered(1, 56, 8), numbered(2, 8, 56)};
  v[0].position = windowToClip(8, 8, kW, kH, -1.0);
  v[1].position = windowToClip(56, 8, kW, kH, 1.0);
  v[2].position = windowToClip(8, 56, kW, kH, 1.0);
  expectFlatValues(Topology::TriangleList, v, [](int) { return 1.0f; }, 1);
}

TEST(PipelineInterpolation, LinesInterpolatePerspectiveCorrectlyOrLinearly) {
  // From w = 1 to w = 4 along a horizontal line: at screen parameter t the perspective
  // weight of the far end is (t / 4) / ((1 - t) + t / 4); noperspective takes t itself.
  const std::vector<Vertex> line = {{windowToClip(4.5, 20.5, kW, kH, 0.5, 1.0), vec4{0, 0, 0, 0}},
                                    {windowToClip(52.5, 20.5, kW, kH, 0.5, 4.0), vec4{1, 10, -2, 0}}};
  const Frame persp = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList),
                                   AttributeShader{}, line);
  const Frame linear = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList),
                                    AttributeShaderT<Interpolation::NoPerspective>{}, line);
  for (int x = 4; x < 52; ++x) {
    const double t = (x + 0.5 - 4.5) / 48.0;
    const double p = (t / 4) / ((1 - t) + t / 4);
    EXPECT_NEAR(persp.at(x, 20).x, p, 1e-5) << "column " << x;
    EXPECT_NEAR(persp.at(x, 20).y, 10 * p, 1e-4) << "column " << x;
    EXPECT_NEAR(linear.at(x, 20).x, t, 1e-5) << "column " << x;
    EXPECT_NEAR(linear.at(x, 20).z, -2 * t, 1e-5) << "column " << x;
  }
}

// --- fragCoord -------------------------------------------------------------------------------

TEST(PipelineInterpolation, FragCoordIsPixelCenterWindowDepthAndInverseW) {
  const SnappedWindowTriangle s = kSlanted.snapped();
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), FragCoordShader{},
                               kSlanted.vertices());
  int covered = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const vec4 c = f.at(x, y);
      if (c == vec4{0, 0, 0, 0}) continue;
      ++covered;
      const auto l = s.linear({x + 0.5, y + 0.5});
      const double depth = l[0] * kSlanted.ndcZ[0] + l[1] * kSlanted.ndcZ[1] + l[2] * kSlanted.ndcZ[2];
      const double invW = l[0] / kSlanted.w[0] + l[1] / kSlanted.w[1] + l[2] / kSlanted.w[2];
      ASSERT_EQ(c.x, x + 0.5f);
      ASSERT_EQ(c.y, y + 0.5f);
      ASSERT_NEAR(c.z, depth, 2e-6) << "window depth at " << x << "," << y;
      ASSERT_NEAR(c.w, invW, 2e-6 * (1 + invW)) << "1/w at " << x << "," << y;
    }
  EXPECT_GT(covered, 1000);
  // Lines and points report the pixel center too; a point's depth and 1/w are its own.
  PipelineState points = standardState(Topology::PointList);
  points.pointSize = 3.0f;
  const Frame p = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), points, FragCoordShader{},
                               std::vector<Vertex>{{windowToClip(20.0, 30.0, kW, kH, 0.25, 4.0), {}}});
  int n = 0;
  for (int y = 28; y <= 30; ++y)
    for (int x = 18; x <= 20; ++x) {
      ++n;
      EXPECT_EQ(p.at(x, y), (vec4{x + 0.5f, y + 0.5f, 0.25f, 0.25f})) << "point pixel " << x << "," << y;
    }
  EXPECT_EQ(p.countNot(vec4{0, 0, 0, 0}), n);
  const Frame l = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList),
                               FragCoordShader{},
                               std::vector<Vertex>{{windowToClip(4.5, 20.5, kW, kH, 0.0, 1.0), {}},
                                                   {windowToClip(36.5, 20.5, kW, kH, 1.0, 2.0), {}}});
  for (int x = 4; x < 36; ++x) {
    const double t = (x + 0.5 - 4.5) / 32.0;
    const vec4 c = l.at(x, 20);
    EXPECT_EQ(c.x, x + 0.5f);
    EXPECT_EQ(c.y, 20.5f);
    EXPECT_NEAR(c.z, t, 1e-6) << "line depth at column " << x;
    EXPECT_NEAR(c.w, 1.0 + t * (0.5 - 1.0), 1e-6) << "line 1/w at column " << x;
  }
}

// --- draws with differently laid out records in one pass ----------------------------------

/// Rows of 5-pixel cells over 3x3 tiles, two triangles a cell at clip w from 1 to 3, drawn in
/// one pass by three pipelines in turn, a draw per row each: one without varyings (IdShader),
/// one with perspective varyings (AttributeShader), one with noperspective ones too
/// (MixedShader). Their setup records differ in size (RecordLayout) and meet in every tile's
/// bin in runs of one draw; every pixel must be what its own pipeline's draws give alone.
TEST(PipelineInterpolation, DrawsWithDifferentRecordLayoutsShareTilesAndKeepTheirOwnVaryings) {
  constexpr int kSize = 150, kCell = 5, kCells = kSize / kCell;
  std::vector<Vertex> rows[3][kCells];
  for (int cy = 0; cy < kCells; ++cy)
    for (int cx = 0; cx < kCells; ++cx) {
      const auto corner = [&](int dx, int dy) {
        const double x = (cx + dx) * kCell, y = (cy + dy) * kCell;
        const double w = 1.0 + 2.0 * (x + 2.0 * y) / (3.0 * kSize);
        return Vertex{windowToClip(x, y, kSize, kSize, 0.5, w),
                      vec4{float(0.1 + x / kSize), float(0.1 + y / kSize), float(0.2 + (x + y) / (4.0 * kSize)), 0.75f}};
      };
      const Vertex c[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
      const int draw = (cx + cy) % 3;
      for (const int i : {0, 1, 2}) rows[draw][cy].push_back(c[i]);
      for (const int i : {0, 2, 3}) rows[(draw + 1) % 3][cy].push_back(c[i]);
    }
  Device& device = sharedDevice();
  PipelineState state = standardState();
  state.vertexLayout = standardLayout();
  const Pipeline<IdShader> none = device.createPipeline<IdShader>(state, IdShader{.tag = 2.0f});
  const Pipeline<AttributeShader> perspective = device.createPipeline<AttributeShader>(state, AttributeShader{});
  const Pipeline<MixedShader> linear = device.createPipeline<MixedShader>(state, MixedShader{});
  std::vector<Buffer> buffers[3];
  for (int d = 0; d < 3; ++d)
    for (const std::vector<Vertex>& row : rows[d]) buffers[d].push_back(Buffer::fromVector(row));
  // Draws of the pipelines in `which`, row by row.
  const auto render = [&](std::initializer_list<int> which) {
    return runPass(device, TargetSpec::sized(kSize, kSize), [&](CommandBuffer& cb) {
      for (int row = 0; row < kCells; ++row)
        for (const int d : which) {
          if (d == 0) cb.bindPipeline(none);
          if (d == 1) cb.bindPipeline(perspective);
          if (d == 2) cb.bindPipeline(linear);
          cb.bindVertexBuffer(0, buffers[d][row]);
          cb.draw(static_cast<std::uint32_t>(rows[d][row].size()));
        }
    });
  };
  const Frame together = render({0, 1, 2});
  const Frame alone[3] = {render({0}), render({1}), render({2})};
  const vec4 background{0, 0, 0, 0};
  int drawn[3] = {0, 0, 0};
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      int owner = -1;
      for (int d = 0; d < 3; ++d)
        if (alone[d].at(x, y) != background) {
          ASSERT_EQ(owner, -1) << "two draws cover pixel " << x << "," << y;
          owner = d;
        }
      ASSERT_NE(owner, -1) << "no draw covers pixel " << x << "," << y;
      ++drawn[owner];
      ASSERT_EQ(together.at(x, y), alone[owner].at(x, y)) << "pixel " << x << "," << y << " of draw " << owner;
    }
  for (int d = 0; d < 3; ++d) EXPECT_GT(drawn[d], kSize * kSize / 4) << "draw " << d;
}

}  // namespace
}  // namespace softgpu::ptest
