// Primitive assembly: which vertices of a draw form each primitive, per topology, in the
// vertex order of Vulkan 21.1 ("Primitive Topologies"), whose first vertex is the
// provoking one.
#pragma once

#include <cstdint>

#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// Vertices per primitive of a topology.
constexpr int verticesPerPrimitive(Topology t) {
  switch (t) {
    case Topology::PointList: return 1;
    case Topology::LineList:
    case Topology::LineStrip: return 2;
    default: return 3;
  }
}

/// Number of primitives `count` vertices make.
std::uint32_t primitiveCount(Topology t, std::uint32_t count);

/// Calls visit(primitiveId, v0, v1, v2) for primitive i; v are positions in the draw's
/// vertex sequence (unused ones are 0).
template <class Visit> void visitPrimitive(Topology t, std::uint32_t i, Visit&& visit) {
  switch (t) {
    case Topology::PointList: visit(i, i, 0u, 0u); break;
    case Topology::LineList: visit(i, 2 * i, 2 * i + 1, 0u); break;
    case Topology::LineStrip: visit(i, i, i + 1, 0u); break;
    case Topology::TriangleList: visit(i, 3 * i, 3 * i + 1, 3 * i + 2); break;
    // Odd strip triangles swap their first two successors to keep a consistent winding.
    case Topology::TriangleStrip: visit(i, i, i + 1 + (i & 1), i + 2 - (i & 1)); break;
    case Topology::TriangleFan: visit(i, i + 1, i + 2, 0u); break;
  }
}

}  // namespace softgpu::detail
