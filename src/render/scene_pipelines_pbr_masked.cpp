// SceneRenderer's PBR pipeline for alpha-mask materials.
#include "scene_pbr_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePbrPipeline> makePbrMaskedPipeline(Device& device, const PipelineState& state) {
  return std::make_unique<TypedScenePbrPipeline<ScenePbrShader<true>>>(device, state);
}

}  // namespace softgpu::render
