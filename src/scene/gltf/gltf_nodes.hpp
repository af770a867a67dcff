// The glTF node hierarchy (glTF 2.0 sections 3.4 to 3.5), cameras (3.10), punctual lights
// (KHR_lights_punctual) and skins (3.7.3) -> their scene:: counterparts.
#pragma once

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

void loadCameras(Context& context, Scene& scene);
void loadLights(Context& context, Scene& scene);
/// Nodes with their transforms, children and parent links, and the default scene's roots;
/// checks that the hierarchy is a forest (no node with two parents, no cycle). Needs meshes,
/// cameras and lights loaded (to check references).
void loadNodes(Context& context, Scene& scene);
/// Skins; needs nodes. Also checks that every skinned primitive's joint indices exist.
void loadSkins(Context& context, Scene& scene);

}  // namespace softgpu::scene::gltf
