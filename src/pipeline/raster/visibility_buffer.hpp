// Hidden surface removal for one tile, as tile-based GPUs do it: primitives whose fragments
// overwrite the pixel whole are first only depth-tested, each pixel remembering the last
// primitive visible there; then each primitive shades just the pixels it kept. With overdraw
// N, the shader runs once per pixel instead of N times, and the image is the same bit for bit.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "softgpu/detail/draw_context.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

class VisibilityBuffer {
 public:
  /// Allocates for tiles of up to tileSize x tileSize pixels, so that frames do not.
  void reserve(int tileSize);
  /// Starts a tile with an empty run.
  void begin(const Rect& tile);
  bool empty() const { return run_.empty(); }
  const Rect& tile() const { return tile_; }

  /// Whether the primitive may be deferred: its draw tests early, overwrites every
  /// attachment of the target, and it is large enough for deferral to pay.
  static bool defers(const RasterPrimitive& primitive, const AttachmentSet& attachments);
  /// Whether shading the primitive now may leave the run deferred: it overwrites every
  /// attachment, so deferred fragments it hides need not be shaded first.
  static bool overwrites(const RasterPrimitive& primitive, const AttachmentSet& attachments);

  /// Adds a primitive to the run (resolving a full run first); its visible lanes are then
  /// recorded with the owner id returned.
  std::uint32_t add(const RasterPrimitive& primitive, const AttachmentSet& attachments,
                    std::span<FragmentCounters> countersByDraw);
  /// The lanes (bit i = lane i) of the batch that the primitive `owner` now owns.
  void record(const QuadBatch& batch, std::uint64_t lanes, std::uint32_t owner);
  /// Depth-tests the covered pixels of a whole 8x8 block inside the tile row by row (the
  /// fast path of a D32F attachment) and records those that pass for `owner`.
  void recordBlock(const RasterPrimitive& primitive, std::int32_t x, std::int32_t y, std::uint64_t mask, Image& depth,
                   std::uint32_t owner, FragmentCounters& counters);
  /// The lanes of the batch were written directly: no deferred primitive owns them any more.
  void release(const QuadBatch& batch, std::uint64_t lanes) { record(batch, lanes, 0); }

  /// Shades each run primitive's remaining pixels with its fragmentVisible kernel, then
  /// empties the run.
  void resolve(const AttachmentSet& attachments, std::span<FragmentCounters> countersByDraw);

 private:
  struct OwnedQuad {
    std::uint32_t owner;
    std::int32_t x, y;
    std::uint8_t coverage;
  };
  std::uint32_t& ownerAt(std::int32_t x, std::int32_t y) {
    return owners_[static_cast<std::size_t>(y - tile_.y) * stride_ + (x - tile_.x)];
  }

  // A run holds at most this many primitives, so that its storage, reserved once, never
  // grows during a frame.
  static constexpr std::size_t kMaxRun = 4096;

  Rect tile_;
  int stride_ = 0;
  // Per pixel of the tile (with one spare row and column, so whole quads can be read):
  // 0 for none, else the index in run_ plus one.
  std::vector<std::uint32_t> owners_;
  std::vector<const RasterPrimitive*> run_;
  std::int32_t minX_ = 0, minY_ = 0, maxX_ = -1, maxY_ = -1;  ///< bounds of the run's primitives in the tile
  std::vector<std::uint32_t> firstQuad_;                      ///< per owner, into quads_
  std::vector<OwnedQuad> scanned_;                            ///< a resolve's owned quads in scan order
  std::vector<OwnedQuad> quads_;                              ///< the same sorted by owner
};

}  // namespace softgpu::detail
