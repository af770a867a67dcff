// Texel reads of a linear footprint from the few 4x4 blocks that hold it. In the tiled layout a
// block of 32-bit texels is 64 bytes, one AVX-512 register; the bilinear taps of a batch's 16
// lanes (four nearby quads) usually fall within a handful of blocks. Loading those blocks and
// picking each lane's texel by permutes takes about a sixth of the time of the hardware
// gathers it replaces (4 taps of 16 lanes: 6.6 against 38 ns on this machine's Zen 5, where a
// 16-lane gather issues as 16 loads); docs/performance.md has the measurements.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#if defined(__AVX512F__) && defined(__AVX512BW__)
#include <immintrin.h>
#endif

#include "softgpu/detail/lane_gather.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

#if defined(__AVX512F__) && defined(__AVX512BW__)
inline constexpr bool kBlockWindowReads = kLaneCount == 16;

/// The blocks of a window of at most kMaxBlocks blocks of one tiled level: block (column c,
/// row r) of the window in register (r << shift) + c, with rows of 1 << shift registers; the
/// registers outside the window repeat its first block.
class BlockWindow {
 public:
  static constexpr int kMaxBlocks = 8;

  /// Loads the window that holds blocks (x >> 2, y >> 2) for every lane's column x in
  /// `columns` and row y in `rows` (texel coordinates inside a level of blocksPerRow x
  /// blockRows blocks); false, having loaded nothing, when it would not fit kMaxBlocks
  /// registers (a wide footprint, a wrap across the level's edge).
  bool load(const std::byte* level, int blocksPerRow, int blockRows, const LaneInts (&columns)[2],
            const LaneInts (&rows)[2]) {
    // Block row in the upper 16 bits, block column in the lower: one pass of unsigned 16-bit
    // minimums gives both axes' (the max as the complement's min).
    const __m512i first = key(columns[0], rows[0]), second = key(columns[1], rows[1]);
    const auto low = static_cast<std::uint32_t>(_mm512_cvtsi512_si32(minAcrossLanes(_mm512_min_epu16(first, second))));
    const auto high = ~static_cast<std::uint32_t>(
        _mm512_cvtsi512_si32(minAcrossLanes(_mm512_min_epu16(~first, ~second))));
    minX_ = static_cast<int>(low & 0xFFFFu);
    minY_ = static_cast<int>(low >> 16);
    const int width = static_cast<int>(high & 0xFFFFu) - minX_ + 1;
    const int height = static_cast<int>(high >> 16) - minY_ + 1;
    // Wrapped coordinates are inside the level; checked anyway, so that no load can leave it.
    if (width > 4 || minX_ + width > blocksPerRow || minY_ + height > blockRows) return false;
    shift_ = width == 1 ? 0 : width == 2 ? 1 : 2;
    registers_ = height << shift_;
    if (registers_ > kMaxBlocks) return false;
    // A fixed number of loads at computed addresses (a loop over the window's blocks would
    // become a call of memcpy into memory).
    const std::byte* origin = level + (static_cast<std::size_t>(minY_) * blocksPerRow + minX_) * 64;
    const std::size_t rowBytes = static_cast<std::size_t>(blocksPerRow) * 64;
    const auto blockAt = [&](int k) {
      const int r = k >> shift_, c = k & ((1 << shift_) - 1);
      const bool inside = r < height && c < width;
      return _mm512_loadu_si512(origin + (inside ? r * rowBytes + c * 64 : 0));
    };
    for (int k = 0; k < 4; ++k) block_[k] = blockAt(k);
    if (registers_ > 4)
      for (int k = 4; k < kMaxBlocks; ++k) block_[k] = blockAt(k);
    return true;
  }

  /// The part of a lane's window index that its row y gives, and the part its column x gives
  /// (the texel's index among the window's blocks is their sum).
  LaneInts rowPart(const LaneInts& y) const { return (((y >> 2) - minY_) << (shift_ + 4)) | ((y & 3) << 2); }
  LaneInts columnPart(const LaneInts& x) const { return (((x >> 2) - minX_) << 4) | (x & 3); }

  /// The texel at each lane's window index.
  LaneInts fetch(const LaneInts& index) const {
    const auto i = std::bit_cast<__m512i>(index);
    const __mmask16 upperPair = _mm512_test_epi32_mask(i, _mm512_set1_epi32(32));
    __m512i texel = _mm512_mask_blend_epi32(upperPair, _mm512_permutex2var_epi32(block_[0], i, block_[1]),
                                            _mm512_permutex2var_epi32(block_[2], i, block_[3]));
    if (registers_ > 4) {
      const __m512i upper = _mm512_mask_blend_epi32(upperPair, _mm512_permutex2var_epi32(block_[4], i, block_[5]),
                                                    _mm512_permutex2var_epi32(block_[6], i, block_[7]));
      texel = _mm512_mask_blend_epi32(_mm512_test_epi32_mask(i, _mm512_set1_epi32(64)), texel, upper);
    }
    return std::bit_cast<LaneInts>(texel);
  }

 private:
  static __m512i key(const LaneInts& x, const LaneInts& y) {
    return std::bit_cast<__m512i>(((y >> 2) << 16) | (x >> 2));
  }
  /// Every lane's 16-bit halves replaced by their minimum over the 16 lanes.
  static __m512i minAcrossLanes(__m512i v) {
    v = _mm512_min_epu16(v, _mm512_shuffle_i64x2(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
    v = _mm512_min_epu16(v, _mm512_shuffle_i64x2(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
    v = _mm512_min_epu16(v, _mm512_shuffle_epi32(v, _MM_PERM_BADC));
    return _mm512_min_epu16(v, _mm512_shuffle_epi32(v, _MM_PERM_CDAB));
  }

  __m512i block_[kMaxBlocks];
  int minX_ = 0, minY_ = 0, shift_ = 0, registers_ = 0;
};
#else
inline constexpr bool kBlockWindowReads = false;
#endif

}  // namespace softgpu::detail
