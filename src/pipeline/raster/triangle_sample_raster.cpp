// Triangle coverage on a multisampled target (Vulkan 28.4 "Multisampling", 28.7.1
// "Basic Polygon Rasterization"): the edge functions of the 1-sample path, evaluated at
// every standard sample location of a pixel instead of its center. Sample positions are
// multiples of 1/16 pixel, so in the 1/256 grid the edge values stay exact integers and the
// top-left rule folded into edgeC applies per sample unchanged. Blocks are still rejected
// or accepted whole, against the box that holds all of the block's samples.
#include <algorithm>

#include "block_coverage.hpp"
#include "rasterizers.hpp"
#include "softgpu/detail/sample_locations.hpp"

namespace softgpu::detail {

namespace {

constexpr std::int64_t kPixel = 256;         // one pixel in 1/256 units
constexpr std::int64_t kSampleUnit = 16;     // one sample-location unit (1/16 pixel) in 1/256 units

/// min and max of a * v over v in [lo, hi].
void extremes(std::int64_t a, std::int64_t lo, std::int64_t hi, std::int64_t& mn, std::int64_t& mx) {
  mn = std::min(a * lo, a * hi);
  mx = std::max(a * lo, a * hi);
}

}  // namespace

void rasterizeTriangleSamples(const RasterPrimitive& t, const Rect& tile, QuadEmitter& emitter) {
  const auto [minX, minY, maxX, maxY] = boundsInTile(t, tile);
  if (minX > maxX || minY > maxY) return;
  const SampleLocations& locations = standardSampleLocations(emitter.samples());
  const int samples = locations.count;

  // Per sample, each edge's value at the sample minus its value at the pixel's corner.
  std::int64_t sampleDelta[kMaxSamples][3];
  std::int64_t loX = kPixel, hiX = 0, loY = kPixel, hiY = 0;  // the samples' box within a pixel
  for (int s = 0; s < samples; ++s) {
    const std::int64_t sx = locations.at[s].x * kSampleUnit, sy = locations.at[s].y * kSampleUnit;
    for (int e = 0; e < 3; ++e) sampleDelta[s][e] = t.edgeA[e] * sx + t.edgeB[e] * sy;
    loX = std::min(loX, sx), hiX = std::max(hiX, sx), loY = std::min(loY, sy), hiY = std::max(hiY, sy);
  }
  const std::int64_t stepX[3] = {t.edgeA[0] * kPixel, t.edgeA[1] * kPixel, t.edgeA[2] * kPixel};
  const std::int64_t stepY[3] = {t.edgeB[0] * kPixel, t.edgeB[1] * kPixel, t.edgeB[2] * kPixel};
  // The samples of a block lie less than 8 pixels apart on each axis.
  const bool lanes = offsetsFit32(stepX, stepY, kBlockSize);
  BlockOffsets offsets;
  if (lanes) makeOffsets(stepX, stepY, offsets);
  const std::int64_t boxHiX = (kBlockSize - 1) * kPixel + hiX, boxHiY = (kBlockSize - 1) * kPixel + hiY;
  // A block's reference value is the edge's at its corner; its sample points lie in the box
  // [loX, boxHiX] x [loY, boxHiY] from there (see triangle_raster.cpp).
  const std::int32_t bx0 = minX & ~(kBlockSize - 1), by0 = minY & ~(kBlockSize - 1);
  BlockEdgeWalk walk;
  for (int e = 0; e < 3; ++e) {
    std::int64_t xMin, xMax, yMin, yMax;
    extremes(t.edgeA[e], loX, boxHiX, xMin, xMax);
    extremes(t.edgeB[e], loY, boxHiY, yMin, yMax);
    walk.lowest[e] = xMin + yMin;
    walk.highest[e] = xMax + yMax;
    walk.stepX[e] = t.edgeA[e] * (kBlockSize * kPixel);
    walk.stepY[e] = t.edgeB[e] * (kBlockSize * kPixel);
    walk.row[e] = t.edgeA[e] * (bx0 * kPixel) + t.edgeB[e] * (by0 * kPixel) + t.edgeC[e];
  }

  BlockMask planes[kMaxSamples];
  for (std::int32_t by = by0; by <= maxY; by += kBlockSize) {
    std::int64_t corner[3] = {walk.row[0], walk.row[1], walk.row[2]};
    // The corner steps in the loop's increment, which every `continue` below still runs.
    for (std::int32_t bx = bx0; bx <= maxX; bx += kBlockSize, corner[0] += walk.stepX[0], corner[1] += walk.stepX[1],
                      corner[2] += walk.stepX[2]) {
      const BlockClass block = classifyBlock(corner, walk);
      if (block.rejected) continue;
      const BlockMask bounds = rectangleMask(bx, by, minX, minY, maxX, maxY);
      if (block.inside) {
        emitter.emitBlock(bx, by, bounds);
        continue;
      }
      BlockMask pixels = 0;
      for (int s = 0; s < samples; ++s) {
        const std::int64_t origin[3] = {corner[0] + sampleDelta[s][0], corner[1] + sampleDelta[s][1],
                                        corner[2] + sampleDelta[s][2]};
        planes[s] = (lanes ? coverLanes(origin, block.crosses, offsets) : coverScalar(origin, stepX, stepY)) & bounds;
        pixels |= planes[s];
      }
      if (pixels) emitter.emitSampleBlock(bx, by, pixels, planes);
    }
    for (int e = 0; e < 3; ++e) walk.row[e] += walk.stepY[e];
  }
}

}  // namespace softgpu::detail
