// SceneRenderer's PBR mode: the glTF metallic-roughness BRDF of render/pbr.hpp on the scene's
// vertex layout (SceneVertex), so it keeps what the other scene modes do in the vertex stage
// (skinning with up to four joints; morph targets arrive blended on the CPU) and adds what
// PbrShader's PbrVertex lacks: vertex colors multiplying the base color. The surface, lights,
// image-based lighting and tone mapping are the PBR module's own functions. Like the phong
// mode, it takes the shadow of the scene's first light and fog; fog mixes linear radiance
// before tone mapping (the fog color is a radiance, exposed and tone mapped with the scene).
#pragma once

#include <cstdint>

#include "scene_shaders.hpp"
#include "softgpu/render/environment.hpp"
#include "softgpu/render/pbr.hpp"
#include "softgpu/render/pbr_shader.hpp"
#include "softgpu/render/tone_mapping.hpp"

namespace softgpu::render {

/// Everything one PBR scene draw reads.
struct ScenePbrUniforms {
  mat4 world;           ///< object -> world
  mat4 viewProjection;  ///< world -> clip
  mat3 normalToWorld;   ///< normalMatrix(world)
  vec3 cameraPosition{0.0f};
  const mat4* joints = nullptr;  ///< FlatScene::jointMatrices of a skinned draw, else null
  std::uint32_t jointCount = 0;
  PbrMaterialUniforms material;
  PunctualLightList lights;
  ImageBasedLighting ibl;  ///< unbound: no image-based light
  ToneMapping toneMapping;
  /// The shadow of lights.lights[shadowedLight] (directional or spot: shadow2D, point:
  /// shadowCube); -1 and null: no shadow.
  int shadowedLight = -1;
  const Shadow2DUniforms* shadow2D = nullptr;
  const ShadowCubeUniforms* shadowCube = nullptr;
  FogSettings fog;  ///< mode None: no fog
  mat4 view;        ///< world -> view, for the fog distance
};

template <bool Mask> struct ScenePbrShader {
  static constexpr bool mayDiscard = Mask;
  template <class F> struct Varyings {
    vec3T<F> worldPosition;
    vec3T<F> normal;
    vec4T<F> tangent;
    vec2T<F> uv0;
    vec2T<F> uv1;
    vec4T<F> color;
  };
  ScenePbrUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const mat4 skin = sceneSkinMatrix(u.joints, u.jointCount, in);
    const vec4 world = u.world * (skin * vec4(in.attribute3(0), 1.0f));
    clip = u.viewProjection * world;
    const mat3 skinLinear = linearPart(skin);  // exact for rigid joints, as the other modes
    const vec4 t = in.attribute(7);
    return {world.xyz(),
            u.normalToWorld * (skinLinear * in.attribute3(1)),
            vec4(linearPart(u.world) * (skinLinear * t.xyz()), t.w),
            in.attribute2(2),
            in.attribute2(3),
            in.attribute(4)};
  }

  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const Varyings<F>& v = in.varyings;
    const PbrMaterialUniforms& m = u.material;
    F alpha(1.0f);
    const PbrSurface<F> s = materialSurface(m, v.worldPosition, v.normal, v.tangent, v.uv0, v.uv1, v.color,
                                            in.frontFacing, u.cameraPosition, alpha);
    F visibility(1.0f);
    if (u.shadow2D || u.shadowCube) {
      // The shadow's receiver offset follows the surface, not the normal map's bumps.
      const vec3T<F> geometricNormal = normalize(v.normal) * F(in.frontFacing ? 1.0f : -1.0f);
      visibility = u.shadow2D ? shadowVisibility(*u.shadow2D, v.worldPosition, geometricNormal)
                              : shadowVisibility(*u.shadowCube, v.worldPosition, geometricNormal);
    }
    vec3T<F> c = s.emissive + shadePunctualLights(s, v.worldPosition, u.lights, u.shadowedLight, visibility);
    if (u.ibl.valid()) c += shadeImageBasedLighting(u.ibl, s);
    if (u.fog.mode != FogMode::None) c = applyFog(u.fog, c, detail::transformPoint(u.view, v.worldPosition).xyz());
    c = u.toneMapping.apply(c);
    if constexpr (Mask) {
      out.discard(alpha < F(m.alphaCutoff));
      out.color[0] = {c.x, c.y, c.z, F(1.0f)};
    } else {
      const F outAlpha = m.alphaMode == scene::AlphaMode::Blend ? saturate(alpha) : F(1.0f);
      out.color[0] = {c.x, c.y, c.z, outAlpha};
    }
  }
};

}  // namespace softgpu::render
