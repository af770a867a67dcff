// Triangle coverage by integer edge functions with the fill rule folded into the constant
// (see RasterPrimitive::edgeC), over 8x8 blocks: a block all outside one edge is skipped, a
// block inside all three edges is accepted whole, the rest are tested pixel by pixel, in
// SIMD lanes where the edge values of a block fit 32 bits. Small triangles skip the blocks:
// their few pixels are tested at once, in one vector of lanes laid out as the kernel's quads
// (pixels within four quads), one by one, or in one 8x8 window of lanes.
#include <algorithm>
#include <array>
#include <cstdlib>

#include "block_coverage.hpp"
#include "rasterizers.hpp"

namespace softgpu::detail {

namespace {

constexpr std::int64_t kSampleStep = 256;  // one pixel in 1/256 units
constexpr std::int64_t kSampleOffset = 128;

/// Triangles whose whole bounds span at most this many pixels per axis take the small path.
constexpr std::int32_t kSmallTriangleSpan = 4;

/// A small triangle: its few pixels tested one by one (the same integer edge values as the
/// block path), grouped into the at most 2x2 blocks they fall in and emitted in the block
/// path's order with the same masks. Hi-Z is never asked: it applies only to triangles of at
/// least 64 pixels of bounds (HierarchicalDepth::spansABlock), and these have at most 16.
void rasterizeSmallTriangle(const RasterPrimitive& t, std::int32_t minX, std::int32_t minY, std::int32_t maxX,
                            std::int32_t maxY, QuadEmitter& emitter) {
  const std::int32_t bx0 = minX & ~(kBlockSize - 1), by0 = minY & ~(kBlockSize - 1);
  BlockMask masks[2][2] = {};
  const std::int64_t a[3] = {t.edgeA[0], t.edgeA[1], t.edgeA[2]}, b[3] = {t.edgeB[0], t.edgeB[1], t.edgeB[2]};
  for (std::int32_t y = minY; y <= maxY; ++y) {
    const std::int64_t sy = y * kSampleStep + kSampleOffset;
    for (std::int32_t x = minX; x <= maxX; ++x) {
      const std::int64_t sx = x * kSampleStep + kSampleOffset;
      const bool covered = a[0] * sx + b[0] * sy + t.edgeC[0] >= 0 && a[1] * sx + b[1] * sy + t.edgeC[1] >= 0 &&
                           a[2] * sx + b[2] * sy + t.edgeC[2] >= 0;
      masks[(y - by0) >> 3][(x - bx0) >> 3] |= BlockMask(covered) << ((y & (kBlockSize - 1)) * kBlockSize + (x & (kBlockSize - 1)));
    }
  }
  for (int row = 0; row < 2; ++row)
    for (int column = 0; column < 2; ++column)
      if (masks[row][column]) emitter.emitBlock(bx0 + column * kBlockSize, by0 + row * kBlockSize, masks[row][column]);
}

/// Per pixel of four quads (2x2 quads, 4x4 pixels), in the kernel's lane order (lane = 4 *
/// quad + 2 * dy + dx, quads row by row): its column and row from the top-left pixel, per
/// vector of lanes.
struct QuadWindowPattern {
  static constexpr int kPixels = 16;
  static_assert(kPixels % kLaneCount == 0, "lanes are at most 16 (AVX-512 floats)");
  static constexpr int kVectors = kPixels / kLaneCount;
  std::array<LaneInts, kVectors> column, row;

  QuadWindowPattern() {
    for (int v = 0; v < kVectors; ++v) {
      column[v] = LaneInts([v](int lane) { return quadWindowColumn(v * kLaneCount + lane); });
      row[v] = LaneInts([v](int lane) { return quadWindowRow(v * kLaneCount + lane); });
    }
  }
};

/// A triangle whose pixels within the tile lie in the four quads at an even corner: their 16
/// pixels tested at once in 32-bit lanes (the block path's integer edge values, exact while
/// they fit 32 bits) and handed to the emitter as quads, with no block masks between. Returns
/// false, having emitted nothing, when the pixels or the edge values do not fit.
bool rasterizeQuadWindow(const RasterPrimitive& t, std::int32_t minX, std::int32_t minY, std::int32_t maxX,
                         std::int32_t maxY, QuadEmitter& emitter) {
  const std::int32_t x0 = minX & ~1, y0 = minY & ~1;
  if (maxX - x0 >= 4 || maxY - y0 >= 4 || !emitter.takesQuads()) return false;
  const std::int64_t sx = x0 * kSampleStep + kSampleOffset, sy = y0 * kSampleStep + kSampleOffset;
  std::int64_t origin[3];
  for (int e = 0; e < 3; ++e) {
    origin[e] = t.edgeA[e] * sx + t.edgeB[e] * sy + t.edgeC[e];
    const std::int64_t reach = (std::abs(std::int64_t{t.edgeA[e]}) + std::abs(std::int64_t{t.edgeB[e]})) * kSampleStep * 3;
    if (std::abs(origin[e]) + reach >= (std::int64_t{1} << 31)) return false;
  }
  static const QuadWindowPattern pattern;
  const LaneInts c0(minX - x0), c1(maxX - x0), r0(minY - y0), r1(maxY - y0);
  std::uint32_t lanes = 0;
  for (int v = 0; v < QuadWindowPattern::kVectors; ++v) {
    const LaneInts &column = pattern.column[v], &row = pattern.row[v];
    auto inside = column >= c0 && column <= c1 && row >= r0 && row <= r1;
    for (int e = 0; e < 3; ++e)
      inside = inside && (column * static_cast<std::int32_t>(t.edgeA[e] * kSampleStep) +
                              row * static_cast<std::int32_t>(t.edgeB[e] * kSampleStep) +
                              static_cast<std::int32_t>(origin[e]) >=
                          0);
    lanes |= static_cast<std::uint32_t>(laneBits(inside)) << (v * kLaneCount);
  }
  emitter.emitQuads(x0, y0, lanes);
  return true;
}

/// Triangles whose bounds span at most this many pixels per axis, and fewer pixels than Hi-Z
/// asks for (HierarchicalDepth::spansABlock), may take the window path.
constexpr std::int32_t kWindowSpan = kBlockSize;

/// The part of `window` (bit 8 * row + column for the pixel at (column, row) from the window's
/// origin) that falls in each of the at most 2x2 tile-aligned blocks, for a window origin at
/// (ox, oy) within its first block: [0] and [1] the upper blocks, [2] and [3] the lower ones.
void splitWindow(BlockMask window, int ox, int oy, BlockMask (&blocks)[4]) {
  constexpr BlockMask kColumns = 0x0101010101010101ull;  // column 0 of every row
  const BlockMask stays = kColumns * ((1u << (kBlockSize - ox)) - 1);  // columns left in the first block
  // Masked first, so that no bit crosses into the next row when shifted along it.
  const BlockMask left = (window & stays) << ox;
  const BlockMask right = ox == 0 ? 0 : (window & ~stays) >> (kBlockSize - ox);
  const int down = kBlockSize * oy;
  blocks[0] = left << down;
  blocks[1] = right << down;
  blocks[2] = oy == 0 ? 0 : left >> (kPixelsPerBlock - down);
  blocks[3] = oy == 0 ? 0 : right >> (kPixelsPerBlock - down);
}

/// A triangle whose pixels within the tile fit one 8x8 window at its (clipped) bounds' corner,
/// tested in 32-bit lanes as a block is, then split into the blocks it covers and emitted in the
/// block path's order with the same masks. Returns false, having emitted nothing, when edge
/// values in the window do not fit 32 bits (a large triangle scissored to a few pixels).
bool rasterizeWindow(const RasterPrimitive& t, const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3],
                     std::int32_t minX, std::int32_t minY, std::int32_t maxX, std::int32_t maxY, QuadEmitter& emitter) {
  std::int64_t origin[3];
  const std::int64_t sx = minX * kSampleStep + kSampleOffset, sy = minY * kSampleStep + kSampleOffset;
  for (int e = 0; e < 3; ++e) {
    origin[e] = t.edgeA[e] * sx + t.edgeB[e] * sy + t.edgeC[e];
    const std::int64_t reach = (std::abs(stepX[e]) + std::abs(stepY[e])) * (kBlockSize - 1);
    if (std::abs(origin[e]) + reach >= (std::int64_t{1} << 31)) return false;
  }
  BlockOffsets offsets;
  makeOffsets(stepX, stepY, offsets);
  const bool crosses[3] = {true, true, true};
  const BlockMask window = coverLanes(origin, crosses, offsets) & rectangleMask(0, 0, 0, 0, maxX - minX, maxY - minY);
  const std::int32_t bx0 = minX & ~(kBlockSize - 1), by0 = minY & ~(kBlockSize - 1);
  BlockMask blocks[4];
  splitWindow(window, minX - bx0, minY - by0, blocks);
  for (int b = 0; b < 4; ++b)
    if (blocks[b]) emitter.emitBlock(bx0 + (b & 1) * kBlockSize, by0 + (b >> 1) * kBlockSize, blocks[b]);
  return true;
}

/// The paths after the quad window's, out of line: the block walk keeps a large frame, which
/// the many small triangles that take the quad window need not set up.
[[gnu::noinline]] void rasterizeTriangleBeyondQuads(const RasterPrimitive& t, std::int32_t minX, std::int32_t minY,
                                                   std::int32_t maxX, std::int32_t maxY, QuadEmitter& emitter) {
  static_assert(kSmallTriangleSpan * kSmallTriangleSpan < kBlockSize * kBlockSize && kSmallTriangleSpan <= kBlockSize);
  if (t.maxX - t.minX < kSmallTriangleSpan && t.maxY - t.minY < kSmallTriangleSpan)
    return rasterizeSmallTriangle(t, minX, minY, maxX, maxY, emitter);
  const std::int64_t stepX[3] = {t.edgeA[0] * kSampleStep, t.edgeA[1] * kSampleStep, t.edgeA[2] * kSampleStep};
  const std::int64_t stepY[3] = {t.edgeB[0] * kSampleStep, t.edgeB[1] * kSampleStep, t.edgeB[2] * kSampleStep};
  static_assert(kWindowSpan <= kBlockSize);
  if (t.maxX - t.minX < kWindowSpan && t.maxY - t.minY < kWindowSpan &&
      boundsArea(t) < kPixelsPerBlock &&
      rasterizeWindow(t, stepX, stepY, minX, minY, maxX, maxY, emitter))
    return;
  const std::int64_t span = kBlockSize - 1;
  const bool lanes = offsetsFit32(stepX, stepY, span);
  BlockOffsets offsets;
  if (lanes) makeOffsets(stepX, stepY, offsets);

  // Blocks are aligned to the tile grid (tile origins are multiples of 8); a block's reference
  // value is the edge's at its first sample point, and classifying it costs two additions and
  // two comparisons per edge.
  const std::int32_t bx0 = minX & ~(kBlockSize - 1), by0 = minY & ~(kBlockSize - 1);
  BlockEdgeWalk walk;
  for (int e = 0; e < 3; ++e) {
    const std::int64_t x = stepX[e] * span, y = stepY[e] * span;
    walk.lowest[e] = std::min<std::int64_t>(x, 0) + std::min<std::int64_t>(y, 0);
    walk.highest[e] = std::max<std::int64_t>(x, 0) + std::max<std::int64_t>(y, 0);
    walk.stepX[e] = stepX[e] * kBlockSize;
    walk.stepY[e] = stepY[e] * kBlockSize;
    walk.row[e] = t.edgeA[e] * (bx0 * kSampleStep + kSampleOffset) + t.edgeB[e] * (by0 * kSampleStep + kSampleOffset) +
                  t.edgeC[e];
  }
  for (std::int32_t by = by0; by <= maxY; by += kBlockSize) {
    std::int64_t origin[3] = {walk.row[0], walk.row[1], walk.row[2]};
    for (std::int32_t bx = bx0; bx <= maxX; bx += kBlockSize) {
      const BlockClass block = classifyBlock(origin, walk);
      if (!block.rejected && !emitter.occluded(bx, by)) {
        const BlockMask bounds = rectangleMask(bx, by, minX, minY, maxX, maxY);
        if (block.inside) {
          emitter.emitBlock(bx, by, bounds);
        } else {
          const BlockMask mask =
              (lanes ? coverLanes(origin, block.crosses, offsets) : coverScalar(origin, stepX, stepY)) & bounds;
          if (mask) emitter.emitBlock(bx, by, mask);
        }
      }
      for (int e = 0; e < 3; ++e) origin[e] += walk.stepX[e];
    }
    for (int e = 0; e < 3; ++e) walk.row[e] += walk.stepY[e];
  }
}

}  // namespace

void rasterizeTriangle(const RasterPrimitive& t, const Rect& tile, QuadEmitter& emitter) {
  if (emitter.samples() > 1) return rasterizeTriangleSamples(t, tile, emitter);
  if (t.windowLanes != 0 && emitter.takesQuads()) {
    const QuadWindow window = setUpQuadWindowInTile(t, tile);
    if (window.lanes != 0) emitter.emitQuads(window.x, window.y, window.lanes);
    return;
  }
  const auto [minX, minY, maxX, maxY] = boundsInTile(t, tile);
  if (minX > maxX || minY > maxY) return;
  if (rasterizeQuadWindow(t, minX, minY, maxX, maxY, emitter)) return;
  rasterizeTriangleBeyondQuads(t, minX, minY, maxX, maxY, emitter);
}

}  // namespace softgpu::detail
