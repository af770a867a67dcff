// The executor: runs a command buffer's render passes through the frontend (per draw) and
// the backend (per tile, in parallel), and collects each draw's statistics.
#pragma once

#include <memory>
#include <vector>

#include "frame_arena.hpp"
#include "pipeline/frontend/draw_frontend.hpp"
#include "pipeline/raster/quad_emitter.hpp"
#include "pipeline/raster/tile_bins.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/device.hpp"
#include "softgpu/statistics.hpp"
#include "thread_pool.hpp"

namespace softgpu::detail {

class Executor : private BinFlusher {
 public:
  Executor(int threads, int tileSize, bool hiddenSurfaceRemoval);
  /// Executes the commands; drawStatistics gets one entry per draw.
  void execute(const CommandBuffer& commands, std::vector<PipelineStatistics>& drawStatistics, StageTimings& timings);
  int threadCount() const { return pool_.size(); }

 private:
  /// The inputs of a draw with the current bindings (params left for the caller).
  DrawInput drawInput(const PipelineBase& pipeline, const void* uniforms, std::uint32_t drawIndex,
                      const std::array<VertexStream, kMaxVertexBindings>& streams, const IndexSource& indices,
                      const command::BeginRendering& pass, const std::uint32_t (&dynamicStencilReference)[2]);
  /// Renders every tile of the current pass with what the bins hold (the pass's clears the
  /// first time, loads after a flush) and adds the fragment counts to the statistics.
  /// `passEnds`: the pass's last rendering, which applies its store ops (an earlier flush
  /// stores everything, as the rest of the pass loads it back).
  void renderBins(bool passEnds);
  /// Mid-pass: renders and empties the bins (BinFlusher).
  void flushBins() override;

  ThreadPool pool_;
  int tileSize_;
  FrameArena arena_;  ///< per-pass data of the submitting thread (draw contexts, shaded vertices)
  TileBins bins_;
  std::vector<std::vector<FragmentCounters>> countersByWorker_;
  std::vector<TileState> tileStateByWorker_;
  // The pass being executed, for renderBins.
  const command::BeginRendering* pass_ = nullptr;
  std::vector<PipelineStatistics>* drawStatistics_ = nullptr;
  bool passFlushed_ = false;  ///< the bins were rendered before: later renders load, not clear
  double flushMs_ = 0.0;      ///< backend time spent in flushes (inside frontend calls)
};

}  // namespace softgpu::detail
