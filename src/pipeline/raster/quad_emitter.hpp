// Turns coverage masks of 8x8 pixel blocks into batches of 2x2 quads for the fragment
// stage, so triangles, lines and points share one path into shading. A batch goes to the
// draw's fragment kernel, or, for a primitive that hidden surface removal defers, only
// through the depth test into the tile's visibility buffer.
#pragma once

#include <bit>
#include <cstdint>

#include "hierarchical_depth.hpp"
#include "tile_memory.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/fragment_kernel.hpp"
#include "visibility_buffer.hpp"

namespace softgpu::detail {

/// Coverage of an 8x8 block: bit (8 * row + column).
using BlockMask = std::uint64_t;
inline constexpr int kBlockSize = 8;

/// What the tile backend keeps for a tile across its primitives.
// Cache-line aligned: the workers' states lie side by side in one array.
struct alignas(64) TileState {
  TileMemory memory;
  HierarchicalDepth hiZ;
  VisibilityBuffer visibility;
  bool hiddenSurfaceRemoval = true;
};

/// What the backend decides once per draw within a tile rather than for each primitive: a
/// tile's bin holds runs of one draw's primitives.
struct DrawInTile {
  const DrawContext* draw = nullptr;
  FragmentKernel kernel = nullptr;
  MixedFragmentKernel mixedKernel = nullptr;  ///< on a 1-sample target, the shader's fragmentMixed
  Image* depth32 = nullptr;  ///< the depth attachment when it is D32F and depth bounds are off
  bool mayDefer = false;     ///< VisibilityBuffer::mayDefer
  bool overwrites = false;   ///< VisibilityBuffer::overwrites
  bool hiZ = false;          ///< HierarchicalDepth::appliesTo
  bool writesDepth = false;  ///< with Hi-Z on: a written block's range must be measured again

  void select(const DrawContext& d, const AttachmentSet& attachments, const TileState& tile) {
    draw = &d;
    kernel = d.kernels->fragment;
    mixedKernel = attachments.samples == 1 ? d.kernels->fragmentMixed : nullptr;
    depth32 = attachments.depth && attachments.depth->format() == Format::D32_FLOAT && !d.state->depthBounds.testEnable
                  ? attachments.depth
                  : nullptr;
    mayDefer = tile.hiddenSurfaceRemoval && VisibilityBuffer::mayDefer(d, attachments);
    overwrites = VisibilityBuffer::overwrites(d, attachments);
    hiZ = tile.hiZ.appliesTo(d);
    writesDepth = tile.hiZ.enabled() && d.state->depth.testEnable && d.state->depth.writeEnable;
  }
};

class QuadEmitter {
 public:
  /// `draw`: selected for the primitive's draw; `owner`: the primitive's id in the tile's
  /// visibility buffer when it is deferred, else 0.
  QuadEmitter(const RasterPrimitive& primitive, const DrawInTile& draw, const AttachmentSet& attachments,
              FragmentCounters& counters, TileState& tile, std::uint32_t owner)
      : primitive_(primitive), attachments_(attachments), counters_(counters), tile_(tile), owner_(owner),
        depth32_(draw.depth32),
        tileRight_(tile.visibility.tile().x + tile.visibility.tile().width),
        tileBottom_(tile.visibility.tile().y + tile.visibility.tile().height),
        kernel_(draw.kernel),
        // A deferred primitive does not ask Hi-Z: its visibility pass tests a block's depth
        // row by row for about what a query costs (a block written since it was last measured
        // adds a 64-texel measurement), so Hi-Z serves the primitives shaded at once.
        testsHiZ_(owner == 0 && draw.hiZ && HierarchicalDepth::spansABlock(primitive)),
        writesDepth_(draw.writesDepth),
        releases_(owner == 0 && !tile.visibility.empty()), samples_(attachments.samples) {}
  ~QuadEmitter() { flush(); }
  QuadEmitter(const QuadEmitter&) = delete;
  QuadEmitter& operator=(const QuadEmitter&) = delete;

  /// Whether Hi-Z shows that no fragment of the primitive in the block at (x, y) is visible.
  bool occluded(std::int32_t x, std::int32_t y) {
    if (!testsHiZ_ || !tile_.hiZ.rejects(primitive_, x, y)) return false;
    ++counters_.hiZRejectedBlocks;
    return true;
  }

  int samples() const { return samples_; }

  /// Queues every non-empty quad of the block whose top-left pixel is (x, y); on a
  /// multisampled target the covered pixels have all their samples covered.
  void emitBlock(std::int32_t x, std::int32_t y, BlockMask mask) {
    if (writesDepth_) tile_.hiZ.invalidate(x, y);
    if (owner_ != 0 && depth32_ != nullptr && x + kBlockSize <= tileRight_ && y + kBlockSize <= tileBottom_) {
      tile_.visibility.recordBlock(primitive_, x, y, mask, *depth32_, owner_, counters_);
      return;
    }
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

  /// Whether emitQuads may take this primitive's coverage: not when it is deferred to the
  /// visibility buffer, which records whole 8x8 blocks, nor on a multisampled target.
  bool takesQuads() const { return owner_ == 0 && samples_ == 1; }

  /// Queues the non-empty quads among the 2x2 quads whose top-left pixel is (x, y), both even,
  /// from 16 coverage bits in the kernel's lane order (4 * quad + 2 * dy + dx, the quads row by
  /// row). Only where takesQuads().
  void emitQuads(std::int32_t x, std::int32_t y, std::uint32_t lanes) {
    while (lanes) {
      const int q = std::countr_zero(lanes) >> 2;
      const std::int32_t qx = x + (q & 1) * 2, qy = y + (q >> 1) * 2;
      if (writesDepth_) tile_.hiZ.invalidate(qx, qy);
      batch_.x[batch_.count] = qx;
      batch_.y[batch_.count] = qy;
      batch_.coverage[batch_.count] = static_cast<std::uint8_t>((lanes >> (4 * q)) & 15u);
      lanes &= ~(15u << (4 * q));
      if (++batch_.count == kQuadsPerBatch) flush();
    }
  }

  /// Multisampled targets: queues the quads of a block from one coverage mask per sample
  /// plane (planes[s] bit = pixel whose sample s is covered); `pixels` is their union.
  /// Hidden surface removal and Hi-Z are off for multisampled targets (they work per pixel).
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
    if (owner_ != 0) {
      tile_.visibility.record(batch_, laneBits(testVisibility(primitive_, batch_, attachments_, counters_)), owner_);
    } else {
      const std::uint64_t written = kernel_(primitive_, batch_, attachments_, counters_);
      if (releases_) tile_.visibility.release(batch_, written);
    }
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
  TileState& tile_;
  std::uint32_t owner_;
  Image* depth32_;  ///< the depth attachment when it is D32F: deferred blocks inside the tile test it row by row
  std::int32_t tileRight_, tileBottom_;
  FragmentKernel kernel_;
  bool testsHiZ_, writesDepth_, releases_;
  int samples_;
  QuadBatch batch_;
};

/// Mask of the pixels of the block at (bx, by) inside the inclusive rectangle: its columns
/// repeated in every row, cut to its rows.
inline BlockMask rectangleMask(std::int32_t bx, std::int32_t by, std::int32_t minX, std::int32_t minY,
                               std::int32_t maxX, std::int32_t maxY) {
  const int c0 = std::max(0, minX - bx), c1 = std::min(kBlockSize - 1, maxX - bx);
  const int r0 = std::max(0, minY - by), r1 = std::min(kBlockSize - 1, maxY - by);
  if (c0 > c1 || r0 > r1) return 0;
  constexpr BlockMask kFirstColumn = 0x0101010101010101ull;  // bit 0 of every row
  const BlockMask columns = (((BlockMask{2} << (c1 - c0)) - 1) << c0) * kFirstColumn;
  const BlockMask rows = (~BlockMask{0} >> (kBlockSize * (kBlockSize - 1 - r1))) & (~BlockMask{0} << (kBlockSize * r0));
  return columns & rows;
}

}  // namespace softgpu::detail
