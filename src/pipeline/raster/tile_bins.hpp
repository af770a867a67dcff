// The bins of sort-middle rendering: the screen split into square tiles, and for each tile
// the setup primitives that touch it, in submission order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

class TileBins {
 public:
  /// Sets the grid for a target size; keeps each bin's memory for reuse.
  void configure(int width, int height, int tileSize);
  void clear();
  /// Appends the primitive to every tile its pixel bounds touch.
  void insert(const RasterPrimitive* primitive);

  int tileCount() const { return tilesX_ * tilesY_; }
  int tileSize() const { return tileSize_; }
  /// Pixel rectangle of a tile, clipped to the target.
  Rect tileRect(int tile) const;
  std::span<const RasterPrimitive* const> bin(int tile) const { return bins_[tile]; }

 private:
  int width_ = 0, height_ = 0, tileSize_ = 64, tileShift_ = 6;
  int tilesX_ = 0, tilesY_ = 0;
  std::vector<std::vector<const RasterPrimitive*>> bins_;
};

}  // namespace softgpu::detail
