// Turns coverage masks of 8x8 pixel blocks into batches of 2x2 quads for the fragment
// kernel, so triangles, lines and points share one path into shading.
#pragma once

#include <bit>
#include <cstdint>

#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

/// Coverage of an 8x8 block: bit (8 * row + column).
using BlockMask = std::uint64_t;
inline constexpr int kBlockSize = 8;

class QuadEmitter {
 public:
  QuadEmitter(const RasterPrimitive& primitive, const AttachmentSet& attachments, FragmentCounters& counters)
      : primitive_(primitive), attachments_(attachments), counters_(counters),
        kernel_(primitive.draw->kernels->fragment), samples_(attachments.samples) {}
  ~QuadEmitter() { flush(); }
  QuadEmitter(const QuadEmitter&) = delete;
  QuadEmitter& operator=(const QuadEmitter&) = delete;

  int samples() const { return samples_; }

  /// Queues every non-empty quad of the block whose top-left pixel is (x, y); on a
  /// multisampled target the covered pixels have all their samples covered.
  void emitBlock(std::int32_t x, std::int32_t y, BlockMask mask) {
    while (mask) {
      const int bit = std::countr_zero(mask);
      const int qx = (bit & 7) >> 1, qy = bit >> 4;  // the quad of this pixel
      const int base = qy * 16 + qx * 2;             // bit of the quad's top-left pixel
      const std::uint8_t quad = quadBits(mask, base);
      mask &= ~quadMask(base);
      batch_.x[batch_.count] = x + qx * 2;
      batch_.y[batch_.count] = y + qy * 2;
      batch_.coverage[batch_.count] = quad;
      if (samples_ > 1)
        for (int s = 0; s < samples_; ++s) batch_.sampleCoverage[s][batch_.count] = quad;
      if (++batch_.count == kQuadsPerBatch) flush();
    }
  }

  /// Multisampled targets: queues the quads of a block from one coverage mask per sample
  /// plane (planes[s] bit = pixel whose sample s is covered); `pixels` is their union.
  void emitSampleBlock(std::int32_t x, std::int32_t y, BlockMask pixels, const BlockMask* planes) {
    while (pixels) {
      const int bit = std::countr_zero(pixels);
      const int qx = (bit & 7) >> 1, qy = bit >> 4;
      const int base = qy * 16 + qx * 2;
      batch_.coverage[batch_.count] = quadBits(pixels, base);
      pixels &= ~quadMask(base);
      for (int s = 0; s < samples_; ++s) batch_.sampleCoverage[s][batch_.count] = quadBits(planes[s], base);
      batch_.x[batch_.count] = x + qx * 2;
      batch_.y[batch_.count] = y + qy * 2;
      if (++batch_.count == kQuadsPerBatch) flush();
    }
  }

  void flush() {
    if (batch_.count == 0) return;
    kernel_(primitive_, batch_, attachments_, counters_);
    batch_.count = 0;
  }

 private:
  /// The 4 coverage bits (2 * dy + dx) of the quad whose top-left pixel is bit `base`.
  static std::uint8_t quadBits(BlockMask mask, int base) {
    return static_cast<std::uint8_t>(((mask >> base) & 3) | (((mask >> (base + 8)) & 3) << 2));
  }
  static BlockMask quadMask(int base) { return (BlockMask{3} << base) | (BlockMask{3} << (base + 8)); }

  const RasterPrimitive& primitive_;
  const AttachmentSet& attachments_;
  FragmentCounters& counters_;
  FragmentKernel kernel_;
  int samples_;
  QuadBatch batch_;
};

/// Mask of the pixels of the block at (bx, by) inside the inclusive rectangle.
inline BlockMask rectangleMask(std::int32_t bx, std::int32_t by, std::int32_t minX, std::int32_t minY,
                               std::int32_t maxX, std::int32_t maxY) {
  const int c0 = std::max(0, minX - bx), c1 = std::min(kBlockSize - 1, maxX - bx);
  const int r0 = std::max(0, minY - by), r1 = std::min(kBlockSize - 1, maxY - by);
  if (c0 > c1 || r0 > r1) return 0;
  const BlockMask row = ((BlockMask{1} << (c1 - c0 + 1)) - 1) << c0;
  BlockMask mask = 0;
  for (int r = r0; r <= r1; ++r) mask |= row << (8 * r);
  return mask;
}

}  // namespace softgpu::detail
