// Wide lines (Vulkan "Wide Lines", non-strict lines), through the public API: a line of width W
// covers exactly the pixels whose centers the parallelogram covers, by the polygon rules
// (top-left), where the parallelogram has its ends along the minor axis, W long and centered
// on the snapped endpoints (x-major when |dx| >= |dy|); the reference is computed here on
// the 1/256 grid. Varyings follow the line's parameter t = ((p - p0) . d) / |d|^2 as for
// one-pixel lines, and lineWidth 1 keeps the one-pixel rule.
#include <gtest/gtest.h>

#include <cmath>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// The parallelogram of a line from a to b (window pixels on the 1/256 grid) of width w, in
/// 1/256 px: ends offset by round(w / 2 * 256) along the minor axis.
std::array<std::array<std::int64_t, 2>, 4> parallelogram(dvec2 a, dvec2 b, double width) {
  const std::int64_t ax = snapToSubpixel(a.x), ay = snapToSubpixel(a.y);
  const std::int64_t bx = snapToSubpixel(b.x), by = snapToSubpixel(b.y);
  const bool xMajor = std::llabs(bx - ax) >= std::llabs(by - ay);
  const std::int64_t half = std::llround(width * 128.0);
  const std::int64_t ox = xMajor ? 0 : half, oy = xMajor ? half : 0;
  return {{{ax - ox, ay - oy}, {bx - ox, by - oy}, {bx + ox, by + oy}, {ax + ox, ay + oy}}};
}

Frame drawLine(dvec2 a, dvec2 b, float width, float ta = 0.0f, float tb = 1.0f) {
  PipelineState s = standardState(Topology::LineList);
  s.lineWidth = width;
  const std::vector<Vertex> v{{windowToClip(a.x, a.y, kW, kH), {ta, 0, 0, 1}}, {windowToClip(b.x, b.y, kW, kH), {tb, 0, 0, 1}}};
  return drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, AttributeShaderT<Interpolation::NoPerspective>{}, v);
}

TEST(PipelineWideLine, CoverageIsTheParallelogramByThePolygonRules) {
  Rng rng(5);
  int lines = 0;
  for (int i = 0; i < 60; ++i) {
    const dvec2 a = randomGridPoint(rng, 8.0, kW - 8.0), b = randomGridPoint(rng, 8.0, kW - 8.0);
    if (a == b) continue;
    const double widths[] = {0.5, 1.5, 2.0, 3.25, 6.0};
    const double width = widths[i % 5];
    const Frame f = drawLine(a, b, float(width));
    std::vector<std::uint8_t> got(kW * kH);
    for (int p = 0; p < kW * kH; ++p) got[p] = f.color[p].w != 0.0f;
    const auto corners = parallelogram(a, b, width);
    const std::vector<std::uint8_t> want = referencePolygonCoverage(corners, kW, kH);
    EXPECT_EQ(got, want) << "line (" << a.x << "," << a.y << ")-(" << b.x << "," << b.y << ") width " << width << ": "
                         << describeMaskDifference(got, want, kW);
    ++lines;
  }
  EXPECT_GT(lines, 50);
}

TEST(PipelineWideLine, AxisAlignedLinesCoverWholeRectangles) {
  // Horizontal from x = 10 to 50 at y = 20, width 4: rows 18..21 (centers 18.5..21.5 in
  // [18, 22)) and columns 10..49.
  const Frame h = drawLine({10, 20}, {50, 20}, 4.0f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      EXPECT_EQ(h.at(x, y).w != 0.0f, x >= 10 && x < 50 && y >= 18 && y < 22) << x << "," << y;
  // A 45-degree line is x-major (|dx| = |dy|): vertical ends.
  const Frame d = drawLine({10, 10}, {40, 40}, 3.0f);
  const std::vector<std::uint8_t> want = referencePolygonCoverage(parallelogram({10, 10}, {40, 40}, 3.0), kW, kH);
  std::vector<std::uint8_t> got(kW * kH);
  for (int p = 0; p < kW * kH; ++p) got[p] = d.color[p].w != 0.0f;
  EXPECT_EQ(got, want) << describeMaskDifference(got, want, kW);
}

TEST(PipelineWideLine, VaryingsFollowTheLineParameter) {
  const dvec2 a{6.5, 9.25}, b{57.0, 30.75};
  const Frame f = drawLine(a, b, 5.0f, 0.0f, 1.0f);
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  int checked = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (f.at(x, y).w == 0.0f) continue;
      const double t = ((x + 0.5 - a.x) * dx + (y + 0.5 - a.y) * dy) / len2;
      EXPECT_NEAR(f.at(x, y).x, t, 1e-5) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 200);
}

TEST(PipelineWideLine, WidthOneKeepsTheOnePixelRule) {
  // Width 1 is the existing rule: one fragment per column of an x-major line.
  const Frame f = drawLine({4.25, 10.5}, {60.75, 30.25}, 1.0f);
  for (int x = 0; x < kW; ++x) {
    int inColumn = 0;
    for (int y = 0; y < kH; ++y) inColumn += f.at(x, y).w != 0.0f;
    EXPECT_EQ(inColumn, x >= 4 && x <= 60 ? 1 : 0) << "column " << x;
  }
}

TEST(PipelineWideLine, LineStripsAndOutOfViewLinesAreClipped) {
  // A wide strip leaving the target: nothing outside, the visible part as a parallelogram of
  // the part inside the view volume.
  PipelineState s = standardState(Topology::LineStrip);
  s.lineWidth = 7.0f;
  const std::vector<Vertex> v{{windowToClip(-40, 20, kW, kH), {1, 1, 1, 1}},
                              {windowToClip(30, 20, kW, kH), {1, 1, 1, 1}},
                              {windowToClip(30, 200, kW, kH), {1, 1, 1, 1}}};
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, AttributeShader{}, v);
  // The horizontal part spans y in [16.5, 23.5]: rows 16..22 (the center 16.5 lies on its top
  // edge, which covers; 23.5 on the bottom edge, which does not), x from 0 to 29; the vertical
  // part x in [26.5, 33.5]: columns 26..32 (left edge covers), from y = 20 down.
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool horizontal = y >= 16 && y <= 22 && x < 30;
      const bool vertical = x >= 26 && x <= 32 && y >= 20;
      EXPECT_EQ(f.at(x, y).w != 0.0f, horizontal || vertical) << x << "," << y;
    }
}

}  // namespace
}  // namespace softgpu::ptest
