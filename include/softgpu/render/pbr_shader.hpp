// PbrShader: a complete shader type (Device::createPipeline<PbrShader>) for a glTF 2.0
// metallic-roughness mesh: world-space shading with the BRDF of render/pbr.hpp, a small list
// of punctual lights, image-based lighting (render/environment.hpp) and tone mapping
// (render/tone_mapping.hpp). The scene renderer sets one per draw (setUniforms) or wraps it.
//
// Vertex input (pbrVertexLayout(), struct PbrVertex): location 0 position (Float3), 1 normal
// (Float3), 2 tangent (Float4, w = handedness; may be 0 when there is no normal map), 3 uv0
// (Float2), 4 uv1 (Float2). Output: color attachment 0, tone-mapped linear RGB (use an
// RGBA8_SRGB target, see tone_mapping.hpp) and alpha = base color alpha (1 for opaque).
#pragma once

#include <cmath>

#include "softgpu/pipeline_state.hpp"
#include "softgpu/render/environment.hpp"
#include "softgpu/render/pbr.hpp"
#include "softgpu/render/tone_mapping.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/scene/scene.hpp"
#include "softgpu/shader.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu::render {

struct PbrVertex {
  vec3 position;
  vec3 normal{0.0f, 0.0f, 1.0f};
  vec4 tangent{0.0f};
  vec2 uv0{0.0f};
  vec2 uv1{0.0f};
};

/// Binding 0 with stride sizeof(PbrVertex) and the five attributes above.
inline VertexLayout pbrVertexLayout() {
  VertexLayout layout;
  layout.bindings = {{0, sizeof(PbrVertex), InputRate::Vertex}};
  layout.attributes = {{0, 0, VertexFormat::Float3, offsetof(PbrVertex, position)},
                       {1, 0, VertexFormat::Float3, offsetof(PbrVertex, normal)},
                       {2, 0, VertexFormat::Float4, offsetof(PbrVertex, tangent)},
                       {3, 0, VertexFormat::Float2, offsetof(PbrVertex, uv0)},
                       {4, 0, VertexFormat::Float2, offsetof(PbrVertex, uv1)}};
  return layout;
}

/// KHR_texture_transform as one matrix: uv' = (T R S (u, v, 1)).xy with the extension's
/// translation, rotation (columns (cos, sin), (-sin, cos)) and scale.
inline mat3 textureTransformMatrix(const scene::TextureTransform& t) {
  const float c = std::cos(t.rotation), s = std::sin(t.rotation);
  const mat3 translation({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {t.offset.x, t.offset.y, 1.0f});
  const mat3 rotation({c, s, 0.0f}, {-s, c, 0.0f}, {0.0f, 0.0f, 1.0f});
  const mat3 scale({t.scale.x, 0.0f, 0.0f}, {0.0f, t.scale.y, 0.0f}, {0.0f, 0.0f, 1.0f});
  return translation * rotation * scale;
}

/// One material texture: what is sampled, with which uv set and transform. Unbound (the
/// default) means the glTF default: as if every texel were 1.
struct PbrTextureBinding {
  SampledTexture texture;
  int texCoord = 0;  ///< 0 = uv0, anything else = uv1
  mat3 transform;    ///< identity unless KHR_texture_transform
  bool transformed = false;

  /// texture(uv) for the fragment's uv set (implicit LOD from the 2x2 quad), or 1 when unbound.
  template <class F> vec4T<F> sample(const vec2T<F>& uv0, const vec2T<F>& uv1) const {
    if (!texture.valid()) return vec4T<F>(F(1.0f));
    vec2T<F> uv = texCoord == 0 ? uv0 : uv1;
    if (transformed) uv = (mat3T<F>(transform) * vec3T<F>(uv, F(1.0f))).xy();
    return softgpu::texture(texture, uv);
  }
};

/// The uniforms of a PbrMaterial: its factors and its textures as SampledTextures.
struct PbrMaterialUniforms {
  vec4 baseColorFactor{1.0f};
  float metallicFactor = 1.0f;
  float roughnessFactor = 1.0f;
  float normalScale = 1.0f;
  float occlusionStrength = 1.0f;
  vec3 emissive{0.0f};  ///< emissiveFactor * emissiveStrength
  float alphaCutoff = 0.5f;
  scene::AlphaMode alphaMode = scene::AlphaMode::Opaque;
  PbrTextureBinding baseColor;          ///< sRGB texture (an _SRGB format decodes it)
  PbrTextureBinding metallicRoughness;  ///< G roughness, B metallic
  PbrTextureBinding normal;
  PbrTextureBinding occlusion;          ///< R
  PbrTextureBinding emissiveMap;        ///< sRGB

  /// From a scene material; its texture references index `scene.textures` (whose images must
  /// outlive the draws). Throws ApiError for a texture index out of range or a bad sampler.
  static PbrMaterialUniforms fromScene(const scene::PbrMaterial& material, const scene::Scene& scene);
};

/// Where the mesh is: object -> world, world -> clip, and the eye in world space.
struct PbrTransforms {
  mat4 model;
  mat4 viewProjection;
  mat3 normalMatrix;  ///< normalMatrix(model): inverse transpose of its linear part
  vec3 cameraPosition{0.0f, 0.0f, 1.0f};

  static PbrTransforms make(const mat4& model, const mat4& viewProjection, const vec3& cameraPosition) {
    return {model, viewProjection, softgpu::normalMatrix(model), cameraPosition};
  }
};

/// The surface of a glTF material at a fragment: its textures (on uv sets 0 and 1) and factors
/// applied, the base color times `vertexColor` (its alpha to `alpha`), normal mapped, the
/// normal and tangent flipped on back faces (double-sided materials; single-sided ones are
/// culled), and the view direction towards `cameraPosition`.
template <class F>
PbrSurface<F> materialSurface(const PbrMaterialUniforms& m, const vec3T<F>& worldPosition, const vec3T<F>& normal,
                              const vec4T<F>& tangent, const vec2T<F>& uv0, const vec2T<F>& uv1,
                              const vec4T<F>& vertexColor, bool frontFacing, const vec3& cameraPosition, F& alpha) {
  const vec4T<F> base = m.baseColor.sample(uv0, uv1) * vec4T<F>(m.baseColorFactor) * vertexColor;
  const vec4T<F> mr = m.metallicRoughness.sample(uv0, uv1);
  PbrSurface<F> s;
  s.baseColor = base.xyz();
  alpha = base.w;
  s.metallic = saturate(mr.z * F(m.metallicFactor));
  s.roughness = saturate(mr.y * F(m.roughnessFactor));
  s.occlusion = m.occlusion.texture.valid() ? occlusionFromTexel(m.occlusion.sample(uv0, uv1).x, m.occlusionStrength)
                                            : F(1.0f);
  s.emissive = m.emissiveMap.sample(uv0, uv1).xyz() * vec3T<F>(m.emissive);
  const F facing = F(frontFacing ? 1.0f : -1.0f);
  s.normal = normalize(normal) * facing;
  if (m.normal.texture.valid()) {
    const vec4T<F> t(tangent.xyz() * facing, tangent.w);
    s.normal = perturbNormal(s.normal, t, m.normal.sample(uv0, uv1).xyz(), m.normalScale);
  }
  s.view = normalize(vec3T<F>(cameraPosition) - worldPosition);
  return s;
}

/// The PBR shader. AlphaMask = true makes it a discarding shader (late depth test) for
/// AlphaMode::Mask materials; opaque and blended materials use PbrShader.
template <bool AlphaMask> struct PbrShaderT {
  template <class F> struct Varyings {
    vec3T<F> worldPosition;
    vec3T<F> normal;
    vec4T<F> tangent;
    vec2T<F> uv0;
    vec2T<F> uv1;
  };
  static constexpr bool mayDiscard = AlphaMask;

  PbrTransforms transforms;
  PbrMaterialUniforms material;
  PunctualLightList lights;
  ImageBasedLighting ibl;  ///< unbound (default): no image-based light
  ToneMapping toneMapping;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const vec4 world = transforms.model * vec4(in.attribute3(0), 1.0f);
    clip = transforms.viewProjection * world;
    const vec4 t = in.attribute(2);
    return {world.xyz(), transforms.normalMatrix * in.attribute3(1),
            vec4(linearPart(transforms.model) * t.xyz(), t.w), in.attribute2(3), in.attribute2(4)};
  }

  /// The surface at a fragment (materialSurface).
  template <class F> PbrSurface<F> surface(const FragmentInput<F, Varyings<F>>& in, F& alpha) const {
    const Varyings<F>& v = in.varyings;
    return materialSurface(material, v.worldPosition, v.normal, v.tangent, v.uv0, v.uv1, vec4T<F>(F(1.0f)),
                           in.frontFacing, transforms.cameraPosition, alpha);
  }

  /// Linear outgoing radiance at the fragment, before tone mapping.
  template <class F> vec3T<F> radiance(const PbrSurface<F>& s, const vec3T<F>& worldPosition) const {
    vec3T<F> c = s.emissive + shadePunctualLights(s, worldPosition, lights);
    if (ibl.valid()) c += shadeImageBasedLighting(ibl, s);
    return c;
  }

  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    F alpha(1.0f);
    const PbrSurface<F> s = surface(in, alpha);
    const vec3T<F> c = toneMapping.apply(radiance(s, in.varyings.worldPosition));
    if constexpr (AlphaMask) out.discard(alpha < F(material.alphaCutoff));
    const F outAlpha = material.alphaMode == scene::AlphaMode::Blend ? saturate(alpha) : F(1.0f);
    out.color[0] = {c.x, c.y, c.z, outAlpha};
  }
};

using PbrShader = PbrShaderT<false>;
using PbrMaskedShader = PbrShaderT<true>;

}  // namespace softgpu::render
