// An indexed triangle mesh as loaders and built-in generators produce it, before it becomes
// vertex and index buffers.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "softgpu/math/vec.hpp"
#include "softgpu/scene/material.hpp"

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
  std::vector<Material> materials;   ///< the materials of the model's MTL files, in file order
  /// The material (an index into materials) of each triangle, or kDefaultMaterial for a
  /// triangle without one; empty when the model uses no material at all.
  std::vector<std::uint32_t> triangleMaterials;

  /// The material index of triangles that have none: the renderer's own settings apply.
  static constexpr std::uint32_t kDefaultMaterial = 0xFFFFFFFFu;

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

/// Replaces mesh.normals with smooth normals: the face normals cross(b - a, c - a) (so each
/// weighted by twice its triangle's area) summed per vertex, then normalized. Triangles with an
/// index out of range or a non-finite face normal (NaN/inf positions) add nothing; a vertex
/// whose sum is zero gets (0, 0, 1). The float arithmetic is that of the reference renderer
/// (lpref), so for the same triangles both get bit-identical normals.
void computeSmoothNormals(Mesh& mesh);

/// As computeSmoothNormals(mesh), but vertices with the same key share one sum, so they get
/// the same normal. loadObj passes each vertex's OBJ position index: a corner split in two (one
/// position with two texture coordinates) then stays smooth, as in lpref.
/// `sharedNormalKey` has one entry per position; keys are small integers (a dense index).
void computeSmoothNormals(Mesh& mesh, std::span<const std::uint32_t> sharedNormalKey);

/// Scales every normal to unit length; a zero or non-finite one becomes (0, 0, 1). Loaders use
/// it on normals from a file, which need not be unit length.
void normalizeNormals(Mesh& mesh);

}  // namespace softgpu
