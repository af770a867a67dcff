// Face culling and facing, through the public API: every combination of cull mode (none,
// front, back), front face (counter-clockwise, clockwise) and on-screen winding, the
// frontFacing flag the fragment shader sees, facing kept through near-plane clipping, and
// lines and points (always front-facing, never culled: culling applies to polygons only,
// Vulkan 28.7.1). The expected winding is computed independently from the NDC positions
// (+y up, so a positive NDC area is counter-clockwise as seen on screen).
#include <gtest/gtest.h>

#include <cmath>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Twice the signed area in NDC (+y up): positive means counter-clockwise on screen.
double ndcArea(const std::vector<vec4>& clip, std::size_t first = 0) {
  const auto ndc = [&](std::size_t i) { return dvec2{clip[i].x / double(clip[i].w), clip[i].y / double(clip[i].w)}; };
  const dvec2 a = ndc(first), b = ndc(first + 1), c = ndc(first + 2);
  return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

std::vector<Vertex> asVertices(const std::vector<vec4>& clip) {
  std::vector<Vertex> v;
  for (const vec4& c : clip) v.push_back({c, {}});
  return v;
}

const char* name(CullMode m) { return m == CullMode::None ? "none" : m == CullMode::Front ? "front" : "back"; }
const char* name(FrontFace f) { return f == FrontFace::CounterClockwise ? "ccw" : "cw"; }

struct Outcome {
  int fragments = 0;
  int frontFacingFragments = 0;
  PipelineStatistics stats;
};

Outcome draw(const std::vector<vec4>& clip, CullMode cull, FrontFace front, Topology topology = Topology::TriangleList) {
  PipelineState s = standardState(topology);
  s.cullMode = cull;
  s.frontFace = front;
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, asVertices(clip));
  Outcome o;
  for (const vec4& c : f.color) {
    if (c.x == 0.0f) continue;
    ++o.fragments;
    o.frontFacingFragments += c.w == 1.0f;
  }
  o.stats = f.total();
  return o;
}

// On screen (y down) (10, 10) -> (10, 50) -> (50, 10) runs counter-clockwise.
const std::vector<vec4> kCcw = {windowToClip(10, 10, kW, kH), windowToClip(10, 50, kW, kH), windowToClip(50, 10, kW, kH)};
const std::vector<vec4> kCw = {windowToClip(10, 10, kW, kH), windowToClip(50, 10, kW, kH), windowToClip(10, 50, kW, kH)};

TEST(PipelineCulling, WindingOfTheFixturesIsAsNamed) {
  EXPECT_GT(ndcArea(kCcw), 0.0);
  EXPECT_LT(ndcArea(kCw), 0.0);
}

TEST(PipelineCulling, EveryCullModeFrontFaceAndWinding) {
  const int area = draw(kCcw, CullMode::None, FrontFace::CounterClockwise).fragments;
  ASSERT_GT(area, 500);
  for (CullMode cull : {CullMode::None, CullMode::Front, CullMode::Back})
    for (FrontFace front : {FrontFace::CounterClockwise, FrontFace::Clockwise})
      for (bool ccw : {true, false}) {
        const bool isFront = ccw == (front == FrontFace::CounterClockwise);
        const bool culled = (cull == CullMode::Front && isFront) || (cull == CullMode::Back && !isFront);
        const Outcome o = draw(ccw ? kCcw : kCw, cull, front);
        const std::string label =
            std::string("cull ") + name(cull) + ", front " + name(front) + ", triangle " + (ccw ? "ccw" : "cw");
        EXPECT_EQ(o.fragments, culled ? 0 : area) << label;
        EXPECT_EQ(o.frontFacingFragments, culled || !isFront ? 0 : area) << label;
        EXPECT_EQ(o.stats.primitivesCulled, culled ? 1u : 0u) << label;
        EXPECT_EQ(o.stats.primitivesRasterized, culled ? 0u : 1u) << label;
        EXPECT_EQ(o.stats.fragmentsShaded, culled ? 0u : static_cast<std::uint64_t>(area)) << label;
      }
}

TEST(PipelineCulling, RandomTrianglesFaceBySignedArea) {
  Rng rng(31);
  int culledCount = 0;
  for (int k = 0; k < 120; ++k) {
    std::vector<vec4> tri;
    for (int i = 0; i < 3; ++i) {
      const dvec2 p = randomGridPoint(rng, -8, kW + 8);
      // Mixed w (all positive): facing is decided after the divide.
      const double w = std::ldexp(1.0, static_cast<int>(rng.range(-2, 2)));
      tri.push_back(windowToClip(p.x, p.y, kW, kH, 0.5, w));
    }
    const double a = ndcArea(tri);
    if (a == 0.0) continue;
    const FrontFace front = k % 2 ? FrontFace::Clockwise : FrontFace::CounterClockwise;
    const bool isFront = (a > 0) == (front == FrontFace::CounterClockwise);
    const Outcome all = draw(tri, CullMode::None, front);
    const Outcome back = draw(tri, CullMode::Back, front);
    const Outcome frontCulled = draw(tri, CullMode::Front, front);
    EXPECT_EQ(all.frontFacingFragments, isFront ? all.fragments : 0) << "triangle " << k;
    EXPECT_EQ(back.fragments, isFront ? all.fragments : 0) << "triangle " << k;
    EXPECT_EQ(frontCulled.fragments, isFront ? 0 : all.fragments) << "triangle " << k;
    culledCount += back.stats.primitivesCulled != 0;
  }
  EXPECT_GT(culledCount, 20);
  EXPECT_LT(culledCount, 100);
}

TEST(PipelineCulling, ClippedTrianglesKeepTheirFacing) {
  // Crossing near (z = -1 at the first vertex): the visible quadrilateral is drawn as two
  // triangles, which must both have the original triangle's facing.
  for (bool ccw : {true, false}) {
    std::vector<vec4> tri = {windowToClip(8, 8, kW, kH, -1), windowToClip(8, 56, kW, kH, 1),
                             windowToClip(56, 8, kW, kH, 1)};
    if (!ccw) std::swap(tri[1], tri[2]);
    ASSERT_EQ(ndcArea(tri) > 0, ccw);
    const Outcome none = draw(tri, CullMode::None, FrontFace::CounterClockwise);
    const Outcome back = draw(tri, CullMode::Back, FrontFace::CounterClockwise);
    EXPECT_EQ(none.stats.primitivesClipped, 1u);
    EXPECT_GT(none.fragments, 300);
    EXPECT_EQ(none.frontFacingFragments, ccw ? none.fragments : 0);
    EXPECT_EQ(back.fragments, ccw ? none.fragments : 0);
  }
}

TEST(PipelineCulling, LinesAndPointsAreFrontFacingAndNeverCulled) {
  const std::vector<vec4> line = {windowToClip(5.5, 20.5, kW, kH), windowToClip(50.5, 20.5, kW, kH)};
  const std::vector<vec4> points = {windowToClip(10.5, 10.5, kW, kH), windowToClip(30.5, 40.5, kW, kH)};
  for (CullMode cull : {CullMode::None, CullMode::Front, CullMode::Back})
    for (FrontFace front : {FrontFace::CounterClockwise, FrontFace::Clockwise}) {
      const Outcome l = draw(line, cull, front, Topology::LineList);
      EXPECT_EQ(l.fragments, 45) << "line, cull " << name(cull) << ", front " << name(front);
      EXPECT_EQ(l.frontFacingFragments, 45);
      const Outcome p = draw(points, cull, front, Topology::PointList);
      EXPECT_EQ(p.fragments, 2) << "points, cull " << name(cull) << ", front " << name(front);
      EXPECT_EQ(p.frontFacingFragments, 2);
      EXPECT_EQ(p.stats.primitivesCulled, 0u);
    }
}

}  // namespace
}  // namespace softgpu::ptest
