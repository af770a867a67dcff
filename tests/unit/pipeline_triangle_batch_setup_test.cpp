// Batched triangle setup (src/pipeline/frontend/triangle_batch_setup.hpp) against
// setupTriangle, its one-triangle original: for random triangles (large, a few pixels, under
// 2x2 sample points, zero-area, with horizontal and vertical edges, partly outside a scissored
// viewport, with vertices anywhere within the batch's reach) and every cull mode and front face, each lane keeps or culls as setupTriangle does
// and writes the same record, field for field and bit for bit, and the coverage of its quad
// window that the integer edge functions give.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "pipeline/frontend/primitive_setup.hpp"
#include "pipeline/frontend/triangle_batch_setup.hpp"

namespace softgpu::detail {
namespace {

ViewportTransform scissoredViewport() {
  ViewportTransform vp{};
  vp.x0 = 7;
  vp.y0 = 3;
  vp.x1 = 190;
  vp.y1 = 141;
  return vp;
}

/// Random window vertices in 1/256 pixel around the viewport, of triangles of every size.
class TriangleSource {
 public:
  explicit TriangleSource(unsigned seed) : rng_(seed) {}

  /// A small triangle around the sample of a pixel inside the viewport (or with a top and a
  /// left edge through it), reaching up to two pixels right and down of it: always kept, and
  /// within its quad window.
  void nextSmall(WindowVertex (&w)[3]) {
    const std::int64_t x = 256 * coordinate(8, 185) + 128, y = 256 * coordinate(4, 135) + 128;
    const auto jitter = [&] { return coordinate(0, 60); };
    w[0] = {x - 150 - jitter(), y - 100 - jitter(), 0.5f, 1.0f};
    w[1] = {x + 300 + 5 * jitter(), y - 100 - jitter(), 0.5f, 1.0f};
    switch (rng_() % 3) {
      case 0: w[2] = {x - 150 - jitter(), y + 300 + 5 * jitter(), 0.5f, 1.0f}; break;  // the right angle top left
      case 1: w[2] = {w[1].x, w[1].x - x + y + 50, 0.5f, 1.0f}; break;  // top right, the sample above the diagonal
      default:  // a top and a left edge through the pixel's sample: on them, it is covered (top-left rule)
        w[0] = {x, y, 0.5f, 1.0f};
        w[1].y = y;
        w[2] = {x, y + 300 + 5 * jitter(), 0.5f, 1.0f};
    }
  }

  void next(WindowVertex (&w)[3]) {
    const int kind = static_cast<int>(rng_() % 7);
    const std::int64_t span = kind == 0 ? 256 * 120 : kind == 1 ? 256 * 6 : 400;  // large, small, sub-pixel
    const std::int64_t x = coordinate(-256 * 20, 256 * 210), y = coordinate(-256 * 20, 256 * 160);
    for (WindowVertex& v : w) {
      v.x = x + coordinate(-span, span);
      v.y = y + coordinate(-span, span);
      v.z = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng_);
      v.invW = std::uniform_real_distribution<float>(0.05f, 4.0f)(rng_);
    }
    if (kind == 3) w[2] = w[1];                                      // zero area
    if (kind == 4) w[1].y = w[0].y, w[2].x = w[0].x;                 // a horizontal and a vertical edge
    if (kind == 5) w[1] = {w[0].x + 256, w[0].y, w[1].z, w[1].invW};  // a 1-pixel edge on a row of samples
    if (kind == 6)  // anywhere the batch takes: its products are largest there
      for (WindowVertex& v : w) {
        v.x = coordinate(1 - kBatchSetupReach, kBatchSetupReach - 1);
        v.y = coordinate(1 - kBatchSetupReach, kBatchSetupReach - 1);
      }
  }

 private:
  std::int64_t coordinate(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng_);
  }
  std::mt19937 rng_;
};

void expectSameBits(float a, float b, const char* field) {
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b)) << field << ": " << a << " vs " << b;
}

void expectSamePlane(const ScreenPlane& a, const ScreenPlane& b, const char* field) {
  expectSameBits(a.a, b.a, field);
  expectSameBits(a.b, b.b, field);
  expectSameBits(a.c, b.c, field);
}

void expectSamePlane(const ScreenGradient& a, const ScreenGradient& b, const char* field) {
  expectSameBits(a.a, b.a, field);
  expectSameBits(a.b, b.b, field);
}

/// The setup of a batch of `count` triangles that `next` makes, their vertices kept in `w`.
template <class Next>
TriangleBatchSetup setUpBatch(Next next, int count, const ViewportTransform& vp, CullMode cull, FrontFace frontFace,
                              WindowVertex (&w)[kTriangleBatch][3]) {
  TriangleBatch batch;
  for (int t = 0; t < count; ++t) {
    next(w[t]);
    batch.add(w[t][0], w[t][1], w[t][2]);
  }
  TriangleBatchSetup setup;
  setupTriangleBatch(batch, vp, cull, frontFace, setup);
  return setup;
}

/// What the batch must find as the record's quad window lanes: the pixels of the 4x4 window at
/// the bounds' even corner whose samples pass all three integer edge functions, when the
/// bounds fit the window; else 0 (the backend tests).
QuadWindowLanes expectedWindowLanes(const RasterPrimitive& t) {
  const std::int64_t x0 = t.minX & ~1, y0 = t.minY & ~1;
  if (t.maxX - x0 >= 4 || t.maxY - y0 >= 4) return 0;
  QuadWindowLanes lanes = 0;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) {
      const std::int64_t x = x0 + column, y = y0 + row;
      if (x < t.minX || x > t.maxX || y < t.minY || y > t.maxY) continue;
      bool inside = true;
      for (int e = 0; e < 3; ++e)
        inside = inside && t.edgeA[e] * (x * 256 + 128) + t.edgeB[e] * (y * 256 + 128) + t.edgeC[e] >= 0;
      if (inside) lanes |= static_cast<QuadWindowLanes>(1u << quadWindowLane(column, row));
    }
  return lanes;
}

void expectSameRecord(const FullRecord& batchedRecord, const FullRecord& singleRecord) {
  const RasterPrimitive &batched = batchedRecord.primitive, &single = singleRecord.primitive;
  EXPECT_EQ(batched.kind, single.kind);
  EXPECT_EQ(batched.frontFacing, single.frontFacing);
  EXPECT_EQ(batched.primitiveId, single.primitiveId);
  EXPECT_EQ(batched.draw, single.draw);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(batched.edgeA[e], single.edgeA[e]) << "edge " << e;
    EXPECT_EQ(batched.edgeB[e], single.edgeB[e]) << "edge " << e;
    EXPECT_EQ(batched.edgeC[e], single.edgeC[e]) << "edge " << e;
  }
  EXPECT_EQ(batched.minX, single.minX);
  EXPECT_EQ(batched.maxX, single.maxX);
  EXPECT_EQ(batched.minY, single.minY);
  EXPECT_EQ(batched.maxY, single.maxY);
  expectSameBits(batched.refX, single.refX, "refX");
  expectSameBits(batched.refY, single.refY, "refY");
  expectSamePlane(batchedRecord.linear.linearB1, singleRecord.linear.linearB1, "linearB1");
  expectSamePlane(batchedRecord.linear.linearB2, singleRecord.linear.linearB2, "linearB2");
  expectSamePlane(batchedRecord.varyings.perspB1, singleRecord.varyings.perspB1, "perspB1");
  expectSamePlane(batchedRecord.varyings.perspB2, singleRecord.varyings.perspB2, "perspB2");
  expectSamePlane(batched.invW, single.invW, "invW");
  expectSamePlane(batched.depth, single.depth, "depth");
  EXPECT_EQ(batched.viewport, single.viewport);
  // The one field setupTriangle leaves to the backend, as the batch may (where few of its
  // triangles are small).
  EXPECT_EQ(single.windowLanes, 0);
  if (batched.windowLanes != 0) {
    EXPECT_EQ(batched.windowLanes, expectedWindowLanes(single));
  }
}

TEST(PipelineTriangleBatchSetup, EachLaneKeepsAndWritesWhatSetupTriangleDoes) {
  PipelineState state;
  PipelineKernels kernels;
  kernels.record = {true, true};  // records with every part, so that all planes are compared
  DrawContext draw;
  draw.state = &state;
  draw.kernels = &kernels;
  const ViewportTransform vp = scissoredViewport();
  TriangleSource source(7);
  int kept = 0, culled = 0, windowed = 0;
  for (const CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front})
    for (const FrontFace frontFace : {FrontFace::CounterClockwise, FrontFace::Clockwise})
      for (int round = 0; round < 400; ++round) {
        // Full batches, and a short one now and then (lanes past the count keep old triangles).
        const int count = round % 9 == 8 ? 1 + round % kTriangleBatch : kTriangleBatch;
        WindowVertex w[kTriangleBatch][3];
        const TriangleBatchSetup setup =
            setUpBatch([&](WindowVertex (&v)[3]) { source.next(v); }, count, vp, cull, frontFace, w);
        for (int t = 0; t < count; ++t) {
          const SetupVertex v[3] = {{{0.0f, 0.0f, 0.0f, 1.0f}, nullptr},
                                    {{0.0f, 0.0f, 0.0f, 1.0f}, nullptr},
                                    {{0.0f, 0.0f, 0.0f, 1.0f}, nullptr}};
          FullRecord single;
          const std::uint32_t id = static_cast<std::uint32_t>(round * kTriangleBatch + t);
          const SetupResult result = setupTriangle(v, w[t], nullptr, draw, vp, cull, frontFace, id, nullptr, single.primitive);
          ASSERT_EQ(setup.kept[t], result == SetupResult::Rasterize) << "round " << round << " lane " << t;
          if (!setup.kept[t]) {
            ++culled;
            continue;
          }
          ++kept;
          FullRecord batched;
          writeBatchTriangle(setup, t, vp, draw, id, nullptr, batched.primitive);
          SCOPED_TRACE(testing::Message() << "round " << round << " lane " << t);
          expectSameRecord(batched, single);
          windowed += batched.primitive.windowLanes != 0;
        }
      }
  // Both outcomes were exercised in numbers.
  EXPECT_GT(kept, 4000);
  EXPECT_GT(culled, 4000);
  EXPECT_GT(windowed, 100);
}

TEST(PipelineTriangleBatchSetup, BatchesOfSmallTrianglesCarryTheirQuadWindowsCoverage) {
  PipelineState state;
  PipelineKernels kernels;
  DrawContext draw;
  draw.state = &state;
  draw.kernels = &kernels;
  const ViewportTransform vp = scissoredViewport();
  TriangleSource source(11);
  QuadWindowLanes lanesSeen = 0;
  for (int round = 0; round < 2000; ++round) {
    WindowVertex w[kTriangleBatch][3];
    const TriangleBatchSetup setup = setUpBatch([&](WindowVertex (&v)[3]) { source.nextSmall(v); }, kTriangleBatch,
                                                vp, CullMode::None, FrontFace::CounterClockwise, w);
    for (int t = 0; t < kTriangleBatch; ++t) {
      ASSERT_TRUE(setup.kept[t]);
      FullRecord record;
      writeBatchTriangle(setup, t, vp, draw, 0, nullptr, record.primitive);
      SCOPED_TRACE(testing::Message() << "round " << round << " lane " << t);
      EXPECT_EQ(record.primitive.windowLanes, expectedWindowLanes(record.primitive));
      EXPECT_NE(record.primitive.windowLanes, 0);  // it covers its pixel's sample
      lanesSeen |= record.primitive.windowLanes;
    }
  }
  for (int quad = 0; quad < 4; ++quad) EXPECT_NE((lanesSeen >> (4 * quad)) & 15, 0) << "quad " << quad;
}

}  // namespace
}  // namespace softgpu::detail
