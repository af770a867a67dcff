// Texel reads of the texture kernels: per-lane level numbers from the texture's level table,
// texel addresses in the tiled or linear layout, and the load and decode of texels at
// per-lane addresses. RGBA8 (UNORM and sRGB) and 32-bit float texels decode in SIMD; other
// formats decode lane by lane through decodeColor.
#pragma once

#include <array>
#include <bit>
#include <cmath>

#include "softgpu/detail/lane_gather.hpp"
#include "softgpu/format.hpp"
#include "softgpu/math/vec.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/texture.hpp"

namespace softgpu::detail {

/// The sRGB decode (KDFS 13.3) of 8-bit values (0..255 per lane) in arithmetic rather than by
/// table: codes up to 10 on the linear segment, c / 12.92; the others by a polynomial of degree
/// 10 in x = (2c - a - b) / (b - a) over [a, b] = [0.04045, 1] (Chebyshev interpolation of
/// ((c + 0.055) / 1.055)^2.4, in powers of x), evaluated by fused multiply-adds so that one
/// fragment and SIMD lanes get the same bits. Its error is at most 1.4e-7 over the 256 codes
/// (tested). A 256-entry table would be exact, but its lookups are gathers, three per texel:
/// trilinear samples took 40% longer with it (docs/textures.md).
template <class F> F srgbDecodeLanes(const IntT<F>& value) {
  static constexpr float kPower[11] = {0.233240902f,    0.466891825f,   0.272592038f,    0.0303047132f,
                                       -0.00378626329f, 0.00106480822f, -0.000399643381f, 4.94144369e-05f,
                                       -6.45980163e-06f, 0.000123743506f, -7.51226107e-05f};
  using std::fma;
  const F code = toFloat<F>(value);
  const F x = fma(code, F(0.00817376655f), F(-1.08431041f));
  F sum = F(kPower[10]);
  for (int k = 9; k >= 0; --k) sum = fma(sum, x, F(kPower[k]));
  return select(code <= F(10.5f), code * F(1.0f / (255.0f * 12.92f)), sum);
}

/// Addressing numbers of the level each lane reads.
template <class F> struct LevelLanes {
  IntT<F> offset, widthInt, blocksPerRow, sliceStride;
  F width, height, depth;
};

template <class F> LevelLanes<F> gatherLevel(const TextureLevelTable& t, const IntT<F>& level) {
  using I = IntT<F>;
  LevelLanes<F> l;
#if defined(__AVX512F__)
  // A column of the table is one vector (16 levels, 16 lanes): each lane's entry by one
  // permute, whatever the lanes' levels, without taking a level to a scalar register and
  // reading the table through it (on a sample's chain from its LOD to its texel reads).
  static_assert(TextureLevelTable::kMaxLevels == 16);
  if constexpr (kIsLanes<F> && sizeof(I) == sizeof(__m512i)) {
    const __m512i index = std::bit_cast<__m512i>(level);
    const auto entry = [&](const std::array<std::int32_t, 16>& column) {
      return std::bit_cast<I>(_mm512_permutexvar_epi32(index, _mm512_loadu_si512(column.data())));
    };
    l.offset = entry(t.offset);
    l.widthInt = entry(t.width);
    l.blocksPerRow = entry(t.blocksPerRow);
    l.sliceStride = entry(t.sliceStride);
    l.width = toFloat<F>(l.widthInt);
    l.height = toFloat<F>(entry(t.height));
    l.depth = toFloat<F>(entry(t.depth));
    return l;
  }
#endif
  if constexpr (kIsLanes<F>) {
    // Usually every lane is at the same level: one table read then.
    const int first = level[0];
    if (stdx::all_of(level == first)) {
      l.offset = I(t.offset[first]);
      l.widthInt = I(t.width[first]);
      l.blocksPerRow = I(t.blocksPerRow[first]);
      l.sliceStride = I(t.sliceStride[first]);
      l.width = F(static_cast<float>(t.width[first]));
      l.height = F(static_cast<float>(t.height[first]));
      l.depth = F(static_cast<float>(t.depth[first]));
      return l;
    }
  }
  l.offset = generate<I>([&](int i) { return t.offset[laneOf(level, i)]; });
  l.widthInt = generate<I>([&](int i) { return t.width[laneOf(level, i)]; });
  l.blocksPerRow = generate<I>([&](int i) { return t.blocksPerRow[laneOf(level, i)]; });
  l.sliceStride = generate<I>([&](int i) { return t.sliceStride[laneOf(level, i)]; });
  l.width = toFloat<F>(l.widthInt);
  l.height = toFloat<F>(generate<I>([&](int i) { return t.height[laneOf(level, i)]; }));
  l.depth = toFloat<F>(generate<I>([&](int i) { return t.depth[laneOf(level, i)]; }));
  return l;
}

/// Vulkan "Level-of-Detail Operation", level selection from the clamped LOD: the level d of
/// mipmapMode Nearest (blend 0), or the levels d_hi = floor(d') and d_lo = min(d_hi + 1, q) of
/// Linear and the weight of d_lo.
template <class F> struct MipLevels {
  IntT<F> hi, lo;
  F blend;
};

template <class F> MipLevels<F> selectLevels(MipmapMode mode, int levels, const F& clampedLod) {
  const float q = static_cast<float>(levels - 1);
  const F dPrime = safeClamp(clampedLod, 0.0f, q);
  if (mode == MipmapMode::Nearest) {
    const IntT<F> d = toInt(select(dPrime <= F(0.5f), F(0.0f), ceilLanes(dPrime + F(0.5f)) - F(1.0f)));
    return {d, d, F(0.0f)};
  }
  const F dHi = floor(dPrime);
  return {toInt(dHi), toInt(min(dHi + F(1.0f), F(q))), dPrime - dHi};
}

/// Byte offset (from Texture::data()) of texel (x, y) of slice `slice`; coordinates are in range.
template <class F>
IntT<F> texelByteOffset(const LevelLanes<F>& l, bool tiled, int texelSize, const IntT<F>& x, const IntT<F>& y,
                        const IntT<F>& slice) {
  IntT<F> index;
  if (tiled) index = (((y >> 2) * l.blocksPerRow + (x >> 2)) << 4) | ((y & 3) << 2) | (x & 3);
  else index = y * l.widthInt + x;
  return l.offset + slice * l.sliceStride + index * texelSize;
}

/// Formats other than RGBA8 (out of line, so the inlined common path stays small): 32-bit
/// floats by loading them, the rest one texel at a time through the format's own decoder.
template <class F> [[gnu::noinline]] vec4T<F> loadTexelsDecoded(Format format, const std::byte* data, const IntT<F>& offset) {
  const auto word = [&](int byte) { return std::bit_cast<F>(gatherWords<F>(data + byte, offset)); };
  switch (format) {
    case Format::R32_FLOAT:
    case Format::D32_FLOAT: return {word(0), F(0.0f), F(0.0f), F(1.0f)};
    case Format::RGBA32_FLOAT: return {word(0), word(4), word(8), word(12)};
    default: break;
  }
  if constexpr (kIsLanes<F>) {
    alignas(64) std::array<float, kLaneCount> c[4];
    for (int i = 0; i < kLaneCount; ++i) {
      const vec4 t = decodeColor(format, data + offset[i]);
      for (int k = 0; k < 4; ++k) c[k][i] = t[k];
    }
    return {F(c[0].data(), stdx::vector_aligned), F(c[1].data(), stdx::vector_aligned),
            F(c[2].data(), stdx::vector_aligned), F(c[3].data(), stdx::vector_aligned)};
  } else {
    return decodeColor(format, data + offset);
  }
}


/// The texels at per-lane byte offsets, decoded to linear RGBA.
template <class F> vec4T<F> loadTexels(Format format, const std::byte* data, const IntT<F>& offset) {
  using I = IntT<F>;
  switch (format) {
    case Format::RGBA8_UNORM: {
      const I w = gatherWords<F>(data, offset);
      constexpr float k = 1.0f / 255.0f;
      return {toFloat<F>(w & 255) * k, toFloat<F>((w >> 8) & 255) * k, toFloat<F>((w >> 16) & 255) * k,
              toFloat<F>((w >> 24) & 255) * k};
    }
    case Format::RGBA8_SRGB: {
      const I w = gatherWords<F>(data, offset);
      const auto channel = [&](int shift) { return srgbDecodeLanes<F>((w >> shift) & 255); };
      return {channel(0), channel(8), channel(16), toFloat<F>((w >> 24) & 255) * (1.0f / 255.0f)};
    }
    default: break;
  }
  return loadTexelsDecoded<F>(format, data, offset);
}

}  // namespace softgpu::detail
