// The frontend of one draw: vertex fetch and shading (each distinct vertex once), primitive
// assembly, clipping, setup and binning into the pass's tiles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "../raster/tile_bins.hpp"
#include "runtime/frame_arena.hpp"
#include "runtime/thread_pool.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu::detail {

struct IndexSource {
  const std::byte* data = nullptr;
  std::size_t size = 0;  ///< bytes from the bound offset to the end of the buffer
  IndexType type = IndexType::U32;
};

struct DrawInput {
  const DrawContext* draw = nullptr;
  VertexFetch fetch;
  command::Draw params{};
  IndexSource indices;  ///< used when params.indexed
};

/// Renders what the bins hold and empties them: the frontend calls it between groups of a
/// draw's primitives once the setup records binned since the last flush outgrow the budget,
/// so that a pass of millions of triangles needs a bounded amount of record memory. The
/// result is the same as without flushing: every tile still sees its primitives in order.
class BinFlusher {
 public:
  virtual void flushBins() = 0;

 protected:
  ~BinFlusher() = default;
};

/// Where the frontend works: the pass's arena (for per-draw data, used by the calling thread
/// only), its bins (which own the primitives), the workers and the target size; with a
/// flusher, the record budget (bytes) past which it flushes the bins.
struct FrontendTarget {
  FrameArena& arena;
  TileBins& bins;
  ThreadPool& pool;
  int width = 0, height = 0;
  BinFlusher* flusher = nullptr;
  std::uint64_t recordBudget = 0;
};

/// Runs the frontend of one draw, in parallel over chunks of its vertices and primitives.
void runDrawFrontend(const DrawInput& input, FrontendTarget& target, PipelineStatistics& stats);

}  // namespace softgpu::detail
