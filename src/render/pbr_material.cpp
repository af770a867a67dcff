// PbrMaterialUniforms::fromScene: a scene material's factors and texture references turned
// into the uniforms PbrShader reads (include/softgpu/render/pbr_shader.hpp).
#include <string>

#include "softgpu/error.hpp"
#include "softgpu/render/pbr_shader.hpp"

namespace softgpu::render {

namespace {

PbrTextureBinding bindTexture(const scene::TextureRef& ref, const scene::Scene& scene, const char* slot) {
  PbrTextureBinding b;
  if (!ref.valid()) return b;
  if (ref.texture >= static_cast<int>(scene.textures.size()) || !scene.textures[ref.texture].image)
    throw ApiError(std::string("PbrMaterialUniforms: the ") + slot + " texture index " + std::to_string(ref.texture) +
                   " names no texture of the scene (it has " + std::to_string(scene.textures.size()) + ")");
  const scene::SceneTexture& t = scene.textures[ref.texture];
  b.texture = SampledTexture(*t.image, Sampler(t.sampler));
  b.texCoord = ref.transform.texCoord >= 0 ? ref.transform.texCoord : ref.texCoord;
  b.transformed = !ref.transform.identity();
  if (b.transformed) b.transform = textureTransformMatrix(ref.transform);
  return b;
}

}  // namespace

PbrMaterialUniforms PbrMaterialUniforms::fromScene(const scene::PbrMaterial& m, const scene::Scene& scene) {
  PbrMaterialUniforms u;
  u.baseColorFactor = m.baseColorFactor;
  u.metallicFactor = m.metallicFactor;
  u.roughnessFactor = m.roughnessFactor;
  u.normalScale = m.normalScale;
  u.occlusionStrength = m.occlusionStrength;
  u.emissive = m.emissiveFactor * m.emissiveStrength;
  u.alphaCutoff = m.alphaCutoff;
  u.alphaMode = m.alphaMode;
  u.baseColor = bindTexture(m.baseColorTexture, scene, "base color");
  u.metallicRoughness = bindTexture(m.metallicRoughnessTexture, scene, "metallic-roughness");
  u.normal = bindTexture(m.normalTexture, scene, "normal");
  u.occlusion = bindTexture(m.occlusionTexture, scene, "occlusion");
  u.emissiveMap = bindTexture(m.emissiveTexture, scene, "emissive");
  return u;
}

}  // namespace softgpu::render
