// The lighting functions of the forward and deferred paths (include/softgpu/render/deferred.hpp):
// what one point light adds at one surface point. Both paths call the same function with
// the same inputs (the deferred path decodes them from the G-buffer), which is what makes
// their images agree. Generic over the lane type F; no branches on lane values.
//
// A lighting model is a struct with two static functions:
//   template <class F> static vec3T<F> ambient(const SurfacePoint<F>& s, const vec3& ambientLight);
//   template <class F> static vec3T<F> pointLight(const SurfacePoint<F>& s, const PointLightSample<F>& light);
// (a PBR model adds itself here and as a LightingModel case in deferred_renderer.cpp).
#pragma once

#include "lighting.hpp"
#include "softgpu/math.hpp"

namespace softgpu::render {

/// What the lighting function knows of a surface point, in view space (eye at the origin).
template <class F> struct SurfacePoint {
  vec3T<F> position;
  vec3T<F> normal;  ///< unit, on the side of the viewer for two-sided surfaces
  vec3T<F> albedo;
  F specular;
  F roughness;
  F metallic;
};

/// A point light in view space, as a shader sees it (uniform or flat-interpolated).
template <class F> struct PointLightSample {
  vec3T<F> position;
  vec3T<F> color;
  F range;
};

/// The plain-float light the renderer hands to shaders, in view space.
struct ViewPointLight {
  vec3 position;
  vec3 color;
  float range;
};

/// Windowed falloff (1 - d^2 / r^2)^2, clamped at 0: smooth, 1 at the light, exactly 0 from
/// d = range on, so a light's influence is the sphere of radius `range`.
template <class F> F rangeAttenuation(const F& distanceSquared, const F& range) {
  const F x = max(F(1.0f) - distanceSquared / (range * range), F(0.0f));
  return x * x;
}

/// Blinn-Phong: albedo * max(N.L, 0) + specular * [N.L > 0] max(N.H, 0)^32, times the
/// light's color and attenuation; ambient is albedo * ambient light.
struct BlinnPhongLighting {
  template <class F> static vec3T<F> ambient(const SurfacePoint<F>& s, const vec3& ambientLight) {
    return s.albedo * vec3T<F>(ambientLight);
  }
  template <class F> static vec3T<F> pointLight(const SurfacePoint<F>& s, const PointLightSample<F>& light) {
    const vec3T<F> toLight = light.position - s.position;
    const F d2 = dot(toLight, toLight);
    const F attenuation = rangeAttenuation(d2, light.range);
    // The max() guards keep a light at the surface point, or a half vector of zero length,
    // from dividing by zero (attenuation and N.L decide the result there).
    const vec3T<F> l = toLight * (F(1.0f) / sqrt(max(d2, F(1e-20f))));
    const vec3T<F> v = s.position * (F(-1.0f) / sqrt(max(dot(s.position, s.position), F(1e-20f))));
    const vec3T<F> hSum = l + v;
    const vec3T<F> h = hSum * (F(1.0f) / sqrt(max(dot(hSum, hSum), F(1e-20f))));
    const F nDotL = dot(s.normal, l);
    const F specular = select(nDotL > F(0.0f), pow32(max(dot(s.normal, h), F(0.0f))), F(0.0f)) * s.specular;
    const F diffuse = max(nDotL, F(0.0f));
    return light.color * attenuation * (s.albedo * diffuse + vec3T<F>(specular));
  }
};

}  // namespace softgpu::render
