// SceneRenderer's per-pixel Blinn-Phong pipelines (opaque and alpha-mask variants).
#include "scene_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePipeline> makePhongPipeline(bool mask, Device& device, const PipelineState& state) {
  return makeMaskedPipeline<ScenePhongShader>(mask, device, state);
}

}  // namespace softgpu::render
