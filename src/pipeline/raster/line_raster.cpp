// Line coverage (rule in rasterizers.hpp), collected per 8x8 block of the tile.
#include <algorithm>
#include <array>
#include <cmath>

#include "rasterizers.hpp"

namespace softgpu::detail {

namespace {

/// Block masks of the 8x8 blocks of a tile that a line's clipped bounds touch (at most
/// 256 / 8 = 32 blocks a side); only those are cleared and emitted, which keeps short lines
/// (wireframes) cheap.
class TileBlockMasks {
 public:
  TileBlockMasks(const Rect& tile, std::int32_t minX, std::int32_t minY, std::int32_t maxX, std::int32_t maxY)
      : originX_(tile.x + (minX - tile.x) / kBlockSize * kBlockSize),
        originY_(tile.y + (minY - tile.y) / kBlockSize * kBlockSize),
        blocksX_((maxX - originX_) / kBlockSize + 1), blocksY_((maxY - originY_) / kBlockSize + 1) {
    std::fill_n(masks_.begin(), blocksX_ * blocksY_, BlockMask{0});
  }
  void set(std::int32_t x, std::int32_t y) {
    const int lx = x - originX_, ly = y - originY_;
    masks_[(ly / kBlockSize) * blocksX_ + lx / kBlockSize] |= BlockMask{1} << ((ly % kBlockSize) * 8 + lx % kBlockSize);
  }
  void emit(QuadEmitter& emitter) const {
    for (int by = 0; by < blocksY_; ++by)
      for (int bx = 0; bx < blocksX_; ++bx)
        if (const BlockMask m = masks_[by * blocksX_ + bx])
          emitter.emitBlock(originX_ + bx * kBlockSize, originY_ + by * kBlockSize, m);
  }

 private:
  std::int32_t originX_, originY_;  ///< the first touched block's top-left pixel
  int blocksX_, blocksY_;
  std::array<BlockMask, 32 * 32> masks_;
};

}  // namespace

void rasterizeLine(const RasterPrimitive& l, const Rect& tile, QuadEmitter& emitter) {
  const auto [minX, minY, maxX, maxY] = boundsInTile(l, tile);
  if (minX > maxX || minY > maxY) return;
  TileBlockMasks masks(tile, minX, minY, maxX, maxY);
  const double x0 = l.lineEnds[0], y0 = l.lineEnds[1], x1 = l.lineEnds[2], y1 = l.lineEnds[3];
  const double dx = x1 - x0, dy = y1 - y0;
  const bool xMajor = std::abs(dx) >= std::abs(dy);
  // Walk the major axis: pixel i is drawn when its center c = i + 0.5 lies in [lo, hi).
  const double lo = xMajor ? std::min(x0, x1) : std::min(y0, y1);
  const double hi = xMajor ? std::max(x0, x1) : std::max(y0, y1);
  const std::int32_t first = static_cast<std::int32_t>(std::ceil(lo - 0.5));
  const std::int32_t last = static_cast<std::int32_t>(std::ceil(hi - 0.5)) - 1;
  const std::int32_t majorMin = xMajor ? minX : minY, majorMax = xMajor ? maxX : maxY;
  for (std::int32_t i = std::max(first, majorMin); i <= std::min(last, majorMax); ++i) {
    const double c = i + 0.5;
    const double minor = xMajor ? y0 + (c - x0) * dy / dx : x0 + (c - y0) * dx / dy;
    const std::int32_t j = static_cast<std::int32_t>(std::floor(minor));
    const std::int32_t px = xMajor ? i : j, py = xMajor ? j : i;
    if (px >= minX && px <= maxX && py >= minY && py <= maxY) masks.set(px, py);
  }
  masks.emit(emitter);
}

}  // namespace softgpu::detail
