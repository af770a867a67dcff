// The shaders of SceneRenderer's forward shading modes (include/softgpu/render/scene_renderer.hpp).
// They share one vertex layout (SceneVertex) and one vertex stage: optional skinning with up
// to four joint weights, the world, view and projection transforms, KHR_texture_transform
// on the chosen uv set, and the vertex color. The fragment stages differ by mode; the ones
// that honour alpha come as <Mask> variants, which discard below the cutoff (only those may
// discard, so opaque draws keep early depth tests and hidden surface removal).
#pragma once

#include <cstdint>

#include "lighting.hpp"
#include "softgpu/render/fog.hpp"
#include "softgpu/render/shadow_sampling.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/shader.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu::render {

/// Vertex attributes by location: 0 position, 1 normal, 2 uv set 0, 3 uv set 1, 4 color
/// (RGBA, 1 when the primitive has none), 5 joints (as floats), 6 joint weights, 7 tangent.
struct SceneVertex {
  vec3 position;
  vec3 normal;
  vec2 uv0;
  vec2 uv1;
  vec4 color{1.0f};
  vec4 joints{0.0f};
  vec4 weights{0.0f};
  vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};
};

struct SceneUniforms {
  mat4 world;           ///< object -> world
  mat4 view;            ///< world -> view
  mat4 viewProjection;  ///< world -> clip
  mat3 normalToView;    ///< object normals -> view space: linear(view) * normalMatrix(world)
  mat3 normalToWorld;   ///< object normals -> world space
  /// Skinning: jointCount matrices (FlatScene::jointMatrices), null when the draw is not skinned.
  const mat4* joints = nullptr;
  std::uint32_t jointCount = 0;
  vec4 baseColor{1.0f};           ///< the material's factor (linear RGBA)
  SampledTexture baseColorTexture;  ///< unbound: none
  mat3 uvTransform;  ///< KHR_texture_transform as a 3x3 matrix on (u, v, 1)
  int uvSet = 0;     ///< 0 or 1
  float alphaCutoff = 0.5f;
  vec3 lightDir{0.0f, 0.0f, 1.0f};  ///< unit, view space, towards the light
  std::uint32_t idBase = 0;          ///< id of the draw's first triangle minus one (id mode)
  // The scene light's position, shadow and fog (phong and flat; gouraud: light and fog).
  bool positionalLight = false;  ///< point or spot: light from lightPosition, not lightDir
  vec3 lightPosition{0.0f};      ///< view space
  vec3 spotDirection{0.0f, 0.0f, -1.0f};  ///< view space, unit, where a spot light shines
  float spotCosOuter = -2.0f;    ///< below -1: no cone (point light)
  float spotCosInner = 1.0f;
  const Shadow2DUniforms* shadow2D = nullptr;      ///< directional or spot shadow, null: none
  const ShadowCubeUniforms* shadowCube = nullptr;  ///< point light shadow, null: none
  FogSettings fog;               ///< mode None: no fog
};

/// The unit view-space direction towards the scene light, and the spot cone's smooth falloff
/// (glTF KHR_lights_punctual: 1 inside the inner cone, 0 outside the outer one).
template <class F> vec3T<F> sceneLightDirection(const SceneUniforms& u, const vec3T<F>& viewPosition, F& cone) {
  cone = F(1.0f);
  if (!u.positionalLight) return vec3T<F>(F(u.lightDir.x), F(u.lightDir.y), F(u.lightDir.z));
  const vec3T<F> l = normalize(vec3T<F>(F(u.lightPosition.x), F(u.lightPosition.y), F(u.lightPosition.z)) - viewPosition);
  if (u.spotCosOuter >= -1.0f) {
    const F cosAngle = -dot(l, vec3T<F>(F(u.spotDirection.x), F(u.spotDirection.y), F(u.spotDirection.z)));
    const float range = u.spotCosInner - u.spotCosOuter > 1e-4f ? u.spotCosInner - u.spotCosOuter : 1e-4f;
    const F t = saturate((cosAngle - F(u.spotCosOuter)) * F(1.0f / range));
    cone = t * t * (F(3.0f) - F(2.0f) * t);
  }
  return l;
}

/// blinnPhong() with the direct light scaled by `visibility` (shadow times cone); with
/// visibility 1 the same arithmetic, so lit pixels match the unshadowed image exactly.
template <class F>
F shadowedBlinnPhong(const vec3T<F>& n, const vec3T<F>& l, const vec3T<F>& v, const F& visibility) {
  const F nDotL = dot(n, l);
  const vec3T<F> h = normalize(l + v);
  const F specular = select(nDotL > F(0.0f), pow32(max(dot(n, h), F(0.0f))), F(0.0f));
  return min(F(kAmbient) + (F(kDiffuse) * max(nDotL, F(0.0f))) * visibility + (F(kSpecular) * specular) * visibility,
             F(1.0f));
}

/// The vertex stage's result, before each shader picks the varyings it needs.
struct SceneVertexOut {
  vec3 viewPosition;
  vec3 viewNormal;
  vec3 worldNormal;
  vec2 uv;
  vec4 color;
  vec3 worldPosition;
};

/// The skin matrix of a vertex (glTF 3.7.3.3 "Skinned Mesh Attributes": the weighted sum of
/// its joint matrices, attributes 5 and 6); identity when the draw is not skinned (null joints).
inline mat4 sceneSkinMatrix(const mat4* joints, std::uint32_t jointCount, const VertexInput& in) {
  if (!joints) return mat4{};
  const vec4 j = in.attribute(5), w = in.attribute(6);
  const float jf[4] = {j.x, j.y, j.z, j.w}, wf[4] = {w.x, w.y, w.z, w.w};
  mat4 skin{vec4{0.0f}, vec4{0.0f}, vec4{0.0f}, vec4{0.0f}};
  for (int k = 0; k < 4; ++k) {
    if (wf[k] == 0.0f) continue;
    const std::uint32_t index = static_cast<std::uint32_t>(jf[k]);
    const mat4& m = joints[index < jointCount ? index : 0u];  // bad indices read joint 0
    for (int c = 0; c < 4; ++c) skin.col[c] = skin.col[c] + m.col[c] * wf[k];
  }
  return skin;
}

inline SceneVertexOut sceneVertex(const SceneUniforms& u, const VertexInput& in, vec4& clip) {
  vec4 p{in.attribute3(0), 1.0f};
  vec3 n = in.attribute3(1);
  if (u.joints) {
    const mat4 skin = sceneSkinMatrix(u.joints, u.jointCount, in);
    p = skin * p;
    n = linearPart(skin) * n;  // exact for rigid joints; the inverse transpose differs only under shear
  }
  const vec4 world = u.world * p;
  clip = u.viewProjection * world;
  SceneVertexOut out;
  out.viewPosition = (u.view * world).xyz();
  out.viewNormal = u.normalToView * n;
  out.worldNormal = u.normalToWorld * n;
  const vec2 uv = u.uvSet == 1 ? in.attribute2(3) : in.attribute2(2);
  out.uv = (u.uvTransform * vec3{uv, 1.0f}).xy();  // affine, so exact per vertex
  out.color = in.attribute(4);
  out.worldPosition = world.xyz();
  return out;
}

/// Base color = factor * vertex color * texture (glTF 3.9.2), as lanes.
template <class F>
vec4T<F> sceneBaseColor(const SceneUniforms& u, const vec4T<F>& vertexColor, const vec2T<F>& uv) {
  vec4T<F> c{vertexColor.x * F(u.baseColor.x), vertexColor.y * F(u.baseColor.y), vertexColor.z * F(u.baseColor.z),
             vertexColor.w * F(u.baseColor.w)};
  if (u.baseColorTexture.valid()) {
    const vec4T<F> t = texture(u.baseColorTexture, uv);
    c = {c.x * t.x, c.y * t.y, c.z * t.z, c.w * t.w};
  }
  return c;
}

/// Alpha-mode output: Mask discards below the cutoff and writes alpha 1, Blend keeps alpha.
template <bool Mask, class F> void writeSceneColor(const SceneUniforms& u, const vec3T<F>& rgb, const F& alpha,
                                                   FragmentOutput<F>& out) {
  if constexpr (Mask) {
    out.discard(alpha < F(u.alphaCutoff));
    out.color[0] = {rgb.x, rgb.y, rgb.z, F(1.0f)};
  } else {
    out.color[0] = {rgb.x, rgb.y, rgb.z, alpha};
  }
}

/// Per-pixel Blinn-Phong (lighting.hpp) on the base color; back faces of double-sided
/// materials light with the flipped normal.
template <bool Mask> struct ScenePhongShader {
  static constexpr bool mayDiscard = Mask;
  template <class F> struct Varyings {
    vec3T<F> normal;
    vec3T<F> viewPosition;
    vec2T<F> uv;
    vec4T<F> color;
    vec3T<F> worldPosition;
    vec3T<F> worldNormal;
  };
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const SceneVertexOut v = sceneVertex(u, in, clip);
    return {v.viewNormal, v.viewPosition, v.uv, v.color, v.worldPosition, v.worldNormal};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    vec3T<F> n = normalize(in.varyings.normal);
    vec3T<F> worldNormal = normalize(in.varyings.worldNormal);
    if (!in.frontFacing) {
      n = -n;
      worldNormal = -worldNormal;
    }
    const vec3T<F> v = -normalize(in.varyings.viewPosition);
    F visibility(1.0f);
    const vec3T<F> l = sceneLightDirection(u, in.varyings.viewPosition, visibility);
    if (u.shadow2D) visibility = visibility * shadowVisibility(*u.shadow2D, in.varyings.worldPosition, worldNormal);
    if (u.shadowCube) visibility = visibility * shadowVisibility(*u.shadowCube, in.varyings.worldPosition, worldNormal);
    const F light = shadowedBlinnPhong(n, l, v, visibility);
    const vec4T<F> base = sceneBaseColor(u, in.varyings.color, in.varyings.uv);
    const vec3T<F> rgb = applyFog(u.fog, vec3T<F>{base.x * light, base.y * light, base.z * light}, in.varyings.viewPosition);
    writeSceneColor<Mask>(u, rgb, base.w, out);
  }
};

/// Per-vertex Blinn-Phong (front and back intensity, picked by facing) times the base color.
template <bool Mask> struct SceneGouraudShader {
  static constexpr bool mayDiscard = Mask;
  template <class F> struct Varyings {
    F front;
    F back;
    vec2T<F> uv;
    vec4T<F> color;
    vec3T<F> viewPosition;
  };
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const SceneVertexOut o = sceneVertex(u, in, clip);
    const vec3 n = normalize(o.viewNormal);
    const vec3 v = -normalize(o.viewPosition);
    float cone = 1.0f;
    const vec3 l = sceneLightDirection(u, o.viewPosition, cone);
    return {shadowedBlinnPhong(n, l, v, cone), shadowedBlinnPhong(-n, l, v, cone), o.uv, o.color, o.viewPosition};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const F light = in.frontFacing ? in.varyings.front : in.varyings.back;
    const vec4T<F> base = sceneBaseColor(u, in.varyings.color, in.varyings.uv);
    const vec3T<F> rgb = applyFog(u.fog, vec3T<F>{base.x * light, base.y * light, base.z * light}, in.varyings.viewPosition);
    writeSceneColor<Mask>(u, rgb, base.w, out);
  }
};

/// The base color without lighting (as KHR_materials_unlit shows a material).
template <bool Mask> struct SceneUnlitShader {
  static constexpr bool mayDiscard = Mask;
  template <class F> struct Varyings {
    vec2T<F> uv;
    vec4T<F> color;
  };
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const SceneVertexOut v = sceneVertex(u, in, clip);
    return {v.uv, v.color};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec4T<F> base = sceneBaseColor(u, in.varyings.color, in.varyings.uv);
    writeSceneColor<Mask>(u, vec3T<F>{base.x, base.y, base.z}, base.w, out);
  }
};

/// The base color texture alone (white where the material has none); its alpha still
/// decides masking and blending.
template <bool Mask> struct SceneTextureShader {
  static constexpr bool mayDiscard = Mask;
  template <class F> struct Varyings {
    vec2T<F> uv;
  };
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const SceneVertexOut v = sceneVertex(u, in, clip);
    return {v.uv};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    vec4T<F> t{F(1.0f), F(1.0f), F(1.0f), F(1.0f)};
    if (u.baseColorTexture.valid()) t = texture(u.baseColorTexture, in.varyings.uv);
    writeSceneColor<Mask>(u, vec3T<F>{t.x, t.y, t.z}, t.w, out);
  }
};

/// The world-space normal mapped from [-1, 1] to [0, 1] per channel (flipped on back faces).
struct SceneNormalShader {
  template <class F> struct Varyings {
    vec3T<F> normal;
  };
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const { return {sceneVertex(u, in, clip).worldNormal}; }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    vec3T<F> n = normalize(in.varyings.normal);
    if (!in.frontFacing) n = -n;
    n = n * F(0.5f) + vec3T<F>(F(0.5f));
    out.color[0] = {n.x, n.y, n.z, F(1.0f)};
  }
};

/// Each triangle colored with its scene-wide id (idBase + primitive index + 1) as 24-bit RGB,
/// R the high byte, as the OBJ path's id mode.
struct SceneIdShader {
  template <class F> struct Varyings {};
  SceneUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    sceneVertex(u, in, clip);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const std::uint32_t id = u.idBase + in.primitiveId + 1;
    const auto byte = [](std::uint32_t b) { return F(static_cast<float>(b & 255u) / 255.0f); };
    out.color[0] = {byte(id >> 16), byte(id >> 8), byte(id), F(1.0f)};
  }
};

}  // namespace softgpu::render
