// A demonstration shader for shadows and fog: per-pixel Blinn-Phong of one directional,
// spot or point light (the lighting model of lighting.hpp: ambient + visibility * (diffuse +
// specular)), with the light's shadow map (render/shadow_sampling.hpp) and fog
// (render/fog.hpp). Lighting is in world space; fog uses the eye-space position. The scene
// renderer may use it as it is or take it as the pattern for its own shaders.
#pragma once

#include <algorithm>

#include "lighting.hpp"
#include "mesh_shaders.hpp"
#include "softgpu/render/fog.hpp"
#include "softgpu/render/shadow_map.hpp"
#include "softgpu/render/shadow_sampling.hpp"
#include "softgpu/shader.hpp"

namespace softgpu::render {

/// The light, in world space.
struct ShadowedLight {
  vec3 direction{0.0f, -1.0f, 0.0f};  ///< directional and spot: the unit direction the light travels
  vec3 position{0.0f};                ///< spot and point
  /// Spot: cosines of glTF's outer and inner cone angles; the light fades smoothly between.
  float cosOuter = 0.70710678f;
  float cosInner = 0.75f;
};

struct ShadowedPhongUniforms {
  mat4 viewProjection;  ///< world -> clip
  mat4 view;            ///< world -> eye, for the fog distance
  mat4 model;           ///< object -> world
  mat3 normalMatrix;    ///< object -> world for normals
  vec3 cameraPosition{0.0f};  ///< world
  vec3 color{1.0f};     ///< material color (linear)
  float opacity = 1.0f;
  ShadowedLight light;
  bool shadows = true;           ///< false: every point is lit (`--shadows off`)
  Shadow2DUniforms shadow2D;     ///< directional and spot: ShadowMap::shadow2D()
  ShadowCubeUniforms shadowCube; ///< point: ShadowMap::shadowCube()
  FogSettings fog;
};

/// Reads MeshVertex (location 0 position, 1 normal). Two-sided: back faces light with the
/// flipped normal.
template <ShadowLightType Light> struct ShadowedPhongShader {
  template <class F> struct Varyings {
    vec3T<F> worldPosition;
    vec3T<F> worldNormal;
    vec3T<F> eyePosition;
  };
  ShadowedPhongUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const vec4 world = u.model * in.attribute(0);
    clip = u.viewProjection * world;
    return {world.xyz(), u.normalMatrix * in.attribute3(1), (u.view * world).xyz()};
  }

  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const auto broadcast = [](const vec3& v) { return vec3T<F>(F(v.x), F(v.y), F(v.z)); };
    vec3T<F> n = normalize(in.varyings.worldNormal);
    if (!in.frontFacing) n = -n;
    const vec3T<F>& p = in.varyings.worldPosition;
    vec3T<F> l;
    F visibility(1.0f);
    if constexpr (Light == ShadowLightType::Directional) {
      l = -broadcast(u.light.direction);
    } else {
      l = normalize(broadcast(u.light.position) - p);
    }
    if constexpr (Light == ShadowLightType::Spot) {
      const F cosAngle = -dot(l, broadcast(u.light.direction));
      const F t = saturate((cosAngle - F(u.light.cosOuter)) * F(1.0f / std::max(u.light.cosInner - u.light.cosOuter, 1e-4f)));
      visibility = t * t * (F(3.0f) - F(2.0f) * t);  // smoothstep
    }
    if (u.shadows) {
      if constexpr (Light == ShadowLightType::Point) visibility = visibility * shadowVisibility(u.shadowCube, p, n);
      else visibility = visibility * shadowVisibility(u.shadow2D, p, n);
    }
    const vec3T<F> v = normalize(broadcast(u.cameraPosition) - p);
    const F nDotL = dot(n, l);
    const F specular = select(nDotL > F(0.0f), pow32(max(dot(n, normalize(l + v)), F(0.0f))), F(0.0f));
    const F c = min(F(kAmbient) + visibility * (F(kDiffuse) * max(nDotL, F(0.0f)) + F(kSpecular) * specular), F(1.0f));
    const vec3T<F> lit = broadcast(u.color) * c;
    const vec3T<F> rgb = applyFog(u.fog, lit, in.varyings.eyePosition);
    out.color[0] = {rgb.x, rgb.y, rgb.z, F(u.opacity)};
  }
};

}  // namespace softgpu::render
