// The depth-only shader of shadow map passes (render/shadow_map.hpp): it transforms a
// caster's positions into the light's clip space and writes no color; the pipeline's depth
// test, depth bias and depth write do the rest.
#pragma once

#include "softgpu/shader.hpp"

namespace softgpu::render {

struct ShadowDepthShader {
  template <class F> struct Varyings {};
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  mat4 worldViewProjection;  ///< the light face's view-projection times the caster's world matrix

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = worldViewProjection * in.attribute(0);  // Float3 positions read w = 1
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>&) const {}
};

}  // namespace softgpu::render
