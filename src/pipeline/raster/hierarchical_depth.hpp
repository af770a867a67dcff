// Hi-Z for one tile: per 8x8 block the nearest and farthest depth stored in a D32F
// attachment, so that a block a triangle cannot pass is rejected before coverage and shading.
#pragma once

#include <cstdint>
#include <vector>

#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/image.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

class HierarchicalDepth {
 public:
  /// Allocates for tiles of up to tileSize x tileSize pixels, so that frames do not.
  void reserve(int tileSize) { blocks_.reserve(static_cast<std::size_t>(tileSize / 8) * (tileSize / 8)); }
  /// Starts a tile: every block's range is unknown, or with `cleared` (the tile's depth was
  /// just cleared) the cleared value, so that no block is measured before it is written.
  /// Hi-Z works only on D32F attachments (smaller formats quantize the fragment's depth
  /// before comparing).
  void begin(const Rect& tile, const Image* depth, bool cleared = false);
  bool enabled() const { return depth_ != nullptr; }

  /// Whether Hi-Z may reject blocks of the draw's triangles: it tests depth early with a
  /// compare op whose outcome a depth range decides. Each triangle's blocks are asked when it
  /// also spansABlock.
  bool appliesTo(const DrawContext& draw) const;
  /// Whether the primitive is a triangle with at least a block's pixels of bounds: smaller
  /// triangles are cheaper to test per quad than to bound.
  static bool spansABlock(const RasterPrimitive& primitive) {
    return primitive.kind == PrimitiveKind::Triangle && boundsArea(primitive) >= 8 * 8;
  }
  /// Whether no fragment of the triangle in the block at (x, y) can pass the depth test.
  bool rejects(const RasterPrimitive& triangle, std::int32_t x, std::int32_t y);
  /// The block at (x, y) had depth written: its range is recomputed when next needed.
  void invalidate(std::int32_t x, std::int32_t y) { blocks_[blockIndex(x, y)].known = false; }

 private:
  struct Range {
    float nearest = 0.0f, farthest = 0.0f;
    bool known = false;
  };
  int blockIndex(std::int32_t x, std::int32_t y) const { return ((y - tile_.y) >> 3) * blocksX_ + ((x - tile_.x) >> 3); }
  void measure(Range& range, std::int32_t x, std::int32_t y) const;

  Rect tile_;
  const Image* depth_ = nullptr;
  int blocksX_ = 0;
  std::vector<Range> blocks_;
};

}  // namespace softgpu::detail
