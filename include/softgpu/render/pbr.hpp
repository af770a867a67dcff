// glTF 2.0 metallic-roughness shading for fragment shaders: the BRDF of the glTF 2.0
// specification's Appendix B (GGX / Trowbridge-Reitz distribution, height-correlated Smith
// visibility, Schlick Fresnel, Lambert diffuse), KHR_lights_punctual lights (directional,
// point, spot) and the normal-map and occlusion rules of the core material. Every function is
// a template over the lane type F (float, or Lanes for a batch of 2x2 quads) and has no
// branch on lane values, so it runs inside the pipeline's SIMD fragment loop.
//
// Where it sits: src/render shaders (render/pbr_shader.hpp's PbrShader, the scene renderer)
// call these per fragment; image-based lighting is in render/environment.hpp, tone mapping
// in render/tone_mapping.hpp. Formulas and their sources: docs/pbr.md.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "softgpu/math.hpp"
#include "softgpu/scene/scene.hpp"

namespace softgpu::render {

inline constexpr float kPi = 3.14159265358979323846f;
/// f0 of every dielectric in the core material (ior 1.5: ((1 - 1.5) / (1 + 1.5))^2).
inline constexpr float kDielectricF0 = 0.04f;
/// Smallest alpha (= roughness^2) the BRDF uses: roughness 0 is a perfect mirror, whose
/// highlight from a punctual light would be a Dirac peak; this keeps it a finite, very small
/// peak (D at the peak is 1 / (pi alpha^2), about 3e5).
inline constexpr float kMinAlpha = 1e-3f;
/// Lower bound of |N.V| and |N.L| in the visibility term, so grazing views do not divide by 0.
inline constexpr float kMinCosine = 1e-4f;

/// What the BRDF needs of a surface point, all in one space (the shader's world space):
/// unit vectors and linear material values after textures and factors are applied.
template <class F> struct PbrSurface {
  vec3T<F> normal;     ///< unit shading normal (normal-mapped, flipped for back faces)
  vec3T<F> view;       ///< unit vector from the point to the eye
  vec3T<F> baseColor;  ///< linear RGB
  F metallic{0.0f};
  F roughness{1.0f};   ///< perceptual roughness; alpha = roughness^2
  F occlusion{1.0f};   ///< ambient occlusion, applied to indirect (image-based) light only
  vec3T<F> emissive;   ///< emitted radiance (factor * texture * strength)
};

/// The metallic-roughness mix of the specification (section 3.9.2 and Appendix B):
/// c_diff = mix(baseColor, 0, metallic), f0 = mix(0.04, baseColor, metallic).
template <class F> vec3T<F> diffuseColor(const PbrSurface<F>& s) { return s.baseColor * (F(1.0f) - s.metallic); }
template <class F> vec3T<F> specularF0(const PbrSurface<F>& s) {
  return mix(vec3T<F>(F(kDielectricF0)), s.baseColor, s.metallic);
}
template <class F> F alphaOf(const F& roughness) { return max(roughness * roughness, F(kMinAlpha)); }

/// Trowbridge-Reitz / GGX: D = alpha^2 chi+(N.H) / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2).
template <class F> F distributionGgx(const F& nDotH, const F& alpha) {
  const F a2 = alpha * alpha;
  const F d = nDotH * nDotH * (a2 - F(1.0f)) + F(1.0f);
  return select(nDotH > F(0.0f), a2 / (F(kPi) * d * d), F(0.0f));
}

/// The visibility term nu = G / (4 |N.L| |N.V|) of the height-correlated Smith masking-shadowing
/// function: 1 / (2 (|N.V| sqrt(a^2 + (1 - a^2)(N.L)^2) + |N.L| sqrt(a^2 + (1 - a^2)(N.V)^2))).
/// The Heaviside factors chi+(H.L) chi+(H.V) are 1 for H = normalize(L + V) (both equal
/// |L + V| / 2 >= 0); callers pass |N.L| and |N.V|.
template <class F> F visibilitySmithGgxCorrelated(const F& nDotL, const F& nDotV, const F& alpha) {
  const F a2 = alpha * alpha;
  const F l = max(abs(nDotL), F(kMinCosine)), v = max(abs(nDotV), F(kMinCosine));
  const F ggxV = l * sqrt(v * v * (F(1.0f) - a2) + a2);
  const F ggxL = v * sqrt(l * l * (F(1.0f) - a2) + a2);
  return F(0.5f) / (ggxV + ggxL);
}

/// (1 - |V.H|)^5, the weight of Schlick's approximation.
template <class F> F schlickWeight(const F& vDotH) {
  const F m = saturate(F(1.0f) - abs(vDotH));
  const F m2 = m * m;
  return m2 * m2 * m;
}
/// Schlick's Fresnel F = f0 + (1 - f0) (1 - |V.H|)^5.
template <class F> vec3T<F> fresnelSchlick(const vec3T<F>& f0, const F& vDotH) {
  const F w = schlickWeight(vDotH);
  return f0 + (vec3T<F>(F(1.0f)) - f0) * w;
}

/// The material BRDF f(l, v) of Appendix B with the specification's c_diff / f0 form:
/// f = (1 - F) c_diff / pi + F D nu, F = Schlick(f0, V.H). `l` is the unit direction to the
/// light. Not multiplied by N.L. For metallic 0 and 1 it equals the Appendix's literal
/// mix(dielectric_brdf, metal_brdf, metallic); docs/pbr.md has the difference in between.
template <class F> vec3T<F> evaluateBrdf(const PbrSurface<F>& s, const vec3T<F>& l) {
  const vec3T<F> h = normalize(l + s.view);
  const F nDotL = dot(s.normal, l), nDotV = dot(s.normal, s.view), nDotH = dot(s.normal, h);
  const F vDotH = dot(s.view, h);
  const F alpha = alphaOf(s.roughness);
  const vec3T<F> fresnel = fresnelSchlick(specularF0(s), vDotH);
  const F specular = distributionGgx(nDotH, alpha) * visibilitySmithGgxCorrelated(nDotL, nDotV, alpha);
  const vec3T<F> diffuse = (vec3T<F>(F(1.0f)) - fresnel) * diffuseColor(s) * F(1.0f / kPi);
  return diffuse + fresnel * specular;
}

/// Outgoing radiance from one light: f(l, v) * radiance * max(N.L, 0).
template <class F>
vec3T<F> shadeLight(const PbrSurface<F>& s, const vec3T<F>& l, const vec3T<F>& incidentRadiance) {
  const F nDotL = max(dot(s.normal, l), F(0.0f));
  return evaluateBrdf(s, l) * incidentRadiance * nDotL;
}

// --- KHR_lights_punctual -------------------------------------------------------------------

/// A punctual light placed in the shading space, ready for the fragment loop: the light of
/// scene::Light (KHR_lights_punctual) with its node's world transform applied.
struct PunctualLight {
  using Type = scene::Light::Type;
  Type type = Type::Directional;
  vec3 position{0.0f};              ///< point and spot
  vec3 direction{0.0f, 0.0f, -1.0f};  ///< unit, the way the light shines (the node's -z)
  vec3 radiance{1.0f};              ///< color * intensity (lux for directional, candela otherwise)
  float range = 0.0f;               ///< 0: infinite
  /// Spot cone: attenuation = saturate(cos(angle) * spotScale + spotOffset)^2, from the cone
  /// angles (1 / max(cos inner - cos outer, 0.001) and -cos outer * scale, as the extension
  /// recommends). A point light keeps scale 0, offset 1.
  float spotScale = 0.0f;
  float spotOffset = 1.0f;

  /// The light of a node: position = world * (0, 0, 0, 1), direction = normalize(world * (0, 0, -1, 0)).
  static PunctualLight fromScene(const scene::Light& light, const mat4& nodeWorld);
  static PunctualLight directional(const vec3& direction, const vec3& radiance);
  static PunctualLight point(const vec3& position, const vec3& radiance, float range = 0.0f);
  static PunctualLight spot(const vec3& position, const vec3& direction, const vec3& radiance,
                            float innerConeAngle, float outerConeAngle, float range = 0.0f);
};

inline PunctualLight PunctualLight::directional(const vec3& direction, const vec3& radiance) {
  PunctualLight l;
  l.type = Type::Directional;
  l.direction = normalize(direction);
  l.radiance = radiance;
  return l;
}
inline PunctualLight PunctualLight::point(const vec3& position, const vec3& radiance, float range) {
  PunctualLight l;
  l.type = Type::Point;
  l.position = position;
  l.radiance = radiance;
  l.range = range;
  return l;
}
inline PunctualLight PunctualLight::spot(const vec3& position, const vec3& direction, const vec3& radiance,
                                         float innerConeAngle, float outerConeAngle, float range) {
  PunctualLight l = point(position, radiance, range);
  l.type = Type::Spot;
  l.direction = normalize(direction);
  const float cosOuter = std::cos(outerConeAngle), cosInner = std::cos(innerConeAngle);
  l.spotScale = 1.0f / std::max(cosInner - cosOuter, 0.001f);
  l.spotOffset = -cosOuter * l.spotScale;
  return l;
}
inline PunctualLight PunctualLight::fromScene(const scene::Light& light, const mat4& nodeWorld) {
  const vec3 position = (nodeWorld * vec4(0.0f, 0.0f, 0.0f, 1.0f)).xyz();
  const vec3 direction = (nodeWorld * vec4(0.0f, 0.0f, -1.0f, 0.0f)).xyz();
  const vec3 radiance = light.color * light.intensity;
  switch (light.type) {
    case Type::Directional: return directional(direction, radiance);
    case Type::Point: return point(position, radiance, light.range);
    case Type::Spot:
      return spot(position, direction, radiance, light.innerConeAngle, light.outerConeAngle, light.range);
  }
  return directional(direction, radiance);
}

/// Direction to a light and the radiance arriving from it at a point.
template <class F> struct LightIncidence {
  vec3T<F> direction;  ///< unit, from the point towards the light
  vec3T<F> radiance;   ///< after distance, range and cone attenuation
};

/// KHR_lights_punctual at world position p: directional lights arrive unattenuated from
/// -direction; point and spot lights fall off with the inverse square of the distance d,
/// times the range window clamp(1 - (d / range)^4, 0, 1) when range > 0; spot lights also
/// by the cone factor. The light type is a uniform (not per lane), so branching on it is fine.
template <class F> LightIncidence<F> lightIncidence(const PunctualLight& light, const vec3T<F>& p) {
  if (light.type == PunctualLight::Type::Directional)
    return {-vec3T<F>(light.direction), vec3T<F>(light.radiance)};
  const vec3T<F> toLight = vec3T<F>(light.position) - p;
  const F distance2 = max(dot(toLight, toLight), F(1e-12f));
  const F invDistance = F(1.0f) / sqrt(distance2);
  const vec3T<F> l = toLight * invDistance;
  F attenuation = F(1.0f) / distance2;
  if (light.range > 0.0f) {
    const F r = distance2 * F(1.0f / (light.range * light.range));  // (d / range)^2
    attenuation = attenuation * saturate(F(1.0f) - r * r);
  }
  if (light.type == PunctualLight::Type::Spot) {
    const F cd = -dot(vec3T<F>(light.direction), l);
    const F cone = saturate(cd * F(light.spotScale) + F(light.spotOffset));
    attenuation = attenuation * cone * cone;
  }
  return {l, vec3T<F>(light.radiance) * attenuation};
}

/// A small fixed list of lights, a shader uniform (no heap, trivially copyable).
struct PunctualLightList {
  static constexpr int kMaxLights = 8;
  std::array<PunctualLight, kMaxLights> lights{};
  int count = 0;

  /// Appends a light; false (and nothing added) when the list is full.
  bool add(const PunctualLight& light) {
    if (count >= kMaxLights) return false;
    lights[count++] = light;
    return true;
  }
};

/// The sum of every light's contribution at world position p; the contribution of light
/// `shadowedLight` (an index into the list, -1: none) is scaled by `visibility`, the lit
/// fraction its shadow map gives.
template <class F>
vec3T<F> shadePunctualLights(const PbrSurface<F>& s, const vec3T<F>& p, const PunctualLightList& list,
                             int shadowedLight = -1, const F& visibility = F(1.0f)) {
  vec3T<F> sum(F(0.0f));
  for (int i = 0; i < list.count; ++i) {
    const LightIncidence<F> in = lightIncidence(list.lights[i], p);
    const vec3T<F> c = shadeLight(s, in.direction, in.radiance);
    sum += i == shadowedLight ? c * visibility : c;
  }
  return sum;
}

// --- material maps -------------------------------------------------------------------------

/// Normal mapping (glTF 2.0 section 3.9.3): the tangent frame from the interpolated normal n
/// and tangent t (xyz, handedness w = +-1; bitangent = cross(n, t) w), with t re-orthogonalised
/// against n (Gram-Schmidt, as interpolation bends them apart); the texel (RGB in [0, 1])
/// becomes (2 rgb - 1) scaled by (normalScale, normalScale, 1), then normalized.
template <class F>
vec3T<F> perturbNormal(const vec3T<F>& n, const vec4T<F>& t, const vec3T<F>& texel, float normalScale) {
  const vec3T<F> nn = normalize(n);
  const vec3T<F> tOrtho = t.xyz() - nn * dot(nn, t.xyz());
  const F tLength2 = dot(tOrtho, tOrtho);
  // A missing (zero) or degenerate tangent leaves the interpolated normal unperturbed.
  const Mask<F> hasTangent = tLength2 > F(1e-12f);
  const vec3T<F> tt = tOrtho * (F(1.0f) / sqrt(max(tLength2, F(1e-12f))));
  const F handedness = select(t.w < F(0.0f), F(-1.0f), F(1.0f));
  const vec3T<F> b = cross(nn, tt) * handedness;
  const F x = (texel.x * F(2.0f) - F(1.0f)) * F(normalScale);
  const F y = (texel.y * F(2.0f) - F(1.0f)) * F(normalScale);
  const F z = texel.z * F(2.0f) - F(1.0f);
  return select(hasTangent, normalize(tt * x + b * y + nn * z), nn);
}

/// The occlusion of the core material: 1 + strength (texel.r - 1).
template <class F> F occlusionFromTexel(const F& r, float strength) { return F(1.0f) + F(strength) * (r - F(1.0f)); }

}  // namespace softgpu::render
