// The one-line JSON report of `softgpu render --stats`: frame times (whole frames and their
// frontend and backend halves), the frame's size and work, and the pipeline statistics of the
// last frame, in lpref's style (snake_case fields) so
// that the two programs' lines can be compared side by side.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "softgpu/render/scene_flattening.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu::cli {

struct StatsReport {
  std::vector<double> frameMs;  ///< wall time of each timed frame; not empty
  /// Frontend and backend time of each timed frame (MeshRenderer::stageTimings), one entry
  /// per entry of frameMs.
  std::vector<StageTimings> stageMs;
  int width = 0;
  int height = 0;
  std::size_t triangles = 0;
  int threads = 0;              ///< worker threads the device really uses
  std::string_view shading;     ///< a shading mode name (plain ASCII, needs no escaping)
  PipelineStatistics statistics;
  /// A glTF scene's flattening of the last frame (draws, culled, state changes), or null.
  const render::SceneStatistics* scene = nullptr;
  int frame = -1;  ///< the frame number of --frames, or -1
};

/// {"frames":N,"median_ms":...,"min_ms":...,"max_ms":...,"frontend_ms":...,"backend_ms":...,
///  "width":...,"height":...,"triangles":...,"threads":...,"shading":"...","vertices_in":...,...}
/// without a newline. frontend_ms and backend_ms are medians over the timed frames, each taken
/// on its own (so they need not add up to the median of the sums). A scene adds "frame" (with
/// --frames) and "scene_draws", "scene_culled", "scene_state_changes", ... (formatStatsJson).
std::string formatStatsJson(const StatsReport& report);

}  // namespace softgpu::cli
