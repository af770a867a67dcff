// The shaders of the forward and deferred paths (include/softgpu/render/deferred.hpp), each a
// template over the lighting model (point_lighting.hpp):
//   GeometryPassShader  mesh draws -> the G-buffer (4 color outputs) and the ambient term
//   TiledLightShader    one rectangle per lit screen tile, lit from the G-buffer by the
//                       lights whose screen rectangles touch the tile
//   ForwardShader       mesh draws lit by every light in a loop, per fragment
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <cstdint>

#include "gbuffer_encoding.hpp"
#include "point_lighting.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/detail/lane_gather.hpp"
#include "softgpu/image.hpp"
#include "softgpu/shader.hpp"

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
  /// The G-buffer, read directly at each fragment's own pixel (no copy, no sampler): the
  /// lighting pass writes none of these (depth is bound read-only).
  const Image* albedo = nullptr;
  const Image* normal = nullptr;
  const Image* material = nullptr;
  const Image* depth = nullptr;
};

/// The 32-bit texel of each lane's pixel (x, y) of a single-sample image with 4-byte texels.
/// Lanes of partly covered quads may lie one past the right or bottom edge, which Image
/// keeps allocated (its extra row) for exactly these whole-quad reads; their values are unused.
template <class F> detail::IntT<F> loadPixelWords(const Image& image, const detail::IntT<F>& x, const detail::IntT<F>& y) {
  const std::byte* base = image.texel(0, 0);
  const std::size_t pitch = image.rowPitch();
  return detail::generate<detail::IntT<F>>([&](int i) {
    std::int32_t word;
    std::memcpy(&word, base + static_cast<std::size_t>(detail::laneOf(y, i)) * pitch + 4 * detail::laneOf(x, i), 4);
    return word;
  });
}

/// RGBA8_UNORM texels to floats, code / 255 as decodeColor gives them.
template <class F> vec4T<F> unpackRgba8(const detail::IntT<F>& w) {
  const auto channel = [&](int shift) { return detail::toFloat<F>((w >> shift) & 255) / F(255.0f); };
  return {channel(0), channel(8), channel(16), channel(24)};
}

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

/// A screen tile of the lighting pass and its lights: lightIndices[offset .. offset + count).
struct LightTile {
  std::int32_t x = 0, y = 0;  ///< top-left pixel
  std::uint32_t offset = 0, count = 0;
};

/// Tiled deferred lighting: one rectangle per screen tile that some light's rectangle
/// touches (the renderer bins the lights' lightRect()s to tiles on the CPU). Each fragment
/// reads its G-buffer pixel once and loops over its tile's lights only; the loop count is
/// the same for every lane of a batch, since a batch belongs to one primitive, so one tile.
template <class Model> struct TiledLightShader {
  template <class F> struct Varyings {};
  LightPassUniforms u;
  const LightTile* tiles = nullptr;
  const std::uint32_t* lightIndices = nullptr;
  int tileSize = 16;

  /// Vertices 6 t .. 6 t + 5 are tile t's two triangles (primitives 2 t and 2 t + 1).
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const LightTile& t = tiles[in.vertexIndex / 6];
    static constexpr std::array<std::uint8_t, 6> kCorner{0, 1, 2, 2, 1, 3};
    const int corner = kCorner[in.vertexIndex % 6];
    const float px = std::min(float(t.x + ((corner & 1) ? tileSize : 0)), u.viewportSize.x);
    const float py = std::min(float(t.y + ((corner & 2) ? tileSize : 0)), u.viewportSize.y);
    clip = {px * (2.0f / u.viewportSize.x) - 1.0f, 1.0f - py * (2.0f / u.viewportSize.y), 0.5f, 1.0f};
    return {};
  }

  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    using detail::toInt;
    const detail::IntT<F> x = toInt(in.fragCoord.x), y = toInt(in.fragCoord.y);  // centers at + 0.5
    const F depth = std::bit_cast<F>(loadPixelWords<F>(*u.depth, x, y));
    const vec4T<F> albedo = unpackRgba8<F>(loadPixelWords<F>(*u.albedo, x, y));
    const vec4T<F> material = unpackRgba8<F>(loadPixelWords<F>(*u.material, x, y));
    SurfacePoint<F> s;
    s.position = viewPositionFromDepth(u.inverseProjection, u.viewportSize, in.fragCoord.x, in.fragCoord.y, depth);
    s.normal = decodeNormal(unpackRgba8<F>(loadPixelWords<F>(*u.normal, x, y)));
    s.albedo = albedo.xyz();
    s.specular = material.x;
    s.roughness = material.y;
    s.metallic = material.z;
    const LightTile& tile = tiles[in.primitiveId / 2];
    vec3T<F> c(F(0.0f));
    for (std::uint32_t i = 0; i < tile.count; ++i) {
      const ViewPointLight& l = u.lights[lightIndices[tile.offset + i]];
      c += Model::pointLight(s, PointLightSample<F>{vec3T<F>(l.position), vec3T<F>(l.color), F(l.range)});
    }
    // Background pixels (depth at the clear value) have no surface (their reconstructed
    // position may be infinite, so select rather than multiply); alpha adds nothing.
    const Mask<F> background = depth == F(u.reverseZ ? 0.0f : 1.0f);
    out.color[0] = {select(background, F(0.0f), c.x), select(background, F(0.0f), c.y),
                    select(background, F(0.0f), c.z), F(0.0f)};
  }
};

}  // namespace softgpu::render
