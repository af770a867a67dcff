// Fog as OpenGL's fixed-function pipeline defines it (OpenGL 1.5/2.1 spec, section 3.10
// "Fog"): a blend factor f in [0, 1] of the eye-space distance c of the fragment, and the
// color f * C + (1 - f) * fogColor. Generic over the lane type F for fragment shaders.
//
//   Linear  f = (end - c) / (end - start)
//   Exp     f = e^(-density c)
//   Exp2    f = e^(-(density c)^2)
//
// c is the radial eye distance |p_eye| by default (GL allows approximating it by |z_eye|,
// which FogDistance::Planar selects, as most GL implementations did).
#pragma once

#include <bit>
#include <cstdint>

#include "softgpu/detail/lane_gather.hpp"
#include "softgpu/math.hpp"

namespace softgpu {

enum class FogMode : std::uint8_t { None, Linear, Exp, Exp2 };

/// How the fog distance c is measured from the eye-space (view-space) position.
enum class FogDistance : std::uint8_t {
  Radial,  ///< c = |p_eye|: the distance to the eye (fog does not change as the camera turns)
  Planar,  ///< c = |z_eye|: the depth along the view direction
};

struct FogSettings {
  FogMode mode = FogMode::None;
  vec3 color{0.5f};      ///< linear RGB
  float start = 0.0f;    ///< Linear: no fog up to here
  float end = 1.0f;      ///< Linear: full fog from here (end != start)
  float density = 1.0f;  ///< Exp, Exp2: >= 0
  FogDistance distance = FogDistance::Radial;

  /// Throws ApiError for an unknown mode or distance, non-finite values, a negative density
  /// or (Linear) end == start.
  void validate() const;
};

namespace detail {
/// e^x for x <= 0 (as fog needs), the same arithmetic for one float and for lanes: 2^(x log2 e)
/// split into 2^n (exponent bits) times 2^g, g in [-0.5, 0.5], by its Taylor series to degree
/// 7 (relative error below 1e-7). Below -87 the result is 0.
template <class F> F expNonPositive(const F& x) {
  const F t = max(x, F(-87.0f)) * F(1.44269504f);  // log2(e)
  const F n = floor(t + F(0.5f));
  const F g = (t - n) * F(0.693147181f);  // back to a natural exponent, |g| <= ln2 / 2
  F p = F(1.0f / 5040.0f);
  p = p * g + F(1.0f / 720.0f);
  p = p * g + F(1.0f / 120.0f);
  p = p * g + F(1.0f / 24.0f);
  p = p * g + F(1.0f / 6.0f);
  p = p * g + F(0.5f);
  p = p * g + F(1.0f);
  p = p * g + F(1.0f);
  const F scale = std::bit_cast<F>((toInt(n) + IntT<F>(127)) << 23);
  return select(x > F(-87.0f), p * scale, F(0.0f));
}
}  // namespace detail

/// The fog distance c of an eye-space position.
template <class F> F fogDistance(const FogSettings& fog, const vec3T<F>& eyePosition) {
  if (fog.distance == FogDistance::Planar) return abs(eyePosition.z);
  return length(eyePosition);
}

/// The fog factor f in [0, 1] at fog distance c (1: no fog, 0: only the fog color).
template <class F> F fogFactor(const FogSettings& fog, const F& c) {
  switch (fog.mode) {
    case FogMode::None: return F(1.0f);
    case FogMode::Linear: return saturate((F(fog.end) - c) * F(1.0f / (fog.end - fog.start)));
    case FogMode::Exp: return saturate(detail::expNonPositive(-F(fog.density) * c));
    case FogMode::Exp2: {
      const F dc = F(fog.density) * c;
      return saturate(detail::expNonPositive(-(dc * dc)));
    }
  }
  return F(1.0f);
}

/// f * color + (1 - f) * fog.color for the fragment at eyePosition.
template <class F> vec3T<F> applyFog(const FogSettings& fog, const vec3T<F>& color, const vec3T<F>& eyePosition) {
  if (fog.mode == FogMode::None) return color;
  const F f = fogFactor(fog, fogDistance(fog, eyePosition));
  const vec3T<F> fogColor(F(fog.color.x), F(fog.color.y), F(fog.color.z));
  return fogColor + (color - fogColor) * f;
}

}  // namespace softgpu
