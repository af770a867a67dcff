// Coverage of an 8x8 block by a triangle's three edge functions, from the edge values at the
// block's first sample point and the per-pixel steps: in 32-bit SIMD lanes where the values
// fit, in 64-bit scalar arithmetic otherwise. Shared by the 1-sample and the multisample
// triangle rasterizers (one call per sample plane there).
#pragma once

#include <array>
#include <cstdint>
#include <cstdlib>

#include "quad_emitter.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

inline constexpr int kPixelsPerBlock = kBlockSize * kBlockSize;
inline constexpr int kVectorsPerBlock = kPixelsPerBlock / kLaneCount;

/// Per edge, the edge function's offset from the block's first pixel at every pixel of a
/// block, as vectors of 32-bit lanes (pixel p = vector * lanes + lane, row-major).
struct BlockOffsets {
  std::array<std::array<LaneInts, kVectorsPerBlock>, 3> edge;
};

/// Whether edge values within a block fit 32 bits: (|stepX| + |stepY|) * span < 2^31, where
/// span (in pixels) bounds the distance between the block's sample points per axis, so that
/// every value of an edge that crosses the block does too.
inline bool offsetsFit32(const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3], std::int64_t span) {
  for (int e = 0; e < 3; ++e)
    if ((std::abs(stepX[e]) + std::abs(stepY[e])) * span >= (std::int64_t{1} << 31)) return false;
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

inline void makeOffsets(const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3], BlockOffsets& o) {
  static const PixelPattern pattern;
  for (int e = 0; e < 3; ++e) {
    const LaneInts sx(static_cast<std::int32_t>(stepX[e])), sy(static_cast<std::int32_t>(stepY[e]));
    for (int v = 0; v < kVectorsPerBlock; ++v) o.edge[e][v] = pattern.column[v] * sx + pattern.row[v] * sy;
  }
}

/// The three edge functions walked block by block, set up once per triangle: per edge the
/// offsets from a block's reference value to the edge's least and greatest values over the
/// block's sample points (a linear function's extremes lie at the corners of their box), the
/// steps to the next block along x and y, and the reference value at the current row's first
/// block.
struct BlockEdgeWalk {
  std::int64_t lowest[3], highest[3], stepX[3], stepY[3], row[3];
};

/// How a block lies against the edges, from its reference values: rejected when outside an
/// edge at every sample point, inside when inside all edges at all of them; crosses[e] when
/// edge e may leave some point out (the ones per-point coverage must test).
struct BlockClass {
  bool rejected = false, inside = true;
  bool crosses[3];
};

inline BlockClass classifyBlock(const std::int64_t (&at)[3], const BlockEdgeWalk& w) {
  BlockClass c;
  for (int e = 0; e < 3; ++e) {
    const bool below = at[e] + w.lowest[e] < 0;
    c.rejected |= at[e] + w.highest[e] < 0;
    c.crosses[e] = below;
    c.inside &= !below;
  }
  return c;
}

/// Coverage of a block from 32-bit lanes; only edges that cross the block are tested.
inline BlockMask coverLanes(const std::int64_t (&origin)[3], const bool (&crosses)[3], const BlockOffsets& o) {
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
inline BlockMask coverScalar(const std::int64_t (&origin)[3], const std::int64_t (&stepX)[3], const std::int64_t (&stepY)[3]) {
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

}  // namespace softgpu::detail
