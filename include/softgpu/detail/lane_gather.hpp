// Per-lane helpers of the texture kernels, generic over the lane type F (float or Lanes):
// the matching 32-bit integer type, conversions, and "generate" (one scalar function call per
// lane, used for gathers of texels and table entries at per-lane addresses).
#pragma once

#include <cstdint>
#include <type_traits>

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

/// The largest lane value (the value itself for a scalar).
template <class F> float maxLane(const F& v) {
  if constexpr (kIsLanes<F>) return stdx::hmax(v);
  else return v;
}

template <class F> F ceilLanes(const F& v) { return -floor(-v); }

}  // namespace softgpu::detail
