// The lighting model the built-in modes share with the llvmpipe reference (lpref): a white
// directional light and material, c = min(0.1 + 0.7 max(N.L, 0) + 0.3 [N.L > 0] max(N.H, 0)^32, 1).
#pragma once

#include "softgpu/math.hpp"

namespace softgpu::render {

inline constexpr float kAmbient = 0.1f;
inline constexpr float kDiffuse = 0.7f;
inline constexpr float kSpecular = 0.3f;

/// x^32 by five squarings: exact enough and far cheaper than pow on SIMD lanes.
template <class F> F pow32(F x) {
  for (int i = 0; i < 5; ++i) x = x * x;
  return x;
}

/// Blinn-Phong intensity for unit normal n, unit light direction l and unit view direction v.
template <class F> F blinnPhong(const vec3T<F>& n, const vec3T<F>& l, const vec3T<F>& v) {
  const F nDotL = dot(n, l);
  const vec3T<F> h = normalize(l + v);
  const F specular = select(nDotL > F(0.0f), pow32(max(dot(n, h), F(0.0f))), F(0.0f));
  return min(F(kAmbient) + F(kDiffuse) * max(nDotL, F(0.0f)) + F(kSpecular) * specular, F(1.0f));
}

}  // namespace softgpu::render
