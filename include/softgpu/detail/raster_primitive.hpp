// The hand-off between the frontend and the backend: a primitive after setup, as binned
// into the tiles it touches. Interpolation data is a set of screen-space planes shared by
// triangles, lines and points, so one fragment kernel serves all three.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>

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

/// The perspective-correct interpolation of a draw with varyings, stored right after each of
/// its records (RasterPrimitive::varyingPlanes). With perspective barycentrics b_i = perspB_i * w
/// and w = 1 / invW, a varying is attributes[k] + b1 * attributes[N + k] + b2 * attributes[2N + k]
/// (the value at vertex 0 and the differences to vertices 1 and 2). Flat varyings have zero
/// differences.
struct VaryingPlanes {
  const float* attributes = nullptr;  ///< 3 * N floats, N = the draw's varying count
  ScreenGradient perspB1, perspB2;
};

/// The screen-linear barycentrics that noperspective varyings use instead of perspB_i, after
/// VaryingPlanes in the records of draws with such varyings (RasterPrimitive::linearPlanes).
struct LinearPlanes {
  ScreenGradient linearB1, linearB2;
};

/// Which parts follow a draw's records: a record holds only what its draw's kernel reads
/// (the backend reads records at memory speed; a draw without varyings, such as a depth or
/// an unlit pass, needs no interpolation planes).
struct RecordLayout {
  bool varyings = false;  ///< VaryingPlanes follow
  bool linear = false;    ///< LinearPlanes follow those (only with varyings)
};

/// A triangle's pixels within the 4x4 pixels whose top-left is its bounds' corner rounded down
/// to even coordinates (four 2x2 quads), in the fragment kernel's lane order: bit 4 * quad +
/// 2 * dy + dx, the quads row by row.
using QuadWindowLanes = std::uint16_t;

/// The lane of the pixel at (column, row) from the quad window's origin.
constexpr int quadWindowLane(int column, int row) {
  return 4 * (2 * (row >> 1) + (column >> 1)) + 2 * (row & 1) + (column & 1);
}
/// The column and row from the quad window's origin of the pixel in lane `lane`.
constexpr int quadWindowColumn(int lane) { return 2 * ((lane >> 2) & 1) + (lane & 1); }
constexpr int quadWindowRow(int lane) { return 2 * (lane >> 3) + ((lane >> 1) & 1); }

/// The lanes of the window's pixels in columns c0..c1 and rows r0..r1 (inclusive).
constexpr QuadWindowLanes quadWindowLanesWithin(int c0, int c1, int r0, int r1) {
  QuadWindowLanes lanes = 0;
  for (int lane = 0; lane < 16; ++lane) {
    const int column = quadWindowColumn(lane), row = quadWindowRow(lane);
    if (column >= c0 && column <= c1 && row >= r0 && row <= r1) lanes |= static_cast<QuadWindowLanes>(1u << lane);
  }
  return lanes;
}

struct RasterPrimitive {
  // A whole byte: g++ 12 cannot list-initialize a scoped-enum bit field (batchTriangle does).
  PrimitiveKind kind = PrimitiveKind::Triangle;
  // Bit fields: with them the window's lanes fit beside, and the record keeps its size.
  bool frontFacing : 1 = true;
  std::uint8_t viewport : 7 = 0;  ///< its index, which selects the depth range (DrawContext::depthRanges)
  /// Triangles whose bounds fit their quad window: its covered pixels, as batched setup found
  /// them (8 triangles at a time, where the backend would test one). 0: test the edges.
  QuadWindowLanes windowLanes = 0;
  std::uint32_t primitiveId = 0;
  const DrawContext* draw = nullptr;

  // Planes of window position relative to the reference point (refX, refY); the varyings'
  // follow the record (VaryingPlanes).
  float refX = 0.0f, refY = 0.0f;
  ScreenPlane invW;
  ScreenPlane depth;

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

  /// The parts after the record, which only a record of a draw whose RecordLayout has them
  /// may ask for (the kernels know from their shader's varyings, setup from the layout).
  VaryingPlanes& varyingPlanes() { return *std::launder(reinterpret_cast<VaryingPlanes*>(tail())); }
  const VaryingPlanes& varyingPlanes() const { return const_cast<RasterPrimitive*>(this)->varyingPlanes(); }
  LinearPlanes& linearPlanes() { return *std::launder(reinterpret_cast<LinearPlanes*>(tail() + sizeof(VaryingPlanes))); }
  const LinearPlanes& linearPlanes() const { return const_cast<RasterPrimitive*>(this)->linearPlanes(); }

 private:
  std::byte* tail() { return reinterpret_cast<std::byte*>(this) + sizeof(RasterPrimitive); }
};

static_assert(kMaxViewports <= 128, "RasterPrimitive::viewport holds 7 bits");
static_assert(sizeof(RasterPrimitive) % alignof(VaryingPlanes) == 0 && sizeof(VaryingPlanes) % alignof(LinearPlanes) == 0,
              "the parts after a record must be aligned where they follow it");

/// Bytes of one record of a draw with this layout, its parts included.
constexpr std::size_t recordBytes(RecordLayout layout) {
  return sizeof(RasterPrimitive) + (layout.varyings ? sizeof(VaryingPlanes) : 0) +
         (layout.linear ? sizeof(LinearPlanes) : 0);
}

/// Creates a record as `make` returns it (a RasterPrimitive prvalue, which is built in place),
/// with the layout's parts, in `storage` (recordBytes(layout) bytes, aligned for
/// RasterPrimitive): a record's fields are then written once, not first with their defaults.
template <class Make> RasterPrimitive* createRecord(void* storage, RecordLayout layout, Make&& make) {
  auto* record = new (storage) RasterPrimitive(make());
  if (layout.varyings) new (&record->varyingPlanes()) VaryingPlanes;
  if (layout.linear) new (&record->linearPlanes()) LinearPlanes;
  return record;
}

/// Creates a record with its defaults and the layout's parts in `storage`.
inline RasterPrimitive* createRecord(void* storage, RecordLayout layout) {
  return createRecord(storage, layout, [] { return RasterPrimitive{}; });
}

/// A record with every part, for records kept in arrays or on the stack (tests, benchmarks):
/// the parts lie where RasterPrimitive::varyingPlanes and linearPlanes look for them.
struct FullRecord {
  RasterPrimitive primitive;
  VaryingPlanes varyings;
  LinearPlanes linear;
};
static_assert(offsetof(FullRecord, varyings) == sizeof(RasterPrimitive) &&
              offsetof(FullRecord, linear) == sizeof(RasterPrimitive) + sizeof(VaryingPlanes) &&
              sizeof(FullRecord) == recordBytes({true, true}));

/// Pixels in a primitive's bounds (what Hi-Z and deferral weigh a primitive by).
inline std::int64_t boundsArea(const RasterPrimitive& p) {
  return std::int64_t(p.maxX - p.minX + 1) * (p.maxY - p.minY + 1);
}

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
static_assert(sizeof(RasterPrimitive) == 104, "RasterPrimitive changed size");

}  // namespace softgpu::detail
