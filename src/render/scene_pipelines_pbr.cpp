// SceneRenderer's PBR pipeline for opaque and blended materials.
#include "scene_pbr_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePbrPipeline> makePbrPipeline(Device& device, const PipelineState& state) {
  return std::make_unique<TypedScenePbrPipeline<ScenePbrShader<false>>>(device, state);
}

}  // namespace softgpu::render
