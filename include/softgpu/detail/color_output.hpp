// Color output of a batch's live lanes: conversion to each attachment's format, the write
// mask, and the store.
#pragma once

#include <algorithm>
#include <bit>

#include "softgpu/detail/quad_access.hpp"
#include "softgpu/format.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// UNORM conversion of lanes as encodeColor does it: NaN and negatives to 0, round to
/// nearest even.
inline LaneInts unorm8Lanes(const Lanes& v) {
  const Lanes clamped = min(select(v > 0.0f, v, Lanes(0.0f)), Lanes(1.0f));
  return stdx::static_simd_cast<LaneInts>(stdx::nearbyint(clamped * 255.0f));
}

template <std::size_t Colors>
void writeColorLanes(const AttachmentSet& attachments, const PipelineState& state,
                     const std::array<vec4T<Lanes>, Colors>& colors, const QuadBatch& batch, const LaneLayout& layout,
                     const LaneMask& live) {
  const int count = std::min(attachments.colorCount, static_cast<int>(Colors));
  for (int a = 0; a < count; ++a) {
    Image* image = attachments.color[a];
    const std::uint8_t mask = state.colorWriteMask[a];
    if (image == nullptr || mask == 0) continue;
    const vec4T<Lanes>& c = colors[a];
    if (image->format() == Format::RGBA8_UNORM && mask == RGBA) {
      const LaneInts packed = unorm8Lanes(c.x) | (unorm8Lanes(c.y) << 8) | (unorm8Lanes(c.z) << 16) | (unorm8Lanes(c.w) << 24);
      const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(packed);
      storeQuads(*image, batch, texels.data(), live);
      continue;
    }
    for (int lane = 0; lane < kLaneCount; ++lane) {
      if (!live[lane]) continue;
      std::byte* texel = image->texel(layout.x[lane], layout.y[lane]);
      vec4 value{c.x[lane], c.y[lane], c.z[lane], c.w[lane]};
      if (mask != RGBA) {
        const vec4 old = decodeColor(image->format(), texel);
        for (int ch = 0; ch < 4; ++ch)
          if (!(mask & (1 << ch))) value[ch] = old[ch];
      }
      encodeColor(image->format(), value, texel);
    }
  }
}

}  // namespace softgpu::detail
