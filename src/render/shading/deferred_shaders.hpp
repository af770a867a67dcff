// The shaders of the forward and deferred paths (include/softgpu/render/deferred.hpp), each a
// template over the lighting model (point_lighting.hpp):
//   GeometryPassShader  mesh draws -> the G-buffer (4 color outputs) and the ambient term
//   LightVolumeShader   one screen rectangle per light (instanced), lit from the G-buffer
//   ForwardShader       mesh draws lit by every light in a loop, per fragment
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "gbuffer_encoding.hpp"
#include "point_lighting.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/shader.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu::render {

/// Per-draw uniforms of the geometry and forward passes.
struct SurfaceUniforms {
  mat4 modelViewProjection;
  mat4 modelView;
  mat3 normalMatrix;  ///< object -> view space for normals
  SurfaceMaterial material;
  vec3 ambient{0.0f};
};

/// The vertex work the geometry and forward passes share.
template <class F> struct SurfaceVaryings {
  vec3T<F> normal;
  vec3T<F> viewPosition;
};

inline SurfaceVaryings<float> shadeSurfaceVertex(const SurfaceUniforms& u, const VertexInput& in, vec4& clip) {
  clip = u.modelViewProjection * in.attribute(0);
  return {u.normalMatrix * in.attribute3(1), (u.modelView * in.attribute(0)).xyz()};
}

/// The surface point of a fragment, two-sided: back faces take the flipped normal.
template <class F>
SurfacePoint<F> surfaceOf(const SurfaceUniforms& u, const FragmentInput<F, SurfaceVaryings<F>>& in) {
  vec3T<F> n = normalize(in.varyings.normal);
  if (!in.frontFacing) n = -n;
  const SurfaceMaterial& m = u.material;
  return {in.varyings.viewPosition, n, vec3T<F>(m.albedo), F(m.specular), F(m.roughness), F(m.metallic)};
}

template <class Model> struct GeometryPassShader {
  static constexpr int colorOutputs = 4;
  template <class F> using Varyings = SurfaceVaryings<F>;
  SurfaceUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const { return shadeSurfaceVertex(u, in, clip); }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F, colorOutputs>& out) const {
    const SurfacePoint<F> s = surfaceOf(u, in);
    out.color[0] = {s.albedo, F(1.0f)};
    out.color[1] = encodeNormal(s.normal);
    out.color[2] = {s.specular, s.roughness, s.metallic, F(1.0f)};
    out.color[3] = {Model::ambient(s, u.ambient), F(1.0f)};
  }
};

template <class Model> struct ForwardShader {
  template <class F> using Varyings = SurfaceVaryings<F>;
  SurfaceUniforms u;
  const ViewPointLight* lights = nullptr;
  std::uint32_t lightCount = 0;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const { return shadeSurfaceVertex(u, in, clip); }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const SurfacePoint<F> s = surfaceOf(u, in);
    vec3T<F> c = Model::ambient(s, u.ambient);
    for (std::uint32_t i = 0; i < lightCount; ++i) {
      const ViewPointLight& l = lights[i];
      c += Model::pointLight(s, PointLightSample<F>{vec3T<F>(l.position), vec3T<F>(l.color), F(l.range)});
    }
    out.color[0] = {c, F(1.0f)};
  }
};

/// Uniforms of the lighting pass.
struct LightPassUniforms {
  mat4 projection;
  mat4 inverseProjection;
  vec2 viewportSize{1.0f};
  bool reverseZ = false;
  const ViewPointLight* lights = nullptr;
  SampledTexture albedo, normal, material, depth;  ///< the G-buffer, read with texelFetch
};

/// The screen rectangle (NDC x0, y0, x1, y1) and window depth of a light's sphere of
/// influence: the projected corners of its view-space bounding box (a convex hull of the
/// sphere, so the rectangle is conservative), at the depth of the sphere's nearest point.
/// A sphere reaching the near plane (or behind the eye) gets the whole screen at the near
/// depth, which every stored depth passes.
struct LightRect {
  float x0, y0, x1, y1, depth;
};

inline LightRect lightRect(const ViewPointLight& l, const mat4& projection, bool reverseZ) {
  const LightRect full{-1.0f, -1.0f, 1.0f, 1.0f, reverseZ ? 1.0f : 0.0f};
  const vec3 c = l.position;
  const float r = l.range;
  const vec4 nearest = projection * vec4{c.x, c.y, c.z + r, 1.0f};
  if (!(nearest.w > 0.0f)) return full;
  const float nearestDepth = nearest.z / nearest.w;
  if (!(nearestDepth >= 0.0f && nearestDepth <= 1.0f)) return full;
  LightRect rect{1.0f, 1.0f, -1.0f, -1.0f, nearestDepth};
  for (int k = 0; k < 8; ++k) {
    const vec3 corner{c.x + ((k & 1) ? r : -r), c.y + ((k & 2) ? r : -r), c.z + ((k & 4) ? r : -r)};
    const vec4 p = projection * vec4{corner, 1.0f};
    if (!(p.w > 0.0f)) return full;
    const float x = p.x / p.w, y = p.y / p.w;
    rect.x0 = std::min(rect.x0, x);
    rect.x1 = std::max(rect.x1, x);
    rect.y0 = std::min(rect.y0, y);
    rect.y1 = std::max(rect.y1, y);
  }
  rect.x0 = std::max(rect.x0, -1.0f);
  rect.y0 = std::max(rect.y0, -1.0f);
  rect.x1 = std::min(rect.x1, 1.0f);
  rect.y1 = std::min(rect.y1, 1.0f);
  return rect;
}

template <class Model> struct LightVolumeShader {
  /// The light travels as flat varyings, so every lane of a batch sees the same light.
  template <class F> struct Varyings {
    vec3T<F> position;
    vec3T<F> color;
    F range;
  };
  static constexpr std::array<Interpolation, 7> interpolation{
      Interpolation::Flat, Interpolation::Flat, Interpolation::Flat, Interpolation::Flat,
      Interpolation::Flat, Interpolation::Flat, Interpolation::Flat};
  LightPassUniforms u;

  /// Instance i is light i; vertices 0..5 are the rectangle's two triangles.
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const ViewPointLight& l = u.lights[in.instanceIndex];
    const LightRect rect = lightRect(l, u.projection, u.reverseZ);
    static constexpr std::array<std::uint8_t, 6> kCorner{0, 1, 2, 2, 1, 3};
    const int corner = kCorner[in.vertexIndex % 6];
    // An empty rectangle (the sphere wholly off screen) collapses to zero area: no fragments.
    const float x1 = std::max(rect.x1, rect.x0), y1 = std::max(rect.y1, rect.y0);
    clip = {(corner & 1) ? x1 : rect.x0, (corner & 2) ? y1 : rect.y0, rect.depth, 1.0f};
    return {l.position, l.color, l.range};
  }

  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    using detail::toInt;
    const TexelCoord<F> texel{toInt(in.fragCoord.x), toInt(in.fragCoord.y), detail::IntT<F>(0)};
    const detail::IntT<F> level(0);
    const F depth = texelFetch(u.depth, texel, level).x;
    const vec4T<F> albedo = texelFetch(u.albedo, texel, level);
    const vec4T<F> material = texelFetch(u.material, texel, level);
    SurfacePoint<F> s;
    s.position = viewPositionFromDepth(u.inverseProjection, u.viewportSize, in.fragCoord.x, in.fragCoord.y, depth);
    s.normal = decodeNormal(texelFetch(u.normal, texel, level));
    s.albedo = albedo.xyz();
    s.specular = material.x;
    s.roughness = material.y;
    s.metallic = material.z;
    const vec3T<F> c = Model::pointLight(s, PointLightSample<F>{in.varyings.position, in.varyings.color, in.varyings.range});
    // Background pixels (depth at the clear value) have no surface (their reconstructed
    // position may be infinite, so select rather than multiply); alpha adds nothing.
    const Mask<F> background = depth == F(u.reverseZ ? 0.0f : 1.0f);
    out.color[0] = {select(background, F(0.0f), c.x), select(background, F(0.0f), c.y),
                    select(background, F(0.0f), c.z), F(0.0f)};
  }
};

}  // namespace softgpu::render
