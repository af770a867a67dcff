// glTF materials (glTF 2.0 section 3.9, metallic-roughness) -> scene::PbrMaterial, with
// KHR_texture_transform on each texture reference and KHR_materials_emissive_strength.
#pragma once

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

/// Fills scene.materials (in file order) and the scene.textures they use.
void loadMaterials(Context& context, Scene& scene);

}  // namespace softgpu::scene::gltf
