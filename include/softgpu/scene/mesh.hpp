// An indexed triangle mesh as loaders and built-in generators produce it, before it becomes
// vertex and index buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "softgpu/math/vec.hpp"

namespace softgpu {

struct MeshGroup {
  std::string name;
  std::uint32_t firstTriangle = 0;
  std::uint32_t triangleCount = 0;
};

struct Mesh {
  std::vector<vec4> positions;       ///< x, y, z and w (1 unless an OBJ `v` line gave a fourth value)
  std::vector<vec3> normals;         ///< one per position; unit length (computed when the file has none)
  std::vector<vec2> texcoords;       ///< one per position, or empty when the source has none
  std::vector<std::uint32_t> indices;  ///< three per triangle, in face order (polygons fan-split)
  std::vector<MeshGroup> groups;     ///< named groups of consecutive triangles (OBJ `g`/`o`)

  std::size_t triangleCount() const { return indices.size() / 3; }
};

struct Bounds {
  vec3 min{0.0f}, max{0.0f};
  vec3 center() const { return (min + max) * 0.5f; }
  /// Half the diagonal: the radius of the sphere around the box, used to frame a model.
  float radius() const { return length(max - min) * 0.5f; }
};

/// Axis-aligned bounds of the finite positions (x, y, z) that triangles use.
Bounds computeBounds(const Mesh& mesh);

/// Replaces mesh.normals with smooth normals: area-weighted face normals summed per vertex.
void computeSmoothNormals(Mesh& mesh);

}  // namespace softgpu
