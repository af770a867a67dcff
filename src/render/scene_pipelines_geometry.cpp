// SceneRenderer's geometry views: world normals and triangle ids (also under the depth preview).
#include "scene_pipeline.hpp"

namespace softgpu::render {

std::unique_ptr<ScenePipeline> makeNormalPipeline(Device& device, const PipelineState& state) {
  return std::make_unique<TypedScenePipeline<SceneNormalShader>>(device, state);
}

std::unique_ptr<ScenePipeline> makeIdPipeline(Device& device, const PipelineState& state) {
  return std::make_unique<TypedScenePipeline<SceneIdShader>>(device, state);
}

}  // namespace softgpu::render
