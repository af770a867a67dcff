// Shader-side shadow lookups: the uniforms a shader keeps for one shadow-casting light (made
// by ShadowMap, render/shadow_map.hpp) and shadowVisibility(), the fraction of the light that
// reaches a surface point, in [0, 1]. Generic over the lane type F (float or Lanes) like all
// shader math; nothing branches on lane values.
//
// Filtering is percentage-closer filtering through the comparison sampler: each tap is a
// hardware-style 2x2 bilinear compare (textureLodCompare at level 0, LessOrEqual: lit where
// the receiver's depth <= the stored depth); pcfRadius r > 0 averages (2r + 1)^2 such taps one
// texel apart (a tent filter 2r + 2 texels wide). Receivers are biased by the depth pass's
// slope-scaled depth bias (ShadowMapSettings) and here by a normal offset: the receiver point
// moves along its normal by normalOffset texels (in world units at its distance) before the
// lookup.
#pragma once

#include "softgpu/math.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu {

/// Largest ShadowMapSettings::pcfRadius: 7 x 7 bilinear compare taps.
inline constexpr int kMaxShadowPcfRadius = 3;

/// The shadow map of a directional or spot light: a 2D D32_FLOAT texture with a comparison
/// sampler (LessOrEqual, linear, clamp to a border of depth 1, so outside the map is lit).
struct Shadow2DUniforms {
  SampledTexture map;
  /// World -> homogeneous shadow coordinates (s w, t w, depth w, w): s, t in [0, 1] texture
  /// space (t = 0 is texel row 0), depth the window depth the depth pass stored.
  mat4 worldToShadow;
  float texelSize = 1.0f;          ///< one texel in s and t: 1 / resolution
  /// World size of one texel at shadow w = 1 (orthographic maps have w = 1 everywhere; for a
  /// spot light w is the distance along its axis, so a texel covers texelWorldPerW * w).
  float texelWorldPerW = 0.0f;
  float normalOffset = 0.0f;       ///< receiver offset along its normal, in texels
  int pcfRadius = 0;               ///< 0: one 2x2 compare; r: (2r + 1)^2 taps one texel apart
};

/// The cube shadow map of a point light: a D32_FLOAT cube (Vulkan face order) whose face f
/// holds the window depth depthScale - depthOffset / ma of the nearest caster, ma the
/// distance along the face's axis (each face is a 90 degree perspective from the light).
struct ShadowCubeUniforms {
  SampledTexture map;
  vec3 lightPosition{0.0f};
  float depthScale = 1.0f;   ///< zFar / (zFar - zNear)
  float depthOffset = 0.0f;  ///< zFar zNear / (zFar - zNear)
  float texelSize = 1.0f;    ///< one texel in face coordinates sc / ma: 2 / resolution
  float normalOffset = 0.0f; ///< receiver offset along its normal, in texels
  int pcfRadius = 0;
};

namespace detail {
/// m * (p, 1) with a float matrix and lane-type points.
template <class F> vec4T<F> transformPoint(const mat4& m, const vec3T<F>& p) {
  const auto row = [&](int r) { return F(m(r, 0)) * p.x + F(m(r, 1)) * p.y + F(m(r, 2)) * p.z + F(m(r, 3)); };
  return {row(0), row(1), row(2), row(3)};
}
}  // namespace detail

/// The lit fraction of world point `position` with unit world normal `normal` (the side the
/// receiver faces) under a directional or spot light's shadow map. Points behind a spot light
/// (w <= 0) are lit; receivers beyond the far plane compare at depth 1.
template <class F>
F shadowVisibility(const Shadow2DUniforms& s, const vec3T<F>& position, const vec3T<F>& normal) {
  const F w0 = detail::transformPoint(s.worldToShadow, position).w;
  const F offset = F(s.texelWorldPerW * s.normalOffset) * abs(w0);
  const vec4T<F> c = detail::transformPoint(s.worldToShadow, position + normal * offset);
  const F invW = F(1.0f) / c.w;
  const F u = c.x * invW, v = c.y * invW;
  const F reference = min(c.z * invW, F(1.0f));
  F lit(0.0f);
  const int r = s.pcfRadius;
  for (int j = -r; j <= r; ++j)
    for (int i = -r; i <= r; ++i) {
      const vec2T<F> p{u + F(static_cast<float>(i) * s.texelSize), v + F(static_cast<float>(j) * s.texelSize)};
      lit = lit + textureLodCompare(s.map, p, reference, F(0.0f));
    }
  const float taps = static_cast<float>((2 * r + 1) * (2 * r + 1));
  return select(c.w > F(0.0f), lit * F(1.0f / taps), F(1.0f));
}

/// The lit fraction of world point `position` with unit world normal `normal` under a point
/// light's cube shadow map. Wide kernels step across the face of the receiver's direction;
/// a tap that crosses into a neighbouring face compares the receiver's depth along that
/// face's axis. (The 2x2 filter itself clamps at face edges: no seamless cube filtering.)
template <class F>
F shadowVisibility(const ShadowCubeUniforms& s, const vec3T<F>& position, const vec3T<F>& normal) {
  const auto majorAxis = [](const vec3T<F>& d) { return max(max(abs(d.x), abs(d.y)), abs(d.z)); };
  const vec3T<F> light(F(s.lightPosition.x), F(s.lightPosition.y), F(s.lightPosition.z));
  const F offset = F(s.texelSize * s.normalOffset) * majorAxis(position - light);
  const vec3T<F> d = position + normal * offset - light;
  const F ma = majorAxis(d);
  const auto reference = [&](const F& distance) {
    return min(F(s.depthScale) - F(s.depthOffset) / distance, F(1.0f));
  };
  const int r = s.pcfRadius;
  if (r == 0) return textureLodCompare(s.map, d, reference(ma), F(0.0f));
  // The face's s and t axes (Vulkan face selection: ties go to x, then y).
  const F ax = abs(d.x), ay = abs(d.y), az = abs(d.z);
  const Mask<F> isX = ax >= ay && ax >= az;
  const Mask<F> isY = !isX && ay >= az;
  const vec3T<F> tangentU(select(isX, F(0.0f), F(1.0f)), F(0.0f), select(isX, F(1.0f), F(0.0f)));
  const vec3T<F> tangentV(F(0.0f), select(isY, F(0.0f), F(1.0f)), select(isY, F(1.0f), F(0.0f)));
  const F step = F(s.texelSize) * ma;
  F lit(0.0f);
  for (int j = -r; j <= r; ++j)
    for (int i = -r; i <= r; ++i) {
      const vec3T<F> tap = d + (tangentU * F(static_cast<float>(i)) + tangentV * F(static_cast<float>(j))) * step;
      // The receiver's distance along the axis of the face this tap lands on.
      const F tx = abs(tap.x), ty = abs(tap.y), tz = abs(tap.z);
      const Mask<F> tapX = tx >= ty && tx >= tz;
      const Mask<F> tapY = !tapX && ty >= tz;
      const F distance = select(tapX, ax, select(tapY, ay, az));
      lit = lit + textureLodCompare(s.map, tap, reference(distance), F(0.0f));
    }
  return lit * F(1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1)));
}

}  // namespace softgpu
