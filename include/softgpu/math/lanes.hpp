// Scalar building blocks that work the same for one float and for a SIMD batch of floats.
// Everything in the math library is generic over a "lane type" F: float for one fragment or
// vertex, Lanes (std::experimental::native_simd<float>) for a batch of 2x2 quads. The
// functions here give both a common spelling (select, min, max, sqrt, ...).
#pragma once

#include <bitset>
#include <cmath>
#include <cstdint>
// GCC 12's AVX-512 intrinsics fill unused operands with a deliberately self-initialized value
// that -Wuninitialized reports wherever they are inlined, e.g. in every sqrt of a Lanes (GCC
// bug 105593). The warning is located in the intrinsic headers, so silencing it around their
// first inclusion removes only that false positive. Clang does not have the bug.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <experimental/simd>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <type_traits>

namespace softgpu {

namespace stdx = std::experimental;

/// The SIMD lane type of the fragment backend: 16 floats with AVX-512, 8 with AVX2.
using Lanes = stdx::native_simd<float>;
using LaneMask = Lanes::mask_type;
using LaneInts = stdx::rebind_simd_t<std::int32_t, Lanes>;
inline constexpr int kLaneCount = static_cast<int>(Lanes::size());

template <class F> struct IsLanes : std::false_type {};
template <class T, class Abi> struct IsLanes<stdx::simd<T, Abi>> : std::true_type {};
template <class F> inline constexpr bool kIsLanes = IsLanes<F>::value;

/// The boolean type that comparisons of F produce: bool for float, a lane mask for SIMD.
template <class F> struct MaskOf { using type = bool; };
template <class T, class Abi> struct MaskOf<stdx::simd<T, Abi>> {
  using type = typename stdx::simd<T, Abi>::mask_type;
};
template <class F> using Mask = typename MaskOf<F>::type;

// --- scalar float versions -------------------------------------------------------------
inline float select(bool m, float a, float b) { return m ? a : b; }
inline double select(bool m, double a, double b) { return m ? a : b; }
template <class T> requires std::is_arithmetic_v<T> T min(T a, T b) { return b < a ? b : a; }
template <class T> requires std::is_arithmetic_v<T> T max(T a, T b) { return a < b ? b : a; }
inline float sqrt(float a) { return std::sqrt(a); }
inline double sqrt(double a) { return std::sqrt(a); }
inline float abs(float a) { return std::fabs(a); }
inline double abs(double a) { return std::fabs(a); }
inline float floor(float a) { return std::floor(a); }
inline float pow(float a, float b) { return std::pow(a, b); }
/// a * b + c rounded once, for code that must give one vertex and lanes of them the same bits.
inline float fma(float a, float b, float c) { return std::fma(a, b, c); }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }
inline bool none(bool m) { return !m; }

// --- SIMD versions ---------------------------------------------------------------------
template <class T, class Abi>
stdx::simd<T, Abi> select(const typename stdx::simd<T, Abi>::mask_type& m,
                          const stdx::simd<T, Abi>& a, const stdx::simd<T, Abi>& b) {
  stdx::simd<T, Abi> r = b;
  stdx::where(m, r) = a;
  return r;
}
// The library's own lane-wise math, brought in by name so that qualified softgpu:: calls and
// unqualified calls (found by argument-dependent lookup) name the same functions.
using stdx::abs;
using stdx::floor;
using stdx::fma;
using stdx::max;
using stdx::min;
using stdx::pow;
using stdx::sqrt;
template <class T, class Abi> bool any(const stdx::simd_mask<T, Abi>& m) { return stdx::any_of(m); }
template <class T, class Abi> bool all(const stdx::simd_mask<T, Abi>& m) { return stdx::all_of(m); }
template <class T, class Abi> bool none(const stdx::simd_mask<T, Abi>& m) { return stdx::none_of(m); }

/// The lanes of a mask as bits (bit i = lane i). libstdc++'s own conversion: the Parallelism
/// TS has none, and this one compiles to a single mask move.
template <class T, class Abi> std::uint64_t laneBits(const stdx::simd_mask<T, Abi>& m) {
  return m.__to_bitset().to_ullong();
}

/// The mask whose lane i is bit i of `bits`: the inverse of laneBits (a single mask move
/// with AVX-512).
inline LaneMask laneMaskFromBits(std::uint64_t bits) {
  return LaneMask::__from_bitset(std::bitset<kLaneCount>(bits));
}

/// The same lanes as a mask of LaneInts (float and int lanes have different mask types; a
/// single mask move with AVX-512).
inline LaneInts::mask_type toIntMask(const LaneMask& m) { return LaneInts::mask_type::__from_bitset(m.__to_bitset()); }

// --- shared ----------------------------------------------------------------------------
template <class F> F clamp(const F& v, const F& lo, const F& hi) { return min(max(v, lo), hi); }
template <class F> F saturate(const F& v) { return clamp(v, F(0.0f), F(1.0f)); }
template <class F> F mix(const F& a, const F& b, const F& t) { return a + (b - a) * t; }

}  // namespace softgpu
