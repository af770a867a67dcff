// Primitive restart (Vulkan 21.1, primitiveRestartEnable), through the public API: an indexed
// strip or fan with restart indices (0xFFFF for U16, 0xFFFFFFFF for U32, compared before
// vertexOffset is added) draws the same image as one draw per run without them, for
// triangle strips, triangle fans and line strips, with runs placed so that the frontend's
// chunks of 2048 primitives start inside runs, at their first primitive and just after them;
// empty runs (consecutive restarts, too few vertices) draw nothing; restart vertices are not
// shaded; 1 and N threads agree; list topologies cannot enable restart.
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 128, kH = 128;
constexpr std::int32_t kVertexOffset = 3;

/// Primitives per run: chunk boundaries (multiples of 2048) fall at the start of run 2, inside
/// run 2 near its end, and inside run 4.
const std::vector<std::uint32_t> kRunPrimitives{2047, 1, 2050, 3, 2048, 5};

struct RestartScene {
  std::vector<Vertex> vertices;        ///< kVertexOffset unused vertices, then the runs' vertices
  std::vector<std::uint32_t> indices;  ///< with restart markers (as 0xFFFFFFFF)
  /// Per run, its first index and index count in `indices`.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
  std::uint32_t shaded = 0;  ///< distinct vertices the indices use
};

std::uint32_t verticesFor(Topology t, std::uint32_t primitives) {
  return t == Topology::LineStrip ? primitives + 1 : primitives + 2;
}

/// Run r lies in the band y in [4 + 20 r, 16 + 20 r]; its vertices zigzag (strips) or fan out
/// from the band's top-left corner along its bottom (fans), x on the 1/256 grid.
RestartScene makeScene(Topology t) {
  RestartScene s;
  s.vertices.assign(kVertexOffset, Vertex{{0, 0, 0, 1}, {}});
  const std::uint32_t restart = 0xFFFFFFFFu;
  s.indices = {restart};  // a restart first, then two in a row below: empty runs
  for (std::size_t r = 0; r < kRunPrimitives.size(); ++r) {
    const std::uint32_t n = verticesFor(t, kRunPrimitives[r]);
    const double y0 = 4 + 20.0 * r;
    s.runs.push_back({static_cast<std::uint32_t>(s.indices.size()), n});
    for (std::uint32_t j = 0; j < n; ++j) {
      double x, y;
      if (t == Topology::TriangleFan) {
        x = j == 0 ? 4.0 : 4.0 + std::floor((j - 1) * 120.0 * 256.0 / (n - 1)) / 256.0;
        y = j == 0 ? y0 : y0 + 12.0;
      } else {
        const std::uint32_t column = t == Topology::TriangleStrip ? j / 2 : j;
        const std::uint32_t columns = t == Topology::TriangleStrip ? (n + 1) / 2 : n;
        x = 4.0 + std::floor(column * 120.0 * 256.0 / columns) / 256.0;
        y = y0 + 12.0 * (j % 2);
      }
      const float shade = float(j) / float(n);
      s.indices.push_back(static_cast<std::uint32_t>(s.vertices.size()) - kVertexOffset);
      s.vertices.push_back({windowToClip(x, y, kW, kH), {shade, float(r + 1) / 8.0f, float(j % 3) / 3.0f, 1.0f}});
    }
    s.shaded += n;
    s.indices.push_back(restart);
    if (r == 2) {
      s.indices.push_back(restart);
      s.indices.push_back(0);  // a run of one vertex (run 0's first again): no primitive
      s.indices.push_back(restart);
    }
  }
  return s;
}

PipelineState stateFor(Topology t, bool restart) {
  PipelineState s = standardState(t);
  s.primitiveRestartEnable = restart;
  return s;
}

/// All runs in one draw with restart, indices as U16 or U32.
Frame drawWithRestart(Device& device, Topology t, const RestartScene& s, IndexType type) {
  const auto pipeline = device.createPipeline<AttributeShader>(stateFor(t, true));
  const Buffer vb = Buffer::fromVector(s.vertices);
  Buffer ib;
  if (type == IndexType::U16) {
    std::vector<std::uint16_t> narrow;
    for (std::uint32_t i : s.indices) narrow.push_back(i == 0xFFFFFFFFu ? 0xFFFF : static_cast<std::uint16_t>(i));
    ib = Buffer::fromVector(narrow);
  } else {
    ib = Buffer::fromVector(s.indices);
  }
  return runPass(device, TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, vb);
    cb.bindIndexBuffer(ib, type);
    cb.drawIndexed(static_cast<std::uint32_t>(s.indices.size()), 1, 0, kVertexOffset);
  });
}

/// Each run in a draw of its own, restart off.
Frame drawSeparately(Topology t, const RestartScene& s) {
  const auto pipeline = sharedDevice().createPipeline<AttributeShader>(stateFor(t, false));
  const Buffer vb = Buffer::fromVector(s.vertices);
  const Buffer ib = Buffer::fromVector(s.indices);
  return runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, vb);
    cb.bindIndexBuffer(ib, IndexType::U32);
    for (const auto& [first, count] : s.runs) cb.drawIndexed(count, 1, first, kVertexOffset);
  });
}

int differingPixels(const Frame& a, const Frame& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) n += !(a.color[i] == b.color[i]);
  return n;
}

class PipelineRestart : public ::testing::TestWithParam<Topology> {};

TEST_P(PipelineRestart, EqualsSeparateDrawsForU16AndU32) {
  const Topology t = GetParam();
  const RestartScene scene = makeScene(t);
  const Frame want = drawSeparately(t, scene);
  EXPECT_GT(want.countNot(vec4{0, 0, 0, 0}), 1000);
  std::uint64_t primitives = 0;
  for (std::uint32_t p : kRunPrimitives) primitives += p;
  for (IndexType type : {IndexType::U16, IndexType::U32}) {
    const Frame got = drawWithRestart(sharedDevice(), t, scene, type);
    EXPECT_EQ(differingPixels(got, want), 0) << (type == IndexType::U16 ? "U16" : "U32");
    EXPECT_EQ(got.total().primitivesIn, primitives);
    EXPECT_EQ(got.total().vertexShaderInvocations, scene.shaded) << "restart indices are not shaded";
    EXPECT_EQ(got.total().primitivesRasterized, want.total().primitivesRasterized);
  }
}

TEST_P(PipelineRestart, OneAndSeveralThreadsAgree) {
  const Topology t = GetParam();
  const RestartScene scene = makeScene(t);
  Device one(DeviceOptions{.threads = 1, .tileSize = 64});
  Device many(DeviceOptions{.threads = 4, .tileSize = 32});
  const Frame a = drawWithRestart(one, t, scene, IndexType::U32);
  const Frame b = drawWithRestart(many, t, scene, IndexType::U32);
  EXPECT_EQ(differingPixels(a, b), 0);
}

INSTANTIATE_TEST_SUITE_P(Topologies, PipelineRestart,
                         ::testing::Values(Topology::TriangleStrip, Topology::TriangleFan, Topology::LineStrip),
                         [](const auto& info) {
                           return info.param == Topology::TriangleStrip ? std::string("TriangleStrip")
                                  : info.param == Topology::TriangleFan ? std::string("TriangleFan")
                                                                        : std::string("LineStrip");
                         });

TEST(PipelineRestartIds, PrimitiveIdsCountAcrossRuns) {
  // Two strips of two triangles, apart: ids 1, 2 then 3, 4 (IdShader writes id + 1).
  const auto at = [](double x, double y) { return Vertex{windowToClip(x, y, 64, 64), {}}; };
  const std::vector<Vertex> v{at(2, 2), at(2, 20), at(20, 2), at(20, 20), at(40, 2), at(40, 20), at(60, 2), at(60, 20)};
  const std::vector<std::uint32_t> indices{0, 1, 2, 3, 0xFFFFFFFFu, 4, 5, 6, 7};
  const Frame f = drawIndexedVertices(sharedDevice(), TargetSpec::sized(64, 64), stateFor(Topology::TriangleStrip, true),
                                      IdShader{}, v, indices);
  EXPECT_EQ(f.at(4, 5).x, 1.0f);
  EXPECT_EQ(f.at(18, 17).x, 2.0f);
  EXPECT_EQ(f.at(42, 5).x, 3.0f);
  EXPECT_EQ(f.at(58, 17).x, 4.0f);
  EXPECT_EQ(f.at(30, 10).x, 0.0f) << "no triangle joins the runs";
  // Without restart the index 0xFFFFFFFF is an ordinary (here out-of-range) vertex.
  const Frame g = drawIndexedVertices(sharedDevice(), TargetSpec::sized(64, 64), stateFor(Topology::TriangleStrip, false),
                                      IdShader{}, v, indices);
  EXPECT_EQ(g.total().primitivesIn, 7u);
}

TEST(PipelineRestartIds, ListTopologiesCannotRestart) {
  for (Topology t : {Topology::PointList, Topology::LineList, Topology::TriangleList}) {
    try {
      (void)sharedDevice().createPipeline<IdShader>(stateFor(t, true));
      ADD_FAILURE() << "no ApiError";
    } catch (const ApiError& e) {
      EXPECT_NE(std::string(e.what()).find("primitiveRestartEnable"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace softgpu::ptest
