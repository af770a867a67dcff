// Coverage of one primitive within one tile, emitted as 8x8 block masks.
#pragma once

#include "quad_emitter.hpp"
#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// Triangles: edge functions tested per block (reject / accept whole / per pixel).
void rasterizeTriangle(const RasterPrimitive& triangle, const Rect& tile, QuadEmitter& emitter);

/// Triangles on a multisampled target: the same edge functions at each standard sample
/// location (triangle_sample_raster.cpp); rasterizeTriangle forwards there.
void rasterizeTriangleSamples(const RasterPrimitive& triangle, const Rect& tile, QuadEmitter& emitter);

/// The covered pixels of a small triangle within a tile, as the lanes (QuadWindowLanes' order)
/// of the four quads whose top-left pixel is (x, y), both even.
struct QuadWindow {
  std::int32_t x = 0, y = 0;
  std::uint32_t lanes = 0;
};
/// The quad window whose coverage setup found (RasterPrimitive::windowLanes, not 0), cut to the
/// tile where it crosses the tile's border; its lanes may then be 0. Inline: the backend takes
/// one for every small triangle.
inline QuadWindow setUpQuadWindowInTile(const RasterPrimitive& t, const Rect& tile) {
  const std::int32_t x0 = t.minX & ~1, y0 = t.minY & ~1;
  std::uint32_t lanes = t.windowLanes;
  const std::int32_t right = tile.x + tile.width - 1, bottom = tile.y + tile.height - 1;
  if (x0 < tile.x || y0 < tile.y || x0 + 3 > right || y0 + 3 > bottom)
    lanes &= quadWindowLanesWithin(tile.x - x0, right - x0, tile.y - y0, bottom - y0);
  return {x0, y0, lanes};
}

/// Lines, one pixel wide: x-major lines get one fragment per pixel column whose center lies
/// in [min x, max x) of the segment, at the row floor(y(center)); y-major lines likewise by
/// rows. The half-open span keeps connected strips from drawing shared vertices twice.
void rasterizeLine(const RasterPrimitive& line, const Rect& tile, QuadEmitter& emitter);
/// Points: the square the setup bounds hold.
void rasterizePoint(const RasterPrimitive& point, const Rect& tile, QuadEmitter& emitter);

}  // namespace softgpu::detail
