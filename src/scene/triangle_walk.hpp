// The triangles of a triangle list, strip or fan in draw order, with the vertex orders of
// Vulkan's "Primitive Topologies" section (glTF 2.0's section 3.7.2.1 gives the same ones):
// strip triangle i is (i, i + 1 + i % 2, i + 2 - i % 2), fan triangle i is (i + 1, i + 2, 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "softgpu/pipeline_state.hpp"

namespace softgpu::scene {

/// Number of triangles `count` vertices (or indices) make in `topology`; 0 for points and lines.
inline std::size_t triangleCount(Topology topology, std::size_t count) {
  switch (topology) {
    case Topology::TriangleList: return count / 3;
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return count >= 3 ? count - 2 : 0;
    default: return 0;
  }
}

/// Calls visit(a, b, c) with the vertex numbers of each triangle in order; they are indices[k]
/// when `indices` is not empty, else the positions k themselves.
template <class Visit>
void forEachTriangle(Topology topology, std::size_t vertexCount, std::span<const std::uint32_t> indices, Visit visit) {
  const std::size_t count = indices.empty() ? vertexCount : indices.size();
  const auto at = [&](std::size_t k) -> std::uint32_t {
    return indices.empty() ? static_cast<std::uint32_t>(k) : indices[k];
  };
  const std::size_t triangles = triangleCount(topology, count);
  for (std::size_t i = 0; i < triangles; ++i) {
    switch (topology) {
      case Topology::TriangleList: visit(at(3 * i), at(3 * i + 1), at(3 * i + 2)); break;
      case Topology::TriangleStrip: visit(at(i), at(i + 1 + i % 2), at(i + 2 - i % 2)); break;
      case Topology::TriangleFan: visit(at(i + 1), at(i + 2), at(0)); break;
      default: return;
    }
  }
}

}  // namespace softgpu::scene
