// The per-pixel stage instantiated for a shader type: interpolation of varyings from the
// primitive's planes, early or late depth test, the shader's fragment(), and color output,
// on one batch of 2x2 quads packed into SIMD lanes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "softgpu/detail/kernel_inlining.hpp"
#include "softgpu/detail/color_output.hpp"
#include "softgpu/detail/depth_stencil_test.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/fragment_invocation.hpp"
#include "softgpu/detail/quad_access.hpp"

namespace softgpu::detail {

/// The lanes' pixel centers relative to the primitive's reference point, and their window
/// depth from the depth plane, clamped to the viewport's range. The visibility pass of hidden
/// surface removal computes depth with this same function, so both paths test equal values.
/// Primitive: a RasterPrimitive, or the per-lane planes of several (MixedPlanes).
struct LaneGeometry {
  Lanes px, py, dx, dy, depth;

  template <class Primitive> LaneGeometry(const Primitive& prim, const LaneLayout& layout) {
    px = stdx::static_simd_cast<Lanes>(layout.x) + 0.5f;
    py = stdx::static_simd_cast<Lanes>(layout.y) + 0.5f;
    dx = px - prim.refX;
    dy = py - prim.refY;
    depth = clampToDepthRange(prim, evaluatePlane(prim.depth, dx, dy));
  }
};

/// The lanes of an early-tested primitive's batch that pass the fragment tests (which also
/// update depth and stencil): the visibility pass of hidden surface removal, which shades later
/// only what stays visible.
SOFTGPU_FLATTEN inline LaneMask testVisibility(const RasterPrimitive& prim, const QuadBatch& batch, const AttachmentSet& attachments,
                               FragmentCounters& counters) {
  const LaneLayout layout(batch);
  LaneMask live = layout.covered;
  const LaneGeometry lanes(prim, layout);
  const DrawContext& draw = *prim.draw;
  const PipelineState& state = *draw.state;
  const StencilOpState& face = prim.frontFacing ? state.stencil.front : state.stencil.back;
  live = depthStencilTestLanes(state, face, draw.stencilReference[prim.frontFacing ? 0 : 1], attachments.depth, batch,
                               layout, lanes.depth, live);
  counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(live));
  return live;
}

/// A fragment kernel's work on one batch; returns the lanes whose fragments were written (bit
/// i = lane i). Primitive: the batch's RasterPrimitive, or the per-lane planes of several
/// (MixedPlanes). kDepthResolved: the batch holds only fragments that the visibility pass
/// (testVisibility) found visible, whose depth test and write are done: shade and write color.
template <class S, bool kDepthResolved, class Primitive>
[[gnu::always_inline]] inline std::uint64_t shadeQuads(const Primitive& prim, const QuadBatch& batch,
                                                       const AttachmentSet& attachments, FragmentCounters& counters) {
  constexpr bool kEarlyDepth = hasEarlyFragmentTests<S>();
  static_assert(!kDepthResolved || kEarlyDepth, "only early-tested shaders are shaded after a visibility pass");
  const DrawContext& draw = *prim.draw;
  const S& shader = *static_cast<const S*>(draw.shader);
  const PipelineState& state = *draw.state;

  const LaneLayout layout(batch);
  LaneMask live = layout.covered;
  const LaneGeometry geometry(prim, layout);
  const Lanes &px = geometry.px, &py = geometry.py, &dx = geometry.dx, &dy = geometry.dy;
  const Lanes& depth = geometry.depth;
  // Lines and points are front-facing (Vulkan "Stencil Test").
  const StencilOpState& stencilFace = prim.frontFacing ? state.stencil.front : state.stencil.back;
  const std::uint32_t stencilReference = draw.stencilReference[prim.frontFacing ? 0 : 1];

  // Early fragment tests (depth bounds, stencil, depth) when the shader can change neither
  // the depth nor the coverage; otherwise they run after it.
  if constexpr (kEarlyDepth && !kDepthResolved) {
    live = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, batch, layout, depth, live);
    if (none(live)) return 0;
  }

  const auto out = runFragmentShader(shader, prim, px, py, dx, dy, depth);
  counters.fragmentsShaded += static_cast<std::uint64_t>(stdx::popcount(live));

  if constexpr (!kEarlyDepth) {
    live = live && !out.discarded;
    const Lanes finalDepth =
        shaderWritesDepth<S>() ? clampToDepthRange(prim, out.depth) : depth;
    live = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, batch, layout, finalDepth,
                                 live);
  }
  if constexpr (!kDepthResolved) counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(live));
  if (none(live)) return 0;
  writeColorLanes(attachments, state, out, batch, layout, live);
  return laneBits(live);
}

// flatten: the lane math (std::experimental::simd's helpers) is inlined into the kernel;
// without it g++ leaves some as calls passing whole vectors. The shader itself runs in
// runFragmentShader, one copy per shader type, and the general depth/stencil and color paths
// are the library's.
template <class S, bool kDepthResolved = false>
SOFTGPU_FLATTEN std::uint64_t shadeQuadBatch(const RasterPrimitive& prim, const QuadBatch& batch,
                                             const AttachmentSet& attachments, FragmentCounters& counters) {
  return shadeQuads<S, kDepthResolved>(prim, batch, attachments, counters);
}

}  // namespace softgpu::detail
