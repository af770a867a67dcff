// glTF animations (glTF 2.0 section 3.11) -> scene::Animation: channels and their samplers'
// key times and values, checked so that sampling (scene/animation.hpp) never reads past them.
#pragma once

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

/// Fills scene.animations; needs nodes and meshes loaded (a weights channel's value count is
/// its node's morph target count).
void loadAnimations(Context& context, Scene& scene);

}  // namespace softgpu::scene::gltf
