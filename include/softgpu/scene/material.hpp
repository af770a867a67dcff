// Surface materials of a mesh as OBJ's MTL files describe them: the diffuse color and texture
// (and opacity) that the mesh renderer's lit modes use.
#pragma once

#include <filesystem>
#include <string>

#include "softgpu/math/vec.hpp"

namespace softgpu {

struct Material {
  std::string name;
  /// MTL `Kd`: the diffuse reflectance, linear RGB. The MTL default when a material gives none.
  vec3 diffuse{0.8f};
  /// MTL `d` (or 1 - `Tr`), clamped to [0, 1]: 1 is opaque.
  float opacity = 1.0f;
  /// MTL `map_Kd`, resolved against the MTL file's directory; empty when the material has none
  /// or the file does not exist (the loader then warns and the diffuse color applies).
  std::filesystem::path diffuseTexture;
};

}  // namespace softgpu
