// The PBR pipelines of SceneRenderer (shading/scene_pbr_shader.hpp). They take their own
// uniforms (material maps, lights, environment, tone mapping), so they sit beside
// ScenePipeline rather than behind it; each variant is instantiated in its own .cpp
// (scene_pipelines_pbr.cpp, scene_pipelines_pbr_masked.cpp) so the two compile in parallel.
#pragma once

#include <memory>

#include "shading/scene_pbr_shader.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/device.hpp"

namespace softgpu::render {

class ScenePbrPipeline {
 public:
  virtual ~ScenePbrPipeline() = default;
  virtual void bind(CommandBuffer& commands) const = 0;
  virtual void setUniforms(CommandBuffer& commands, const ScenePbrUniforms& uniforms) const = 0;
};

template <Shader S> class TypedScenePbrPipeline final : public ScenePbrPipeline {
 public:
  TypedScenePbrPipeline(Device& device, const PipelineState& state) : pipeline_(device.createPipeline<S>(state)) {}
  void bind(CommandBuffer& commands) const override { commands.bindPipeline(pipeline_); }
  void setUniforms(CommandBuffer& commands, const ScenePbrUniforms& uniforms) const override {
    commands.setUniforms(S{uniforms});
  }

 private:
  Pipeline<S> pipeline_;
};

/// Opaque and blended materials.
std::unique_ptr<ScenePbrPipeline> makePbrPipeline(Device& device, const PipelineState& state);
/// Alpha-mask materials (a discarding shader, late depth test).
std::unique_ptr<ScenePbrPipeline> makePbrMaskedPipeline(Device& device, const PipelineState& state);

}  // namespace softgpu::render
