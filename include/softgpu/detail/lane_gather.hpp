// Per-lane helpers of the texture kernels, generic over the lane type F (float or Lanes):
// the matching 32-bit integer type, conversions, "generate" (one scalar function call per
// lane) and the gather of 32-bit words at per-lane addresses (one hardware gather
// instruction with AVX-512 or AVX2).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

template <class F> struct IntOf { using type = std::int32_t; };
template <> struct IntOf<Lanes> { using type = LaneInts; };
/// int32 for F = float, LaneInts for F = Lanes.
template <class F> using IntT = typename IntOf<F>::type;

template <class F> IntT<F> toInt(const F& v) {
  if constexpr (kIsLanes<F>) return stdx::static_simd_cast<LaneInts>(v);
  else return static_cast<std::int32_t>(v);
}
template <class F> F toFloat(const IntT<F>& v) {
  if constexpr (kIsLanes<F>) return stdx::static_simd_cast<Lanes>(v);
  else return static_cast<float>(v);
}

/// Lane i of a value (the value itself for a scalar).
template <class V> auto laneOf(const V& v, int i) {
  if constexpr (std::is_arithmetic_v<V>) {
    (void)i;
    return v;
  } else {
    return v[i];
  }
}

/// A V (scalar or SIMD) whose lane i is fn(i).
template <class V, class Fn> V generate(Fn&& fn) {
  if constexpr (std::is_arithmetic_v<V>) return static_cast<V>(fn(0));
  else return V([&](auto i) { return fn(static_cast<int>(decltype(i)::value)); });
}

/// The 32-bit words at base + kScale * index, one per lane (unaligned reads are fine): one
/// hardware gather, whose addressing applies the scale (1 or 4), or one read per lane.
template <int kScale, class F> IntT<F> gatherScaled(const std::byte* base, const IntT<F>& index) {
  using I = IntT<F>;
  static_assert(kScale == 1 || kScale == 2 || kScale == 4 || kScale == 8);
#if defined(__AVX512F__)
  if constexpr (kIsLanes<F> && sizeof(I) == sizeof(__m512i))
    return std::bit_cast<I>(_mm512_i32gather_epi32(std::bit_cast<__m512i>(index), base, kScale));
#endif
#if defined(__AVX2__)
  if constexpr (kIsLanes<F> && sizeof(I) == sizeof(__m256i))
    return std::bit_cast<I>(
        _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), std::bit_cast<__m256i>(index), kScale));
#endif
  return generate<I>([&](int i) {
    std::int32_t w;
    std::memcpy(&w, base + static_cast<std::ptrdiff_t>(kScale) * laneOf(index, i), 4);
    return w;
  });
}

/// The 32-bit words at byte offsets from `base`, one per lane.
template <class F> IntT<F> gatherWords(const std::byte* base, const IntT<F>& byteOffset) {
  return gatherScaled<1, F>(base, byteOffset);
}

/// The 32-bit texels at indices (in 4-byte units) from `base`, one per lane: the scaling by 4
/// done by the gather's addressing instead of a shift per lane.
template <class F> IntT<F> gatherTexelWords(const std::byte* base, const IntT<F>& index) {
  return gatherScaled<4, F>(base, index);
}

/// The largest lane value (the value itself for a scalar).
template <class F> float maxLane(const F& v) {
  if constexpr (kIsLanes<F>) return stdx::hmax(v);
  else return v;
}

template <class F> F ceilLanes(const F& v) { return -floor(-v); }

/// v clamped to [lo, hi], NaN to lo.
template <class F> F safeClamp(const F& v, float lo, float hi) {
  F r = select(v >= F(lo), v, F(lo));
  return select(r <= F(hi), r, F(hi));
}

}  // namespace softgpu::detail
