// Triangle coverage and the fill rule, through the public API: vertices snap to 1/256 px
// (ties to even), a pixel center exactly on an edge belongs to the triangle only for a top
// edge (horizontal, interior below) or a left edge (interior at +x), and zero-area triangles
// make nothing. Checked against closed forms (squares and right triangles through pixel
// centers) and against the exact integer reference rasterizer of
// tests/support/pipeline_test_util.cpp on random and jittered scenes, each triangle rendered
// in its own pass so a pixel covered twice or not at all shows as a coverage count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Expects every triangle's rendered coverage to equal the reference, pixel for pixel.
void expectEachMatchesReference(Device& device, const std::vector<WindowTriangle>& tris, int w, int h,
                                const std::string& label) {
  const auto masks = renderCoverageEach(device, tris, w, h);
  ASSERT_EQ(masks.size(), tris.size());
  int failures = 0;
  for (std::size_t i = 0; i < tris.size() && failures < 5; ++i) {
    const auto want = referenceCoverage(tris[i], w, h);
    if (masks[i] == want) continue;
    ++failures;
    const auto& t = tris[i].v;
    ADD_FAILURE() << label << ": triangle " << i << " (" << t[0].x << "," << t[0].y << ") (" << t[1].x << ","
                  << t[1].y << ") (" << t[2].x << "," << t[2].y << "):" << describeMaskDifference(masks[i], want, w);
  }
}

/// Per-pixel number of triangles that covered it, each rendered alone.
std::vector<int> coverageCount(const std::vector<std::vector<std::uint8_t>>& masks, std::size_t pixels) {
  std::vector<int> count(pixels, 0);
  for (const auto& m : masks)
    for (std::size_t i = 0; i < pixels; ++i) count[i] += m[i];
  return count;
}

/// The two triangles of the axis-aligned rectangle [x0, x1] x [y0, y1], split along one of
/// its diagonals, in either winding.
std::vector<WindowTriangle> rectangle(double x0, double y0, double x1, double y1, bool otherDiagonal, bool flip) {
  const dvec2 a{x0, y0}, b{x1, y0}, c{x1, y1}, d{x0, y1};
  std::vector<WindowTriangle> t = otherDiagonal ? std::vector<WindowTriangle>{{{a, b, d}}, {{b, c, d}}}
                                                : std::vector<WindowTriangle>{{{a, b, c}}, {{a, c, d}}};
  if (flip)
    for (auto& tri : t) std::swap(tri.v[1], tri.v[2]);
  return t;
}

/// 1 inside the pixel rectangle [c0, c1) x [r0, r1).
std::vector<std::uint8_t> pixelRect(int c0, int r0, int c1, int r1, int w, int h) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h, 0);
  for (int y = r0; y < r1; ++y)
    for (int x = c0; x < c1; ++x) m[static_cast<std::size_t>(y) * w + x] = 1;
  return m;
}

std::vector<std::uint8_t> unionOf(const std::vector<std::vector<std::uint8_t>>& masks, std::size_t pixels) {
  std::vector<std::uint8_t> u(pixels, 0);
  for (const auto& m : masks)
    for (std::size_t i = 0; i < pixels; ++i) u[i] |= m[i];
  return u;
}

TEST(PipelineFillRule, ReferenceTriangleAndPolygonRulesAgree) {
  // The test's two formulations of the rule (third-vertex side test for triangles, gradient
  // of the inside function for polygons) must agree, in both windings.
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    WindowTriangle t{{randomGridPoint(rng, -4, 20), randomGridPoint(rng, -4, 20), randomGridPoint(rng, -4, 20)}};
    if (i % 3 == 0)  // vertices on pixel centers: many samples exactly on edges
      for (auto& v : t.v) v = {std::floor(v.x) + 0.5, std::floor(v.y) + 0.5};
    const SnappedTriangle s = snap(t);
    const std::array<std::int64_t, 2> poly[3] = {{s.x[0], s.y[0]}, {s.x[1], s.y[1]}, {s.x[2], s.y[2]}};
    const std::array<std::int64_t, 2> reversed[3] = {poly[0], poly[2], poly[1]};
    const auto tri = referenceCoverage(t, 16, 16);
    EXPECT_EQ(tri, referencePolygonCoverage(poly, 16, 16)) << "triangle " << i;
    EXPECT_EQ(tri, referencePolygonCoverage(reversed, 16, 16)) << "triangle " << i;
  }
}

TEST(PipelineFillRule, SquareWithCornersOnPixelCentersCoversHalfOpenRange) {
  // Corners at pixel centers (10.5, 10.5) and (20.5, 20.5): the top and left edges take the
  // centers on them, the bottom and right edges do not, so exactly columns 10..19 and rows
  // 10..19 are covered, each pixel by exactly one of the two triangles, whatever the
  // diagonal (which runs through pixel centers too) and the winding.
  const auto want = pixelRect(10, 10, 20, 20, kW, kH);
  for (bool diagonal : {false, true})
    for (bool flip : {false, true}) {
      const auto tris = rectangle(10.5, 10.5, 20.5, 20.5, diagonal, flip);
      const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
      const auto count = coverageCount(masks, want.size());
      for (std::size_t i = 0; i < want.size(); ++i)
        ASSERT_EQ(count[i], want[i]) << "pixel (" << i % kW << "," << i / kW << ") diagonal " << diagonal << " flip "
                                     << flip;
    }
}

TEST(PipelineFillRule, RightTrianglesThroughPixelCentersClosedForm) {
  // Upper-left half of the square above: top edge y = 10.5 and left edge x = 10.5 take their
  // centers; the hypotenuse x + y = 31 is a right edge and does not. Pixel (i, j) is covered
  // iff i >= 10, j >= 10 and i + j < 30: 10 + 9 + ... + 1 = 55 pixels.
  const WindowTriangle upper{{dvec2{10.5, 10.5}, dvec2{20.5, 10.5}, dvec2{10.5, 20.5}}};
  // Lower-right half: its hypotenuse is a left edge (interior at +x) and takes the centers;
  // its bottom and right edges do not: i < 20, j < 20, i + j >= 30: 45 pixels.
  const WindowTriangle lower{{dvec2{20.5, 10.5}, dvec2{20.5, 20.5}, dvec2{10.5, 20.5}}};
  const auto masks = renderCoverageEach(sharedDevice(), std::vector{upper, lower}, kW, kH);
  int nUpper = 0, nLower = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const std::size_t p = static_cast<std::size_t>(j) * kW + i;
      EXPECT_EQ(masks[0][p], i >= 10 && j >= 10 && i + j < 30) << "upper, pixel " << i << "," << j;
      EXPECT_EQ(masks[1][p], i < 20 && j < 20 && i + j >= 30) << "lower, pixel " << i << "," << j;
      nUpper += masks[0][p];
      nLower += masks[1][p];
    }
  EXPECT_EQ(nUpper, 55);
  EXPECT_EQ(nLower, 45);
}

TEST(PipelineFillRule, SharedHorizontalAndVerticalEdgesThroughCenterRowsAndColumns) {
  // Two rectangles sharing the horizontal edge y = 20.5 (a row of pixel centers): row 20 goes
  // to the lower one (for it a top edge), none to the upper (its bottom edge).
  {
    auto tris = rectangle(10.5, 10.5, 30.5, 20.5, false, false);
    const auto below = rectangle(10.5, 20.5, 30.5, 30.5, true, true);
    tris.insert(tris.end(), below.begin(), below.end());
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    EXPECT_EQ(unionOf({masks[0], masks[1]}, kW * kH), pixelRect(10, 10, 30, 20, kW, kH));
    EXPECT_EQ(unionOf({masks[2], masks[3]}, kW * kH), pixelRect(10, 20, 30, 30, kW, kH));
  }
  // Moved down by 1/256 px the edge passes just below the centers of row 20: the upper
  // rectangle now holds them strictly inside.
  {
    const double e = 20.5 + 1.0 / 256;
    auto tris = rectangle(10.5, 10.5, 30.5, e, false, true);
    const auto below = rectangle(10.5, e, 30.5, 30.5, false, false);
    tris.insert(tris.end(), below.begin(), below.end());
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    EXPECT_EQ(unionOf({masks[0], masks[1]}, kW * kH), pixelRect(10, 10, 30, 21, kW, kH));
    EXPECT_EQ(unionOf({masks[2], masks[3]}, kW * kH), pixelRect(10, 21, 30, 30, kW, kH));
  }
  // A shared vertical edge x = 20.5 (a column of centers): column 20 goes to the right one.
  {
    auto tris = rectangle(10.5, 10.5, 20.5, 30.5, true, false);
    const auto right = rectangle(20.5, 10.5, 30.5, 30.5, false, true);
    tris.insert(tris.end(), right.begin(), right.end());
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    EXPECT_EQ(unionOf({masks[0], masks[1]}, kW * kH), pixelRect(10, 10, 20, 30, kW, kH));
    EXPECT_EQ(unionOf({masks[2], masks[3]}, kW * kH), pixelRect(20, 10, 30, 30, kW, kH));
  }
}

TEST(PipelineFillRule, SnapRoundsHalfSubpixelToEven) {
  // Edges at an odd multiple of 1/512 px snap to the even 1/256 neighbour: x = 10.5 + 1/512
  // (2688.5 / 256) snaps to 10.5, so column 10 is covered (left edge through its center)
  // and, with the right edge at 20.5 + 1/512 -> 20.5, column 20 is not; rows likewise.
  // Rounding half up would shift the covered range to columns 11..20 and rows 6..9.
  const double h = 1.0 / 512;
  for (bool flip : {false, true}) {
    const auto tris = rectangle(10.5 + h, 5.5 + h, 20.5 + h, 9.5 + h, flip, flip);
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    EXPECT_EQ(unionOf(masks, kW * kH), pixelRect(10, 5, 20, 9, kW, kH))
        << describeMaskDifference(unionOf(masks, kW * kH), pixelRect(10, 5, 20, 9, kW, kH), kW);
  }
  // 3/512 past the center snaps up to 2/256 past it: column 10 is then not covered.
  const auto tris = rectangle(10.5 + 3 * h, 5.5 + 3 * h, 20.5 + 3 * h, 9.5 + 3 * h, false, false);
  const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
  EXPECT_EQ(unionOf(masks, kW * kH), pixelRect(11, 6, 21, 10, kW, kH));
  // Random triangles whose every coordinate is a tie: any other tie rule disagrees with the
  // reference somewhere.
  Rng rng(5);
  std::vector<WindowTriangle> ties;
  for (int i = 0; i < 150; ++i) {
    WindowTriangle t;
    for (auto& v : t.v) v = {(2.0 * rng.range(-300, 8500) + 1) / 512.0, (2.0 * rng.range(-300, 8500) + 1) / 512.0};
    ties.push_back(t);
  }
  expectEachMatchesReference(sharedDevice(), ties, kW, kH, "ties");
}

/// A grid mesh of cells x cells over [lo, hi]^2: outer vertices exact, inner ones jittered
/// on the 1/256 grid (a share of them moved onto pixel centers), cells split along random
/// diagonals, triangles in random winding.
std::vector<WindowTriangle> jitteredGrid(Rng& rng, int cells, double lo, double hi, double pixelCenterShare) {
  const double step = (hi - lo) / cells;
  std::vector<dvec2> v((cells + 1) * (cells + 1));
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      dvec2 p{lo + i * step, lo + j * step};
      if (i > 0 && j > 0 && i < cells && j < cells) {
        p.x += rng.uniform(-0.4, 0.4) * step;
        p.y += rng.uniform(-0.4, 0.4) * step;
        if (rng.unit() < pixelCenterShare) p = {std::floor(p.x) + 0.5, std::floor(p.y) + 0.5};
        p = {std::round(p.x * 256) / 256, std::round(p.y * 256) / 256};
      }
      v[j * (cells + 1) + i] = p;
    }
  std::vector<WindowTriangle> tris;
  const auto at = [&](int i, int j) { return v[j * (cells + 1) + i]; };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const dvec2 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      WindowTriangle t0, t1;
      if (rng.unit() < 0.5) {
        t0 = {{a, b, c}};
        t1 = {{a, c, d}};
      } else {
        t0 = {{a, b, d}};
        t1 = {{b, c, d}};
      }
      if (rng.unit() < 0.5) std::swap(t0.v[1], t0.v[2]);
      if (rng.unit() < 0.5) std::swap(t1.v[0], t1.v[2]);
      tris.push_back(t0);
      tris.push_back(t1);
    }
  return tris;
}

TEST(PipelineFillRule, JitteredGridCoversEveryPixelExactlyOnce) {
  // The mesh reaches 3 px past every border, so each pixel of the image lies inside it.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    const auto tris = jitteredGrid(rng, 6, -3.0, kW + 3.0, seed == 3 ? 0.5 : 0.15);
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    const auto count = coverageCount(masks, kW * kH);
    for (std::size_t i = 0; i < count.size(); ++i)
      ASSERT_EQ(count[i], 1) << "seed " << seed << ": pixel (" << i % kW << "," << i / kW << ") covered " << count[i]
                             << " times";
    expectEachMatchesReference(sharedDevice(), tris, kW, kH, "grid seed " + std::to_string(seed));
  }
}

TEST(PipelineFillRule, AFineGridInOneDrawGivesEachPixelToTheReferencesTriangle) {
  // Cells of 2 px: batched setup finds most triangles' coverage in their quad windows
  // (RasterPrimitive::windowLanes), which only draws of many small triangles take. One mesh
  // with every vertex on a pixel center (edges through many of them), one with the inner
  // vertices moved by up to a fifth of a cell on the 1/256 grid (too little to fold it).
  for (std::uint32_t seed : {4u, 5u}) {
    Rng rng(seed);
    constexpr int kCells = 36;
    const double jitter = seed == 4 ? 0.0 : 0.4;
    std::vector<dvec2> v((kCells + 1) * (kCells + 1));
    for (int j = 0; j <= kCells; ++j)
      for (int i = 0; i <= kCells; ++i) {
        dvec2 p{-3.5 + 2.0 * i, -3.5 + 2.0 * j};
        if (i > 0 && j > 0 && i < kCells && j < kCells)
          p = {std::round((p.x + rng.uniform(-jitter, jitter)) * 256) / 256,
               std::round((p.y + rng.uniform(-jitter, jitter)) * 256) / 256};
        v[j * (kCells + 1) + i] = p;
      }
    std::vector<WindowTriangle> tris;
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        const dvec2 a = v[j * (kCells + 1) + i], b = v[j * (kCells + 1) + i + 1];
        const dvec2 c = v[(j + 1) * (kCells + 1) + i + 1], d = v[(j + 1) * (kCells + 1) + i];
        if (rng.unit() < 0.5) {
          tris.push_back({{a, b, c}});
          tris.push_back({{a, c, d}});
        } else {
          tris.push_back({{a, b, d}});
          tris.push_back({{b, c, d}});
        }
      }
    const std::vector<int> ids = renderIdImage(sharedDevice(), tris, kW, kH);
    std::vector<int> want(static_cast<std::size_t>(kW) * kH, 0), owners(want.size(), 0);
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const SnappedTriangle t = snap(tris[i]);
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
          if (referenceCovers(t, x, y)) {
            want[static_cast<std::size_t>(y) * kW + x] = static_cast<int>(i) + 1;
            ++owners[static_cast<std::size_t>(y) * kW + x];
          }
    }
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(owners[i], 1) << "seed " << seed << ": the reference covers pixel " << i << " " << owners[i] << " times";
      ASSERT_EQ(ids[i], want[i]) << "seed " << seed << ": pixel (" << i % kW << "," << i / kW << ")";
    }
  }
}

TEST(PipelineFillRule, GridWithAllVerticesOnPixelCentersCoversEachPixelOnce) {
  // Every vertex on a pixel center: edges pass through many centers, which the rule must
  // give to exactly one side. The outer ring (at pixel centers 0.5 and W - 0.5) bounds the
  // covered set to columns and rows 0 .. W-2.
  Rng rng(77);
  std::vector<dvec2> v;
  const int n = 8;  // vertices per side
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = 0.5 + i * 9.0, y = 0.5 + j * 9.0;
      if (i > 0 && j > 0 && i < n - 1 && j < n - 1) {
        x += static_cast<double>(rng.range(-3, 3));
        y += static_cast<double>(rng.range(-3, 3));
      }
      v.push_back({x, y});
    }
  std::vector<WindowTriangle> tris;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const dvec2 a = v[j * n + i], b = v[j * n + i + 1], c = v[(j + 1) * n + i + 1], d = v[(j + 1) * n + i];
      if ((i + j) % 2) {
        tris.push_back({{a, b, c}});
        tris.push_back({{a, c, d}});
      } else {
        tris.push_back({{a, b, d}});
        tris.push_back({{b, c, d}});
      }
    }
  const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
  const auto count = coverageCount(masks, kW * kH);
  const int last = static_cast<int>(v.back().x - 0.5);  // 63: the right/bottom ring excludes it
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      ASSERT_EQ(count[static_cast<std::size_t>(y) * kW + x], (x < last && y < last) ? 1 : 0)
          << "pixel (" << x << "," << y << ")";
  expectEachMatchesReference(sharedDevice(), tris, kW, kH, "pixel-center grid");
}

/// A closed fan of `spokes` triangles (center, rim i, rim i + 1) with rim vertices at jittered
/// angles and random radii on the 1/256 grid.
std::vector<WindowTriangle> fan(Rng& rng, dvec2 center, int spokes, double rMin, double rMax) {
  std::vector<dvec2> rim;
  for (int i = 0; i < spokes; ++i) {
    const double angle = (i + rng.uniform(-0.3, 0.3)) * 2.0 * std::numbers::pi / spokes;
    const double r = rng.uniform(rMin, rMax);
    rim.push_back({std::round((center.x + r * std::cos(angle)) * 256) / 256,
                   std::round((center.y + r * std::sin(angle)) * 256) / 256});
  }
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < spokes; ++i) tris.push_back({{center, rim[i], rim[(i + 1) % spokes]}});
  return tris;
}

TEST(PipelineFillRule, FansCoverEachPixelAtMostOnceAndTheCenterOnce) {
  Rng rng(21);
  for (int f = 0; f < 6; ++f) {
    // Half the fans are centered exactly on a pixel center, where all spokes meet.
    dvec2 center = randomGridPoint(rng, 20, 44);
    if (f % 2 == 0) center = {std::floor(center.x) + 0.5, std::floor(center.y) + 0.5};
    const auto tris = fan(rng, center, 6 + 3 * f, 6.0, 26.0);
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH);
    const auto count = coverageCount(masks, kW * kH);
    for (std::size_t i = 0; i < count.size(); ++i)
      ASSERT_LE(count[i], 1) << "fan " << f << ": pixel (" << i % kW << "," << i / kW << ")";
    const int cx = static_cast<int>(std::floor(center.x)), cy = static_cast<int>(std::floor(center.y));
    if (f % 2 == 0) {
      EXPECT_EQ(count[static_cast<std::size_t>(cy) * kW + cx], 1) << "fan " << f << ": center pixel";
    }
    expectEachMatchesReference(sharedDevice(), tris, kW, kH, "fan " + std::to_string(f));

    // The same fan as one TriangleFan draw (center first, rim closed by repeating rim 0):
    // fan triangle i is (rim i, rim i+1, center), so each pixel shows the id of the one
    // reference triangle that covers it.
    std::vector<Vertex> verts{{windowToClip(center.x, center.y, kW, kH), {}}};
    for (std::size_t i = 0; i <= tris.size(); ++i) {
      const dvec2 p = tris[i % tris.size()].v[1];
      verts.push_back({windowToClip(p.x, p.y, kW, kH), {}});
    }
    const Frame frame = drawVertices(sharedDevice(), TargetSpec{}, standardState(Topology::TriangleFan), IdShader{}, verts);
    std::vector<std::vector<std::uint8_t>> reference;
    for (const auto& t : tris) reference.push_back(referenceCoverage(t, kW, kH));
    for (std::size_t p = 0; p < count.size(); ++p) {
      float want = 0.0f;
      for (std::size_t t = 0; t < reference.size(); ++t)
        if (reference[t][p]) want = static_cast<float>(t + 1);
      ASSERT_EQ(frame.color[p].x, want) << "fan draw " << f << ": pixel (" << p % kW << "," << p / kW << ")";
    }
  }
}

TEST(PipelineFillRule, ZeroAreaTrianglesProduceNothing) {
  const double tiny = 1.0 / 1024;  // below half a snap step: these vertices snap together
  const std::vector<WindowTriangle> degenerate = {
      {{dvec2{5.5, 10.5}, dvec2{30.5, 10.5}, dvec2{17.5, 10.5}}},          // along a row of centers
      {{dvec2{10.5, 4.5}, dvec2{10.5, 40.5}, dvec2{10.5, 20.5}}},          // along a column of centers
      {{dvec2{3.25, 3.25}, dvec2{40.75, 40.75}, dvec2{20.0, 20.0}}},       // diagonal through centers
      {{dvec2{12.5, 12.5}, dvec2{12.5, 12.5}, dvec2{30.0, 2.0}}},          // repeated vertex
      {{dvec2{20.5, 20.5}, dvec2{20.5 + tiny, 20.5}, dvec2{20.5, 20.5 + tiny}}},  // snaps to a point
      {{dvec2{8.0, 8.0}, dvec2{50.0, 50.0 + tiny}, dvec2{29.0, 29.0}}},    // collinear after snapping
  };
  std::vector<PipelineStatistics> stats;
  const auto masks = renderCoverageEach(sharedDevice(), degenerate, kW, kH, &stats);
  for (std::size_t i = 0; i < degenerate.size(); ++i) {
    EXPECT_EQ(std::count(masks[i].begin(), masks[i].end(), 1), 0) << "triangle " << i;
    EXPECT_EQ(stats[i].primitivesIn, 1u) << "triangle " << i;
    EXPECT_EQ(stats[i].primitivesRasterized, 0u) << "triangle " << i;
    EXPECT_EQ(stats[i].primitivesCulled, 1u) << "triangle " << i;
    EXPECT_EQ(stats[i].fragmentsShaded, 0u) << "triangle " << i;
  }
}

TEST(PipelineFillRule, SubPixelTriangles) {
  const double s = 1.0 / 256;
  // A one-step triangle with its corner on the center of pixel (10, 10), where its top edge
  // and its left edge meet: covered, and only that pixel.
  // The mirrored one has a bottom and a right edge there: nothing.
  const std::vector<WindowTriangle> corner = {
      {{dvec2{10.5, 10.5}, dvec2{10.5 + s, 10.5}, dvec2{10.5, 10.5 + s}}},
      {{dvec2{10.5, 10.5}, dvec2{10.5 - s, 10.5}, dvec2{10.5, 10.5 - s}}},
      {{dvec2{20.2, 20.2}, dvec2{20.45, 20.2}, dvec2{20.2, 20.45}}},  // holds no center
      {{dvec2{30.4, 30.4}, dvec2{30.9, 30.45}, dvec2{30.5, 30.8}}},   // holds the center (30.5, 30.5)
  };
  const auto masks = renderCoverageEach(sharedDevice(), corner, kW, kH);
  EXPECT_EQ(masks[0], pixelRect(10, 10, 11, 11, kW, kH)) << describeMaskDifference(masks[0], pixelRect(10, 10, 11, 11, kW, kH), kW);
  EXPECT_EQ(std::count(masks[1].begin(), masks[1].end(), 1), 0);
  EXPECT_EQ(std::count(masks[2].begin(), masks[2].end(), 1), 0);
  EXPECT_EQ(masks[3], pixelRect(30, 30, 31, 31, kW, kH));

  // Random sub-pixel triangles near pixel centers: most cover nothing, some one pixel.
  Rng rng(9);
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 300; ++i) {
    const dvec2 c{static_cast<double>(rng.range(2, kW - 3)) + 0.5, static_cast<double>(rng.range(2, kH - 3)) + 0.5};
    WindowTriangle t;
    for (auto& v : t.v)
      v = {c.x + static_cast<double>(rng.range(-100, 100)) / 256, c.y + static_cast<double>(rng.range(-100, 100)) / 256};
    if (i % 4 == 0) t.v[0] = c;  // a vertex exactly on the center
    tris.push_back(t);
  }
  std::vector<PipelineStatistics> stats;
  const auto got = renderCoverageEach(sharedDevice(), tris, kW, kH, &stats);
  int covering = 0;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto want = referenceCoverage(tris[i], kW, kH);
    ASSERT_EQ(got[i], want) << "triangle " << i << describeMaskDifference(got[i], want, kW);
    const auto n = std::count(want.begin(), want.end(), 1);
    EXPECT_LE(n, 1) << "a triangle within 100/256 px of a center covers at most that pixel";
    EXPECT_EQ(stats[i].fragmentsShaded, static_cast<std::uint64_t>(n));
    covering += n != 0;
  }
  EXPECT_GT(covering, 10);  // the scene must exercise both outcomes
  EXPECT_LT(covering, 290);
}

TEST(PipelineFillRule, RandomTrianglesMatchExactReferenceOnEveryPixel) {
  // Grid vertices up to 20 px outside the image (inside the guard band: not clipped), a
  // quarter of the triangles with every vertex on a pixel center, sizes from sub-pixel to
  // larger than the image, both windings; at 16 px tiles and at 64.
  Device small(DeviceOptions{.threads = 2, .tileSize = 16});
  Rng rng(1234);
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 300; ++i) {
    const dvec2 c = randomGridPoint(rng, -10, kW + 10);
    const double size = i % 3 == 0 ? 2.0 : i % 3 == 1 ? 16.0 : 80.0;
    WindowTriangle t;
    for (auto& v : t.v) {
      v = c + dvec2{rng.uniform(-size, size), rng.uniform(-size, size)};
      v = {std::clamp(std::round(v.x * 256) / 256, -20.0, kW + 20.0), std::clamp(std::round(v.y * 256) / 256, -20.0, kH + 20.0)};
      if (i % 4 == 3) v = {std::floor(v.x) + 0.5, std::floor(v.y) + 0.5};  // on pixel centers
    }
    tris.push_back(t);
  }
  expectEachMatchesReference(sharedDevice(), tris, kW, kH, "tile 64");
  expectEachMatchesReference(small, tris, kW, kH, "tile 16");
}

TEST(PipelineFillRule, OddSizedTargetsMatchTheReference) {
  // 37 x 23: partial 8x8 blocks and 2x2 quads at the right and bottom edges. Grid vertices
  // are 1/512 px from any snap tie, so the inexact clip positions of a non-power-of-two
  // target still snap to the intended points.
  const int w = 37, h = 23;
  Rng rng(8);
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 120; ++i) {
    WindowTriangle t;
    for (auto& v : t.v) v = randomGridPoint(rng, -6, 43);
    if (i % 3 == 0) t.v[0] = {w - 0.5, h - 0.5};  // a vertex on the last pixel's center
    tris.push_back(t);
  }
  expectEachMatchesReference(sharedDevice(), tris, w, h, "37x23");
}

TEST(PipelineFillRule, TrianglesScissoredToAFewPixelsMatchTheReference) {
  // A scissor of at most 8x8 pixels (fewer than 64) sends every triangle down a small-triangle
  // path: up to 4x4 pixels tested one by one, above that in one 8x8 window of 32-bit lanes.
  // Triangles of a few pixels, of hundreds, and of up to 16000 (vertices near the guard band's
  // limit, so that an edge crossing the window has values past 32 bits there, which the
  // window path must leave to the block path) must cover just the reference's pixels inside
  // the scissor.
  Rng rng(77);
  int partial = 0;
  for (int window = 0; window < 80; ++window) {
    const int span = window % 2 == 0 ? 4 : 8;  // both paths, alternately
    const int w = static_cast<int>(rng.range(1, span));
    const int h = w == 8 ? static_cast<int>(rng.range(1, 7)) : static_cast<int>(rng.range(1, span));
    const Rect scissor{static_cast<int>(rng.range(0, kW - w)), static_cast<int>(rng.range(0, kH - h)), w, h};
    const dvec2 center{scissor.x + w / 2.0, scissor.y + h / 2.0};
    std::vector<WindowTriangle> tris;
    for (int i = 0; i < 9; ++i) {
      const double size = i < 3 ? 3.0 : i < 6 ? 200.0 : 8000.0;
      WindowTriangle t;
      for (auto& v : t.v) {
        v = center + dvec2{rng.uniform(-size, size), rng.uniform(-size, size)};
        v = {std::round(v.x * 256) / 256, std::round(v.y * 256) / 256};
      }
      tris.push_back(t);
    }
    const auto masks = renderCoverageEach(sharedDevice(), tris, kW, kH, nullptr, scissor);
    for (std::size_t i = 0; i < tris.size(); ++i) {
      auto want = referenceCoverage(tris[i], kW, kH);
      int inside = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          std::uint8_t& m = want[static_cast<std::size_t>(y) * kW + x];
          if (x < scissor.x || x >= scissor.x + w || y < scissor.y || y >= scissor.y + h) m = 0;
          inside += m;
        }
      partial += inside > 0 && inside < w * h;
      ASSERT_EQ(masks[i], want) << "window " << window << ", triangle " << i << describeMaskDifference(masks[i], want, kW);
    }
  }
  EXPECT_GT(partial, 40);  // edges must cross the windows, not only cover or miss them whole
}

TEST(PipelineFillRule, ArbitraryFloatVerticesSnapLikeTheReference) {
  // Clip positions that are arbitrary floats (not on the 1/256 grid). With w = 1 and a
  // 64 px target the window coordinate is float(x * 32 + 32) (the product is exact), which
  // the reference then snaps itself.
  Rng rng(99);
  std::vector<Vertex> verts;
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 200; ++i) {
    WindowTriangle t;
    for (int k = 0; k < 3; ++k) {
      const float cx = static_cast<float>(rng.uniform(-1.2, 1.2)), cy = static_cast<float>(rng.uniform(-1.2, 1.2));
      verts.push_back({{cx, cy, 0.5f, 1.0f}, {}});
      const float wx = cx * 32.0f + 32.0f, wy = cy * -32.0f + 32.0f;
      t.v[k] = {static_cast<double>(wx), static_cast<double>(wy)};
    }
    tris.push_back(t);
  }
  const Pipeline<IdShader> pipeline = sharedDevice().createPipeline<IdShader>(standardState());
  const Buffer buffer = Buffer::fromVector(verts);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const Frame f = runPass(sharedDevice(), TargetSpec{}, [&](CommandBuffer& cb) {
      cb.bindPipeline(pipeline);
      cb.bindVertexBuffer(0, buffer);
      cb.draw(3, 1, static_cast<std::uint32_t>(3 * i));
    });
    const auto want = referenceCoverage(tris[i], kW, kH);
    ASSERT_EQ(f.maskOfX(), want) << "triangle " << i << describeMaskDifference(f.maskOfX(), want, kW);
  }
}

}  // namespace
}  // namespace softgpu::ptest
