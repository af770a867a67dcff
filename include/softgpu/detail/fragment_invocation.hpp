// One invocation of a shader's fragment() on a batch of lanes: interpolation of the varyings
// at the lanes' positions, the built-in inputs, and the call. Every fragment kernel of a
// pipeline (1-sample, after the visibility pass, multisampled per pixel and per sample)
// calls this one copy: the shader's whole call tree is inlined here (flatten) and nowhere
// else (noinline), so that a shader type is compiled once, not once per kernel and call site.
// The call costs a few stores per batch of lanes, nothing beside the shader's own work.
#pragma once

#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/kernel_inlining.hpp"
#include "softgpu/detail/varying_interpolation.hpp"

namespace softgpu::detail {

/// The shader at window position (x, y) = ref + (dx, dy), with window depth `depth`; sample
/// shading passes the sample's index and its position in the pixel. Primitive: the batch's
/// RasterPrimitive, or the per-lane planes of a batch of several (MixedPlanes).
template <class S, class Primitive>
[[gnu::noinline]] SOFTGPU_FLATTEN FragmentOutput<Lanes, shaderColorOutputs<S>()> runFragmentShader(
    const S& shader, const Primitive& prim, const Lanes& x, const Lanes& y, const Lanes& dx, const Lanes& dy,
    const Lanes& depth, int sampleId = 0, vec2 samplePosition = {0.5f, 0.5f}) {
  FragmentInput<Lanes, typename S::template Varyings<Lanes>> in{};
  const Lanes invW = evaluatePlane(prim.invW, dx, dy);
  interpolateVaryings<S>(prim, dx, dy, invW, in.varyings);
  in.fragCoord = {x, y, depth, invW};
  in.frontFacing = prim.frontFacing;
  in.primitiveId = prim.primitiveId;
  in.sampleId = sampleId;
  in.samplePosition = samplePosition;
  FragmentOutput<Lanes, shaderColorOutputs<S>()> out{};
  out.depth = depth;
  shader.fragment(in, out);
  return out;
}

}  // namespace softgpu::detail
