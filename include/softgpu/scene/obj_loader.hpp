// Wavefront OBJ loading (through tinyobjloader) into a Mesh.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "softgpu/scene/mesh.hpp"

namespace softgpu {

/// A file that could not be loaded; what() names the file and what is wrong with it.
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads positions (with the optional fourth `v` component as w), normals, texture
/// coordinates and groups. Polygons are fan-split (0, i, i+1) in face order, so triangle i
/// of the mesh is the i-th triangle of the file. Vertices are the unique (v, vt, vn) corners.
/// When any face corner lacks a normal, smooth normals are computed for the whole mesh.
/// Throws LoadError for a missing, unreadable or malformed file.
Mesh loadObj(const std::filesystem::path& path);

}  // namespace softgpu
