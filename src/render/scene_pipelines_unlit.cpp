// SceneRenderer's unlit (base color) and texture pipelines (opaque and alpha-mask variants).
#include "scene_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePipeline> makeUnlitPipeline(bool mask, Device& device, const PipelineState& state) {
  return makeMaskedPipeline<SceneUnlitShader>(mask, device, state);
}

std::unique_ptr<ScenePipeline> makeTexturePipeline(bool mask, Device& device, const PipelineState& state) {
  return makeMaskedPipeline<SceneTextureShader>(mask, device, state);
}

}  // namespace softgpu::render
