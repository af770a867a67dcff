// What a triangle needs of each of its vertices before clipping and setup, computed once per
// shaded vertex instead of once per triangle that uses it (a mesh vertex is in about six):
// the outcode against viewport 0's planes and the snapped window position.
#pragma once

#include <cstddef>
#include <cstdint>

#include "clipping.hpp"
#include "primitive_setup.hpp"
#include "triangle_batch_setup.hpp"

namespace softgpu::detail {

struct VertexPrep {
  static constexpr std::uint32_t kNotFinite = 1u << 31;  ///< a position component is not finite
  static constexpr std::uint32_t kNoWindow = 1u << 30;   ///< the window position is beyond kBatchSetupReach
  std::uint32_t code = 0;  ///< outcode, or one of the flags above; the rest holds only where it is 0
  std::int32_t x = 0, y = 0;
  float z = 0.0f, invW = 0.0f;
};
static_assert(ClipPlanes::kCount < 30, "the outcode bits must leave room for VertexPrep's flags");

/// The preparation of one clip position: outcode, then toWindow where the outcode is 0.
VertexPrep prepareVertex(const vec4& clip, const ViewportTransform& vp, const ClipPlanes& planes);

/// The preparation of `count` shaded vertices (clip positions `stride` floats apart), in
/// SIMD lanes: bit for bit prepareVertex's for each.
void prepareVertices(const float* shaded, std::size_t stride, std::uint32_t count, const ViewportTransform& vp,
                     const ClipPlanes& planes, VertexPrep* out);

}  // namespace softgpu::detail
