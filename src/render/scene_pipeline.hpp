// The pipelines of SceneRenderer behind one interface, so that each shading family is
// compiled in its own file (scene_pipelines_*.cpp: a shader type instantiates the whole
// pipeline, which is slow to compile) and new shading models (PBR, deferred G-buffer
// passes) plug in by adding a family.
#pragma once

#include <memory>

#include "shading/scene_shaders.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"

namespace softgpu::render {

/// One pipeline of one shader type, and how the per-draw uniforms reach it.
class ScenePipeline {
 public:
  virtual ~ScenePipeline() = default;
  virtual void bind(CommandBuffer& commands) const = 0;
  virtual void setUniforms(CommandBuffer& commands, const SceneUniforms& uniforms) const = 0;
};

template <Shader S> class TypedScenePipeline final : public ScenePipeline {
 public:
  TypedScenePipeline(Device& device, const PipelineState& state) : pipeline_(device.createPipeline<S>(state)) {}
  void bind(CommandBuffer& commands) const override { commands.bindPipeline(pipeline_); }
  void setUniforms(CommandBuffer& commands, const SceneUniforms& uniforms) const override {
    commands.setUniforms(S{uniforms});
  }

 private:
  Pipeline<S> pipeline_;
};

template <template <bool> class S>
std::unique_ptr<ScenePipeline> makeMaskedPipeline(bool mask, Device& device, const PipelineState& state) {
  if (mask) return std::make_unique<TypedScenePipeline<S<true>>>(device, state);
  return std::make_unique<TypedScenePipeline<S<false>>>(device, state);
}

/// Each family makes the pipelines of its modes; `mask` selects the alpha-mask variant.
std::unique_ptr<ScenePipeline> makePhongPipeline(bool mask, Device& device, const PipelineState& state);
std::unique_ptr<ScenePipeline> makeGouraudPipeline(bool mask, Device& device, const PipelineState& state);
std::unique_ptr<ScenePipeline> makeUnlitPipeline(bool mask, Device& device, const PipelineState& state);
std::unique_ptr<ScenePipeline> makeTexturePipeline(bool mask, Device& device, const PipelineState& state);
std::unique_ptr<ScenePipeline> makeNormalPipeline(Device& device, const PipelineState& state);
std::unique_ptr<ScenePipeline> makeIdPipeline(Device& device, const PipelineState& state);

}  // namespace softgpu::render
