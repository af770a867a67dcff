// Triangle coverage by integer edge functions with the fill rule folded into the constant
// (see RasterPrimitive::edgeC), over 8x8 blocks: a block all outside one edge is skipped, a
// block inside all three edges is accepted whole, the rest are tested pixel by pixel, in
// SIMD lanes where the edge values of a block fit 32 bits.
#include <algorithm>
#include <array>

#include "rasterizers.hpp"

namespace softgpu::detail {

namespace {

constexpr std::int64_t kSampleStep = 256;  // one pixel in 1/256 units
constexpr std::int64_t kSampleOffset = 128;
constexpr int kPixelsPerBlock = kBlockSize * kBlockSize;
constexpr int kVectorsPerBlock = kPixelsPerBlock / kLaneCount;

/// Per edge, the edge function's offset from the block's first pixel at every pixel of a
/// block, as vectors of 32-bit lanes (pixel p = vector * lanes + lane, row-major).
struct BlockOffsets {
  std::array<std::array<LaneInts, kVectorsPerBlock>, 3> edge;
};

/// Whether offsets within a block fit 32 bits: |7 stepX| + |7 stepY| < 2^31, so that every
/// value of an edge that crosses the block does too.
bool offsetsFit32(const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3]) {
  for (int e = 0; e < 3; ++e)
    if ((std::abs(stepX[e]) + std::abs(stepY[e])) * (kBlockSize - 1) >= (std::int64_t{1} << 31)) return false;
  return true;
}

/// Column and row of each pixel of a block, per vector of lanes.
struct PixelPattern {
  std::array<LaneInts, kVectorsPerBlock> column, row;
  PixelPattern() {
    for (int v = 0; v < kVectorsPerBlock; ++v) {
      column[v] = LaneInts([v](int lane) { return (v * kLaneCount + lane) % kBlockSize; });
      row[v] = LaneInts([v](int lane) { return (v * kLaneCount + lane) / kBlockSize; });
    }
  }
};

void makeOffsets(const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3], BlockOffsets& o) {
  static const PixelPattern pattern;
  for (int e = 0; e < 3; ++e) {
    const LaneInts sx(static_cast<std::int32_t>(stepX[e])), sy(static_cast<std::int32_t>(stepY[e]));
    for (int v = 0; v < kVectorsPerBlock; ++v) o.edge[e][v] = pattern.column[v] * sx + pattern.row[v] * sy;
  }
}

/// Coverage of a block from 32-bit lanes; only edges that cross the block are tested.
BlockMask coverLanes(const std::int64_t (&origin)[3], const bool (&crosses)[3], const BlockOffsets& o) {
  BlockMask mask = 0;
  for (int v = 0; v < kVectorsPerBlock; ++v) {
    auto inside = LaneInts(0) == LaneInts(0);
    for (int e = 0; e < 3; ++e)
      if (crosses[e]) inside = inside && (o.edge[e][v] + static_cast<std::int32_t>(origin[e]) >= 0);
    mask |= laneBits(inside) << (v * kLaneCount);
  }
  return mask;
}

/// Coverage of a block in 64-bit scalar arithmetic, for triangles too large for coverLanes.
BlockMask coverScalar(const std::int64_t (&origin)[3], const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3]) {
  BlockMask mask = 0;
  for (int row = 0; row < kBlockSize; ++row) {
    const std::int64_t r0 = origin[0] + stepY[0] * row, r1 = origin[1] + stepY[1] * row, r2 = origin[2] + stepY[2] * row;
    for (int col = 0; col < kBlockSize; ++col) {
      const bool covered = (r0 + stepX[0] * col) >= 0 && (r1 + stepX[1] * col) >= 0 && (r2 + stepX[2] * col) >= 0;
      mask |= BlockMask(covered) << (row * kBlockSize + col);
    }
  }
  return mask;
}

}  // namespace

void rasterizeTriangle(const RasterPrimitive& t, const Rect& tile, QuadEmitter& emitter) {
  const std::int32_t minX = std::max(t.minX, tile.x), maxX = std::min(t.maxX, tile.x + tile.width - 1);
  const std::int32_t minY = std::max(t.minY, tile.y), maxY = std::min(t.maxY, tile.y + tile.height - 1);
  if (minX > maxX || minY > maxY) return;
  const std::int64_t stepX[3] = {t.edgeA[0] * kSampleStep, t.edgeA[1] * kSampleStep, t.edgeA[2] * kSampleStep};
  const std::int64_t stepY[3] = {t.edgeB[0] * kSampleStep, t.edgeB[1] * kSampleStep, t.edgeB[2] * kSampleStep};
  const std::int64_t span = kBlockSize - 1;
  const bool lanes = offsetsFit32(stepX, stepY);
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
