// The per-fragment tests against the depth/stencil attachment, in Vulkan's order: depth
// bounds ("Depth Bounds Test"), stencil ("Stencil Test"), depth ("Depth Test"), then the
// stencil update by the outcome and the depth write of the lanes that passed. All of it is
// lane-parallel: texels are loaded per quad, split into depth (in the format's own units) and
// stencil lanes, tested and recombined; only D32_FLOAT_S8_UINT splits its 8-byte texels in a
// per-lane loop.
#pragma once

#include <bit>

#include "softgpu/detail/depth_compare.hpp"
#include "softgpu/detail/quad_access.hpp"
#include "softgpu/format.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// The general path: every depth/stencil format, the bounds test and the stencil test and
/// update (see the file comment). Compiled once in the library (src/pipeline/fragment), not
/// into every shader's kernels: they inline only the D32F fast path below.
LaneMask depthStencilTestAllLanes(const PipelineState& state, const StencilOpState& face, std::uint32_t reference,
                                  Image& image, const QuadBatch& batch, const Lanes& depth, LaneMask live);

/// Depth bounds, stencil and depth test (and the writes) of the live lanes against the
/// depth/stencil attachment; returns the lanes that passed. `face` and `reference` are the
/// primitive's stencil face state and reference. D32F without bounds keeps its own short path.
inline LaneMask depthStencilTestLanes(const PipelineState& state, const StencilOpState& face, std::uint32_t reference,
                                      Image* depthImage, const QuadBatch& batch, const LaneLayout& layout,
                                      const Lanes& depth, LaneMask live) {
  if (depthImage == nullptr) return live;
  const DepthState& ds = state.depth;
  const bool stencilOn = state.stencil.testEnable && hasStencil(depthImage->format());
  if (!ds.testEnable && !stencilOn && !state.depthBounds.testEnable) return live;
  if (depthImage->format() != Format::D32_FLOAT || state.depthBounds.testEnable)
    return depthStencilTestAllLanes(state, face, reference, *depthImage, batch, depth, live);
  const LaneInts stored = loadQuadWords(*depthImage, batch, layout);
  live = live && compareDepth(ds.compareOp, depth, std::bit_cast<Lanes>(stored));
  if (ds.writeEnable) {
    // The lanes that failed (or are not covered) write back what they read.
    LaneInts merged = stored;
    stdx::where(toIntMask(live), merged) = std::bit_cast<LaneInts>(depth);
    storeWholeQuadWords(*depthImage, batch, merged);
  }
  return live;
}

}  // namespace softgpu::detail
