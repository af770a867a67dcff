// End-to-end tests of `softgpu render --polygon-mode`, `--line-width` and `--point-size` on
// the clip-space triangle of tests/data/cli/clip_triangle.obj (id shading, 64x64): the
// wireframe covers only pixels near the triangle's edges and leaves its inside empty, wider
// lines cover more of the same band, and points draw a square of point-size pixels at each
// corner, closed form.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

constexpr int kSize = 64;
// The corners of clip_triangle.obj (NDC x, y).
constexpr std::array<std::array<double, 2>, 3> kCorners{{{-0.7, -0.55}, {0.61, -0.63}, {-0.23, 0.81}}};

std::array<double, 2> toWindow(const std::array<double, 2>& ndc) {
  return {(ndc[0] + 1.0) * 0.5 * kSize, (1.0 - ndc[1]) * 0.5 * kSize};
}

/// Distance in pixels from the pixel center to the nearest edge segment of the triangle.
double distanceToOutline(int x, int y) {
  const double px = x + 0.5, py = y + 0.5;
  double nearest = INFINITY;
  for (int i = 0; i < 3; ++i) {
    const auto a = toWindow(kCorners[i]), b = toWindow(kCorners[(i + 1) % 3]);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double t = std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    nearest = std::min(nearest, std::hypot(px - (a[0] + t * dx), py - (a[1] + t * dy)));
  }
  return nearest;
}

class PrimitivesCli : public CliTest {
 protected:
  RgbImage render(const std::vector<std::string>& options, const std::string& out) {
    std::vector<std::string> args{"render", dataFile("clip_triangle.obj").string(), "--clip-space", "--shading", "id",
                                  "--size", "64x64", "-o", out};
    args.insert(args.end(), options.begin(), options.end());
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readPng(dir / out);
  }
};

TEST_F(PrimitivesCli, WireframeCoversOnlyTheOutline) {
  const RgbImage fill = render({"--polygon-mode", "fill"}, "fill.png");
  const RgbImage thin = render({"--polygon-mode", "line"}, "thin.png");
  const RgbImage wide = render({"--polygon-mode", "line", "--line-width", "4"}, "wide.png");
  ASSERT_FALSE(thin.empty());
  ASSERT_FALSE(wide.empty());
  std::size_t thinCount = 0, wideCount = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double d = distanceToOutline(x, y);
      const bool inThin = thin.at(x, y)[2] != 0, inWide = wide.at(x, y)[2] != 0;
      // One-pixel lines stay within a pixel diagonal of the edge, 4-pixel ones within 2 px
      // along the minor axis (at most 2 * sqrt(2) away) plus the half-pixel of the center.
      if (inThin) EXPECT_LT(d, 1.0) << x << "," << y;
      if (inWide) EXPECT_LT(d, 2.0 * std::sqrt(2.0) + 0.01) << x << "," << y;
      // Inside the triangle and within 1 px of an edge: at most sqrt(2) px from the edge along
      // the minor axis, so inside the 4 px line.
      if (d < 1.0 && fill.at(x, y)[2] != 0) EXPECT_TRUE(inWide) << x << "," << y;
      thinCount += inThin;
      wideCount += inWide;
    }
  // The outline is about 130 px long.
  EXPECT_GT(thinCount, 100u);
  EXPECT_LT(thinCount, 170u);
  EXPECT_GT(wideCount, 3 * thinCount);
  const auto centroid = toWindow({(-0.7 + 0.61 - 0.23) / 3.0, (-0.55 - 0.63 + 0.81) / 3.0});
  EXPECT_EQ(thin.at(int(centroid[0]), int(centroid[1]))[2], 0) << "the wireframe leaves the inside empty";
  EXPECT_NE(fill.at(int(centroid[0]), int(centroid[1]))[2], 0);
}

TEST_F(PrimitivesCli, PointModeDrawsASquareAtEachCorner) {
  const RgbImage image = render({"--polygon-mode", "point", "--point-size", "5"}, "points.png");
  ASSERT_FALSE(image.empty());
  // A point of size 5 covers the pixels whose centers lie in [c - 2.5, c + 2.5): 5 x 5 of them.
  std::size_t expected = 0, covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      bool inSquare = false;
      for (const auto& corner : kCorners) {
        const auto c = toWindow(corner);
        inSquare = inSquare || (x + 0.5 >= c[0] - 2.5 && x + 0.5 < c[0] + 2.5 && y + 0.5 >= c[1] - 2.5 &&
                                y + 0.5 < c[1] + 2.5);
      }
      const bool got = image.at(x, y)[2] != 0;
      EXPECT_EQ(got, inSquare) << x << "," << y;
      expected += inSquare;
      covered += got;
    }
  EXPECT_EQ(expected, 75u);
  EXPECT_EQ(covered, 75u);
}

}  // namespace
}  // namespace softgpu::clitest
