// Batches of several primitives' pixels, for shaders that declare independentLanes
// (src/pipeline/raster/mixed_quad_emitter.hpp, include/softgpu/detail/mixed_fragment_kernel.hpp).
// The emitter puts small triangles' quads in one batch while no pixel is covered twice, and
// ends a batch where one is, where it is full, or where the facing changes. Through the
// public API, a shader with independentLanes renders every image bit for bit as its twin
// without it: grids of 2-pixel triangles with perspective, noperspective and flat varyings
// and both facings, a second grid over the first in the same draw (pixels covered twice),
// with blending, and with large triangles among them that hidden surface removal defers.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "pipeline/raster/mixed_quad_emitter.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

// --- the emitter ---------------------------------------------------------------------------

struct ShadedQuad {
  std::int32_t x, y;
  int coverage;
  bool operator==(const ShadedQuad&) const = default;
};
struct ShadedBatch {
  bool mixed = false;  ///< by the mixed kernel, else by the 1-sample one
  std::vector<ShadedQuad> quads;
  std::vector<std::pair<const detail::RasterPrimitive*, std::uint32_t>> lanesOf;
};
std::vector<ShadedBatch> shadedBatches;

ShadedBatch quadsOf(const detail::QuadBatch& batch) {
  ShadedBatch shaded;
  for (int q = 0; q < batch.count; ++q) shaded.quads.push_back({batch.x[q], batch.y[q], batch.coverage[q]});
  return shaded;
}

/// A mixed kernel that records what it is given.
std::uint64_t recordBatch(const detail::MixedQuadBatch& batch, const detail::AttachmentSet&,
                          detail::FragmentCounters&) {
  ShadedBatch shaded = quadsOf(batch.quads);
  shaded.mixed = true;
  for (int p = 0; p < batch.primitiveCount; ++p) shaded.lanesOf.emplace_back(batch.primitives[p], batch.lanesOf[p]);
  shadedBatches.push_back(shaded);
  return 0;
}

/// The 1-sample kernel, which shades a batch of one primitive: recorded likewise.
std::uint64_t recordOnePrimitive(const detail::RasterPrimitive& primitive, const detail::QuadBatch& batch,
                                 const detail::AttachmentSet&, detail::FragmentCounters&) {
  ShadedBatch shaded = quadsOf(batch);
  std::uint32_t lanes = 0;
  for (int q = 0; q < batch.count; ++q) lanes |= std::uint32_t{batch.coverage[q]} << (4 * q);
  shaded.lanesOf.emplace_back(&primitive, lanes);
  shadedBatches.push_back(shaded);
  return 0;
}

class MixedQuadEmitterTest : public ::testing::Test {
 protected:
  MixedQuadEmitterTest() {
    shadedBatches.clear();
    draw.draw = &context;
    draw.kernel = &recordOnePrimitive;
    draw.mixedKernel = &recordBatch;
    draw.overwrites = true;
  }
  detail::RasterPrimitive triangle(bool frontFacing = true) const {
    detail::RasterPrimitive p;
    p.draw = &context;
    p.frontFacing = frontFacing;
    return p;
  }
  void emit(const detail::RasterPrimitive& p, std::int32_t x, std::int32_t y, std::uint32_t lanes) {
    emitter.emit(p, {x, y, lanes}, draw, counters);
  }

  detail::DrawContext context;
  detail::DrawInTile draw;
  detail::TileState tile;
  detail::AttachmentSet attachments;
  detail::FragmentCounters counters;
  detail::MixedQuadEmitter emitter{attachments, tile};
};

TEST_F(MixedQuadEmitterTest, TrianglesMeetingInAQuadShareItUntilAPixelIsCoveredAgain) {
  const detail::RasterPrimitive a = triangle(), b = triangle(), c = triangle();
  emit(a, 10, 20, 0b0011);              // the top row of the quad at (10, 20)
  emit(b, 10, 20, 0b1100 | 0b0011'0000);  // its bottom row, and the top row of the quad at (12, 20)
  EXPECT_TRUE(shadedBatches.empty()) << "nothing is shaded before the batch ends";
  emit(c, 12, 20, 0b0001);  // pixel (12, 20) again: a's and b's fragments go first
  ASSERT_EQ(shadedBatches.size(), 1u);
  EXPECT_TRUE(shadedBatches[0].mixed);
  EXPECT_EQ(shadedBatches[0].quads, (std::vector<ShadedQuad>{{10, 20, 0b1111}, {12, 20, 0b0011}}));
  EXPECT_EQ(shadedBatches[0].lanesOf,
            (std::vector<std::pair<const detail::RasterPrimitive*, std::uint32_t>>{{&a, 0b0011}, {&b, 0b0011'1100}}));
  emitter.flush();
  ASSERT_EQ(shadedBatches.size(), 2u);
  EXPECT_FALSE(shadedBatches[1].mixed) << "one primitive needs no planes per lane";
  EXPECT_EQ(shadedBatches[1].quads, (std::vector<ShadedQuad>{{12, 20, 0b0001}}));
  EXPECT_EQ(shadedBatches[1].lanesOf,
            (std::vector<std::pair<const detail::RasterPrimitive*, std::uint32_t>>{{&c, 0b0001}}));
  emitter.flush();
  EXPECT_EQ(shadedBatches.size(), 2u) << "an empty batch is not shaded";
}

TEST_F(MixedQuadEmitterTest, ABatchEndsWhenItsQuadsAreFullOrTheFacingChanges) {
  // One quad each, all at different places: kQuadsPerBatch to a batch.
  std::vector<detail::RasterPrimitive> front(detail::kQuadsPerBatch + 1, triangle());
  for (int i = 0; i <= detail::kQuadsPerBatch; ++i) emit(front[i], 2 * i, 0, 0b1001);
  ASSERT_EQ(shadedBatches.size(), 1u);
  EXPECT_EQ(shadedBatches[0].quads.size(), static_cast<std::size_t>(detail::kQuadsPerBatch));
  EXPECT_EQ(shadedBatches[0].lanesOf.back().second, 0b1001u << (4 * (detail::kQuadsPerBatch - 1)));
  const detail::RasterPrimitive back = triangle(false);
  emit(back, 0, 8, 0b0110);  // another place, but back-facing
  ASSERT_EQ(shadedBatches.size(), 2u);
  EXPECT_EQ(shadedBatches[1].quads, (std::vector<ShadedQuad>{{2 * detail::kQuadsPerBatch, 0, 0b1001}}));
  emitter.flush();
  ASSERT_EQ(shadedBatches.size(), 3u);
  EXPECT_EQ(shadedBatches[2].lanesOf.front().first, &back);
}

// --- through the public API ----------------------------------------------------------------

/// Perspective, noperspective and flat varyings and the facing in the color; alpha below 1
/// so that blending shows the order of fragments. kIndependent: whether it declares
/// independentLanes (which it may: it reads nothing of a lane's neighbours, nor primitiveId).
template <bool kIndependent> struct TwinShader {
  static constexpr bool independentLanes = kIndependent;
  template <class F> struct Varyings {
    vec4T<F> perspective;
    F linear, flat;
  };
  static constexpr std::array<Interpolation, 6> interpolation{
      Interpolation::Perspective, Interpolation::Perspective, Interpolation::Perspective,
      Interpolation::Perspective, Interpolation::NoPerspective, Interpolation::Flat};

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    const vec4 a = in.attribute(1);
    return {a, a.x * a.y, a.z - a.w};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec4T<F>& p = in.varyings.perspective;
    const F facing = in.frontFacing ? F(0.25f) : F(0.75f);
    out.color[0] = {p.x + in.varyings.linear * F(0.5f), p.y * facing + in.fragCoord.w * F(0.01f),
                    p.z + in.varyings.flat, p.w * F(0.5f) + F(0.25f)};
  }
};

constexpr int kSize = 96;  // tiles of 64 pixels: windows cross tile borders

/// A grid of cells of about 2 pixels starting at `offset`, its inner vertices jittered, each
/// cell split along a random diagonal, random depth, w and payload per vertex; a fifth of the
/// cells wound the other way (back-facing). `twice`: each cell drawn again right after itself
/// with other payloads, so that the same pixels come twice within a batch's reach.
void appendGrid(std::mt19937& rng, double offset, double z0, std::vector<ptest::Vertex>& out, bool twice = false) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kCells = kSize / 2 - 1;
  std::vector<ptest::Vertex> v((kCells + 1) * (kCells + 1));
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i) {
      const bool inner = i > 0 && j > 0 && i < kCells && j < kCells;
      const double x = offset + 2.0 * i + (inner ? unit(rng) * 0.8 - 0.4 : 0.0);
      const double y = offset + 2.0 * j + (inner ? unit(rng) * 0.8 - 0.4 : 0.0);
      const double w = std::ldexp(1.0, static_cast<int>(rng() % 3));  // 1, 2 or 4: exact clip positions
      const auto payload = [&] { return static_cast<float>(unit(rng)); };
      v[j * (kCells + 1) + i] = {ptest::windowToClip(std::round(x * 256) / 256, std::round(y * 256) / 256, kSize, kSize,
                                                     z0 + 0.1 * unit(rng), w),
                                 {payload(), payload(), payload(), payload()}};
    }
  for (int j = 0; j < kCells; ++j)
    for (int i = 0; i < kCells; ++i) {
      const ptest::Vertex a = v[j * (kCells + 1) + i], b = v[j * (kCells + 1) + i + 1];
      const ptest::Vertex c = v[(j + 1) * (kCells + 1) + i + 1], d = v[(j + 1) * (kCells + 1) + i];
      std::array<ptest::Vertex, 6> cell = rng() % 2 ? std::array{a, b, c, a, c, d} : std::array{a, b, d, b, c, d};
      if (rng() % 5 == 0) {
        std::swap(cell[1], cell[2]);
        std::swap(cell[4], cell[5]);
      }
      out.insert(out.end(), cell.begin(), cell.end());
      if (twice)
        for (ptest::Vertex vertex : cell) {
          vertex.attribute = {vertex.attribute.w, vertex.attribute.z, vertex.attribute.y, vertex.attribute.x};
          out.push_back(vertex);
        }
    }
}

/// A triangle of window pixels large enough to be deferred, at NDC depth z.
void appendLarge(double x, double y, double size, double z, std::vector<ptest::Vertex>& out) {
  for (const dvec2 p : {dvec2{x, y}, dvec2{x + size, y}, dvec2{x, y + size}})
    out.push_back({ptest::windowToClip(p.x, p.y, kSize, kSize, z), {0.9f, 0.1f, 0.4f, 0.8f}});
}

/// One draw after another in one pass, each with its state and vertices.
struct TwinDraw {
  PipelineState state;
  std::vector<ptest::Vertex> vertices;
};

template <bool kIndependent> ptest::Frame renderTwin(std::span<const TwinDraw> draws) {
  Device& device = ptest::sharedDevice();
  std::vector<Pipeline<TwinShader<kIndependent>>> pipelines;
  std::vector<Buffer> buffers;
  for (const TwinDraw& d : draws) {
    PipelineState state = d.state;
    state.vertexLayout = ptest::standardLayout();
    pipelines.push_back(device.createPipeline<TwinShader<kIndependent>>(state, {}));
    buffers.push_back(Buffer::fromVector(d.vertices));
  }
  return ptest::runPass(device, ptest::TargetSpec::sized(kSize, kSize, Format::D32_FLOAT), [&](CommandBuffer& cb) {
    for (std::size_t i = 0; i < draws.size(); ++i) {
      cb.bindPipeline(pipelines[i]);
      cb.bindVertexBuffer(0, buffers[i]);
      cb.draw(static_cast<std::uint32_t>(draws[i].vertices.size()));
    }
  });
}

void expectTwinsAgree(std::span<const TwinDraw> draws, const std::string& what) {
  const ptest::Frame mixed = renderTwin<true>(draws), alone = renderTwin<false>(draws);
  ASSERT_EQ(mixed.color.size(), alone.color.size());
  EXPECT_GT(mixed.countNot(vec4{0.0f}), kSize * kSize * 3 / 4) << what << ": the grid covers the target";
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      ASSERT_EQ(std::memcmp(&mixed.at(x, y), &alone.at(x, y), sizeof(vec4)), 0) << what << ": color at " << x << "," << y;
      ASSERT_EQ(std::memcmp(&mixed.depth[y * kSize + x], &alone.depth[y * kSize + x], sizeof(float)), 0)
          << what << ": depth at " << x << "," << y;
    }
  EXPECT_EQ(mixed.total().fragmentsShaded, alone.total().fragmentsShaded) << what;
  EXPECT_EQ(mixed.total().depthTestPasses, alone.total().depthTestPasses) << what;
}

PipelineState twinState(bool blend) {
  PipelineState state = ptest::standardState();
  state.depth = {true, true, CompareOp::LessOrEqual};
  if (blend) state.colorBlend.attachments[0] = ColorBlendAttachment::alpha();
  return state;
}

TEST(PipelineMixedBatches, GridsOfTinyTrianglesRenderAsWithOneTriangleABatch) {
  for (const bool blend : {false, true}) {
    std::mt19937 rng(blend ? 11 : 12);
    TwinDraw draw{twinState(blend), {}};
    appendGrid(rng, 1.0, 0.3, draw.vertices);
    appendGrid(rng, 2.0, 0.25, draw.vertices, true);  // over the first, one pixel down and right
    expectTwinsAgree({&draw, 1}, blend ? "blended" : "opaque");
  }
}

TEST(PipelineMixedBatches, TinyTrianglesAmongDeferredOnesRenderAsWithOneTriangleABatch) {
  // Hidden surface removal defers the large triangles; the tiny ones drawn after them release
  // the pixels they overwrite, and those drawn before are shaded before they are tested. A
  // blended draw after it must first have the deferred ones shaded.
  std::mt19937 rng(13);
  TwinDraw opaque{twinState(false), {}};
  appendLarge(4, 4, 60, 0.2, opaque.vertices);
  appendGrid(rng, 1.0, 0.15, opaque.vertices);
  appendLarge(30, 20, 70, 0.1, opaque.vertices);
  appendGrid(rng, 2.0, 0.05, opaque.vertices);
  appendLarge(0, 40, 90, 0.12, opaque.vertices);
  expectTwinsAgree({&opaque, 1}, "among deferred triangles");
  TwinDraw blended{twinState(true), {}};
  appendGrid(rng, 1.0, 0.0, blended.vertices);
  const TwinDraw draws[] = {opaque, blended};
  expectTwinsAgree(draws, "a blended draw after deferred triangles");
}

}  // namespace
}  // namespace softgpu
