// Whole rows of an 8x8 block in SIMD lanes: a vector of lanes holds kLaneCount / 8 rows of a
// block, two with AVX-512, one with AVX2. The rows go straight into the register halves:
// through a buffer in memory, two row stores followed by one wide load would stall store
// forwarding.
#pragma once

#include <cstdint>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

inline constexpr int kRowsPerVector = kLaneCount / 8;
static_assert(kRowsPerVector == 1 || kRowsPerVector == 2);

/// Lanes from the 8 floats at row0 and, with two rows per vector, the 8 at row1.
inline Lanes loadRows(const float* row0, const float* row1) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  if constexpr (kRowsPerVector == 2)
    return Lanes(_mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(row0)), _mm256_loadu_ps(row1), 1));
#endif
  static_cast<void>(row1);
  return Lanes(row0, stdx::element_aligned);
}

/// The inverse of loadRows.
inline void storeRows(const Lanes& v, float* row0, float* row1) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  if constexpr (kRowsPerVector == 2) {
    const __m512 x = static_cast<__m512>(v);
    _mm256_storeu_ps(row0, _mm512_castps512_ps256(x));
    _mm256_storeu_ps(row1, _mm512_extractf32x8_ps(x, 1));
    return;
  }
#endif
  static_cast<void>(row1);
  v.copy_to(row0, stdx::element_aligned);
}

inline LaneInts loadRows(const std::int32_t* row0, const std::int32_t* row1) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  if constexpr (kRowsPerVector == 2)
    return LaneInts(_mm512_inserti32x8(_mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row0))),
                                       _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row1)), 1));
#endif
  static_cast<void>(row1);
  return LaneInts(row0, stdx::element_aligned);
}

inline void storeRows(const LaneInts& v, std::int32_t* row0, std::int32_t* row1) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  if constexpr (kRowsPerVector == 2) {
    const __m512i x = static_cast<__m512i>(v);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(row0), _mm512_castsi512_si256(x));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(row1), _mm512_extracti32x8_epi32(x, 1));
    return;
  }
#endif
  static_cast<void>(row1);
  v.copy_to(row0, stdx::element_aligned);
}

}  // namespace softgpu::detail
