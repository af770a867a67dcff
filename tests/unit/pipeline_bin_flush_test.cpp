// Bin flushes (BinFlusher, src/pipeline/frontend/draw_frontend.hpp): once a pass's setup
// records outgrow the budget (64 MiB), the frontend has the tiles rendered with what is binned
// and goes on with empty bins. Through the public API: a draw big enough to flush mid-pass
// gives the image and depth of the same triangles drawn in two passes (the second loading
// what the first left, neither flushing), and the same with 1 and 3 threads; with the depth
// store op DontCare the flush still stores depth, which the rest of the pass tests against.
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 480, kH = 320;
// 420k kept triangles of 4 varying floats take 420k x 240 bytes of records: over the budget.
constexpr int kTriangles = 420000;

std::vector<Vertex> smallTriangles() {
  Rng rng(31);
  std::vector<Vertex> v;
  v.reserve(3 * kTriangles);
  for (int i = 0; i < kTriangles; ++i) {
    // Right triangles of 3 px legs on pixel corners: each covers whole pixels, none is culled.
    const double x = static_cast<double>(rng.range(0, kW - 4)), y = static_cast<double>(rng.range(0, kH - 4));
    const double z = rng.uniform(0.0, 1.0);
    const vec4 color{float(rng.unit()), float(rng.unit()), float(rng.unit()), 1.0f};
    v.push_back({windowToClip(x, y, kW, kH, z), color});
    v.push_back({windowToClip(x + 3, y, kW, kH, z), color});
    v.push_back({windowToClip(x, y + 3, kW, kH, z), color});
  }
  return v;
}

struct Images {
  std::vector<std::byte> color, depth;
  std::uint64_t rasterized = 0;
};

/// The triangles in `passes` passes of one draw each (the first clears, the others load); the
/// last pass stores depth by `lastDepthStore`.
Images render(Device& device, const std::vector<Vertex>& vertices, int passes,
              StoreOp lastDepthStore = StoreOp::Store) {
  PipelineState state = standardState();
  state.depth = {true, true, CompareOp::LessOrEqual};
  const Pipeline<AttributeShader> pipeline = device.createPipeline<AttributeShader>(state);
  const Buffer buffer = Buffer::fromVector(vertices);
  Image color(Format::RGBA8_UNORM, kW, kH), depth(Format::D32_FLOAT, kW, kH);
  CommandBuffer cb;
  const std::uint32_t perPass = static_cast<std::uint32_t>(vertices.size()) / passes;
  for (int p = 0; p < passes; ++p) {
    ClearValues clear;
    if (p == 0) {
      clear.color[0] = vec4{0.0f, 0.0f, 0.0f, 1.0f};
      clear.depth = 1.0f;
    }
    StoreOps store;
    if (p == passes - 1) store.depth = lastDepthStore;
    cb.beginRendering(RenderTarget::of(&color, &depth), clear, store);
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, buffer);
    cb.draw(perPass, 1, p * perPass);
    cb.endRendering();
  }
  const Fence fence = device.queue().submit(cb);
  fence.wait();
  Images out;
  out.color.assign(color.bytes().begin(), color.bytes().end());
  out.depth.assign(depth.bytes().begin(), depth.bytes().end());
  for (const PipelineStatistics& s : fence.drawStatistics()) out.rasterized += s.primitivesRasterized;
  return out;
}

TEST(BinFlush, AFlushedPassEqualsTheSameTrianglesInTwoPasses) {
  const std::vector<Vertex> vertices = smallTriangles();
  Device one(DeviceOptions{.threads = 1}), three(DeviceOptions{.threads = 3});
  const Images flushed = render(one, vertices, 1), twoPasses = render(one, vertices, 2),
               flushedThreads = render(three, vertices, 1);
  EXPECT_EQ(flushed.rasterized, static_cast<std::uint64_t>(kTriangles));
  EXPECT_EQ(twoPasses.rasterized, static_cast<std::uint64_t>(kTriangles));
  EXPECT_TRUE(flushed.color == twoPasses.color) << "color differs";
  EXPECT_TRUE(flushed.depth == twoPasses.depth) << "depth differs";
  EXPECT_TRUE(flushed.color == flushedThreads.color) << "color differs between 1 and 3 threads";
  EXPECT_TRUE(flushed.depth == flushedThreads.depth) << "depth differs between 1 and 3 threads";
  EXPECT_TRUE(render(one, vertices, 1, StoreOp::DontCare).color == flushed.color) << "color differs without depth store";
}

}  // namespace
}  // namespace softgpu::ptest
