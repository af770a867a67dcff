// glTF materials -> PbrMaterial (gltf_materials.hpp).
#include "gltf_materials.hpp"

#include <cmath>

#include "gltf_textures.hpp"

namespace softgpu::scene::gltf {

namespace {

float number(const tinygltf::Value& v, float fallback) {
  return v.IsNumber() ? static_cast<float>(v.GetNumberAsDouble()) : fallback;
}

const tinygltf::Value* extension(const tinygltf::ExtensionMap& extensions, const char* name) {
  const auto found = extensions.find(name);
  return found != extensions.end() && found->second.IsObject() ? &found->second : nullptr;
}

// KHR_texture_transform: offset, rotation, scale and an optional texCoord override.
TextureTransform textureTransform(const tinygltf::ExtensionMap& extensions) {
  TextureTransform t;
  const tinygltf::Value* e = extension(extensions, "KHR_texture_transform");
  if (!e) return t;
  const auto vec2Of = [&](const char* key, vec2 fallback) {
    const tinygltf::Value& v = e->Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2) return fallback;
    return vec2(number(v.Get(0), fallback.x), number(v.Get(1), fallback.y));
  };
  t.offset = vec2Of("offset", t.offset);
  t.scale = vec2Of("scale", t.scale);
  t.rotation = number(e->Get("rotation"), 0.0f);
  const tinygltf::Value& texCoord = e->Get("texCoord");
  if (texCoord.IsInt()) t.texCoord = texCoord.GetNumberAsInt();
  return t;
}

template <class Info>
TextureRef textureRef(TextureTable& table, const Info& info, bool srgb, const std::string& what) {
  TextureRef ref;
  if (info.index < 0) return ref;
  ref.texture = table.get(info.index, srgb, what);
  ref.texCoord = info.texCoord;
  ref.transform = textureTransform(info.extensions);
  return ref;
}

float finiteOr(double v, float fallback) { return std::isfinite(v) ? static_cast<float>(v) : fallback; }

}  // namespace

void loadMaterials(Context& context, Scene& scene) {
  TextureTable table(context, scene);
  const auto& materials = context.model.materials;
  scene.materials.reserve(materials.size());
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const tinygltf::Material& m = materials[i];
    const std::string what = "material " + std::to_string(i);
    PbrMaterial out;
    out.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) {
      out.baseColorFactor = vec4(finiteOr(pbr.baseColorFactor[0], 1), finiteOr(pbr.baseColorFactor[1], 1),
                                 finiteOr(pbr.baseColorFactor[2], 1), finiteOr(pbr.baseColorFactor[3], 1));
    }
    out.baseColorTexture = textureRef(table, pbr.baseColorTexture, true, what + " baseColorTexture");
    out.metallicFactor = finiteOr(pbr.metallicFactor, 1.0f);
    out.roughnessFactor = finiteOr(pbr.roughnessFactor, 1.0f);
    out.metallicRoughnessTexture =
        textureRef(table, pbr.metallicRoughnessTexture, false, what + " metallicRoughnessTexture");
    out.normalTexture = textureRef(table, m.normalTexture, false, what + " normalTexture");
    out.normalScale = finiteOr(m.normalTexture.scale, 1.0f);
    out.occlusionTexture = textureRef(table, m.occlusionTexture, false, what + " occlusionTexture");
    out.occlusionStrength = finiteOr(m.occlusionTexture.strength, 1.0f);
    out.emissiveTexture = textureRef(table, m.emissiveTexture, true, what + " emissiveTexture");
    if (m.emissiveFactor.size() == 3) {
      out.emissiveFactor =
          vec3(finiteOr(m.emissiveFactor[0], 0), finiteOr(m.emissiveFactor[1], 0), finiteOr(m.emissiveFactor[2], 0));
    }
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_emissive_strength")) {
      out.emissiveStrength = number(e->Get("emissiveStrength"), 1.0f);
    }
    if (m.alphaMode == "OPAQUE" || m.alphaMode.empty()) {
      out.alphaMode = AlphaMode::Opaque;
    } else if (m.alphaMode == "MASK") {
      out.alphaMode = AlphaMode::Mask;
    } else if (m.alphaMode == "BLEND") {
      out.alphaMode = AlphaMode::Blend;
    } else {
      context.fail(what + ": unknown alphaMode '" + m.alphaMode + "' (OPAQUE, MASK or BLEND)");
    }
    out.alphaCutoff = finiteOr(m.alphaCutoff, 0.5f);
    out.doubleSided = m.doubleSided;
    scene.materials.push_back(std::move(out));
  }
}

}  // namespace softgpu::scene::gltf
