// Tile bins (see tile_bins.hpp).
#include "tile_bins.hpp"

#include <algorithm>
#include <bit>

namespace softgpu::detail {

void TileBins::configure(int width, int height, int tileSize) {
  reset();  // addChunks empties each chunk's bins and arena before it is used again
  width_ = width;
  height_ = height;
  tileSize_ = tileSize;
  tileShift_ = std::countr_zero(static_cast<unsigned>(tileSize));
  tilesX_ = (width + tileSize - 1) / tileSize;
  tilesY_ = (height + tileSize - 1) / tileSize;
}

int TileBins::addChunks(int count) {
  const int first = chunksUsed_;
  chunksUsed_ += count;
  if (static_cast<int>(chunks_.size()) < chunksUsed_) chunks_.resize(chunksUsed_);
  // A chunk's primitives take about 0.5 MiB; smaller blocks keep idle chunks cheap.
  constexpr std::size_t kChunkArenaBlock = 128 * 1024;
  while (static_cast<int>(arenas_.size()) < chunksUsed_) arenas_.push_back(std::make_unique<FrameArena>(kChunkArenaBlock));
  for (int c = first; c < chunksUsed_; ++c) {
    arenas_[c]->reset();
    if (static_cast<int>(chunks_[c].size()) < tileCount()) chunks_[c].resize(tileCount());
    for (auto& bin : chunks_[c]) bin.clear();
  }
  return first;
}

Rect TileBins::tileRect(int tile) const {
  const int tx = tile % tilesX_, ty = tile / tilesX_;
  const int x = tx * tileSize_, y = ty * tileSize_;
  return {x, y, std::min(tileSize_, width_ - x), std::min(tileSize_, height_ - y)};
}

}  // namespace softgpu::detail
