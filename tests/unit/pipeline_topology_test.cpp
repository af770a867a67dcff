// Primitive topologies and indexed draws, through the public API: primitive counts in the
// statistics for every topology and vertex count, the exact pixels of simple points
// (squares of pointSize whose centers lie in [x - s/2, x + s/2)), lines (one pixel per
// major-axis step whose center lies in [min, max), at floor of the minor coordinate) and
// triangles, strips keeping one winding, the primitiveId sequence, u16 and u32 indices,
// vertexOffset (base vertex), firstIndex and the index buffer offset, and the post-transform
// cache (each distinct vertex of an indexed draw shaded once).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

Vertex at(double x, double y) { return {windowToClip(x, y, kW, kH), {}}; }

Frame drawTopology(Topology t, const std::vector<Vertex>& v, float pointSize = 1.0f, CullMode cull = CullMode::None) {
  PipelineState s = standardState(t);
  s.pointSize = pointSize;
  s.cullMode = cull;
  return drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, v);
}

void expectMask(const Frame& f, const std::vector<std::uint8_t>& want, const std::string& label) {
  const auto got = f.maskOfX();
  EXPECT_EQ(got, want) << label << ":" << describeMaskDifference(got, want, kW);
}

std::uint64_t expectedPrimitives(Topology t, std::uint64_t n) {
  switch (t) {
    case Topology::PointList: return n;
    case Topology::LineList: return n / 2;
    case Topology::LineStrip: return n >= 2 ? n - 1 : 0;
    case Topology::TriangleList: return n / 3;
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return n >= 3 ? n - 2 : 0;
  }
  return 0;
}

TEST(PipelineTopology, PrimitiveCountsForEveryTopologyAndCount) {
  const Topology all[] = {Topology::PointList,    Topology::LineList,      Topology::LineStrip,
                          Topology::TriangleList, Topology::TriangleStrip, Topology::TriangleFan};
  for (Topology t : all)
    for (int n = 0; n <= 8; ++n) {
      std::vector<Vertex> v;
      for (int i = 0; i < n; ++i) v.push_back(at(4.5 + 7 * i, i % 2 ? 40.5 : 10.5));
      if (v.empty()) v.push_back(at(1, 1));  // a buffer of one vertex, drawn with count 0
      PipelineState s = standardState(t);
      const Pipeline<IdShader> p = sharedDevice().createPipeline<IdShader>(s);
      const Buffer b = Buffer::fromVector(v);
      const Frame f = runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
        cb.bindPipeline(p);
        cb.bindVertexBuffer(0, b);
        cb.draw(static_cast<std::uint32_t>(n));
      });
      const PipelineStatistics st = f.drawStats.at(0);
      const std::string label = "topology " + std::to_string(int(t)) + ", " + std::to_string(n) + " vertices";
      EXPECT_EQ(st.verticesIn, std::uint64_t(n)) << label;
      EXPECT_EQ(st.vertexShaderInvocations, std::uint64_t(n)) << label;
      EXPECT_EQ(st.primitivesIn, expectedPrimitives(t, n)) << label;
      EXPECT_EQ(st.primitivesRasterized, expectedPrimitives(t, n)) << label;  // all visible, none degenerate
      if (expectedPrimitives(t, n) == 0) {
        EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), 0) << label;
      }
    }
}

TEST(PipelineTopology, PointsAreSquaresOfPointSize) {
  struct Case {
    double x, y;
    float size;
    int x0, y0, x1, y1;  // covered pixels [x0, x1] x [y0, y1]
  };
  const Case cases[] = {
      {10.0, 10.0, 1.0f, 9, 9, 9, 9},        // [9.5, 10.5): center 9.5 only
      {10.5, 10.5, 1.0f, 10, 10, 10, 10},    // [10, 11)
      {10.0, 10.0, 2.0f, 9, 9, 10, 10},      // [9, 11)
      {10.5, 10.5, 3.0f, 9, 9, 11, 11},      // [9, 12)
      {20.25, 20.75, 4.0f, 18, 19, 21, 22},  // [18.25, 22.25) x [18.75, 22.75)
      {30.5, 30.5, 0.5f, 30, 30, 30, 30},    // [30.25, 30.75) holds 30.5
      {40.0, 40.0, 0.5f, -1, -1, -2, -2},    // [39.75, 40.25) holds no center
      {0.5, 63.5, 5.0f, 0, 61, 2, 63},       // clipped by the target
  };
  for (const Case& c : cases) {
    const Frame f = drawTopology(Topology::PointList, {at(c.x, c.y)}, c.size);
    std::vector<std::uint8_t> want(kW * kH, 0);
    for (int y = c.y0; y <= c.y1; ++y)
      for (int x = c.x0; x <= c.x1; ++x) want[static_cast<std::size_t>(y) * kW + x] = 1;
    expectMask(f, want, "point at " + std::to_string(c.x) + "," + std::to_string(c.y) + " size " + std::to_string(c.size));
  }
}

/// The line rule written out: endpoints snapped to 1/256 px, x-major when |dx| >= |dy|;
/// pixel i along the major axis when its center lies in [min, max) of the segment, at floor
/// of the minor coordinate there.
std::vector<std::uint8_t> referenceLine(double x0, double y0, double x1, double y1) {
  x0 = snapToSubpixel(x0) / 256.0;
  y0 = snapToSubpixel(y0) / 256.0;
  x1 = snapToSubpixel(x1) / 256.0;
  y1 = snapToSubpixel(y1) / 256.0;
  std::vector<std::uint8_t> m(kW * kH, 0);
  const bool xMajor = std::abs(x1 - x0) >= std::abs(y1 - y0);
  const double lo = xMajor ? std::min(x0, x1) : std::min(y0, y1), hi = xMajor ? std::max(x0, x1) : std::max(y0, y1);
  for (int i = -1; i <= kW; ++i) {
    const double c = i + 0.5;
    if (!(c >= lo && c < hi)) continue;
    const double minor = xMajor ? y0 + (c - x0) * (y1 - y0) / (x1 - x0) : x0 + (c - y0) * (x1 - x0) / (y1 - y0);
    const int j = static_cast<int>(std::floor(minor));
    const int px = xMajor ? i : j, py = xMajor ? j : i;
    if (px >= 0 && px < kW && py >= 0 && py < kH) m[static_cast<std::size_t>(py) * kW + px] = 1;
  }
  return m;
}

TEST(PipelineTopology, LinesDrawOnePixelPerMajorStep) {
  struct Case {
    double x0, y0, x1, y1;
  };
  const Case cases[] = {
      {2.5, 4.5, 10.5, 4.5},    // horizontal: columns 2..9 of row 4
      {10.5, 6.5, 2.5, 6.5},    // the same, drawn right to left
      {7.5, 3.5, 7.5, 12.5},    // vertical: rows 3..11 of column 7
      {2.5, 2.5, 30.5, 16.5},   // slope 1/2
      {2.5, 20.5, 12.5, 30.5},  // 45 degrees: x-major, (i, i + 18)
      {5.5, 1.5, 9.5, 21.5},    // steep: y-major
      {40.25, 50.75, 60.0, 33.1},
      {61.0, 2.0, 35.3, 9.9},
  };
  for (const Case& c : cases) {
    const Frame f = drawTopology(Topology::LineList, {at(c.x0, c.y0), at(c.x1, c.y1)});
    const auto want = referenceLine(c.x0, c.y0, c.x1, c.y1);
    expectMask(f, want, "line " + std::to_string(c.x0) + "," + std::to_string(c.y0) + " - " + std::to_string(c.x1) +
                            "," + std::to_string(c.y1));
    EXPECT_EQ(f.total().fragmentsShaded, static_cast<std::uint64_t>(std::count(want.begin(), want.end(), 1)));
  }
  // Closed forms of the first cases, independent of the reference above.
  std::vector<std::uint8_t> row(kW * kH, 0);
  for (int x = 2; x <= 9; ++x) row[4 * kW + x] = 1;
  EXPECT_EQ(referenceLine(2.5, 4.5, 10.5, 4.5), row);
  std::vector<std::uint8_t> diagonal(kW * kH, 0);
  for (int i = 2; i <= 11; ++i) diagonal[static_cast<std::size_t>(i + 18) * kW + i] = 1;
  EXPECT_EQ(referenceLine(2.5, 20.5, 12.5, 30.5), diagonal);
}

TEST(PipelineTopology, LineStripDrawsSharedVerticesOnce) {
  // A monotonic staircase: the half-open spans give each column exactly one fragment.
  const Frame f = drawTopology(Topology::LineStrip, {at(2.5, 5.5), at(12.5, 5.5), at(22.5, 5.5), at(40.5, 14.5)});
  std::vector<std::uint8_t> want(kW * kH, 0);
  for (int x = 2; x <= 21; ++x) want[5 * kW + x] = 1;
  for (int x = 22; x <= 39; ++x) want[static_cast<std::size_t>(std::floor(5.5 + (x + 0.5 - 22.5) * 0.5)) * kW + x] = 1;
  expectMask(f, want, "strip");
  EXPECT_EQ(f.total().fragmentsShaded, 38u);
  EXPECT_EQ(f.total().primitivesIn, 3u);
  // Each segment carries its own primitiveId.
  EXPECT_EQ(f.at(5, 5).x, 1.0f);
  EXPECT_EQ(f.at(15, 5).x, 2.0f);
  EXPECT_EQ(f.at(30, 9).x, 3.0f);
}

/// A zigzag strip: vertices 2k at (x_k, 6), 2k + 1 at (x_k, 58). Its triangles tile the
/// rectangle [4, 60] x [6, 58] (integer corners: no pixel center on its boundary).
std::vector<Vertex> zigzag(int columns) {
  std::vector<Vertex> v;
  for (int k = 0; k <= columns; ++k) {
    const double x = 4.0 + 56.0 * k / columns;
    v.push_back(at(x, 6));
    v.push_back(at(x, 58));
  }
  return v;
}

TEST(PipelineTopology, TrianglesStripsAndFansCoverTheirArea) {
  std::vector<std::uint8_t> rect(kW * kH, 0);
  for (int y = 6; y < 58; ++y)
    for (int x = 4; x < 60; ++x) rect[static_cast<std::size_t>(y) * kW + x] = 1;
  const std::uint64_t area = 56 * 52;
  // The rectangle as a strip, a fan (around a corner) and a list.
  const Frame strip = drawTopology(Topology::TriangleStrip, zigzag(4));
  expectMask(strip, rect, "strip");
  EXPECT_EQ(strip.total().fragmentsShaded, area);
  const Frame fan = drawTopology(Topology::TriangleFan, {at(4, 6), at(4, 58), at(32, 58), at(60, 58), at(60, 30), at(60, 6)});
  expectMask(fan, rect, "fan");
  EXPECT_EQ(fan.total().fragmentsShaded, area);
  const Frame list = drawTopology(Topology::TriangleList, {at(4, 6), at(60, 6), at(60, 58), at(4, 6), at(60, 58), at(4, 58)});
  expectMask(list, rect, "list");
  EXPECT_EQ(list.total().fragmentsShaded, area);
}

TEST(PipelineTopology, StripTrianglesAllFaceTheSameWay) {
  // Triangle 0 (top-left, bottom-left, top-right) is counter-clockwise on screen; the odd
  // ones are reordered (i, i+2, i+1) so that they are too: culling back faces keeps all of
  // them, culling front faces none.
  const std::vector<Vertex> v = zigzag(4);
  const Frame back = drawTopology(Topology::TriangleStrip, v, 1.0f, CullMode::Back);
  EXPECT_EQ(back.total().primitivesCulled, 0u);
  EXPECT_EQ(back.total().primitivesRasterized, 8u);
  int frontFacing = 0;
  for (const vec4& c : back.color) frontFacing += c.x != 0.0f && c.w == 1.0f;
  EXPECT_EQ(frontFacing, 56 * 52);
  const Frame front = drawTopology(Topology::TriangleStrip, v, 1.0f, CullMode::Front);
  EXPECT_EQ(front.total().primitivesCulled, 8u);
  EXPECT_EQ(front.countNot(vec4{0, 0, 0, 0}), 0);
  // Fans keep one winding too.
  const Frame fan = drawTopology(Topology::TriangleFan, {at(32, 32), at(60, 32), at(32, 4), at(4, 32), at(32, 60)}, 1.0f,
                                 CullMode::Front);
  EXPECT_EQ(fan.total().primitivesCulled, 3u);
}

TEST(PipelineTopology, PrimitiveIdCountsPrimitivesInDrawOrder) {
  // Strip triangle i lies over column band i; its interior pixels show id i + 1.
  const Frame strip = drawTopology(Topology::TriangleStrip, zigzag(4));
  // Band k = [4 + 14 k, 4 + 14 (k + 1)): triangle 2k is the upper-left half, 2k + 1 the
  // lower-right one.
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(strip.at(4 + 14 * k + 2, 10).x, float(2 * k + 1)) << "band " << k;
    EXPECT_EQ(strip.at(4 + 14 * k + 11, 54).x, float(2 * k + 2)) << "band " << k;
  }
  // Points and lines number their primitives too; ids restart in every draw.
  std::vector<Vertex> pts;
  for (int i = 0; i < 6; ++i) pts.push_back(at(5.5 + 9 * i, 30.5));
  const Frame p = drawTopology(Topology::PointList, pts);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p.at(5 + 9 * i, 30).x, float(i + 1));
  std::vector<Vertex> lines;
  for (int i = 0; i < 5; ++i) {
    lines.push_back(at(3.5, 5.5 + 10 * i));
    lines.push_back(at(50.5, 5.5 + 10 * i));
  }
  const Frame l = drawTopology(Topology::LineList, lines);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(l.at(20, 5 + 10 * i).x, float(i + 1));
}

/// An n x n grid of vertices over [4, 60]^2 and the indices of its 2 (n-1)^2 triangles.
struct Grid {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
};
Grid grid(int n) {
  Grid g;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.vertices.push_back(at(4.0 + 56.0 * i / (n - 1), 4.0 + 56.0 * j / (n - 1)));
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const std::uint32_t a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      for (std::uint32_t k : {a, b, c, a, c, d}) g.indices.push_back(k);
    }
  return g;
}

/// Draws `vertices` with `indexBytes` as an index buffer of type `type`, on `device`.
Frame drawIndexedOn(Device& device, const std::vector<Vertex>& vertices, const std::vector<std::byte>& indexBytes,
                    IndexType type, std::uint32_t count, std::uint32_t firstIndex = 0, std::int32_t vertexOffset = 0,
                    std::size_t indexBufferOffset = 0) {
  const Pipeline<IdShader> p = device.createPipeline<IdShader>(standardState());
  const Buffer vb = Buffer::fromVector(vertices);
  const Buffer ib{std::span<const std::byte>(indexBytes)};
  return runPass(device, TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, vb);
    cb.bindIndexBuffer(ib, type, indexBufferOffset);
    cb.drawIndexed(count, 1, firstIndex, vertexOffset);
  });
}

Frame drawIndexed(const std::vector<Vertex>& vertices, const std::vector<std::byte>& indexBytes, IndexType type,
                  std::uint32_t count, std::uint32_t firstIndex = 0, std::int32_t vertexOffset = 0,
                  std::size_t indexBufferOffset = 0) {
  return drawIndexedOn(sharedDevice(), vertices, indexBytes, type, count, firstIndex, vertexOffset, indexBufferOffset);
}

template <class T> std::vector<std::byte> bytesOf(const std::vector<T>& v) {
  std::vector<std::byte> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

TEST(PipelineTopology, IndexedDrawsWithU16AndU32MatchTheExpandedDraw) {
  const Grid g = grid(9);
  std::vector<Vertex> expanded;
  for (std::uint32_t i : g.indices) expanded.push_back(g.vertices[i]);
  const Frame plain = drawTopology(Topology::TriangleList, expanded);
  const auto count = static_cast<std::uint32_t>(g.indices.size());
  const Frame u32 = drawIndexed(g.vertices, bytesOf(g.indices), IndexType::U32, count);
  std::vector<std::uint16_t> i16(g.indices.begin(), g.indices.end());
  const Frame u16 = drawIndexed(g.vertices, bytesOf(i16), IndexType::U16, count);
  EXPECT_EQ(u32.color, plain.color);
  EXPECT_EQ(u16.color, plain.color);
  EXPECT_EQ(plain.countNot(vec4{0, 0, 0, 0}), 56 * 56);
  for (const Frame* f : {&u32, &u16}) {
    EXPECT_EQ(f->total().verticesIn, count);
    EXPECT_EQ(f->total().primitivesIn, count / 3);
    // The post-transform cache: each of the 81 vertices shaded once, not 384 times.
    EXPECT_EQ(f->total().vertexShaderInvocations, 81u);
  }
  EXPECT_EQ(plain.total().vertexShaderInvocations, count);
}

TEST(PipelineTopology, VertexOffsetFirstIndexAndIndexBufferOffset) {
  const Grid g = grid(5);
  const auto count = static_cast<std::uint32_t>(g.indices.size());
  const Frame want = drawIndexed(g.vertices, bytesOf(g.indices), IndexType::U32, count);
  ASSERT_GT(want.countNot(vec4{0, 0, 0, 0}), 3000);
  // Base vertex: 7 junk vertices in front of the grid, indices unchanged.
  std::vector<Vertex> shifted(7, at(-50, -50));
  shifted.insert(shifted.end(), g.vertices.begin(), g.vertices.end());
  EXPECT_EQ(drawIndexed(shifted, bytesOf(g.indices), IndexType::U32, count, 0, 7).color, want.color);
  // A negative base vertex: indices 5 too large.
  std::vector<std::uint32_t> plus5 = g.indices;
  for (auto& i : plus5) i += 5;
  EXPECT_EQ(drawIndexed(g.vertices, bytesOf(plus5), IndexType::U32, count, 0, -5).color, want.color);
  // firstIndex: 4 junk indices first (u16, so the skip is 8 bytes).
  std::vector<std::uint16_t> prefixed = {9, 9, 9, 9};
  prefixed.insert(prefixed.end(), g.indices.begin(), g.indices.end());
  EXPECT_EQ(drawIndexed(g.vertices, bytesOf(prefixed), IndexType::U16, count, 4).color, want.color);
  // The same skip as a byte offset of the index buffer binding.
  EXPECT_EQ(drawIndexed(g.vertices, bytesOf(prefixed), IndexType::U16, count, 0, 0, 8).color, want.color);
  // A sub-range: firstIndex = 6 and 6 indices draw exactly the second cell's two triangles,
  // as primitives 0 and 1.
  const Frame two = drawIndexed(g.vertices, bytesOf(g.indices), IndexType::U32, 6, 6);
  EXPECT_EQ(two.total().primitivesIn, 2u);
  EXPECT_EQ(two.total().vertexShaderInvocations, 4u);
  std::vector<Vertex> cell;
  for (int k = 6; k < 12; ++k) cell.push_back(g.vertices[g.indices[k]]);
  EXPECT_EQ(two.color, drawTopology(Topology::TriangleList, cell).color);
}

TEST(PipelineTopology, PostTransformCacheShadesEachDistinctVertexOnce) {
  // Indices touching only some vertices, repeated many times.
  const Grid g = grid(6);
  std::vector<std::uint32_t> repeated;
  for (int r = 0; r < 20; ++r) repeated.insert(repeated.end(), g.indices.begin(), g.indices.begin() + 30);
  std::vector<std::uint32_t> distinct(g.indices.begin(), g.indices.begin() + 30);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  const Frame f = drawIndexed(g.vertices, bytesOf(repeated), IndexType::U32, static_cast<std::uint32_t>(repeated.size()));
  EXPECT_EQ(f.total().vertexShaderInvocations, distinct.size());
  EXPECT_EQ(f.total().verticesIn, repeated.size());
  // Sparse indices far apart (a range much larger than the draw): still once each.
  std::vector<Vertex> big(300001, Vertex{{0, 0, 0, 1}, {}});
  big[0] = at(10, 10);
  big[150000] = at(50, 12);
  big[300000] = at(20, 50);
  const std::vector<std::uint32_t> sparse = {0, 150000, 300000, 300000, 150000, 0, 0, 150000, 300000};
  const Frame s = drawIndexed(big, bytesOf(sparse), IndexType::U32, 9);
  EXPECT_EQ(s.total().vertexShaderInvocations, 3u);
  EXPECT_EQ(s.total().primitivesRasterized, 3u);
  const WindowTriangle t{{dvec2{10, 10}, dvec2{50, 12}, dvec2{20, 50}}};
  EXPECT_EQ(s.maskOfX(), referenceCoverage(t, kW, kH));
  EXPECT_EQ(s.at(25, 25).x, 3.0f);  // the last of the three identical triangles
}

TEST(PipelineTopology, LargeIndexedDrawsMatchTheExpandedDrawOnAnyThreadCount) {
  // Draws of many index tasks and range blocks (the parallel collection works in blocks of
  // 65,536), with every vertex of the range used, with unused vertices between the used
  // ones, in u16 and u32, against the same triangles drawn without indices.
  struct Case {
    int n;        // grid side
    int spacing;  // vertex k of the grid is vertex spacing * k + 1 of the buffer
    IndexType type;
  };
  for (const Case c : {Case{270, 1, IndexType::U32}, Case{270, 2, IndexType::U32}, Case{180, 2, IndexType::U16}}) {
    const Grid g = grid(c.n);
    std::vector<Vertex> vertices(std::size_t(c.spacing) * g.vertices.size() + 1, at(-30, -30));  // unused: off screen
    for (std::size_t k = 0; k < g.vertices.size(); ++k) vertices[c.spacing * k + 1] = g.vertices[k];
    std::vector<std::uint32_t> indices;
    std::vector<Vertex> expanded;
    for (std::uint32_t i : g.indices) {
      indices.push_back(c.spacing * i + 1);
      expanded.push_back(g.vertices[i]);
    }
    const auto count = static_cast<std::uint32_t>(indices.size());
    std::vector<std::uint16_t> i16(indices.begin(), indices.end());
    const std::vector<std::byte> bytes = c.type == IndexType::U16 ? bytesOf(i16) : bytesOf(indices);
    const std::string label = "grid " + std::to_string(c.n) + ", spacing " + std::to_string(c.spacing) +
                              (c.type == IndexType::U16 ? ", u16" : ", u32");
    const Frame want = drawTopology(Topology::TriangleList, expanded);
    ASSERT_EQ(want.countNot(vec4{0, 0, 0, 0}), 56 * 56) << label;
    for (int threads : {1, 2, 3}) {
      Device device{DeviceOptions{.threads = threads}};
      const Frame f = drawIndexedOn(device, vertices, bytes, c.type, count);
      EXPECT_EQ(f.color, want.color) << label << ", " << threads << " threads";
      EXPECT_EQ(f.total().vertexShaderInvocations, g.vertices.size()) << label << ", " << threads << " threads";
      EXPECT_EQ(f.total().primitivesIn, count / 3) << label;
      // Three indices past the buffer read as index 0 (robust access): one more triangle,
      // degenerate and culled, one more vertex shaded, the image unchanged.
      const Frame past = drawIndexedOn(device, vertices, bytes, c.type, count + 3);
      EXPECT_EQ(past.color, want.color) << label << ", " << threads << " threads, past the buffer";
      EXPECT_EQ(past.total().vertexShaderInvocations, g.vertices.size() + 1) << label;
      EXPECT_EQ(past.total().primitivesIn, count / 3 + 1) << label;
    }
  }
}

}  // namespace
}  // namespace softgpu::ptest
