// The fragment stage on a multisampled target (Vulkan 28.4 "Multisampling" through 29.4
// "Multisample Coverage"), instantiated for a shader type next to the 1-sample kernel
// (fragment_kernel.hpp, which stays as it is). Per batch: the per-sample coverage ANDed
// with the sample mask; the shader once per pixel at its center (any sample covered) or,
// with sample shading, once per covered sample at the sample's position; then per sample
// plane: depth at the sample position, discard, alpha to coverage, the depth test and the
// color write, each on whole SIMD vectors through the plane-level functions.
#pragma once

#include <array>

#include "softgpu/detail/kernel_inlining.hpp"
#include "softgpu/detail/color_output.hpp"
#include "softgpu/detail/depth_stencil_test.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/fragment_invocation.hpp"
#include "softgpu/detail/sample_coverage.hpp"

namespace softgpu::detail {

/// Returns the lanes whose every sample was written (bit i = lane i), the pixels a later
/// fragment overwrote whole, as the 1-sample kernel's result means.
template <class S>
SOFTGPU_FLATTEN std::uint64_t shadeQuadBatchMultisample(const RasterPrimitive& prim, const QuadBatch& batch,
                                                         const AttachmentSet& attachments, FragmentCounters& counters) {
  constexpr bool kShaderAllowsEarlyDepth = hasEarlyFragmentTests<S>();
  const DrawContext& draw = *prim.draw;
  const S& shader = *static_cast<const S*>(draw.shader);
  const PipelineState& state = *draw.state;
  const MultisampleState& ms = state.multisample;
  const int samples = attachments.samples;
  const int rows = attachments.height;
  const SampleLocations& locations = standardSampleLocations(samples);
  // Alpha to coverage needs the shader's alpha before any depth write.
  const bool early = kShaderAllowsEarlyDepth && !ms.alphaToCoverageEnable;

  const LaneLayout layout(batch);
  const Lanes px = stdx::static_simd_cast<Lanes>(layout.x) + 0.5f;
  const Lanes py = stdx::static_simd_cast<Lanes>(layout.y) + 0.5f;
  const Lanes dx = px - prim.refX, dy = py - prim.refY;
  const auto offsetOf = [&](int s) {
    return vec2{locations.at[s].x / 16.0f - 0.5f, locations.at[s].y / 16.0f - 0.5f};
  };
  const auto sampleDepth = [&](vec2 o) { return clampToDepthRange(prim, evaluatePlane(prim.depth, dx + o.x, dy + o.y)); };

  // Lines and points are front-facing (Vulkan "Stencil Test").
  const StencilOpState& stencilFace = prim.frontFacing ? state.stencil.front : state.stencil.back;
  const std::uint32_t stencilReference = prim.draw->stencilReference[prim.frontFacing ? 0 : 1];

  std::array<LaneMask, kMaxSamples> covered;
  LaneMask anyCovered(false);
  for (int s = 0; s < samples; ++s) {
    covered[s] = (ms.sampleMask >> s) & 1u ? sampleLanes(batch, s, samples) : LaneMask(false);
    anyCovered = anyCovered || covered[s];
  }
  if (none(anyCovered)) return 0;
  LaneMask allWritten(true);
  SamplePlanes planes(batch, samples, rows);

  if (shadesPerSample(ms, samples)) {
    for (int s = 0; s < samples; ++s) {
      if (none(covered[s])) {
        allWritten = LaneMask(false);
        continue;
      }
      const SamplePlane& plane = planes[s];
      const vec2 o = offsetOf(s);
      const Lanes depth = sampleDepth(o);
      LaneMask live = covered[s];
      if (early) {
        live = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, plane.batch, plane.layout,
                                     depth, live);
        if (none(live)) {
          allWritten = LaneMask(false);
          continue;
        }
      }
      const auto out = runFragmentShader(shader, prim, px + o.x, py + o.y, dx + o.x, dy + o.y, depth, s,
                                         vec2{o.x + 0.5f, o.y + 0.5f});
      counters.fragmentsShaded += static_cast<std::uint64_t>(stdx::popcount(live));
      if (!early) {
        live = live && !out.discarded;
        if (ms.alphaToCoverageEnable) live = live && alphaToCoverageLanes(out.color[0].w, s, samples);
        const Lanes finalDepth = shaderWritesDepth<S>() ? clampToDepthRange(prim, out.depth) : depth;
        live = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, plane.batch, plane.layout,
                                     finalDepth, live);
      }
      counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(live));
      if (any(live)) writeColorLanes(attachments, state, out, plane.batch, plane.layout, live);
      allWritten = allWritten && live;
    }
    return laneBits(allWritten);
  }

  // Once per pixel: early depth per sample first, the shader at the pixel center, then the
  // remaining tests and the writes per sample.
  LaneMask live = anyCovered;
  if (early) {
    live = LaneMask(false);
    for (int s = 0; s < samples; ++s) {
      if (none(covered[s])) continue;
      const SamplePlane& plane = planes[s];
      covered[s] = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, plane.batch,
                                         plane.layout, sampleDepth(offsetOf(s)), covered[s]);
      live = live || covered[s];
    }
    if (none(live)) return 0;
  }
  const auto out = runFragmentShader(shader, prim, px, py, dx, dy, sampleDepth({0.0f, 0.0f}), 0, vec2{0.5f, 0.5f});
  counters.fragmentsShaded += static_cast<std::uint64_t>(stdx::popcount(live));
  LaneMask passed(false);
  for (int s = 0; s < samples; ++s) {
    if (none(covered[s])) {
      allWritten = LaneMask(false);
      continue;
    }
    const SamplePlane& plane = planes[s];
    LaneMask m = covered[s];
    if (!early) {
      m = m && !out.discarded;
      if (ms.alphaToCoverageEnable) m = m && alphaToCoverageLanes(out.color[0].w, s, samples);
      // A shader-written depth is the fragment's: the same for all of its samples.
      const Lanes finalDepth = shaderWritesDepth<S>() ? clampToDepthRange(prim, out.depth) : sampleDepth(offsetOf(s));
      m = depthStencilTestLanes(state, stencilFace, stencilReference, attachments.depth, plane.batch, plane.layout,
                                finalDepth, m);
    }
    passed = passed || m;
    allWritten = allWritten && m;
    if (any(m)) writeColorLanes(attachments, state, out, plane.batch, plane.layout, m);
  }
  counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(passed));
  return laneBits(allWritten);
}

}  // namespace softgpu::detail
