// The per-pixel stage instantiated for a shader type: interpolation of varyings from the
// primitive's planes, early or late depth test, the shader's fragment(), and color output,
// on one batch of 2x2 quads packed into SIMD lanes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "softgpu/detail/color_output.hpp"
#include "softgpu/detail/depth_stencil_test.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/quad_access.hpp"
#include "softgpu/detail/varying_interpolation.hpp"

namespace softgpu::detail {

// flatten: the shader and the lane math (std::experimental::simd's helpers, normalize, ...)
// are inlined into the kernel; without it g++ leaves some as calls passing whole vectors.
template <class S>
[[gnu::flatten]] void shadeQuadBatch(const RasterPrimitive& prim, const QuadBatch& batch, const AttachmentSet& attachments,
                    FragmentCounters& counters) {
  using VaryingsF = typename S::template Varyings<Lanes>;
  constexpr bool kEarlyDepth = !shaderWritesDepth<S>() && !shaderMayDiscard<S>();
  const DrawContext& draw = *prim.draw;
  const S& shader = *static_cast<const S*>(draw.shader);
  const PipelineState& state = *draw.state;

  const LaneLayout layout(batch);
  LaneMask live;
  live.copy_from(layout.covered.data(), stdx::element_aligned);
  const LaneInts xi(layout.x.data(), stdx::vector_aligned), yi(layout.y.data(), stdx::vector_aligned);
  const Lanes px = stdx::static_simd_cast<Lanes>(xi) + 0.5f;
  const Lanes py = stdx::static_simd_cast<Lanes>(yi) + 0.5f;
  const Lanes dx = px - prim.refX, dy = py - prim.refY;
  const Lanes depth = clamp(evaluatePlane(prim.depth, dx, dy), Lanes(prim.minDepth), Lanes(prim.maxDepth));

  if constexpr (kEarlyDepth) {
    live = depthTestLanes(state.depth, attachments.depth, batch, layout, depth, live);
    if (none(live)) return;
  }

  FragmentInput<Lanes, VaryingsF> in{};
  const Lanes invW = evaluatePlane(prim.invW, dx, dy);
  interpolateVaryings<S>(prim, dx, dy, invW, in.varyings);
  in.fragCoord = {px, py, depth, invW};
  in.frontFacing = prim.frontFacing;
  in.primitiveId = prim.primitiveId;

  FragmentOutput<Lanes, shaderColorOutputs<S>()> out{};
  out.depth = depth;
  shader.fragment(in, out);
  counters.fragmentsShaded += static_cast<std::uint64_t>(stdx::popcount(live));

  if constexpr (!kEarlyDepth) {
    live = live && !out.discarded;
    const Lanes finalDepth =
        shaderWritesDepth<S>() ? clamp(out.depth, Lanes(prim.minDepth), Lanes(prim.maxDepth)) : depth;
    live = depthTestLanes(state.depth, attachments.depth, batch, layout, finalDepth, live);
  }
  counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(live));
  if (none(live)) return;
  writeColorLanes(attachments, state, out.color, batch, layout, live);
}

}  // namespace softgpu::detail
