// Point coverage: the square of pixels whose centers lie in the point's bounds.
#include <algorithm>

#include "rasterizers.hpp"

namespace softgpu::detail {

void rasterizePoint(const RasterPrimitive& p, const Rect& tile, QuadEmitter& emitter) {
  const auto [minX, minY, maxX, maxY] = boundsInTile(p, tile);
  if (minX > maxX || minY > maxY) return;
  for (std::int32_t by = minY & ~(kBlockSize - 1); by <= maxY; by += kBlockSize)
    for (std::int32_t bx = minX & ~(kBlockSize - 1); bx <= maxX; bx += kBlockSize)
      if (const BlockMask m = rectangleMask(bx, by, minX, minY, maxX, maxY)) emitter.emitBlock(bx, by, m);
}

}  // namespace softgpu::detail
