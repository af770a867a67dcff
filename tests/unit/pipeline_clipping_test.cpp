// Clipping, through the public API: triangles inside the view volume go through unclipped,
// triangles outside one plane are culled, triangles crossing near or far are cut in
// homogeneous space (the visible part rendered, nothing in front of near), x and y are cut
// only past the 8192 px guard band, degenerate w (0, tiny, negative), huge and non-finite
// positions neither crash nor leak fragments, clipped vertices interpolate attributes
// exactly, lines are clipped (Liang-Barsky) and points culled whole, for the Vulkan and the
// GL depth range. References: exact polygons where the cut points are exact in float, else
// a double-precision clipper with a stated band around edges where rounding may decide.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Window position of a clip position for a viewport (double precision).
dvec2 toWindow(const dvec4& c, const Viewport& vp) {
  return {vp.x + (c.x / c.w + 1.0) * 0.5 * vp.width, vp.y + (1.0 - c.y / c.w) * 0.5 * vp.height};
}
Viewport fullViewport() { return Viewport{0, 0, float(kW), float(kH), 0, 1}; }

std::array<std::int64_t, 2> snapped(dvec2 p) { return {snapToSubpixel(p.x), snapToSubpixel(p.y)}; }

std::vector<Vertex> withClipAsAttribute(const std::vector<vec4>& clip) {
  std::vector<Vertex> v;
  for (const vec4& c : clip) v.push_back({c, c});
  return v;
}

Frame drawClip(const std::vector<vec4>& clip, PipelineState state = standardState(),
               TargetSpec spec = TargetSpec::sized(kW, kH)) {
  return drawVertices(sharedDevice(), spec, state, AttributeShader{}, withClipAsAttribute(clip));
}

/// The pixels a draw covers, from an IdShader pass (primitiveId + 1 is never 0).
std::vector<std::uint8_t> coverageOf(const std::vector<vec4>& clip, PipelineState state = standardState(),
                                     TargetSpec spec = TargetSpec::sized(kW, kH), Frame* out = nullptr) {
  const Frame f = drawVertices(sharedDevice(), spec, state, IdShader{}, withClipAsAttribute(clip));
  if (out) *out = f;
  return f.maskOfX();
}

/// Compares coverage with a classification: Inside must be covered, Outside must not.
void expectCoverageMatchesClasses(const std::vector<std::uint8_t>& got, const std::vector<PixelClass>& want,
                                  const std::string& label, int* ambiguousOut = nullptr) {
  int wrong = 0, ambiguous = 0;
  std::string first;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (want[i] == PixelClass::Ambiguous) {
      ++ambiguous;
      continue;
    }
    if (got[i] == (want[i] == PixelClass::Inside)) continue;
    if (++wrong <= 6)
      first += " (" + std::to_string(i % kW) + "," + std::to_string(i / kW) + ") got " + std::to_string(got[i]) + ";";
  }
  EXPECT_EQ(wrong, 0) << label << ":" << first;
  if (ambiguousOut) *ambiguousOut = ambiguous;
}

std::vector<vec4> fromWindow(std::initializer_list<std::array<double, 4>> pts) {
  // (window x, window y, ndc z, w)
  std::vector<vec4> out;
  for (const auto& p : pts) out.push_back(windowToClip(p[0], p[1], kW, kH, p[2], p[3]));
  return out;
}

TEST(PipelineClipping, TriangleInsideIsNotClipped) {
  const std::vector<vec4> tri = fromWindow({{5.25, 7.5, 0.1, 1}, {60.0, 12.75, 0.9, 1}, {20.5, 58.0, 0.5, 1}});
  Frame f;
  const auto got = coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &f);
  const PipelineStatistics s = f.total();
  EXPECT_EQ(s.primitivesIn, 1u);
  EXPECT_EQ(s.primitivesClipped, 0u);
  EXPECT_EQ(s.primitivesCulled, 0u);
  EXPECT_EQ(s.primitivesInvalid, 0u);
  EXPECT_EQ(s.primitivesRasterized, 1u);
  const WindowTriangle wt{{dvec2{5.25, 7.5}, dvec2{60.0, 12.75}, dvec2{20.5, 58.0}}};
  EXPECT_EQ(got, referenceCoverage(wt, kW, kH));
  // Partly outside the viewport but inside the guard band: still not clipped.
  const std::vector<vec4> wide = fromWindow({{-3000.0, -10.0, 0.5, 1}, {5000.0, 20.0, 0.5, 1}, {30.0, 4000.0, 0.5, 1}});
  const auto wideGot = coverageOf(wide, standardState(), TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(f.total().primitivesClipped, 0u);
  EXPECT_EQ(f.total().primitivesRasterized, 1u);
  const WindowTriangle wwt{{dvec2{-3000.0, -10.0}, dvec2{5000.0, 20.0}, dvec2{30.0, 4000.0}}};
  EXPECT_EQ(wideGot, referenceCoverage(wwt, kW, kH)) << describeMaskDifference(wideGot, referenceCoverage(wwt, kW, kH), kW);
}

TEST(PipelineClipping, TriangleOutsideOnePlaneIsCulled) {
  struct Case {
    const char* name;
    std::vector<vec4> clip;
  };
  const std::vector<Case> cases = {
      {"in front of near", {{-0.5f, -0.5f, -0.1f, 1}, {0.5f, -0.5f, -0.5f, 1}, {0.0f, 0.5f, -2.0f, 1}}},
      {"beyond far", {{-0.5f, -0.5f, 1.1f, 1}, {0.5f, -0.5f, 1.5f, 1}, {0.0f, 0.5f, 3.0f, 1}}},
      {"behind the eye (w < 0)", {{-0.5f, -0.5f, 0.5f, -1}, {0.5f, -0.5f, 0.5f, -1}, {0.0f, 0.5f, 0.5f, -2}}},
      {"left, past the guard band", {{-400.0f, -0.5f, 0.5f, 1}, {-300.0f, -0.5f, 0.5f, 1}, {-350.0f, 0.5f, 0.5f, 1}}},
      {"right, past the guard band", {{400.0f, -0.5f, 0.5f, 1}, {300.0f, -0.5f, 0.5f, 1}, {350.0f, 0.5f, 0.5f, 1}}},
      {"above, past the guard band", {{-0.5f, 400.0f, 0.5f, 1}, {0.5f, 300.0f, 0.5f, 1}, {0.0f, 350.0f, 0.5f, 1}}},
      {"below, past the guard band", {{-0.5f, -400.0f, 0.5f, 1}, {0.5f, -300.0f, 0.5f, 1}, {0.0f, -350.0f, 0.5f, 1}}},
      {"left, inside the guard band", {{-3.0f, -0.5f, 0.5f, 1}, {-1.01f, -0.5f, 0.5f, 1}, {-2.0f, 0.5f, 0.5f, 1}}},
      {"below, inside the guard band", {{-0.5f, -3.0f, 0.5f, 1}, {0.5f, -1.01f, 0.5f, 1}, {0.0f, -2.0f, 0.5f, 1}}},
  };
  for (const Case& c : cases) {
    Frame f;
    const auto got = coverageOf(c.clip, standardState(), TargetSpec::sized(kW, kH), &f);
    const PipelineStatistics s = f.total();
    EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0) << c.name;
    EXPECT_EQ(s.primitivesCulled, 1u) << c.name;
    EXPECT_EQ(s.primitivesRasterized, 0u) << c.name;
    EXPECT_EQ(s.primitivesClipped, 0u) << c.name;
    EXPECT_EQ(s.fragmentsShaded, 0u) << c.name;
  }
}

TEST(PipelineClipping, TriangleCrossingNearKeepsTheVisiblePartExactly) {
  // w = 1, z = -1 at (8, 8) and +1 at (56, 8) and (8, 56): the near plane z = 0 cuts both
  // edges at their midpoints (t = 1/2 exactly in float), leaving the quadrilateral
  // (32, 8) (56, 8) (8, 56) (8, 32).
  const std::vector<vec4> tri = fromWindow({{8, 8, -1, 1}, {56, 8, 1, 1}, {8, 56, 1, 1}});
  Frame ids;
  const auto got = coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &ids);
  const std::array<std::int64_t, 2> quad[4] = {
      snapped({32, 8}), snapped({56, 8}), snapped({8, 56}), snapped({8, 32})};
  const auto want = referencePolygonCoverage(quad, kW, kH);
  EXPECT_EQ(got, want) << describeMaskDifference(got, want, kW);
  const PipelineStatistics s = ids.total();
  EXPECT_EQ(s.primitivesClipped, 1u);
  EXPECT_EQ(s.primitivesCulled, 0u);
  EXPECT_EQ(s.primitivesRasterized, 2u);  // the quadrilateral as two triangles
  EXPECT_EQ(s.fragmentsShaded, static_cast<std::uint64_t>(std::count(want.begin(), want.end(), 1)));
  // No fragment in front of near: the interpolated clip z is >= 0 wherever something is drawn.
  const Frame f = drawClip(tri);
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i]) {
      EXPECT_GE(f.color[i].z, -1e-6f) << "pixel " << i % kW << "," << i / kW;
    }
}

TEST(PipelineClipping, TriangleCrossingFarKeepsTheVisiblePartExactly) {
  // z = 0.5 at (8, 8), 1.5 at (56, 8) and (8, 56): far (z = w = 1) cuts both at the middle.
  const std::vector<vec4> tri = fromWindow({{8, 8, 0.5, 1}, {56, 8, 1.5, 1}, {8, 56, 1.5, 1}});
  Frame ids;
  const auto got = coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &ids);
  const std::array<std::int64_t, 2> tri2[3] = {snapped({8, 8}), snapped({32, 8}), snapped({8, 32})};
  const auto want = referencePolygonCoverage(tri2, kW, kH);
  EXPECT_EQ(got, want) << describeMaskDifference(got, want, kW);
  EXPECT_EQ(ids.total().primitivesClipped, 1u);
  const Frame f = drawClip(tri);
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i]) {
      EXPECT_LE(f.color[i].z, 1.0f + 1e-6f) << "pixel " << i % kW << "," << i / kW;
    }
}

TEST(PipelineClipping, VertexExactlyOnNearPlaneIsNotClipped) {
  // z = 0 is inside (0 <= z): no cut, the whole triangle is drawn.
  for (int onPlane = 1; onPlane <= 2; ++onPlane) {
    const std::vector<vec4> tri =
        fromWindow({{6, 6, 0.0, 1}, {58, 10, onPlane == 2 ? 0.0 : 0.7, 1}, {12, 57, 0.4, 1}});
    Frame f;
    const auto got = coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &f);
    EXPECT_EQ(f.total().primitivesClipped, 0u) << onPlane << " vertices on near";
    EXPECT_EQ(f.total().primitivesRasterized, 1u);
    const WindowTriangle wt{{dvec2{6, 6}, dvec2{58, 10}, dvec2{12, 57}}};
    EXPECT_EQ(got, referenceCoverage(wt, kW, kH));
  }
}

/// A perspective projection (Vulkan depth, looking down -z) in double.
dvec4 project(const dvec3& view) {
  const double n = 0.5, far = 20.0, f = 1.0 / std::tan(0.5);
  return {f * view.x, f * view.y, far / (n - far) * view.z + n * far / (n - far), -view.z};
}

/// The visible region of a clip-space triangle in window space, per pixel, from the double
/// clipper against the whole view volume (x and y too, so that cut vertices stay at w > 0
/// and the polygon is bounded even where the triangle reaches w = 0).
std::vector<PixelClass> visibleClasses(const std::vector<dvec4>& tri, const Viewport& vp, double margin,
                                       ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  const auto poly = clipPolygon(tri, viewVolumePlanes(range));
  std::vector<dvec2> window;
  for (const dvec4& p : poly) window.push_back(toWindow(p, vp));
  return classifyPixels(window, kW, kH, margin);
}

std::vector<vec4> toFloat(const std::vector<dvec4>& v) {
  std::vector<vec4> out;
  for (const dvec4& p : v) out.push_back(vec4(p));
  return out;
}
std::vector<dvec4> toDouble(const std::vector<vec4>& v) {
  std::vector<dvec4> out;
  for (const vec4& p : v) out.push_back(dvec4(p));
  return out;
}

TEST(PipelineClipping, PerspectiveTriangleBehindTheEyeIsCutAtNear) {
  // One vertex behind the eye (w < 0), two in front: the visible region is the double
  // clipper's polygon; pixels within 1/32 px of its edges may go either way (float cut
  // points, 1/256 px snapping).
  const std::vector<std::vector<dvec3>> scenes = {
      {{-1.0, -0.5, -3.0}, {1.5, -0.4, -2.0}, {0.2, 0.3, 1.0}},
      {{-2.0, -1.0, -4.0}, {2.0, -1.0, -4.0}, {0.0, -1.0, 2.0}},  // a floor reaching behind the eye
      {{0.3, 0.9, 0.2}, {-1.0, -0.6, -1.5}, {1.2, 0.1, -6.0}},
  };
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    std::vector<dvec4> clip;
    for (const dvec3& v : scenes[k]) clip.push_back(project(v));
    const std::vector<vec4> clipF = toFloat(clip);
    Frame ids;
    const auto got = coverageOf(clipF, standardState(), TargetSpec::sized(kW, kH), &ids);
    EXPECT_EQ(ids.total().primitivesClipped, 1u) << "scene " << k;
    EXPECT_GT(std::count(got.begin(), got.end(), 1), 100) << "scene " << k;
    expectCoverageMatchesClasses(got, visibleClasses(toDouble(clipF), fullViewport(), 1.0 / 32),
                                 "scene " + std::to_string(k));
    const Frame f = drawClip(clipF);
    for (std::size_t i = 0; i < got.size(); ++i) {
      if (!got[i]) continue;
      const vec4 c = f.color[i];
      ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w));
      EXPECT_GE(c.z, -1e-5f * c.w) << "in front of near at pixel " << i % kW << "," << i / kW;
      EXPECT_GT(c.w, 0.0f);
    }
  }
}

/// Solves for the perspective-correct barycentrics of the pixel center (nx, ny) in the
/// clip-space triangle c: sum b_i = 1 and (sum b_i c_i).xy = (nx, ny) (sum b_i c_i).w.
std::array<double, 3> clipBarycentrics(const std::vector<dvec4>& c, double nx, double ny) {
  double m[3][4];
  for (int i = 0; i < 3; ++i) {
    m[0][i] = c[i].x - nx * c[i].w;
    m[1][i] = c[i].y - ny * c[i].w;
    m[2][i] = 1.0;
  }
  m[0][3] = 0;
  m[1][3] = 0;
  m[2][3] = 1;
  const auto det3 = [](double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  double a[3][3];
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) a[r][col] = m[r][col];
  const double d = det3(a);
  std::array<double, 3> b{};
  for (int k = 0; k < 3; ++k) {
    double ak[3][3];
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) ak[r][col] = col == k ? m[r][3] : m[r][col];
    b[k] = det3(ak) / d;
  }
  return b;
}

TEST(PipelineClipping, ClippedVerticesInterpolateAttributesExactly) {
  // The attribute is a linear function of the clip position, so wherever a pixel is drawn
  // it must equal that function at the surface point seen through the pixel center, however
  // the triangle was cut (near, far, guard band). Tolerance: snapping moves each (cut)
  // vertex by up to 1/512 px per axis, which moves the interpolated value by up to about
  // |gradient per px| / 362; we allow |gradient| / 256, plus float rounding (2e-4 relative).
  // Affine (not perspective-correct) interpolation would be off by 0.1 and more here.
  const auto attributeOf = [](const dvec4& c) {
    return dvec4{0.5 * c.x + 0.25 * c.w, c.y - 0.5 * c.z, 2.0 * c.z + 1.0 * c.w, 0.125 * c.x + c.w};
  };
  std::vector<std::vector<dvec4>> scenes;
  scenes.push_back({project({-1.0, -0.5, -3.0}), project({1.5, -0.4, -2.0}), project({0.2, 0.3, 1.0})});
  scenes.push_back({project({-2.0, -1.0, -30.0}), project({2.0, -1.0, -1.0}), project({0.0, 1.5, -2.0})});  // far
  scenes.push_back({dvec4{-900, -0.5, 0.5, 1}, dvec4{1.0, 0.75, 0.2, 1}, dvec4{0.5, -0.9, 0.9, 1}});       // guard band
  scenes.push_back({dvec4{-0.9, -0.9, 0.5, 2.0}, dvec4{3000, 10, 0.3, 4.0}, dvec4{0.2, -2000, 0.1, 0.5}});
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    std::vector<Vertex> verts;
    std::vector<dvec4> clipD;
    for (const dvec4& c : scenes[k]) {
      const vec4 cf(c);
      clipD.push_back(dvec4(cf));
      verts.push_back({cf, vec4(attributeOf(dvec4(cf)))});
    }
    const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), AttributeShader{}, verts);
    const Frame ids = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(), IdShader{}, verts);
    EXPECT_EQ(ids.total().primitivesClipped, 1u) << "scene " << k;
    // The value at window point (wx, wy), full-target viewport.
    const auto expected = [&](double wx, double wy) {
      const double nx = 2.0 * wx / kW - 1.0, ny = 1.0 - 2.0 * wy / kH;
      const auto b = clipBarycentrics(clipD, nx, ny);
      return attributeOf(clipD[0] * b[0] + clipD[1] * b[1] + clipD[2] * b[2]);
    };
    int checked = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (ids.at(x, y).x == 0.0f) continue;
        const dvec4 want = expected(x + 0.5, y + 0.5);
        const dvec4 ddx = (expected(x + 1.0, y + 0.5) - expected(x, y + 0.5));
        const dvec4 ddy = (expected(x + 0.5, y + 1.0) - expected(x + 0.5, y));
        const vec4 got = f.at(x, y);
        for (int ch = 0; ch < 4; ++ch) {
          const double tol = std::hypot(ddx[ch], ddy[ch]) / 256 + 2e-4 * (1.0 + std::abs(want[ch]));
          ASSERT_NEAR(got[ch], want[ch], tol) << "scene " << k << " pixel " << x << "," << y << " channel " << ch;
        }
        ++checked;
      }
    EXPECT_GT(checked, 50) << "scene " << k;
  }
}

TEST(PipelineClipping, GuardBandCrossingMatchesTheExactTriangle) {
  // Vertices tens of thousands of pixels away: cut at the guard band, the part in the
  // viewport must still be the original triangle's coverage. The cut points carry float
  // error of about 1e-3 px at the band, so pixels within 1/32 px of an edge are not judged;
  // all others must match the exact reference of the uncut triangle.
  Rng rng(4);
  for (int k = 0; k < 40; ++k) {
    WindowTriangle t;
    for (auto& v : t.v) v = {rng.uniform(-30000, 30000), rng.uniform(-30000, 30000)};
    t.v[k % 3] = randomGridPoint(rng, 0, 64);  // one vertex in view, so edges cross it
    t.v[(k + 1) % 3].x = (k % 2 ? 1 : -1) * rng.uniform(20000, 30000);  // one past the band
    for (auto& v : t.v) v = {std::clamp(v.x, -30000.0, 30000.0), std::clamp(v.y, -30000.0, 30000.0)};
    for (auto& v : t.v) v = {std::round(v.x * 256) / 256, std::round(v.y * 256) / 256};
    std::vector<vec4> clip;
    for (const auto& v : t.v) clip.push_back(windowToClip(v.x, v.y, kW, kH));
    Frame ids;
    const auto got = coverageOf(clip, standardState(), TargetSpec::sized(kW, kH), &ids);
    EXPECT_EQ(ids.total().primitivesClipped, 1u) << "triangle " << k;
    const auto want = referenceCoverage(t, kW, kH);
    const std::vector<dvec2> poly(t.v.begin(), t.v.end());
    const auto classes = classifyPixels(poly, kW, kH, 1.0 / 32);
    for (std::size_t i = 0; i < got.size(); ++i) {
      if (classes[i] == PixelClass::Ambiguous) continue;
      ASSERT_EQ(got[i], want[i]) << "triangle " << k << " pixel " << i % kW << "," << i / kW;
    }
  }
}

TEST(PipelineClipping, HugeCoordinatesAreClippedNotInvalid) {
  // 1e30 is finite: such triangles are clipped, and what remains in view is the triangle's.
  const std::vector<std::vector<vec4>> cases = {
      {{1e30f, 0.0f, 0.5f, 1.0f}, {-0.5f, -0.5f, 0.5f, 1.0f}, {-0.5f, 0.5f, 0.5f, 1.0f}},
      {{0.2f, -1e30f, 0.5f, 1.0f}, {-0.8f, 0.6f, 0.5f, 1.0f}, {0.7f, 0.9f, 0.5f, 1.0f}},
      {{1e30f, 1e30f, 0.5f, 1.0f}, {-1e30f, 1e30f, 0.5f, 1.0f}, {0.0f, -0.5f, 0.5f, 1.0f}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    Frame ids;
    const auto got = coverageOf(cases[k], standardState(), TargetSpec::sized(kW, kH), &ids);
    EXPECT_EQ(ids.total().primitivesInvalid, 0u) << "case " << k;
    EXPECT_EQ(ids.total().primitivesClipped, 1u) << "case " << k;
    std::vector<dvec2> poly;
    for (const vec4& c : cases[k]) poly.push_back(toWindow(dvec4(c), fullViewport()));
    int ambiguous = 0;
    expectCoverageMatchesClasses(got, classifyPixels(poly, kW, kH, 1.0 / 32), "case " + std::to_string(k), &ambiguous);
    EXPECT_GT(std::count(got.begin(), got.end(), 1), 200) << "case " << k;
  }
}

TEST(PipelineClipping, NonFiniteVerticesAreSkippedAndCounted) {
  const vec4 a{-0.5f, -0.5f, 0.5f, 1.0f}, b{0.5f, -0.5f, 0.5f, 1.0f}, c{0.0f, 0.5f, 0.5f, 1.0f};
  const std::vector<vec4> bad = {{kNaN, 0, 0.5f, 1}, {0, kNaN, 0.5f, 1}, {0, 0, kNaN, 1},  {0, 0, 0.5f, kNaN},
                                 {kInf, 0, 0.5f, 1}, {0, -kInf, 0.5f, 1}, {0, 0, kInf, 1}, {0, 0, 0.5f, kInf}};
  for (std::size_t k = 0; k < bad.size(); ++k)
    for (int slot = 0; slot < 3; ++slot) {
      std::vector<vec4> tri{a, b, c};
      tri[slot] = bad[k];
      Frame f;
      const auto got = coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &f);
      EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0) << "value " << k << " slot " << slot;
      EXPECT_EQ(f.total().primitivesInvalid, 1u) << "value " << k << " slot " << slot;
      EXPECT_EQ(f.total().primitivesRasterized, 0u);
    }
  // Its other two vertices outside one plane (left, past the guard band) do not make it a
  // culled triangle: it is still invalid.
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const std::vector<vec4> tri{{-400.0f, -0.5f, 0.5f, 1}, bad[k], {-300.0f, 0.5f, 0.5f, 1}};
    Frame f;
    coverageOf(tri, standardState(), TargetSpec::sized(kW, kH), &f);
    EXPECT_EQ(f.total().primitivesInvalid, 1u) << "value " << k;
    EXPECT_EQ(f.total().primitivesCulled, 0u) << "value " << k;
  }
  // In a draw with good triangles around it, only the bad one is skipped.
  std::vector<vec4> three{a, b, c, {kNaN, 0, 0, 1}, b, c, a, c, b};
  Frame f;
  const auto got = coverageOf(three, standardState(), TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(f.total().primitivesIn, 3u);
  EXPECT_EQ(f.total().primitivesInvalid, 1u);
  EXPECT_EQ(f.total().primitivesRasterized, 2u);
  EXPECT_GT(std::count(got.begin(), got.end(), 1), 100);
  // Lines and points with a non-finite position are skipped the same way.
  for (Topology t : {Topology::LineList, Topology::PointList}) {
    const std::vector<vec4> prims = t == Topology::LineList ? std::vector<vec4>{a, {kInf, 0, 0.5f, 1}, a, b}
                                                            : std::vector<vec4>{a, {0, kNaN, 0.5f, 1}, b};
    const auto drawn = coverageOf(prims, standardState(t), TargetSpec::sized(kW, kH), &f);
    EXPECT_GT(std::count(drawn.begin(), drawn.end(), 1), 0) << int(t);
    EXPECT_EQ(f.total().primitivesInvalid, 1u) << int(t);
    EXPECT_EQ(f.total().primitivesRasterized, 1u + (t == Topology::PointList)) << int(t);
  }
}

/// No fragment outside the viewport, nothing non-finite: the properties that must hold
/// however degenerate the input.
void expectContained(const Frame& f, const Rect& vp, const std::string& label) {
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const vec4 c = f.at(x, y);
      const bool drawn = !(c == vec4{0, 0, 0, 0});
      const bool inside = x >= vp.x && x < vp.x + vp.width && y >= vp.y && y < vp.y + vp.height;
      if (drawn && !inside) {
        ADD_FAILURE() << label << ": fragment outside the viewport at " << x << "," << y;
        return;
      }
      if (drawn && !(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w))) {
        ADD_FAILURE() << label << ": non-finite value (" << c.x << ", " << c.y << ", " << c.z << ", " << c.w
                      << ") at " << x << "," << y;
        return;
      }
    }
}

TEST(PipelineClipping, DegenerateWNeitherCrashesNorLeaks) {
  // Vertices with w = 0, tiny or negative, in a viewport smaller than the target. The drawn
  // region must match the double clipper's visible polygon outside a 1/16 px band (a
  // triangle crossing both near and far can reach w = 0, where z = 0 and z = w meet: a
  // point at infinity, whose direction only homogeneous clipping gets right).
  const Rect vpRect{16, 8, 32, 40};
  PipelineState state = standardState();
  state.viewport = Viewport{16, 8, 32, 40, 0, 1};
  const Viewport vp = *state.viewport;
  const float ws[] = {1.0f, 1e-3f, 1e-7f, 1e-20f, 1e-38f, 0.0f, -1e-7f, -1.0f, 3.0f};
  Rng rng(17);
  int compared = 0;
  for (int k = 0; k < 240; ++k) {
    std::vector<vec4> tri;
    for (int i = 0; i < 3; ++i) {
      const float w = ws[rng.range(0, 8)];
      const float s = std::abs(w) > 1e-3f ? std::abs(w) : 1.0f;
      tri.push_back({static_cast<float>(rng.uniform(-1.5, 1.5)) * s, static_cast<float>(rng.uniform(-1.5, 1.5)) * s,
                     static_cast<float>(rng.uniform(-0.2, 1.2)) * s, w});
    }
    std::ostringstream name;
    name.precision(9);
    name << "triangle " << k;
    for (const vec4& c : tri) name << " (" << c.x << ", " << c.y << ", " << c.z << ", " << c.w << ")";
    const std::string label = name.str();
    const Frame f = drawClip(tri, state);
    expectContained(f, vpRect, label + " (attributes)");
    const Frame fc = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), state, FragCoordShader{},
                                  withClipAsAttribute(tri));
    expectContained(fc, vpRect, label + " (fragCoord)");
    // The reference: the double clipper against the whole view volume, which keeps every
    // cut vertex at w > 0 unless the triangle passes through the homogeneous origin.
    const auto poly = clipPolygon(toDouble(tri), viewVolumePlanes());
    bool defined = poly.size() >= 3;
    for (const dvec4& p : poly) defined = defined && p.w > 1e-9;
    if (!defined) continue;
    std::vector<dvec2> window;
    for (const dvec4& p : poly) window.push_back(toWindow(p, vp));
    const auto classes = classifyPixels(window, kW, kH, 1.0 / 16);
    const Frame ids = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), state, IdShader{}, withClipAsAttribute(tri));
    expectCoverageMatchesClasses(ids.maskOfX(), classes, label);
    ++compared;
  }
  EXPECT_GT(compared, 60);
}

TEST(PipelineClipping, VertexAtTheHomogeneousOrigin) {
  // (0, 0, 0, 0) lies on every clip plane (each distance is 0), so no plane rejects it; it
  // has no window position. The pipeline must not divide by its w = 0 and draw garbage:
  // nothing outside the viewport, nothing non-finite.
  const Rect vpRect{16, 8, 32, 40};
  PipelineState state = standardState();
  state.viewport = Viewport{16, 8, 32, 40, 0, 1};
  const std::vector<std::vector<vec4>> cases = {
      {{0, 0, 0, 0}, {0.5f, 0.0f, 0.5f, 1.0f}, {0.0f, 0.5f, 0.5f, 1.0f}},
      {{0, 0, 0, 0}, {0.5f, -0.5f, 0.5f, 1.0f}, {-0.5f, 0.5f, 0.5f, 1.0f}},
      {{0, 0, 0, 1e-40f}, {0.5f, 0.0f, 0.5f, 1.0f}, {0.0f, 0.5f, 0.5f, 1.0f}},  // w denormal: 1/w = inf
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Frame f = drawClip(cases[k], state);
    expectContained(f, vpRect, "case " + std::to_string(k));
    const Frame fc = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), state, FragCoordShader{},
                                  withClipAsAttribute(cases[k]));
    expectContained(fc, vpRect, "case " + std::to_string(k) + " (fragCoord)");
  }
  // Lines and points with such an end or center: a line from the origin (each plane
  // distance 0, so Liang-Barsky keeps the whole segment) and points at w = 1e-40 (inside
  // every |x|, |y|, z <= w test with x = y = z = 0, but 1 / w overflows).
  PipelineState lineState = state, pointState = state;
  lineState.topology = Topology::LineList;
  pointState.topology = Topology::PointList;
  pointState.pointSize = 3.0f;
  const std::vector<std::pair<PipelineState, std::vector<vec4>>> others = {
      {lineState, {{0, 0, 0, 0}, {0.5f, 0.25f, 0.5f, 1.0f}}},
      {lineState, {{0, 0, 0, 1e-40f}, {0.5f, 0.25f, 0.5f, 1.0f}}},
      {pointState, {{0, 0, 0, 1e-40f}}},
      {pointState, {{0, 0, 0, 0}}},
  };
  for (std::size_t k = 0; k < others.size(); ++k) {
    const auto& [st, prim] = others[k];
    const Frame f = drawClip(prim, st);
    expectContained(f, vpRect, "line/point case " + std::to_string(k));
    const Frame fc = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), st, FragCoordShader{},
                                  withClipAsAttribute(prim));
    expectContained(fc, vpRect, "line/point case " + std::to_string(k) + " (fragCoord)");
  }
}

TEST(PipelineClipping, ExtremeFiniteCoordinatesNeitherCrashNorLeak) {
  // Near FLT_MAX the clipper's differences overflow to infinity; the result must still be
  // contained and finite.
  const Rect vpRect{16, 8, 32, 40};
  PipelineState state = standardState();
  state.viewport = Viewport{16, 8, 32, 40, 0, 1};
  const float big = 3e38f;
  const std::vector<std::vector<vec4>> cases = {
      {{big, 0, 0.5f, 1}, {-big, 0.1f, 0.5f, 1}, {0, 0.5f, 0.5f, 1}},
      {{big, big, 0.5f, 1}, {-big, -big, 0.5f, 1}, {0.2f, -0.5f, 0.5f, 1}},
      {{0.1f, 0.2f, big, 1}, {0.3f, -0.2f, -big, 1}, {-0.4f, 0.1f, 0.5f, 1}},
      {{0.5f, 0.5f, 0.5f, big}, {-0.5f, 0.5f, 0.5f, -big}, {0.0f, -0.5f, 0.5f, 1}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Frame f = drawClip(cases[k], state);
    expectContained(f, vpRect, "case " + std::to_string(k));
    EXPECT_EQ(f.total().primitivesInvalid, 0u) << "finite input is not invalid";
  }
}

std::vector<std::uint8_t> pixels(std::initializer_list<std::pair<int, int>> xy) {
  std::vector<std::uint8_t> m(kW * kH, 0);
  for (auto [x, y] : xy) m[static_cast<std::size_t>(y) * kW + x] = 1;
  return m;
}

TEST(PipelineClipping, LinesAreClippedToTheViewVolume) {
  const PipelineState lines = standardState(Topology::LineList);
  const auto run = [&](const std::vector<vec4>& clip, PipelineStatistics* s = nullptr) {
    Frame f;
    const auto m = coverageOf(clip, lines, TargetSpec::sized(kW, kH), &f);
    if (s) *s = f.total();
    return m;
  };
  const auto row = [](int y, int x0, int x1) {  // columns x0..x1 inclusive
    std::vector<std::uint8_t> m(kW * kH, 0);
    for (int x = x0; x <= x1; ++x) m[static_cast<std::size_t>(y) * kW + x] = 1;
    return m;
  };
  PipelineStatistics s;
  // Inside: centers in [10.5, 40.5) -> columns 10..39 on row 20; not clipped.
  EXPECT_EQ(run(fromWindow({{10.5, 20.5, 0.5, 1}, {40.5, 20.5, 0.5, 1}}), &s), row(20, 10, 39));
  EXPECT_EQ(s.primitivesClipped, 0u);
  // Leaving on the right: cut at window x = 64, columns 10..63.
  EXPECT_EQ(run(fromWindow({{10.5, 20.5, 0.5, 1}, {200.0, 20.5, 0.5, 1}}), &s), row(20, 10, 63));
  EXPECT_EQ(s.primitivesClipped, 1u);
  EXPECT_EQ(s.primitivesRasterized, 1u);
  // Through the whole viewport from outside to outside: columns 0..63.
  EXPECT_EQ(run(fromWindow({{-100.0, 30.5, 0.5, 1}, {300.0, 30.5, 0.5, 1}}), &s), row(30, 0, 63));
  EXPECT_EQ(s.primitivesClipped, 1u);
  // Crossing near (z = -1 .. 1, w = 1): cut at the midpoint x = 32.5 -> columns 32..59.
  EXPECT_EQ(run(fromWindow({{4.5, 10.5, -1, 1}, {60.5, 10.5, 1, 1}}), &s), row(10, 32, 59));
  EXPECT_EQ(s.primitivesClipped, 1u);
  // Crossing far (z = 0.5 .. 1.5): cut at the midpoint too, kept part is the first half.
  EXPECT_EQ(run(fromWindow({{4.5, 12.5, 0.5, 1}, {60.5, 12.5, 1.5, 1}}), &s), row(12, 4, 31));
  // Slope 1/2 leaving on the right: cut at (64, 37.25) exactly; column i at row
  // floor(10.5 + (i - 10) / 2).
  {
    std::vector<std::uint8_t> want(kW * kH, 0);
    for (int i = 10; i < 64; ++i)
      want[static_cast<std::size_t>(std::floor(10.5 + (i - 10) * 0.5)) * kW + i] = 1;
    const auto got = run(fromWindow({{10.5, 10.5, 0.5, 1}, {74.5, 42.5, 0.5, 1}}), &s);
    EXPECT_EQ(got, want) << describeMaskDifference(got, want, kW);
  }
  // Wholly outside one plane: culled.
  for (const auto& clip : {fromWindow({{70.0, 10.5, 0.5, 1}, {90.0, 30.5, 0.5, 1}}),
                           fromWindow({{10.5, 10.5, -0.5, 1}, {40.5, 10.5, -0.1, 1}}),
                           fromWindow({{10.5, -1.0, 0.5, 1}, {40.5, -20.0, 0.5, 1}})}) {
    const auto got = run(clip, &s);
    EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0);
    EXPECT_EQ(s.primitivesCulled, 1u);
    EXPECT_EQ(s.primitivesRasterized, 0u);
  }
  // The clipped line's varyings are those of the original at the cut: attribute = clip
  // position, so at each drawn pixel x / w is the pixel center's NDC x.
  const Frame f = drawClip(fromWindow({{10.5, 20.5, 0.5, 1}, {200.0, 20.5, 0.5, 1}}), lines);
  for (int x = 10; x < 64; ++x)
    EXPECT_NEAR(f.at(x, 20).x / f.at(x, 20).w, pixelCenterNdc(x, 20, kW, kH).x, 1e-5) << "column " << x;
}

TEST(PipelineClipping, PointsOutsideTheViewVolumeAreCulledWhole) {
  PipelineState points = standardState(Topology::PointList);
  points.pointSize = 4.0f;
  Frame f;
  // Center just left of the viewport: culled although its square would reach columns 0..1.
  auto got = coverageOf(fromWindow({{-0.25, 10.0, 0.5, 1}}), points, TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0);
  EXPECT_EQ(f.total().primitivesCulled, 1u);
  // Center just inside: the square [-1.75, 2.25) x [8, 12) holds centers of columns 0, 1
  // (column -1 is off the target) and rows 8..11.
  got = coverageOf(fromWindow({{0.25, 10.0, 0.5, 1}}), points, TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(got, pixels({{0, 8}, {1, 8}, {0, 9}, {1, 9}, {0, 10}, {1, 10}, {0, 11}, {1, 11}}))
      << describeMaskDifference(got, pixels({{0, 8}, {1, 8}, {0, 9}, {1, 9}, {0, 10}, {1, 10}, {0, 11}, {1, 11}}), kW);
  EXPECT_EQ(f.total().primitivesRasterized, 1u);
  // In front of near, beyond far, behind the eye: culled.
  for (const vec4& p : {windowToClip(20, 20, kW, kH, -0.01), windowToClip(20, 20, kW, kH, 1.01),
                        vec4{0.1f, 0.1f, 0.5f, -1.0f}}) {
    got = coverageOf({p}, points, TargetSpec::sized(kW, kH), &f);
    EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0);
    EXPECT_EQ(f.total().primitivesCulled, 1u);
  }
}

TEST(PipelineClipping, GLDepthRangeClipsAtMinusW) {
  PipelineState gl = standardState();
  gl.clipDepthRange = ClipDepthRange::MinusOneToOne;
  // z = -0.5 is inside for GL (-w <= z) but in front of near for Vulkan's 0 <= z.
  const std::vector<vec4> inside = fromWindow({{8, 8, -0.5, 1}, {56, 8, -0.5, 1}, {8, 56, -0.5, 1}});
  Frame f;
  auto got = coverageOf(inside, gl, TargetSpec::sized(kW, kH, Format::D32_FLOAT), &f);
  EXPECT_EQ(f.total().primitivesClipped, 0u);
  EXPECT_EQ(got, referenceCoverage({{dvec2{8, 8}, dvec2{56, 8}, dvec2{8, 56}}}, kW, kH));
  // Window depth = z / 2 + 1/2 = 0.25 for GL.
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i]) {
      ASSERT_FLOAT_EQ(f.color[i].z, 0.25f);
    }
  got = coverageOf(inside, standardState(), TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(std::count(got.begin(), got.end(), 1), 0);
  // z = -3 at (8, 8), +1 elsewhere: GL's near (z = -w) cuts both edges at their midpoints;
  // Vulkan's (z = 0) at 3/4 of the way from (8, 8).
  const std::vector<vec4> crossing = fromWindow({{8, 8, -3, 1}, {56, 8, 1, 1}, {8, 56, 1, 1}});
  got = coverageOf(crossing, gl, TargetSpec::sized(kW, kH), &f);
  const std::array<std::int64_t, 2> glQuad[4] = {snapped({32, 8}), snapped({56, 8}), snapped({8, 56}), snapped({8, 32})};
  EXPECT_EQ(got, referencePolygonCoverage(glQuad, kW, kH))
      << describeMaskDifference(got, referencePolygonCoverage(glQuad, kW, kH), kW);
  EXPECT_EQ(f.total().primitivesClipped, 1u);
  got = coverageOf(crossing, standardState(), TargetSpec::sized(kW, kH), &f);
  const std::array<std::int64_t, 2> vkQuad[4] = {snapped({44, 8}), snapped({56, 8}), snapped({8, 56}), snapped({8, 44})};
  EXPECT_EQ(got, referencePolygonCoverage(vkQuad, kW, kH))
      << describeMaskDifference(got, referencePolygonCoverage(vkQuad, kW, kH), kW);
  // GL far is z = w as for Vulkan; GL lines and points clip at -w too.
  PipelineState glLines = gl;
  glLines.topology = Topology::LineList;
  got = coverageOf(fromWindow({{4.5, 10.5, -3, 1}, {60.5, 10.5, 1, 1}}), glLines, TargetSpec::sized(kW, kH), &f);
  std::vector<std::uint8_t> row(kW * kH, 0);
  for (int x = 32; x < 60; ++x) row[10 * kW + x] = 1;
  EXPECT_EQ(got, row) << describeMaskDifference(got, row, kW);
  PipelineState glPoints = gl;
  glPoints.topology = Topology::PointList;
  got = coverageOf({windowToClip(20.5, 20.5, kW, kH, -0.9)}, glPoints, TargetSpec::sized(kW, kH), &f);
  EXPECT_EQ(got, pixels({{20, 20}}));
}

}  // namespace
}  // namespace softgpu::ptest
