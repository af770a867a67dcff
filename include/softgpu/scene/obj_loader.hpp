// Wavefront OBJ loading (through tinyobjloader) into a Mesh, with its MTL materials.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "softgpu/scene/load_error.hpp"
#include "softgpu/scene/mesh.hpp"

namespace softgpu {

/// Loads positions (with the optional fourth `v` component as w), normals, texture
/// coordinates and groups. Polygons are fan-split (0, i, i+1) in face order, so triangle i
/// of the mesh is the i-th triangle of the file. Vertices are the unique (v, vt, vn) corners.
/// When any face corner lacks a normal, smooth normals are computed for the whole mesh.
/// Throws LoadError for a missing, unreadable or malformed file.
///
/// Materials: `mtllib` files (relative to the OBJ's directory) are read with loadMtl into
/// mesh.materials, and `usemtl NAME` sets the material of the faces after it, recorded per
/// triangle in mesh.triangleMaterials. A missing MTL file, a missing map_Kd texture or a
/// `usemtl` of an undefined name is a warning (added to `warnings`, naming the file or
/// material); those faces get Mesh::kDefaultMaterial. A malformed MTL line is a LoadError.
Mesh loadObj(const std::filesystem::path& path, std::vector<std::string>& warnings);
/// As above, with the warnings dropped.
Mesh loadObj(const std::filesystem::path& path);

}  // namespace softgpu
