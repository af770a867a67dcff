// Pipeline objects: baked fixed-function state plus the stage kernels instantiated for one
// shader type. Creating Pipeline<S> is where the shader is compiled into the pipeline.
#pragma once

#include <memory>
#include <typeindex>

#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/fragment_kernel.hpp"
#include "softgpu/detail/mixed_fragment_kernel.hpp"
#include "softgpu/detail/multisample_fragment_kernel.hpp"
#include "softgpu/detail/vertex_kernel.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/shader.hpp"

namespace softgpu {

/// The type-erased part of a pipeline that command buffers record.
class PipelineBase {
 public:
  const PipelineState& state() const { return data_->state; }
  const detail::PipelineKernels& kernels() const { return data_->kernels; }
  /// The shader object given at creation: the uniforms until setUniforms replaces them.
  const void* initialShader() const { return data_->shader.get(); }
  std::type_index shaderType() const { return data_->shaderType; }

 protected:
  struct Data {
    PipelineState state;
    detail::PipelineKernels kernels;
    std::shared_ptr<const void> shader;
    std::type_index shaderType = typeid(void);
  };
  /// Checks the state (throws ApiError naming the bad field); implemented in src/pipeline.
  static void validate(const PipelineState& state);
  /// Checks the color blend state for a shader with `colorOutputs` outputs that does or does
  /// not write a second source (dual-source blending); in src/pipeline/color_blend_validation.cpp.
  static void validateColorBlend(const PipelineState& state, int colorOutputs, bool dualSourceBlend);
  std::shared_ptr<const Data> data_;
};

template <Shader S> class Pipeline : public PipelineBase {
 public:
  Pipeline(const PipelineState& state, const S& shader) {
    constexpr int kFloats = detail::varyingFloatCount<S>();
    static_assert(kFloats <= detail::kMaxVaryingFloats, "too many varyings");
    static_assert(sizeof(typename S::template Varyings<float>) % sizeof(float) == 0 ||
                      std::is_empty_v<typename S::template Varyings<float>>,
                  "Varyings<float> must hold only float members");
    validate(state);
    validateColorBlend(state, detail::shaderColorOutputs<S>(), detail::shaderDualSourceBlend<S>());
    auto data = std::make_shared<Data>();
    data->state = state;
    data->kernels.vertex = &detail::shadeVertices<S>;
    // The 1-sample kernel unless the state needs per-sample work (see MultisampleState);
    // hidden surface removal (fragmentVisible) works per pixel, so only with that kernel.
    const MultisampleState& ms = state.multisample;
    const bool perSample = ms.rasterizationSamples > 1 || ms.alphaToCoverageEnable || (ms.sampleMask & 1u) == 0;
    data->kernels.fragment = perSample ? &detail::shadeQuadBatchMultisample<S> : &detail::shadeQuadBatch<S>;
    if constexpr (detail::hasEarlyFragmentTests<S>())
      if (!perSample) data->kernels.fragmentVisible = &detail::shadeQuadBatch<S, true>;
    if constexpr (detail::shaderIndependentLanes<S>())
      if (!perSample) data->kernels.fragmentMixed = &detail::shadeMixedQuadBatch<S>;
    data->kernels.overwrittenAttachments = detail::overwrittenAttachments(state, detail::shaderColorOutputs<S>());
    data->kernels.varyingFloats = kFloats;
    data->kernels.record = detail::recordLayoutOf<S>();
    data->kernels.writesViewportIndex = detail::shaderWritesBuiltins<S>();
    for (int k = 0; k < kFloats; ++k) data->kernels.interpolation[k] = detail::interpolationOf<S>(k);
    data->shader = std::make_shared<const S>(shader);
    data->shaderType = typeid(S);
    data_ = std::move(data);
  }
};

}  // namespace softgpu
