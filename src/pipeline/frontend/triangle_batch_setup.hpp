// Setup of several triangles at once, one per SIMD lane: the common case of a mesh draw
// (triangles inside the guard band, filled, one sample per pixel, no depth bias) takes the
// same steps as setupTriangle, area and culling, edge functions with the fill rule, pixel
// bounds, the coverage test of tiny bounds and the interpolation planes, in about two thirds
// of setupTriangle's time per triangle (kernel_bench). The arithmetic is setupTriangle's,
// in doubles: window positions are below kBatchSetupReach, so its integer products are exact
// in a double's 53 bits, and its plane math was done in double already; each lane's record is
// bit for bit the one setupTriangle writes, but for one addition: the coverage of a small
// triangle's quad window (RasterPrimitive::windowLanes), tested here for 8 triangles at once
// so that the backend need not test it for each.
#pragma once

#include <cstdint>

#include "primitive_setup.hpp"

namespace softgpu::detail {

inline constexpr int kTriangleBatch = 8;

/// Window coordinates the batch takes lie within +-2^25 in 1/256 pixel (131,072 pixels; the
/// guard band reaches 8,192 pixels past the viewport): there every product of setup (below
/// 2^53) is exact in a double. The frontend sends vertices beyond, in viewports of that size,
/// to setupTriangle's 64-bit arithmetic.
inline constexpr std::int64_t kBatchSetupReach = std::int64_t{1} << 25;

/// The window vertices of up to kTriangleBatch triangles, triangle t in lane t.
// Lanes past `count` keep an earlier batch's triangles (zero at first), so that every lane
// computes with finite values.
struct TriangleBatch {
  int count = 0;
  double x[3][kTriangleBatch]{}, y[3][kTriangleBatch]{};  ///< snapped, 1/256 pixel
  double z[3][kTriangleBatch]{}, invW[3][kTriangleBatch]{};

  /// Appends a triangle of window vertices (WindowVertex, or any type with its members x, y,
  /// z and invW, as the frontend's prepared vertices).
  template <class Vertex> void add(const Vertex& a, const Vertex& b, const Vertex& c) {
    const Vertex* v[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
      x[i][count] = static_cast<double>(v[i]->x);
      y[i][count] = static_cast<double>(v[i]->y);
      z[i][count] = v[i]->z;
      invW[i][count] = v[i]->invW;
    }
    ++count;
  }
};

/// What setup found for each triangle of a batch.
struct TriangleBatchSetup {
  bool kept[kTriangleBatch];  ///< else culled (zero area, facing, or no sample covered)
  bool frontFacing[kTriangleBatch];
  std::int32_t edgeA[3][kTriangleBatch], edgeB[3][kTriangleBatch];
  std::int64_t edgeC[3][kTriangleBatch];
  std::int32_t minX[kTriangleBatch], maxX[kTriangleBatch], minY[kTriangleBatch], maxY[kTriangleBatch];
  std::int32_t windowLanes[kTriangleBatch];  ///< RasterPrimitive::windowLanes
  float refX[kTriangleBatch], refY[kTriangleBatch];
  float linear[4][kTriangleBatch];  ///< linearB1.a, .b, linearB2.a, .b
  float persp[4][kTriangleBatch];   ///< perspB1.a, .b, perspB2.a, .b
  float invW[3][kTriangleBatch];    ///< the 1/w plane's a, b, c
  float depth[3][kTriangleBatch];   ///< the depth plane's a, b, c
};

/// Sets up the batch's triangles for viewport `vp` (of a single-sample target, without depth
/// bias: setupTriangle covers the rest).
void setupTriangleBatch(const TriangleBatch& batch, const ViewportTransform& vp, CullMode cull, FrontFace frontFace,
                        TriangleBatchSetup& out);

/// The record of triangle `lane` of a kept setup, as setupTriangle writes it but for the parts
/// after it (createBatchRecord). Inline: it runs once per binned triangle.
inline RasterPrimitive batchTriangle(const TriangleBatchSetup& setup, int lane, const ViewportTransform& vp,
                                     const DrawContext& draw, std::uint32_t primitiveId) {
  // Within the viewport's pixels (a kept triangle covers some), so bounds within 16 bits.
  return {.kind = PrimitiveKind::Triangle,
          .frontFacing = setup.frontFacing[lane],
          .viewport = static_cast<std::uint8_t>(vp.index),
          .windowLanes = static_cast<QuadWindowLanes>(setup.windowLanes[lane]),
          .primitiveId = primitiveId,
          .draw = &draw,
          .refX = setup.refX[lane],
          .refY = setup.refY[lane],
          .invW = {setup.invW[0][lane], setup.invW[1][lane], setup.invW[2][lane]},
          .depth = {setup.depth[0][lane], setup.depth[1][lane], setup.depth[2][lane]},
          .minX = static_cast<std::int16_t>(setup.minX[lane]),
          .minY = static_cast<std::int16_t>(setup.minY[lane]),
          .maxX = static_cast<std::int16_t>(setup.maxX[lane]),
          .maxY = static_cast<std::int16_t>(setup.maxY[lane]),
          .edgeA = {setup.edgeA[0][lane], setup.edgeA[1][lane], setup.edgeA[2][lane]},
          .edgeB = {setup.edgeB[0][lane], setup.edgeB[1][lane], setup.edgeB[2][lane]},
          .edgeC = {setup.edgeC[0][lane], setup.edgeC[1][lane], setup.edgeC[2][lane]}};
}

/// Creates the record of triangle `lane` of a kept setup in `storage` (recordBytes(layout)
/// bytes, aligned for RasterPrimitive), with the parts `layout` has, each written once; the
/// frontend's path, which knows its draw's layout (storeVaryingPlanes would load it through
/// the record's draw, after the record's stores).
inline RasterPrimitive* createBatchRecord(void* storage, RecordLayout layout, const TriangleBatchSetup& setup,
                                          int lane, const ViewportTransform& vp, const DrawContext& draw,
                                          std::uint32_t primitiveId, const float* attributes) {
  auto* record = new (storage) RasterPrimitive(batchTriangle(setup, lane, vp, draw, primitiveId));
  if (layout.varyings)
    new (&record->varyingPlanes()) VaryingPlanes{attributes,
                                                 {setup.persp[0][lane], setup.persp[1][lane]},
                                                 {setup.persp[2][lane], setup.persp[3][lane]}};
  if (layout.linear)
    new (&record->linearPlanes()) LinearPlanes{{setup.linear[0][lane], setup.linear[1][lane]},
                                               {setup.linear[2][lane], setup.linear[3][lane]}};
  return record;
}

/// Writes triangle `lane` of a kept setup into `out` with the parts of its draw's layout, as
/// the frontend creates it (tests, benchmarks).
inline void writeBatchTriangle(const TriangleBatchSetup& setup, int lane, const ViewportTransform& vp,
                               const DrawContext& draw, std::uint32_t primitiveId, const float* attributes,
                               RasterPrimitive& out) {
  createBatchRecord(&out, draw.kernels->record, setup, lane, vp, draw, primitiveId, attributes);
}

}  // namespace softgpu::detail
