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

  /// Deferring costs a second pass over the primitive's pixels; below this many pixels of
  /// bounds, its fragments are cheaper shaded at once (they still hide deferred ones). 64
  /// rather than 32: the bunny's triangles (bounds of about 20 pixels, 2% of their fragments
  /// hidden later) lost time deferred, while the textured cow's (about 120) and the ogre's
  /// gain as before (1-thread backend, alternating runs: bunny 20.7-22.6 -> 20.1-21.4 ms,
  /// cow 8.7-9.0 -> 8.7-8.9, ogre 16.1-16.7 -> 16.5; 96 made the cow and the ogre slower).
  static constexpr std::int64_t kMinDeferredArea = 64;

  /// Whether the draw's primitives may be deferred: it tests early and overwrites every
  /// attachment of the target; each one is when it is also largeEnough.
  static bool mayDefer(const DrawContext& draw, const AttachmentSet& attachments);
  /// Whether a primitive of a draw that mayDefer is large enough for deferral to pay.
  static bool largeEnough(const RasterPrimitive& primitive) {
    return boundsArea(primitive) >= kMinDeferredArea;
  }
  /// Whether shading the draw's primitives now may leave the run deferred: they overwrite
  /// every attachment, so deferred fragments they hide need not be shaded first.
  static bool overwrites(const DrawContext& draw, const AttachmentSet& attachments);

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
