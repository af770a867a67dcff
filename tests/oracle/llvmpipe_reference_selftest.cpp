// Tests of the llvmpipe oracle itself, before anything is compared against it: hand-made
// scenes with known answers (full coverage, a pixel-aligned rectangle, edges through pixel
// centers, depth order, the clip depth range), and the generated scenes checked against an
// exact integer model of the rasterization rules softgpu specifies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "oracle/llvmpipe_reference.hpp"
#include "oracle/random_triangles.hpp"

namespace softgpu::oracle {
namespace {

// One context for the whole file: creating an llvmpipe context costs tens of milliseconds.
LlvmpipeReference& oracle() {
  static LlvmpipeReference instance;
  return instance;
}

IdRenderOptions idsWithoutDepth(int margin = 0, bool mirror = true) {
  IdRenderOptions o;
  o.depthTest = false;
  o.margin = margin;
  o.mirrorForTopLeftRule = mirror;
  return o;
}

CoverageRenderOptions coverage(int margin = 0, bool mirror = true) {
  CoverageRenderOptions o;
  o.margin = margin;
  o.mirrorForTopLeftRule = mirror;
  return o;
}

// A scene of window-pixel triangles (y down) at one depth, as the tests below write them.
TriangleScene windowTriangles(const std::vector<std::array<double, 6>>& triangles, int width, int height,
                              double depth = 0.5) {
  TriangleScene scene;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      scene.indices.push_back(static_cast<std::uint32_t>(scene.clipPositions.size()));
      scene.clipPositions.push_back(windowToClip(t[2 * k], t[2 * k + 1], depth, width, height));
    }
  }
  return scene;
}

// The exact model: what softgpu specifies, in integers. Vertices at 1/256 px (the scenes
// here are on that grid already, so no rounding happens), edge functions evaluated exactly
// at pixel centers, the top-left rule for centers on an edge (y down: an edge owns them when
// the interior lies below a horizontal edge or right of any other edge), and with the depth
// test a strict "less" on each triangle's (flat) window depth.
struct ExactImage {
  std::vector<std::uint32_t> ids;
  std::vector<int> counts;
};

ExactImage rasterizeExactly(const TriangleScene& scene, int width, int height, bool depthTest) {
  struct P {
    std::int64_t x, y;
  };
  auto toSubpixels = [&](const std::array<float, 4>& c) {
    const double x = (static_cast<double>(c[0]) / c[3] + 1.0) * width / 2 * 256;
    const double y = (1.0 - static_cast<double>(c[1]) / c[3]) * height / 2 * 256;
    if (x != std::round(x) || y != std::round(y)) ADD_FAILURE() << "a vertex is off the 1/256 px grid";
    return P{static_cast<std::int64_t>(x), static_cast<std::int64_t>(y)};
  };
  ExactImage image{std::vector<std::uint32_t>(static_cast<std::size_t>(width) * height, 0),
                   std::vector<int>(static_cast<std::size_t>(width) * height, 0)};
  std::vector<float> depth(image.ids.size(), 1.0f);
  for (std::size_t t = 0; t < scene.triangleCount(); ++t) {
    const auto& c0 = scene.clipPositions[scene.indices[3 * t]];
    P v[3] = {toSubpixels(c0), toSubpixels(scene.clipPositions[scene.indices[3 * t + 1]]),
              toSubpixels(scene.clipPositions[scene.indices[3 * t + 2]])};
    const float z = c0[2] / c0[3];
    std::int64_t area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    if (area == 0) continue;  // zero-area triangles make no fragments
    if (area < 0) std::swap(v[1], v[2]);
    const std::int64_t x0 = std::max<std::int64_t>(0, std::min({v[0].x, v[1].x, v[2].x}) / 256 - 1);
    const std::int64_t x1 = std::min<std::int64_t>(width - 1, std::max({v[0].x, v[1].x, v[2].x}) / 256 + 1);
    const std::int64_t y0 = std::max<std::int64_t>(0, std::min({v[0].y, v[1].y, v[2].y}) / 256 - 1);
    const std::int64_t y1 = std::min<std::int64_t>(height - 1, std::max({v[0].y, v[1].y, v[2].y}) / 256 + 1);
    for (std::int64_t py = y0; py <= y1; ++py) {
      for (std::int64_t px = x0; px <= x1; ++px) {
        const P center{px * 256 + 128, py * 256 + 128};
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e) {
          const P a = v[e], b = v[(e + 1) % 3];
          const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
          const std::int64_t f = dx * (center.y - a.y) - dy * (center.x - a.x);  // > 0 inside
          const bool topOrLeft = dy < 0 || (dy == 0 && dx > 0);
          inside = f > 0 || (f == 0 && topOrLeft);
        }
        if (!inside) continue;
        const std::size_t i = static_cast<std::size_t>(py) * width + static_cast<std::size_t>(px);
        ++image.counts[i];
        if (depthTest && !(z < depth[i])) continue;
        depth[i] = z;
        image.ids[i] = static_cast<std::uint32_t>(t + 1);
      }
    }
  }
  return image;
}

// Number of differing pixels, with the first few listed in the failure message.
template <class A, class B>
std::size_t countDifferences(const std::vector<A>& got, const std::vector<B>& want, int width,
                             std::string* firstFew) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (static_cast<long long>(got[i]) == static_cast<long long>(want[i])) continue;
    if (++differing <= 8 && firstFew)
      *firstFew += " (" + std::to_string(i % width) + "," + std::to_string(i / width) + "): got " +
                   std::to_string(got[i]) + " want " + std::to_string(want[i]) + ";";
  }
  return differing;
}

TEST(LlvmpipeReference, RunsOnLlvmpipe) {
  const std::string renderer = oracle().renderer();
  RecordProperty("renderer", renderer);
  // The findings this oracle relies on (fill rule, 1/256 px snap) were measured on llvmpipe;
  // OSMesa can be switched to softpipe with GALLIUM_DRIVER, which is not what we calibrated.
  EXPECT_NE(renderer.find("llvmpipe"), std::string::npos) << renderer;
}

TEST(LlvmpipeReference, FullScreenPairCoversEveryPixelExactlyOnce) {
  const std::vector<std::array<float, 4>> corners = {
      {-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}, {1, 1, 0.5f, 1}, {-1, 1, 0.5f, 1}};
  const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
  for (const auto& [w, h] : {std::pair{64, 64}, std::pair{37, 23}}) {
    for (bool mirror : {true, false}) {
      const auto counts = oracle().renderTriangleCoverageCounts(corners, indices, w, h, coverage(0, mirror));
      EXPECT_TRUE(std::all_of(counts.begin(), counts.end(), [](int c) { return c == 1; }))
          << w << "x" << h << " mirror " << mirror;
      const auto ids = oracle().renderTriangleIds(corners, indices, w, h, idsWithoutDepth(0, mirror));
      EXPECT_TRUE(std::all_of(ids.begin(), ids.end(), [](std::uint32_t id) { return id == 1 || id == 2; }));
    }
  }
}

TEST(LlvmpipeReference, AxisAlignedRectangleCoversExactlyItsPixels) {
  const int w = 64, h = 32;  // (8, 8) to (24, 16): rows 8..15 from the TOP, columns 8..23
  const TriangleScene rect = windowTriangles({{8, 8, 24, 8, 24, 16}, {8, 8, 24, 16, 8, 16}}, w, h);
  for (bool mirror : {true, false}) {
    for (int margin : {0, 16}) {
      const auto counts =
          oracle().renderTriangleCoverageCounts(rect.clipPositions, rect.indices, w, h, coverage(margin, mirror));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          ASSERT_EQ(counts[y * w + x], (x >= 8 && x < 24 && y >= 8 && y < 16) ? 1 : 0)
              << "pixel (" << x << "," << y << ") mirror " << mirror << " margin " << margin;
    }
  }
}

// Triangles whose edges run exactly through a row or column of pixel centers (x = 10.5 or
// y = 10.5 / 20.5): which of them own those centers is the fill rule.
TEST(LlvmpipeReference, EdgesThroughPixelCentersFollowTheTopLeftRuleWhenMirrored) {
  const int w = 64, h = 64;
  struct Case {
    const char* edge;
    std::array<double, 6> triangle;
    bool vertical;  // the on-edge centers are in column 10 (else row 10 or 20)
    int line;       // that row or column
    bool ownedTopLeft, ownedByLlvmpipeNatively;
  };
  const Case cases[] = {
      // A top edge (interior below) at y = 10.5: the top-left rule owns it, GL's does not.
      {"top", {4, 10.5, 40, 10.5, 22, 40}, false, 10, true, false},
      // A bottom edge (interior above) at y = 20.5: the reverse.
      {"bottom", {22, 2, 4, 20.5, 40, 20.5}, false, 20, false, true},
      // Left and right edges at x = 10.5: both rules own left edges and not right ones.
      {"left", {10.5, 4, 10.5, 40, 40, 22}, true, 10, true, true},
      {"right", {10.5, 4, 10.5, 40, -20, 22}, true, 10, false, false},
  };
  for (const Case& c : cases) {
    const TriangleScene s = windowTriangles({c.triangle}, w, h);
    for (bool mirror : {true, false}) {
      const auto counts =
          oracle().renderTriangleCoverageCounts(s.clipPositions, s.indices, w, h, coverage(16, mirror));
      const bool expected = mirror ? c.ownedTopLeft : c.ownedByLlvmpipeNatively;
      // The centers strictly between the edge's end points: x 4.5..39.5 or y 4.5..39.5.
      int covered = 0, total = 0;
      for (int k = 5; k < 39; ++k) {
        const int x = c.vertical ? c.line : k, y = c.vertical ? k : c.line;
        covered += counts[y * w + x];
        ++total;
      }
      EXPECT_EQ(covered, expected ? total : 0) << c.edge << " edge, mirror " << mirror;
    }
  }
}

TEST(LlvmpipeReference, MarginKeepsTheIdsOfTrianglesInsideTheViewport) {
  const int w = 128, h = 128;
  // Random triangles, keeping only those entirely inside the viewport.
  const TriangleScene all = randomTriangles(w, h, 300, 7);
  TriangleScene inside;
  for (std::size_t t = 0; t < all.triangleCount(); ++t) {
    bool keep = true;
    for (int k = 0; k < 3; ++k) {
      const auto& p = all.clipPositions[all.indices[3 * t + k]];
      keep = keep && std::abs(p[0]) <= 1 && std::abs(p[1]) <= 1;
    }
    for (int k = 0; keep && k < 3; ++k) {
      inside.indices.push_back(static_cast<std::uint32_t>(inside.clipPositions.size()));
      inside.clipPositions.push_back(all.clipPositions[all.indices[3 * t + k]]);
    }
  }
  ASSERT_GT(inside.triangleCount(), 50u);
  const auto reference = oracle().renderTriangleIds(inside.clipPositions, inside.indices, w, h, idsWithoutDepth(0));
  // 64: the canvas is 256, every scale exact; 37: a canvas of 202, scales rounded.
  for (int margin : {64, 37}) {
    const auto ids = oracle().renderTriangleIds(inside.clipPositions, inside.indices, w, h, idsWithoutDepth(margin));
    std::string where;
    EXPECT_EQ(countDifferences(ids, reference, w, &where), 0u) << "margin " << margin << where;
  }
}

TEST(LlvmpipeReference, MarginGivesExactIdsForATriangleCrossingTheBorder) {
  const int w = 64, h = 64;
  // Reaches 40 px beyond the left and 30 px beyond the top border; its edges cross the
  // borders at slopes that put the clipped vertices off the snap grid.
  const TriangleScene s = windowTriangles({{-40.25, 20.5, 100.125, -30, 61, 90.75}}, w, h);
  EXPECT_GT(LlvmpipeReference::trianglesClippedByCanvas(s.clipPositions, s.indices, w, h, 0), 0u);
  ASSERT_EQ(LlvmpipeReference::trianglesClippedByCanvas(s.clipPositions, s.indices, w, h, 64), 0u);
  const auto ids = oracle().renderTriangleIds(s.clipPositions, s.indices, w, h, idsWithoutDepth(64));
  std::string where;
  EXPECT_EQ(countDifferences(ids, rasterizeExactly(s, w, h, false).ids, w, &where), 0u) << where;
}

TEST(LlvmpipeReference, DepthTestKeepsTheNearerTriangle) {
  const int w = 32, h = 32;
  const std::array<double, 6> first = {2, 2, 28, 2, 2, 28}, second = {6, 6, 30, 6, 6, 30};
  const int overlapX = 10, overlapY = 10;  // inside both triangles
  for (bool nearFirst : {true, false}) {
    TriangleScene s = windowTriangles({first}, w, h, nearFirst ? 0.25 : 0.75);
    const TriangleScene later = windowTriangles({second}, w, h, nearFirst ? 0.75 : 0.25);
    for (int k = 0; k < 3; ++k) {
      s.indices.push_back(static_cast<std::uint32_t>(s.clipPositions.size()));
      s.clipPositions.push_back(later.clipPositions[k]);
    }
    IdRenderOptions depthOn;
    depthOn.depthTest = true;
    const auto tested = oracle().renderTriangleIds(s.clipPositions, s.indices, w, h, depthOn);
    EXPECT_EQ(tested[overlapY * w + overlapX], nearFirst ? 1u : 2u) << "near first: " << nearFirst;
    const auto untested = oracle().renderTriangleIds(s.clipPositions, s.indices, w, h, idsWithoutDepth());
    EXPECT_EQ(untested[overlapY * w + overlapX], 2u) << "without the depth test the later triangle wins";
  }
}

TEST(LlvmpipeReference, ClipDepthRangeDecidesWhatNearClippingRemoves) {
  const int w = 16, h = 16;
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  auto triangleAt = [](float z) {
    return std::vector<std::array<float, 4>>{{-1, -1, z, 1}, {3, -1, z, 1}, {-1, 3, z, 1}};
  };
  auto coveredPixels = [&](float z, ClipDepthRange range) {
    IdRenderOptions o;
    o.clipDepth = range;
    const auto ids = oracle().renderTriangleIds(triangleAt(z), indices, w, h, o);
    return std::count(ids.begin(), ids.end(), 1u);
  };
  // z = -w/4 lies outside softgpu's 0 <= z <= w but inside GL's -w <= z <= w.
  EXPECT_EQ(coveredPixels(-0.25f, ClipDepthRange::ZeroToOne), 0);
  EXPECT_EQ(coveredPixels(-0.25f, ClipDepthRange::MinusOneToOne), w * h);
  // z = 0 is on the near plane of [0, w]: the clip volume includes its boundary.
  EXPECT_EQ(coveredPixels(0.0f, ClipDepthRange::ZeroToOne), w * h);
}

TEST(LlvmpipeReference, RejectsBadArguments) {
  const std::vector<std::array<float, 4>> p = {{0, 0, 0.5f, 1}, {1, 0, 0.5f, 1}, {0, 1, 0.5f, 1}};
  EXPECT_THROW(oracle().renderTriangleIds(p, {0, 1, 3}, 8, 8), std::invalid_argument);
  EXPECT_THROW(oracle().renderTriangleIds(p, {0, 1}, 8, 8), std::invalid_argument);
  EXPECT_THROW(oracle().renderTriangleIds(p, {0, 1, 2}, 0, 8), std::invalid_argument);
  EXPECT_THROW(oracle().renderTriangleIds(p, {0, 1, 2}, 8, 8, idsWithoutDepth(-1)), std::invalid_argument);
  EXPECT_THROW(oracle().renderTriangleIds(p, {0, 1, 2}, 8, 8, idsWithoutDepth(20000)), std::invalid_argument);
  EXPECT_TRUE(oracle().renderTriangleIds({}, {}, 4, 4) == std::vector<std::uint32_t>(16, 0u));
}

// The generated scenes, rendered with a margin that holds them, against the exact model: this
// checks the oracle (fill rule, snap, crop, ids beyond 8 bits) and the generators' exactness.
class GeneratedScenesMatchTheExactModel : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(GeneratedScenesMatchTheExactModel, WithoutAndWithDepthTest) {
  const auto [w, h] = GetParam();
  const int margin = 128;  // > max(W, H) / 4: every generated vertex lies inside the canvas
  for (const NamedScene& g : sceneCatalog(w, h, 2024)) {
    SCOPED_TRACE(g.name);
    const TriangleScene& s = g.scene;
    ASSERT_EQ(LlvmpipeReference::trianglesClippedByCanvas(s.clipPositions, s.indices, w, h, margin), 0u);
    const ExactImage exact = rasterizeExactly(s, w, h, false);
    std::string where;
    const auto ids = oracle().renderTriangleIds(s.clipPositions, s.indices, w, h, idsWithoutDepth(margin));
    EXPECT_EQ(countDifferences(ids, exact.ids, w, &where), 0u) << "ids:" << where;
    where.clear();
    const auto counts = oracle().renderTriangleCoverageCounts(s.clipPositions, s.indices, w, h, coverage(margin));
    EXPECT_EQ(countDifferences(counts, exact.counts, w, &where), 0u) << "counts:" << where;

    const TriangleScene layered = withFlatRandomDepths(s, 99);
    IdRenderOptions depthOn;
    depthOn.margin = margin;
    const auto tested = oracle().renderTriangleIds(layered.clipPositions, layered.indices, w, h, depthOn);
    where.clear();
    EXPECT_EQ(countDifferences(tested, rasterizeExactly(layered, w, h, true).ids, w, &where), 0u)
        << "depth-tested ids:" << where;
  }
}

// 256x256 maps into a 512x512 canvas with exact scales; 512x256 into 768x512, whose x scale
// 2/3 rounds: grid vertices must still land on the same snap points.
INSTANTIATE_TEST_SUITE_P(Sizes, GeneratedScenesMatchTheExactModel,
                         ::testing::Values(std::pair{256, 256}, std::pair{512, 256}),
                         [](const auto& info) {
                           return std::to_string(info.param.first) + "x" + std::to_string(info.param.second);
                         });

TEST(RandomTriangles, JitteredGridCoversItsInteriorExactlyOnce) {
  const int w = 256, h = 256;
  const PixelRect rect{10.5, 20, 230.25, 250};
  const TriangleScene s = jitteredGridMesh(w, h, rect, 20, 18, 5);
  const auto counts = oracle().renderTriangleCoverageCounts(s.clipPositions, s.indices, w, h, coverage(128));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      const bool interior = cx > rect.x0 && cx < rect.x1 && cy > rect.y0 && cy < rect.y1;
      const bool exterior = cx < rect.x0 || cx > rect.x1 || cy < rect.y0 || cy > rect.y1;
      if (interior || exterior) {
        ASSERT_EQ(counts[y * w + x], interior ? 1 : 0) << "pixel (" << x << "," << y << ")";
      }
    }
  }
}

TEST(RandomTriangles, SameSeedSameSceneOtherSeedOtherScene) {
  auto same = [](const TriangleScene& a, const TriangleScene& b) {
    return a.clipPositions == b.clipPositions && a.indices == b.indices;
  };
  const auto a = sceneCatalog(256, 256, 11), b = sceneCatalog(256, 256, 11), c = sceneCatalog(256, 256, 12);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same(a[i].scene, b[i].scene)) << a[i].name;
    EXPECT_FALSE(same(a[i].scene, c[i].scene)) << a[i].name;
  }
}

}  // namespace
}  // namespace softgpu::oracle
