// How the fragment stage reaches a batch's pixels: the lane layout of its quads, and loads
// and stores of the texels of whole 2x2 quads in an attachment.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>

#include "softgpu/detail/fragment_batch.hpp"
#include "softgpu/detail/lane_gather.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

/// Pixel coordinates and coverage of the lanes of a batch; lanes past batch.count repeat
/// quad 0 so that every lane computes finite values. Built in registers from the batch's
/// scalars: the rasterizer has just stored them one by one, and a vector load of values
/// stored piecewise a moment ago waits for the stores to retire (no store forwarding).
struct LaneLayout {
  LaneInts x, y;
  LaneMask covered;

  explicit LaneLayout(const QuadBatch& batch) {
    const LaneInts quadOfLane([](auto lane) { return static_cast<std::int32_t>(lane) >> 2; });
    const LaneInts cornerX([](auto lane) { return static_cast<std::int32_t>(lane) & 1; });
    const LaneInts cornerY([](auto lane) { return (static_cast<std::int32_t>(lane) >> 1) & 1; });
    const int count = std::clamp(batch.count, 0, kQuadsPerBatch);
    LaneInts quadX(batch.x[0]), quadY(batch.y[0]);
    std::uint64_t coverage = count > 0 ? batch.coverage[0] & 15u : 0;
    for (int q = 1; q < count; ++q) {
      const auto lanes = quadOfLane == q;
      stdx::where(lanes, quadX) = batch.x[q];
      stdx::where(lanes, quadY) = batch.y[q];
      coverage |= std::uint64_t{batch.coverage[q] & 15u} << (4 * q);
    }
    x = quadX + cornerX;
    y = quadY + cornerY;
    covered = laneMaskFromBits(coverage);
  }
};

/// Reads the 2x2 texels of every quad of the batch (Texel: an unsigned integer of the
/// texel's size, 32 bits for RGBA8 and D32F) into lane order; lanes past the batch read 0.
/// Images keep a spare row, so a quad's far texels may lie past an edge.
template <class Texel> void loadQuads(const Image& image, const QuadBatch& batch, Texel* out) {
  const std::size_t pitch = image.rowPitch();
  // Bounded explicitly: g++ 12 cannot see that count <= kQuadsPerBatch and warns of overflow.
  const int count = std::clamp(batch.count, 0, kQuadsPerBatch);
  for (int q = 0; q < count; ++q) {
    const std::byte* row = image.texel(batch.x[q], batch.y[q]);
    std::memcpy(out + 4 * q, row, 2 * sizeof(Texel));
    std::memcpy(out + 4 * q + 2, row + pitch, 2 * sizeof(Texel));
  }
  for (int lane = 4 * count; lane < kLaneCount; ++lane) out[lane] = 0;
}

/// The 32-bit texels (RGBA8, D32F) of every lane's pixel, read straight into lanes rather
/// than through memory, for the same reason LaneLayout is built in registers: two 64-bit
/// loads per quad with AVX-512 (lanes past the batch read 0), otherwise a gather (lanes past
/// the batch read quad 0). All quads of a batch lie in one tile, so the gather's offsets from
/// quad 0 fit 32 bits.
inline LaneInts loadQuadWords(const Image& image, const QuadBatch& batch, const LaneLayout& layout) {
#if defined(__AVX512F__)
  if constexpr (kLaneCount == 16) {
    const std::size_t pitch = image.rowPitch();
    const auto quad = [&](int q) {
      const std::byte* top = image.texel(batch.x[q], batch.y[q]);
      const __m128i upper = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(top));
      return _mm_castpd_si128(_mm_loadh_pd(_mm_castsi128_pd(upper), reinterpret_cast<const double*>(top + pitch)));
    };
    __m512i v = _mm512_setzero_si512();
    switch (batch.count) {
      default: v = _mm512_inserti32x4(v, quad(3), 3); [[fallthrough]];
      case 3: v = _mm512_inserti32x4(v, quad(2), 2); [[fallthrough]];
      case 2: v = _mm512_inserti32x4(v, quad(1), 1); [[fallthrough]];
      case 1: v = _mm512_inserti32x4(v, quad(0), 0); [[fallthrough]];
      case 0: break;
    }
    return LaneInts(v);
  }
#endif
  const LaneInts pitch(static_cast<std::int32_t>(image.rowPitch()));
  const LaneInts offset = (layout.y - batch.y[0]) * pitch + ((layout.x - batch.x[0]) << 2);
  return gatherWords<Lanes>(image.texel(batch.x[0], batch.y[0]), offset);
}

/// Writes the live lanes' texels back to their quads.
template <class Texel>
void storeQuads(Image& image, const QuadBatch& batch, const Texel* values, const LaneMask& live) {
  const std::size_t pitch = image.rowPitch();
  const std::uint64_t bits = laneBits(live);
  for (int q = 0; q < batch.count; ++q) {
    const unsigned quad = (bits >> (4 * q)) & 15u;
    if (quad == 0) continue;
    std::byte* row = image.texel(batch.x[q], batch.y[q]);
    if (quad == 15u) {
      std::memcpy(row, values + 4 * q, 2 * sizeof(Texel));
      std::memcpy(row + pitch, values + 4 * q + 2, 2 * sizeof(Texel));
      continue;
    }
    for (int corner = 0; corner < 4; ++corner)
      if (quad & (1u << corner))
        std::memcpy(row + (corner >> 1) * pitch + (corner & 1) * sizeof(Texel), values + 4 * q + corner, sizeof(Texel));
  }
}

#if defined(__AVX512F__)
/// Calls store(q, texels) for each quad q of the batch, texels its four lanes of `values`
/// (16 lanes).
template <class Store> void forEachBatchQuad(const QuadBatch& batch, const LaneInts& values, Store&& store) {
  const __m512i v = static_cast<__m512i>(values);
  // Zero-masked extracts, also for the low quad: the plain extract (and g++ 12's
  // _mm512_castsi512_si128, built on it) fills an operand with a self-initialized value that
  // g++ 12 reports as maybe uninitialized wherever it is inlined (GCC bug 105593).
  constexpr auto kAllLanes = static_cast<__mmask8>(-1);
  switch (batch.count) {
    default: store(3, _mm512_maskz_extracti32x4_epi32(kAllLanes, v, 3)); [[fallthrough]];
    case 3: store(2, _mm512_maskz_extracti32x4_epi32(kAllLanes, v, 2)); [[fallthrough]];
    case 2: store(1, _mm512_maskz_extracti32x4_epi32(kAllLanes, v, 1)); [[fallthrough]];
    case 1: store(0, _mm512_maskz_extracti32x4_epi32(kAllLanes, v, 0)); [[fallthrough]];
    case 0: break;
  }
}
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
/// The 32-bit values of one quad's lanes (corner 2 * dy + dx) stored as two masked pairs, the
/// upper at `top` and the lower `pitch` bytes on; only the `corners` bits are written, with no
/// branch on them.
inline void storeQuadPairs(void* top, std::size_t pitch, __mmask8 corners, __m128i values) {
  _mm_mask_storeu_epi32(top, corners & 3, values);
  _mm_mask_storeu_epi32(static_cast<std::byte*>(top) + pitch, corners >> 2, _mm_unpackhi_epi64(values, values));
}
#endif

/// storeQuads of 32-bit texels from lanes: with AVX-512, two masked stores per quad
/// (storeQuadPairs).
inline void storeQuadWords(Image& image, const QuadBatch& batch, const LaneInts& values, const LaneMask& live) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (kLaneCount == 16) {
    const std::size_t pitch = image.rowPitch();
    const auto bits = static_cast<unsigned>(laneBits(live));
    forEachBatchQuad(batch, values, [&](int q, __m128i texels) {
      const auto corners = static_cast<__mmask8>((bits >> (4 * q)) & 15u);
      storeQuadPairs(image.texel(batch.x[q], batch.y[q]), pitch, corners, texels);
    });
    return;
  }
#endif
  const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(values);
  storeQuads(image, batch, texels.data(), live);
}

/// The 32-bit texels of every quad of the batch, all four lanes of each (the caller has merged
/// the lanes it keeps with what it read): plain 64-bit stores, two per quad. A load of the
/// same quad soon after, as the next small triangle's depth test makes, takes its values from
/// the store buffer; after a masked store it would wait for the store to retire.
inline void storeWholeQuadWords(Image& image, const QuadBatch& batch, const LaneInts& values) {
#if defined(__AVX512F__)
  if constexpr (kLaneCount == 16) {
    const std::size_t pitch = image.rowPitch();
    forEachBatchQuad(batch, values, [&](int q, __m128i texels) {
      std::byte* top = image.texel(batch.x[q], batch.y[q]);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(top), texels);
      _mm_storeh_pd(reinterpret_cast<double*>(top + pitch), _mm_castsi128_pd(texels));
    });
    return;
  }
#endif
  const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(values);
  storeQuads(image, batch, texels.data(), LaneMask(true));
}

}  // namespace softgpu::detail
