// Polygon modes (Vulkan "Polygon Mode"), through the public API: PolygonMode::Line draws each
// triangle's edges v0-v1, v1-v2, v2-v0 exactly as a LineList of those edges would (same
// pixels, same interpolated varyings, edges shared by two triangles drawn twice);
// PolygonMode::Point draws its vertices as a PointList of them would, with pointSize; culling
// by facing applies before either, fragments carry the triangle's facing and flat varyings
// its provoking vertex's values; a clipped triangle's outline includes the clip edge; and
// 1 and N threads agree.
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Random triangles inside the target, with random per-vertex payloads and w in {1, 2, 4}
/// (exact, see windowToClip), so perspective-correct varyings differ along the edges.
std::vector<Vertex> randomTriangles(std::uint32_t seed, int count) {
  Rng rng(seed);
  std::vector<Vertex> v;
  for (int i = 0; i < 3 * count; ++i) {
    const dvec2 p = randomGridPoint(rng, 1.0, kW - 1.0);
    const double w = double(1 << rng.range(0, 2));
    v.push_back({windowToClip(p.x, p.y, kW, kH, rng.uniform(0.1, 0.9), w),
                 {float(rng.unit()), float(rng.unit()), float(rng.unit()), 1.0f}});
  }
  return v;
}

/// The edges v0-v1, v1-v2, v2-v0 of each triangle, as a line list.
std::vector<Vertex> edgesOf(const std::vector<Vertex>& triangles) {
  std::vector<Vertex> lines;
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      lines.push_back(triangles[t + e]);
      lines.push_back(triangles[t + (e + 1) % 3]);
    }
  return lines;
}

PipelineState modeState(PolygonMode mode, Topology topology = Topology::TriangleList) {
  PipelineState s = standardState(topology);
  s.polygonMode = mode;
  return s;
}

void expectSameImage(const Frame& got, const Frame& want, const std::string& label) {
  int differing = 0;
  for (std::size_t i = 0; i < got.color.size(); ++i)
    if (!(got.color[i] == want.color[i])) {
      if (++differing <= 4)
        ADD_FAILURE() << label << ": pixel (" << i % got.width << "," << i / got.width << ") got " << got.color[i].x
                      << "," << got.color[i].y << "," << got.color[i].z << " want " << want.color[i].x << ","
                      << want.color[i].y << "," << want.color[i].z;
    }
  EXPECT_EQ(differing, 0) << label;
}

TEST(PipelinePolygonMode, LineModeEqualsTheEdgesAsALineList) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const std::vector<Vertex> tris = randomTriangles(seed, 12);
    const Frame wire = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), modeState(PolygonMode::Line),
                                    AttributeShader{}, tris);
    const Frame lines = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList),
                                     AttributeShader{}, edgesOf(tris));
    expectSameImage(wire, lines, "seed " + std::to_string(seed));
    EXPECT_GT(wire.countNot(vec4{0, 0, 0, 0}), 100) << "the edges are drawn";
    EXPECT_EQ(wire.total().primitivesIn, 12u);
    EXPECT_EQ(wire.total().primitivesRasterized, lines.total().primitivesRasterized);
  }
}

TEST(PipelinePolygonMode, LineModeOfAStripDrawsSharedEdgesTwice) {
  // A strip's triangles share edges; the wireframe is the line list of each triangle's edges
  // in the strip's vertex order (odd triangles swap their first two successors).
  const std::vector<Vertex> verts = randomTriangles(7, 3);  // 9 vertices: a strip of 7 triangles
  std::vector<Vertex> asList;
  for (std::uint32_t i = 0; i + 2 < verts.size(); ++i) {
    const std::uint32_t odd = i & 1;
    asList.push_back(verts[i]);
    asList.push_back(verts[i + 1 + odd]);
    asList.push_back(verts[i + 2 - odd]);
  }
  const Frame wire = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH),
                                  modeState(PolygonMode::Line, Topology::TriangleStrip), AttributeShader{}, verts);
  const Frame lines = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList),
                                   AttributeShader{}, edgesOf(asList));
  expectSameImage(wire, lines, "strip");
  EXPECT_EQ(wire.total().primitivesRasterized, 21u) << "3 edges for each of 7 triangles";
}

TEST(PipelinePolygonMode, PointModeEqualsTheVerticesAsAPointList) {
  for (float size : {1.0f, 3.0f}) {
    const std::vector<Vertex> tris = randomTriangles(11, 10);
    PipelineState points = modeState(PolygonMode::Point);
    points.pointSize = size;
    PipelineState list = standardState(Topology::PointList);
    list.pointSize = size;
    const Frame got = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), points, AttributeShader{}, tris);
    const Frame want = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), list, AttributeShader{}, tris);
    expectSameImage(got, want, "point size " + std::to_string(size));
    EXPECT_GT(got.countNot(vec4{0, 0, 0, 0}), 0);
  }
}

/// Two triangles apart: the left counter-clockwise on screen (front), the right clockwise.
std::vector<Vertex> frontAndBack() {
  const auto at = [](double x, double y) { return Vertex{windowToClip(x, y, kW, kH), {1, 1, 1, 1}}; };
  return {at(4, 4), at(4, 28), at(28, 4),      // y down: (4,4) -> (4,28) -> (28,4) is CCW on screen
          at(36, 4), at(60, 4), at(36, 28)};   // clockwise
}

TEST(PipelinePolygonMode, CullingAppliesBeforeThePolygonModeAndFragmentsKeepTheFacing) {
  const std::vector<Vertex> tris = frontAndBack();
  const std::vector<Vertex> frontOnly(tris.begin(), tris.begin() + 3), backOnly(tris.begin() + 3, tris.end());
  for (PolygonMode mode : {PolygonMode::Line, PolygonMode::Point}) {
    const std::string label = mode == PolygonMode::Line ? "line" : "point";
    PipelineState s = modeState(mode);
    s.pointSize = 2.0f;
    const Frame both = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, tris);
    // IdShader writes the facing to alpha: 1 on the left triangle's outline, 0 on the right's.
    int front = 0, back = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const vec4 c = both.at(x, y);
        if (c.x == 0.0f) continue;
        (x < 32 ? front : back)++;
        EXPECT_EQ(c.w, x < 32 ? 1.0f : 0.0f) << label << " pixel " << x << "," << y;
      }
    EXPECT_GT(front, 0) << label;
    EXPECT_GT(back, 0) << label;
    s.cullMode = CullMode::Back;
    const Frame culledBack = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, tris);
    const Frame wantFront = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, frontOnly);
    expectSameImage(culledBack, wantFront, label + ", cull back");
    EXPECT_EQ(culledBack.total().primitivesCulled, 1u) << label;
    s.cullMode = CullMode::Front;
    const Frame culledFront = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, tris);
    EXPECT_EQ(culledFront.countNot(vec4{0, 0, 0, 0}), back) << label << ": only the back triangle remains";
    s.cullMode = CullMode::Back;
    s.frontFace = FrontFace::Clockwise;
    const Frame swapped = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, tris);
    EXPECT_EQ(swapped.countNot(vec4{0, 0, 0, 0}), back) << label << ": clockwise front keeps the right triangle";
    (void)backOnly;
  }
}

TEST(PipelinePolygonMode, FlatVaryingsComeFromTheProvokingVertex) {
  using FlatShader = AttributeShaderT<Interpolation::Flat>;
  const auto at = [](double x, double y, float tag) { return Vertex{windowToClip(x, y, kW, kH), {tag, tag, tag, 1}}; };
  const std::vector<Vertex> tri{at(8, 8, 0.25f), at(8, 50, 0.5f), at(50, 8, 0.75f)};
  for (PolygonMode mode : {PolygonMode::Line, PolygonMode::Point}) {
    PipelineState s = modeState(mode);
    s.pointSize = 3.0f;
    const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, FlatShader{}, tri);
    int drawn = 0;
    for (const vec4& c : f.color)
      if (c.w != 0.0f) {
        ++drawn;
        EXPECT_EQ(c.x, 0.25f);
      }
    EXPECT_GT(drawn, mode == PolygonMode::Line ? 80 : 20);
  }
}

TEST(PipelinePolygonMode, AClippedTriangleOutlinesTheClippedPolygon) {
  // A triangle through the near plane (z < 0 at one vertex): its outline includes the edge
  // clipping made, where the near plane cuts it. Compare with the line list of the clipped
  // polygon's edges, computed here in double: the two new vertices are exact on the pixel grid
  // (z goes from -0.5 to 0.5 over 32 px, so the cut lies halfway).
  const auto at = [](double x, double y, double z) { return Vertex{windowToClip(x, y, kW, kH, z), {1, 1, 1, 1}}; };
  const std::vector<Vertex> tri{at(8, 8, -0.5), at(8, 40, 0.5), at(40, 8, 0.5)};
  const std::vector<Vertex> clipped{at(8, 24, 0.0), at(8, 40, 0.5), at(40, 8, 0.5), at(24, 8, 0.0)};
  std::vector<Vertex> outline;
  for (std::size_t i = 0; i < clipped.size(); ++i) {
    outline.push_back(clipped[i]);
    outline.push_back(clipped[(i + 1) % clipped.size()]);
  }
  const Frame wire = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), modeState(PolygonMode::Line), IdShader{}, tri);
  const Frame want =
      drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), standardState(Topology::LineList), IdShader{}, outline);
  // The clipper starts its polygon at another vertex than our list, so compare coverage.
  const std::vector<std::uint8_t> got = wire.maskOfX(), expected = want.maskOfX();
  EXPECT_EQ(got, expected) << describeMaskDifference(got, expected, kW);
  EXPECT_EQ(wire.at(8, 10).x, 0.0f) << "the part in front of the near plane is gone";
}

TEST(PipelinePolygonMode, OneAndSeveralThreadsAgree) {
  std::vector<Vertex> tris;
  for (std::uint32_t seed = 20; seed < 30; ++seed) {
    const std::vector<Vertex> t = randomTriangles(seed, 300);
    tris.insert(tris.end(), t.begin(), t.end());
  }
  for (PolygonMode mode : {PolygonMode::Line, PolygonMode::Point}) {
    PipelineState s = modeState(mode);
    s.pointSize = 2.0f;
    s.lineWidth = 2.5f;
    Device one(DeviceOptions{.threads = 1, .tileSize = 64});
    Device many(DeviceOptions{.threads = 3, .tileSize = 16});
    const Frame a = drawVertices(one, TargetSpec::sized(kW, kH), s, AttributeShader{}, tris);
    const Frame b = drawVertices(many, TargetSpec::sized(kW, kH), s, AttributeShader{}, tris);
    expectSameImage(a, b, "threads");
    EXPECT_EQ(a.total().primitivesRasterized, b.total().primitivesRasterized);
  }
}

TEST(PipelinePolygonMode, BadPolygonModeAndSizesAreApiErrors) {
  const auto create = [](const PipelineState& s) { (void)sharedDevice().createPipeline<IdShader>(s); };
  const auto expectError = [&](const PipelineState& s, const std::string& part) {
    try {
      create(s);
      ADD_FAILURE() << "no ApiError mentioning " << part;
    } catch (const ApiError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  PipelineState s = standardState();
  s.polygonMode = static_cast<PolygonMode>(7);
  expectError(s, "polygonMode");
  for (float bad : {0.0f, -1.0f, kMaxLineWidth * 1.01f, std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::infinity()}) {
    s = standardState();
    s.lineWidth = bad;
    expectError(s, "lineWidth");
  }
  s = standardState();
  s.pointSize = kMaxPointSize * 2.0f;
  expectError(s, "pointSize");
  s = standardState();
  s.lineWidth = kMaxLineWidth;
  s.pointSize = kMaxPointSize;
  EXPECT_NO_THROW(create(s));
}

}  // namespace
}  // namespace softgpu::ptest
