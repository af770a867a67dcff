// The per-pixel stage instantiated for a shader type: interpolation of varyings from the
// primitive's planes, early or late depth test, the shader's fragment(), and color output,
// on one batch of 2x2 quads packed into SIMD lanes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "softgpu/detail/depth_compare.hpp"
#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

inline Lanes evaluatePlane(const ScreenPlane& p, const Lanes& dx, const Lanes& dy) {
  return p.a * dx + p.b * dy + p.c;
}

/// Pixel coordinates of the lanes of a batch; lanes past batch.count repeat quad 0 so that
/// every lane computes finite values.
struct LaneLayout {
  alignas(64) std::array<std::int32_t, kLaneCount> x{}, y{};
  alignas(64) std::array<bool, kLaneCount> covered{};

  explicit LaneLayout(const QuadBatch& batch) {
    for (int lane = 0; lane < kLaneCount; ++lane) {
      const int quad = lane / 4 < batch.count ? lane / 4 : 0;
      const int corner = lane % 4;
      x[lane] = batch.x[quad] + (corner & 1);
      y[lane] = batch.y[quad] + (corner >> 1);
      covered[lane] = lane / 4 < batch.count && ((batch.coverage[quad] >> corner) & 1);
    }
  }
};

/// Reads the 2x2 texels of every quad of the batch, 32 bits each, into lane order; lanes
/// past the batch read 0. Images keep a spare row, so a quad's far texels may lie past an edge.
inline void loadQuads(const Image& image, const QuadBatch& batch, std::uint32_t* out) {
  const std::size_t pitch = image.rowPitch();
  // Bounded explicitly: g++ 12 cannot see that count <= kQuadsPerBatch and warns of overflow.
  const int count = std::clamp(batch.count, 0, kQuadsPerBatch);
  for (int q = 0; q < count; ++q) {
    const std::byte* row = image.texel(batch.x[q], batch.y[q]);
    std::memcpy(out + 4 * q, row, 8);
    std::memcpy(out + 4 * q + 2, row + pitch, 8);
  }
  for (int lane = 4 * count; lane < kLaneCount; ++lane) out[lane] = 0;
}

/// Writes the live lanes' 32-bit texels back to their quads.
inline void storeQuads(Image& image, const QuadBatch& batch, const std::uint32_t* values, const LaneMask& live) {
  const std::size_t pitch = image.rowPitch();
  const std::uint64_t bits = laneBits(live);
  for (int q = 0; q < batch.count; ++q) {
    const unsigned quad = (bits >> (4 * q)) & 15u;
    if (quad == 0) continue;
    std::byte* row = image.texel(batch.x[q], batch.y[q]);
    if (quad == 15u) {
      std::memcpy(row, values + 4 * q, 8);
      std::memcpy(row + pitch, values + 4 * q + 2, 8);
      continue;
    }
    for (int corner = 0; corner < 4; ++corner)
      if (quad & (1u << corner))
        std::memcpy(row + (corner >> 1) * pitch + (corner & 1) * 4, values + 4 * q + corner, 4);
  }
}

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

// flatten: the shader and the lane math (std::experimental::simd's helpers, normalize, ...)
// are inlined into the kernel; without it g++ leaves some as calls passing whole vectors.
template <class S>
[[gnu::flatten]] void shadeQuadBatch(const RasterPrimitive& prim, const QuadBatch& batch, const AttachmentSet& attachments,
                    FragmentCounters& counters) {
  using VaryingsF = typename S::template Varyings<Lanes>;
  constexpr int kFloats = varyingFloatCount<S>();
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
  if constexpr (kFloats > 0) {
    const Lanes w = 1.0f / invW;
    const Lanes b1 = evaluatePlane(prim.perspB1, dx, dy) * w;
    const Lanes b2 = evaluatePlane(prim.perspB2, dx, dy) * w;
    Lanes l1 = b1, l2 = b2;
    constexpr bool kAnyLinear = [] {
      for (int k = 0; k < kFloats; ++k)
        if (interpolationOf<S>(k) == Interpolation::NoPerspective) return true;
      return false;
    }();
    if constexpr (kAnyLinear) {
      l1 = evaluatePlane(prim.linearB1, dx, dy);
      l2 = evaluatePlane(prim.linearB2, dx, dy);
    }
    static_assert(sizeof(VaryingsF) == kFloats * sizeof(Lanes), "Varyings<F> must hold only F members");
    Lanes* v = reinterpret_cast<Lanes*>(&in.varyings);
    const float* a = prim.attributes;
    [&]<int... K>(std::integer_sequence<int, K...>) {
      ((v[K] = interpolationOf<S>(K) == Interpolation::NoPerspective
                   ? a[K] + l1 * a[kFloats + K] + l2 * a[2 * kFloats + K]
                   : a[K] + b1 * a[kFloats + K] + b2 * a[2 * kFloats + K]),
       ...);
    }(std::make_integer_sequence<int, kFloats>{});
  }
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
