// Formats the --stats JSON line.
#include "stats_json.hpp"

#include <algorithm>
#include <cstdio>

namespace softgpu::cli {
namespace {

std::string milliseconds(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ms);
  return text;
}

std::string quoted(std::string_view text) {
  // Appending, not "\"" + std::string: g++ 12 warns falsely on that (-Wrestrict, GCC bug 105329).
  std::string json = "\"";
  json += text;
  json += '"';
  return json;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2.0;
}

}  // namespace

std::string formatStatsJson(const StatsReport& r) {
  const auto [minMs, maxMs] = std::minmax_element(r.frameMs.begin(), r.frameMs.end());
  const PipelineStatistics& s = r.statistics;
  std::string json = "{";
  const auto field = [&json](std::string_view name, const std::string& value) {
    if (json.size() > 1) json += ',';
    json += '"';
    json += name;
    json += "\":";
    json += value;
  };
  field("frames", std::to_string(r.frameMs.size()));
  field("median_ms", milliseconds(median(r.frameMs)));
  field("min_ms", milliseconds(*minMs));
  field("max_ms", milliseconds(*maxMs));
  std::vector<double> frontendMs, backendMs;
  for (const StageTimings& t : r.stageMs) {
    frontendMs.push_back(t.frontendMs);
    backendMs.push_back(t.backendMs);
  }
  field("frontend_ms", milliseconds(frontendMs.empty() ? 0.0 : median(std::move(frontendMs))));
  field("backend_ms", milliseconds(backendMs.empty() ? 0.0 : median(std::move(backendMs))));
  field("width", std::to_string(r.width));
  field("height", std::to_string(r.height));
  field("triangles", std::to_string(r.triangles));
  field("threads", std::to_string(r.threads));
  field("shading", quoted(r.shading));
  field("vertices_in", std::to_string(s.verticesIn));
  field("vertex_shader_invocations", std::to_string(s.vertexShaderInvocations));
  field("primitives_in", std::to_string(s.primitivesIn));
  field("primitives_invalid", std::to_string(s.primitivesInvalid));
  field("primitives_clipped", std::to_string(s.primitivesClipped));
  field("primitives_culled", std::to_string(s.primitivesCulled));
  field("primitives_rasterized", std::to_string(s.primitivesRasterized));
  field("fragments_shaded", std::to_string(s.fragmentsShaded));
  field("depth_test_passes", std::to_string(s.depthTestPasses));
  field("hiz_rejected_blocks", std::to_string(s.hiZRejectedBlocks));
  if (r.frame >= 0) field("frame", std::to_string(r.frame));
  if (const render::SceneStatistics* sc = r.scene) {
    field("scene_nodes", std::to_string(sc->nodes));
    field("scene_primitives", std::to_string(sc->primitives));
    field("scene_draws", std::to_string(sc->draws));
    field("scene_opaque_draws", std::to_string(sc->opaqueDraws));
    field("scene_transparent_draws", std::to_string(sc->transparentDraws));
    field("scene_culled", std::to_string(sc->culled));
    field("scene_pipeline_changes", std::to_string(sc->pipelineChanges));
    field("scene_material_changes", std::to_string(sc->materialChanges));
    field("scene_state_changes", std::to_string(sc->stateChanges));
    field("scene_state_changes_unsorted", std::to_string(sc->stateChangesUnsorted));
    field("scene_triangles_drawn", std::to_string(sc->triangles));
    field("scene_lights", std::to_string(sc->lights));
    field("scene_cameras", std::to_string(sc->cameras));
  }
  return json + "}";
}

}  // namespace softgpu::cli
