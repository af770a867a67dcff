// The depth test of a batch's live lanes against the depth attachment (Vulkan 28.9
// "Depth Test"), with the depth write of the lanes that pass.
#pragma once

#include <bit>

#include "softgpu/detail/depth_compare.hpp"
#include "softgpu/detail/quad_access.hpp"
#include "softgpu/format.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// Depth test (and write, when it passes and writing is on) of the live lanes against the
/// depth attachment; returns the lanes that passed. D32F runs lane-parallel; D16 compares
/// at its own precision (Vulkan: depth is converted to the attachment format first).
inline LaneMask depthTestLanes(const DepthState& state, Image* depthImage, const QuadBatch& batch,
                               const LaneLayout& layout, const Lanes& depth, LaneMask live) {
  if (!state.testEnable || depthImage == nullptr) return live;
  if (depthImage->format() == Format::D32_FLOAT) {
    alignas(64) std::uint32_t stored[kLaneCount];
    loadQuads(*depthImage, batch, stored);
    live = live && compareDepth(state.compareOp, depth, std::bit_cast<Lanes>(stored));
    if (state.writeEnable) {
      const auto values = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(depth);
      storeQuads(*depthImage, batch, values.data(), live);
    }
    return live;
  }
  const Format format = depthImage->format();
  for (int lane = 0; lane < kLaneCount; ++lane) {
    if (!live[lane]) continue;
    std::byte* texel = depthImage->texel(layout.x[lane], layout.y[lane]);
    std::byte quantized[4];
    encodeDepth(format, depth[lane], quantized);
    const float fragment = decodeDepth(format, quantized);
    if (compareDepth(state.compareOp, fragment, decodeDepth(format, texel))) {
      if (state.writeEnable) encodeDepth(format, fragment, texel);
    } else {
      live[lane] = false;
    }
  }
  return live;
}

}  // namespace softgpu::detail
