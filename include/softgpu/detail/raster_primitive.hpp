// The hand-off between the frontend and the backend: a primitive after setup, as binned
// into the tiles it touches. Interpolation data is a set of screen-space planes shared by
// triangles, lines and points, so one fragment kernel serves all three.
#pragma once

#include <algorithm>
#include <cstdint>

#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

struct DrawContext;

/// An affine function of window position, relative to the primitive's reference point:
/// value(x, y) = a * (x - refX) + b * (y - refY) + c.
struct ScreenPlane {
  float a = 0.0f, b = 0.0f, c = 0.0f;
};

/// An affine function of window position that is zero at the reference point, as a
/// barycentric of the other vertices is at vertex 0: value(x, y) = a * (x - refX) + b * (y - refY).
/// Stored without the plane's constant, it keeps four of them out of every record.
struct ScreenGradient {
  float a = 0.0f, b = 0.0f;
};

enum class PrimitiveKind : std::uint8_t { Triangle, Line, Point };

struct RasterPrimitive {
  PrimitiveKind kind = PrimitiveKind::Triangle;
  bool frontFacing = true;
  std::uint8_t viewport = 0;  ///< its index, which selects the depth range (DrawContext::depthRanges)
  std::uint32_t primitiveId = 0;
  const DrawContext* draw = nullptr;

  // Interpolation. With perspective barycentrics b_i = perspB_i * w and w = 1 / invW, a
  // varying is attributes[k] + b1 * attributes[N + k] + b2 * attributes[2N + k]
  // (the value at vertex 0 and the differences to vertices 1 and 2). noperspective varyings
  // use the screen-linear barycentrics linearB_i instead. Flat varyings have zero differences.
  float refX = 0.0f, refY = 0.0f;
  ScreenGradient perspB1, perspB2;
  ScreenPlane invW;
  ScreenGradient linearB1, linearB2;
  ScreenPlane depth;
  const float* attributes = nullptr;       ///< 3 * N floats, N = the draw's varying count

  /// Pixels that may be covered, inclusive, already clipped to the scissor and target: 16 bits
  /// hold any target's (Image::kMaxDimension); users widen them before arithmetic.
  std::int16_t minX = 0, minY = 0, maxX = -1, maxY = -1;

  // Triangles: edge functions E_i(s) = edgeA[i] * s.x + edgeB[i] * s.y + edgeC[i] at sample
  // positions s in 1/256 pixel (pixel (i, j) samples at (256 i + 128, 256 j + 128)), oriented
  // positive inside and with the top-left fill rule folded into edgeC: covered iff all >= 0.
  // A and B are coordinate differences (< 2^24 within the guard band) and fit 32 bits, which
  // keeps the record small; users widen them to 64 bits before multiplying.
  std::int32_t edgeA[3]{}, edgeB[3]{};
  union {
    std::int64_t edgeC[3]{};
    /// Lines, which have no edge functions: the window endpoints x0, y0, x1, y1; one fragment
    /// per pixel column (x-major) or row (y-major).
    float lineEnds[4];
  };
};
/// A primitive's pixel bounds within a tile, inclusive, widened to 32 bits (empty: min > max).
struct TileBounds {
  std::int32_t minX, minY, maxX, maxY;
};
inline TileBounds boundsInTile(const RasterPrimitive& p, const Rect& tile) {
  return {std::max<std::int32_t>(p.minX, tile.x), std::max<std::int32_t>(p.minY, tile.y),
          std::min<std::int32_t>(p.maxX, tile.x + tile.width - 1), std::min<std::int32_t>(p.maxY, tile.y + tile.height - 1)};
}

// Each record is written by the frontend and read back by the backend once per binned primitive:
// its size is frame time (docs/performance.md), so it should only grow on purpose.
static_assert(sizeof(RasterPrimitive) == 144, "RasterPrimitive changed size");

}  // namespace softgpu::detail
