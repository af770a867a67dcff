// glTF textures, images and samplers (glTF 2.0 sections 3.8) -> scene::SceneTexture: each
// image becomes a softgpu::Texture with a full mip chain, in sRGB for color maps (base color,
// emissive) and linear for data maps; each glTF sampler becomes a SamplerState.
#pragma once

#include <map>
#include <memory>
#include <utility>

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

/// The SamplerState of glTF sampler `index` (-1: the default, trilinear and repeating).
SamplerState samplerState(const Context& context, int index);

/// Decodes the images stored in buffer views (GLB files mostly) into context.images; tinygltf
/// hands those to its image callback before it has checked the view's range, so they are read
/// here instead, after checking it.
void decodeBufferViewImages(Context& context);

/// Scene textures made on demand, one per (glTF texture, color space), each image converted once
/// per color space and shared between the textures that use it.
class TextureTable {
 public:
  TextureTable(Context& context, Scene& scene) : context_(context), scene_(scene) {}
  /// The Scene::textures index for glTF texture `texture` sampled as sRGB or linear; -1 (with a
  /// warning) when its image is missing or could not be read.
  int get(int texture, bool srgb, const std::string& what);

 private:
  std::shared_ptr<const Texture> image(int image, bool srgb, const std::string& what);

  Context& context_;
  Scene& scene_;
  std::map<std::pair<int, bool>, int> textures_;
  std::map<std::pair<int, bool>, std::shared_ptr<const Texture>> images_;
};

}  // namespace softgpu::scene::gltf
