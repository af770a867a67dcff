// Tile bins (see tile_bins.hpp).
#include "tile_bins.hpp"

#include <algorithm>
#include <bit>

namespace softgpu::detail {

void TileBins::configure(int width, int height, int tileSize) {
  width_ = width;
  height_ = height;
  tileSize_ = tileSize;
  tileShift_ = std::countr_zero(static_cast<unsigned>(tileSize));
  tilesX_ = (width + tileSize - 1) / tileSize;
  tilesY_ = (height + tileSize - 1) / tileSize;
  if (static_cast<int>(bins_.size()) < tilesX_ * tilesY_) bins_.resize(tilesX_ * tilesY_);
  clear();
}

void TileBins::clear() {
  for (auto& bin : bins_) bin.clear();
}

void TileBins::insert(const RasterPrimitive* p) {
  const int tx0 = std::max(0, p->minX >> tileShift_), tx1 = std::min(tilesX_ - 1, p->maxX >> tileShift_);
  const int ty0 = std::max(0, p->minY >> tileShift_), ty1 = std::min(tilesY_ - 1, p->maxY >> tileShift_);
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) bins_[ty * tilesX_ + tx].push_back(p);
}

Rect TileBins::tileRect(int tile) const {
  const int tx = tile % tilesX_, ty = tile / tilesX_;
  const int x = tx * tileSize_, y = ty * tileSize_;
  return {x, y, std::min(tileSize_, width_ - x), std::min(tileSize_, height_ - y)};
}

}  // namespace softgpu::detail
