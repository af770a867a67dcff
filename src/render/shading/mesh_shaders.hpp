// The shaders of the built-in shading modes of MeshRenderer. Each is a shader type for
// Device::createPipeline; their uniforms are the MeshUniforms member.
#pragma once

#include "lighting.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/shader.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu::render {

/// Vertex attributes of a mesh vertex: location 0 position (x, y, z, w), 1 normal, 2 uv.
struct MeshVertex {
  vec4 position;
  vec3 normal;
  vec2 uv;
};

struct MeshUniforms {
  mat4 modelViewProjection;
  mat4 modelView;
  mat3 normalMatrix;   ///< object -> view space for normals
  vec3 color{1.0f};
  vec3 lightDir{0.0f, 0.0f, 1.0f};  ///< unit, view space, towards the light
  float opacity = 1.0f;             ///< the alpha every shading mode writes
  SampledTexture albedo;           ///< the textured modes' base color
};

/// Shared vertex work: clip position from the MVP.
inline vec4 transformPosition(const MeshUniforms& u, const VertexInput& in) {
  return u.modelViewProjection * in.attribute(0);
}

/// Per-pixel Blinn-Phong, two-sided: back faces light with the flipped normal. Also the flat
/// mode, which feeds it face normals.
struct PhongShader {
  template <class F> struct Varyings {
    vec3T<F> normal;
    vec3T<F> viewPosition;
  };
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    const vec4 p = in.attribute(0);
    return {u.normalMatrix * in.attribute3(1), (u.modelView * p).xyz()};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    vec3T<F> n = normalize(in.varyings.normal);
    if (!in.frontFacing) n = -n;
    const vec3T<F> v = -normalize(in.varyings.viewPosition);
    const F c = blinnPhong(n, vec3T<F>(u.lightDir), v);
    out.color[0] = {c * u.color.x, c * u.color.y, c * u.color.z, F(u.opacity)};
  }
};

/// The fixed-function per-vertex model: lighting at the vertices (front and back side, the
/// way two-sided GL lighting picks by facing), colors interpolated.
struct GouraudShader {
  template <class F> struct Varyings {
    vec3T<F> front;
    vec3T<F> back;
  };
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    const vec3 n = normalize(u.normalMatrix * in.attribute3(1));
    const vec3 v = -normalize((u.modelView * in.attribute(0)).xyz());
    return {u.color * blinnPhong(n, u.lightDir, v), u.color * blinnPhong(-n, u.lightDir, v)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec3T<F>& c = in.frontFacing ? in.varyings.front : in.varyings.back;
    out.color[0] = {c.x, c.y, c.z, F(u.opacity)};
  }
};

/// Phong with the material color multiplied by the texture (GL's modulate).
struct TexturedPhongShader {
  template <class F> struct Varyings {
    vec3T<F> normal;
    vec3T<F> viewPosition;
    vec2T<F> uv;
  };
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    const vec4 p = in.attribute(0);
    return {u.normalMatrix * in.attribute3(1), (u.modelView * p).xyz(), in.attribute2(2)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    vec3T<F> n = normalize(in.varyings.normal);
    if (!in.frontFacing) n = -n;
    const vec3T<F> v = -normalize(in.varyings.viewPosition);
    const F c = blinnPhong(n, vec3T<F>(u.lightDir), v);
    const vec4T<F> t = texture(u.albedo, in.varyings.uv);
    out.color[0] = {c * u.color.x * t.x, c * u.color.y * t.y, c * u.color.z * t.z, F(u.opacity)};
  }
};

/// Gouraud lighting times the texture, sampled per pixel.
struct TexturedGouraudShader {
  template <class F> struct Varyings {
    vec3T<F> front;
    vec3T<F> back;
    vec2T<F> uv;
  };
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    const vec3 n = normalize(u.normalMatrix * in.attribute3(1));
    const vec3 v = -normalize((u.modelView * in.attribute(0)).xyz());
    return {u.color * blinnPhong(n, u.lightDir, v), u.color * blinnPhong(-n, u.lightDir, v), in.attribute2(2)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec3T<F>& c = in.frontFacing ? in.varyings.front : in.varyings.back;
    const vec4T<F> t = texture(u.albedo, in.varyings.uv);
    out.color[0] = {c.x * t.x, c.y * t.y, c.z * t.z, F(u.opacity)};
  }
};

/// The texture alone, no lighting: lpref's `--shading texture` (rgb of texture(tex, uv), alpha 1).
struct TextureShader {
  template <class F> struct Varyings {
    vec2T<F> uv;
  };
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    return {in.attribute2(2)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec4T<F> t = texture(u.albedo, in.varyings.uv);
    out.color[0] = {t.x, t.y, t.z, F(u.opacity)};
  }
};

struct UnlitShader {
  template <class F> struct Varyings {};
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(u.color.x), F(u.color.y), F(u.color.z), F(u.opacity)};
  }
};

/// The object-space normal mapped from [-1, 1] to [0, 1] per channel.
struct NormalShader {
  template <class F> struct Varyings {
    vec3T<F> normal;
  };
  static constexpr bool independentLanes = true;  // no derivatives, no primitiveId
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    return {in.attribute3(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec3T<F> n = normalize(in.varyings.normal) * F(0.5f) + vec3T<F>(F(0.5f));
    out.color[0] = {n.x, n.y, n.z, F(u.opacity)};
  }
};

/// Each triangle colored with (primitive index + 1) as a 24-bit number, R the high byte.
struct IdShader {
  template <class F> struct Varyings {};
  MeshUniforms u;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = transformPosition(u, in);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const std::uint32_t id = in.primitiveId + 1;
    const auto byte = [](std::uint32_t b) { return F(static_cast<float>(b & 255u) / 255.0f); };
    out.color[0] = {byte(id >> 16), byte(id >> 8), byte(id), F(u.opacity)};
  }
};

}  // namespace softgpu::render
