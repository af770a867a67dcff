// Triangle coverage by integer edge functions with the fill rule folded into the constant
// (see RasterPrimitive::edgeC), over 8x8 blocks: a block all outside one edge is skipped, a
// block inside all three edges is accepted whole, the rest are tested pixel by pixel, in
// SIMD lanes where the edge values of a block fit 32 bits.
#include <algorithm>
#include <array>

#include "block_coverage.hpp"
#include "rasterizers.hpp"

namespace softgpu::detail {

namespace {

constexpr std::int64_t kSampleStep = 256;  // one pixel in 1/256 units
constexpr std::int64_t kSampleOffset = 128;

}  // namespace

void rasterizeTriangle(const RasterPrimitive& t, const Rect& tile, QuadEmitter& emitter) {
  if (emitter.samples() > 1) return rasterizeTriangleSamples(t, tile, emitter);
  const std::int32_t minX = std::max(t.minX, tile.x), maxX = std::min(t.maxX, tile.x + tile.width - 1);
  const std::int32_t minY = std::max(t.minY, tile.y), maxY = std::min(t.maxY, tile.y + tile.height - 1);
  if (minX > maxX || minY > maxY) return;
  const std::int64_t stepX[3] = {t.edgeA[0] * kSampleStep, t.edgeA[1] * kSampleStep, t.edgeA[2] * kSampleStep};
  const std::int64_t stepY[3] = {t.edgeB[0] * kSampleStep, t.edgeB[1] * kSampleStep, t.edgeB[2] * kSampleStep};
  const std::int64_t span = kBlockSize - 1;
  const bool lanes = offsetsFit32(stepX, stepY, span);
  BlockOffsets offsets;
  if (lanes) makeOffsets(stepX, stepY, offsets);

  // Blocks are aligned to the tile grid (tile origins are multiples of 8).
  for (std::int32_t by = minY & ~(kBlockSize - 1); by <= maxY; by += kBlockSize) {
    for (std::int32_t bx = minX & ~(kBlockSize - 1); bx <= maxX; bx += kBlockSize) {
      std::int64_t origin[3];
      bool crosses[3];
      bool rejected = false, inside = true;
      for (int e = 0; e < 3; ++e) {
        origin[e] = t.edgeA[e] * (bx * kSampleStep + kSampleOffset) + t.edgeB[e] * (by * kSampleStep + kSampleOffset) +
                    t.edgeC[e];
        // The extremes of a linear function over the block lie at its corners.
        const std::int64_t c1 = origin[e] + stepX[e] * span, c2 = origin[e] + stepY[e] * span;
        const std::int64_t c3 = c1 + stepY[e] * span;
        const std::int64_t lo = std::min({origin[e], c1, c2, c3}), hi = std::max({origin[e], c1, c2, c3});
        if (hi < 0) rejected = true;
        crosses[e] = lo < 0;
        if (lo < 0) inside = false;
      }
      if (rejected || emitter.occluded(bx, by)) continue;
      const BlockMask bounds = rectangleMask(bx, by, minX, minY, maxX, maxY);
      if (inside) {
        emitter.emitBlock(bx, by, bounds);
        continue;
      }
      const BlockMask mask = (lanes ? coverLanes(origin, crosses, offsets) : coverScalar(origin, stepX, stepY)) & bounds;
      if (mask) emitter.emitBlock(bx, by, mask);
    }
  }
}

}  // namespace softgpu::detail
