// Vertex preparation in SIMD lanes (src/pipeline/frontend/vertex_preparation.hpp) against
// prepareVertex, its one-vertex original: for random clip positions inside and outside every
// plane, on the planes, at tiny and negative w, not finite, beyond the batched setup's reach,
// and on subpixel ties, each vertex gets the same outcode or flag, and where that is 0 the
// same snapped window position, depth and 1/w, bit for bit, for any count (whole lane groups
// and the rest) and vertex stride.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pipeline/frontend/vertex_preparation.hpp"

namespace softgpu::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// A 1920x1080 viewport (y down) with depths [0, 1], as makeViewportTransform makes it.
ViewportTransform viewport(float width, float height) {
  ViewportTransform vp{};
  vp.scaleX = 0.5f * width;
  vp.offsetX = 0.5f * width;
  vp.scaleY = -0.5f * height;
  vp.offsetY = 0.5f * height;
  vp.depthScale = 1.0f;
  vp.depthOffset = 0.0f;
  vp.x1 = static_cast<std::int32_t>(width);
  vp.y1 = static_cast<std::int32_t>(height);
  return vp;
}

/// Clip positions of every kind the preparation tells apart.
std::vector<vec4> positions(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> inside(-1.0f, 1.0f), wide(-12.0f, 12.0f), w(0.05f, 40.0f);
  std::vector<vec4> out;
  // On the planes: x = +-w, y = +-w, z = 0, z = w.
  for (float pw : {1.0f, 0.5f, 3.0f}) {
    out.push_back({pw, 0.0f, 0.5f * pw, pw});
    out.push_back({-pw, 0.0f, 0.5f * pw, pw});
    out.push_back({0.0f, pw, 0.0f, pw});
    out.push_back({0.0f, -pw, pw, pw});
  }
  // Tiny, zero and negative w; not finite components.
  out.push_back({0.0f, 0.0f, 0.0f, 1e-30f});
  out.push_back({1e-22f, 0.0f, 1e-22f, 1e-21f});
  out.push_back({0.0f, 0.0f, 0.0f, 0.0f});
  out.push_back({0.1f, 0.2f, 0.3f, -1.0f});
  for (int c = 0; c < 4; ++c)
    for (float bad : {kNaN, kInf, -kInf}) {
      vec4 p{0.1f, -0.2f, 0.5f, 1.0f};
      (&p.x)[c] = bad;
      out.push_back(p);
    }
  out.push_back({1e30f, 1e30f, 0.5f, 1.0f});
  // The special cases come first, so that they fall in whole lane groups, not the rest.
  for (int i = 0; i < 400; ++i) {
    const float pw = w(rng);
    out.push_back({inside(rng) * pw, inside(rng) * pw, inside(rng) * pw, pw});  // in the view volume
    out.push_back({wide(rng) * pw, wide(rng) * pw, (inside(rng) * 1.5f) * pw, pw});  // past the planes
    out.push_back({inside(rng) * pw, inside(rng) * pw, -pw * 0.01f * (i % 3), pw});  // on and beyond near
  }
  return out;
}

void expectSame(const VertexPrep& lanes, const VertexPrep& one, std::size_t i, const vec4& p) {
  SCOPED_TRACE(::testing::Message() << "vertex " << i << " at (" << p.x << ", " << p.y << ", " << p.z << ", " << p.w
                                    << ")");
  ASSERT_EQ(lanes.code, one.code);
  if (one.code != 0) return;  // the window position means nothing then
  EXPECT_EQ(lanes.x, one.x);
  EXPECT_EQ(lanes.y, one.y);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.z), std::bit_cast<std::uint32_t>(one.z));
  EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.invW), std::bit_cast<std::uint32_t>(one.invW));
}

/// prepareVertices over `points` laid out `stride` floats apart, then each against prepareVertex.
void checkAll(const std::vector<vec4>& points, std::size_t stride, const ViewportTransform& vp, const ClipPlanes& planes) {
  std::vector<float> shaded(points.size() * stride, -7.0f);  // the floats after the position are not read
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 4; ++c) shaded[i * stride + c] = (&points[i].x)[c];
  std::vector<VertexPrep> out(points.size());
  prepareVertices(shaded.data(), stride, static_cast<std::uint32_t>(points.size()), vp, planes, out.data());
  for (std::size_t i = 0; i < points.size(); ++i) expectSame(out[i], prepareVertex(points[i], vp, planes), i, points[i]);
}

TEST(VertexPreparation, LanesGiveEachVertexWhatTheOneVertexPreparationGives) {
  const ViewportTransform vp = viewport(1920.0f, 1080.0f);
  for (ClipDepthRange range : {ClipDepthRange::ZeroToOne, ClipDepthRange::MinusOneToOne}) {
    const ClipPlanes planes = makeTriangleClipPlanes(range, 1920.0f, 1080.0f, 8192.0f);
    for (unsigned seed : {1u, 2u, 3u}) {
      const std::vector<vec4> points = positions(seed);
      for (std::size_t stride : {std::size_t{4}, std::size_t{7}}) checkAll(points, stride, vp, planes);
    }
  }
}

TEST(VertexPreparation, SubpixelTiesRoundToEvenInBoth) {
  // A viewport of scale 1 and offset 0: window x and y are the clip ones (w = 1), and
  // (k + 1/2) / 256 is exactly a tie between two subpixel positions.
  ViewportTransform unit{};
  unit.scaleX = unit.scaleY = unit.depthScale = 1.0f;
  const ClipPlanes planes = makeTriangleClipPlanes(ClipDepthRange::ZeroToOne, 2.0f, 2.0f, 8192.0f);
  std::vector<vec4> ties;
  for (int k = -40; k < 40; ++k) {
    const float half = (static_cast<float>(k) + 0.5f) / 256.0f;
    ties.push_back({half, 0.25f, 0.5f, 1.0f});
    ties.push_back({0.25f, half, 0.5f, 1.0f});
  }
  checkAll(ties, 4, unit, planes);
  EXPECT_EQ(prepareVertex({0.5f / 256.0f, 1.5f / 256.0f, 0.5f, 1.0f}, unit, planes).x, 0);
  EXPECT_EQ(prepareVertex({0.5f / 256.0f, 1.5f / 256.0f, 0.5f, 1.0f}, unit, planes).y, 2);
  EXPECT_EQ(prepareVertex({-2.5f / 256.0f, 0.0f, 0.5f, 1.0f}, unit, planes).x, -2);
}

TEST(VertexPreparation, EveryCountPreparesItsVerticesAndNoMore) {
  const ViewportTransform vp = viewport(640.0f, 480.0f);
  const ClipPlanes planes = makeTriangleClipPlanes(ClipDepthRange::ZeroToOne, 640.0f, 480.0f, 8192.0f);
  const std::vector<vec4> all = positions(9);
  for (std::size_t count = 0; count <= 3 * static_cast<std::size_t>(kLaneCount) + 1; ++count) {
    SCOPED_TRACE(::testing::Message() << count << " vertices");
    const std::vector<vec4> points(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(count));
    std::vector<float> shaded(count * 4 + 1);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < 4; ++c) shaded[i * 4 + c] = (&points[i].x)[c];
    std::vector<VertexPrep> out(count + 1, VertexPrep{0xdeadbeefu, 1, 2, 3.0f, 4.0f});
    prepareVertices(shaded.data(), 4, static_cast<std::uint32_t>(count), vp, planes, out.data());
    for (std::size_t i = 0; i < count; ++i) expectSame(out[i], prepareVertex(points[i], vp, planes), i, points[i]);
    EXPECT_EQ(out[count].code, 0xdeadbeefu) << "the entry after the last was written";
  }
}

TEST(VertexPreparation, FlagsAndWindowPositions) {
  const ViewportTransform vp = viewport(1920.0f, 1080.0f);
  const ClipPlanes planes = makeTriangleClipPlanes(ClipDepthRange::ZeroToOne, 1920.0f, 1080.0f, 8192.0f);
  // The centre of the view volume maps to the viewport's centre, in 1/256 pixel.
  const VertexPrep centre = prepareVertex({0.0f, 0.0f, 0.5f, 2.0f}, vp, planes);
  EXPECT_EQ(centre.code, 0u);
  EXPECT_EQ(centre.x, 960 * 256);
  EXPECT_EQ(centre.y, 540 * 256);
  EXPECT_EQ(centre.z, 0.25f);
  EXPECT_EQ(centre.invW, 0.5f);
  EXPECT_EQ(prepareVertex({0.0f, kNaN, 0.5f, 1.0f}, vp, planes).code, VertexPrep::kNotFinite);
  EXPECT_NE(prepareVertex({0.0f, 0.0f, -0.5f, 1.0f}, vp, planes).code & ~(VertexPrep::kNoWindow | VertexPrep::kNotFinite),
            0u) << "in front of near: an outcode bit";
  // A viewport 2^20 pixels wide puts in-band vertices beyond the batched setup's reach.
  const ViewportTransform huge = viewport(1048576.0f, 1080.0f);
  const ClipPlanes hugePlanes = makeTriangleClipPlanes(ClipDepthRange::ZeroToOne, 1048576.0f, 1080.0f, 8192.0f);
  const std::vector<vec4> far = {{0.9f, 0.0f, 0.5f, 1.0f}, {-0.5f, 0.0f, 0.5f, 1.0f}, {-0.9f, 0.0f, 0.5f, 1.0f}};
  EXPECT_EQ(prepareVertex(far[0], huge, hugePlanes).code, VertexPrep::kNoWindow);
  EXPECT_EQ(prepareVertex(far[1], huge, hugePlanes).code, VertexPrep::kNoWindow);
  EXPECT_EQ(prepareVertex(far[2], huge, hugePlanes).code, 0u) << "52,429 pixels: within the reach";
  std::vector<vec4> many;
  for (int i = 0; i < 5 * kLaneCount; ++i) many.push_back(far[static_cast<std::size_t>(i) % far.size()]);
  checkAll(many, 4, huge, hugePlanes);
}

}  // namespace
}  // namespace softgpu::detail
