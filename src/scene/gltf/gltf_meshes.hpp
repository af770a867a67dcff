// glTF meshes (glTF 2.0 section 3.7) -> scene::SceneMesh: primitives with their vertex
// attributes, indices, modes, morph targets, and the normals and tangents the spec asks a
// loader to compute when the file has none.
#pragma once

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

/// Fills scene.meshes in file order; scene.materials must be loaded (normal maps decide
/// whether tangents are generated).
void loadMeshes(Context& context, Scene& scene);

}  // namespace softgpu::scene::gltf
