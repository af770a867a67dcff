// SceneRenderer's per-vertex (Gouraud) Blinn-Phong pipelines (opaque and alpha-mask variants).
#include "scene_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePipeline> makeGouraudPipeline(bool mask, Device& device, const PipelineState& state) {
  return makeMaskedPipeline<SceneGouraudShader>(mask, device, state);
}

}  // namespace softgpu::render
