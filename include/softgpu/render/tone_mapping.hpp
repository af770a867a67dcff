// Tone mapping and display encoding, for the end of a fragment shader or a full-screen pass:
// scene-linear radiance times an exposure, compressed into [0, 1] by a tone curve, then
// (optionally) encoded with the sRGB transfer function. Templates over the lane type F, with
// no branches on lane values.
//
// Which encoding to use: render into an RGBA8_SRGB target and leave `encodeSrgb` off; the
// pipeline encodes linear values on write (and blends in linear, as the Vulkan spec's sRGB
// formats do). Turn encodeSrgb on only for a UNORM target that must hold display values.
// For HDR output (an RGBA32F target written to EXR) use ToneMapOperator::None with
// encodeSrgb off and clampToUnit off: the radiance times the exposure, unchanged.
#pragma once

#include <cstdint>

#include "softgpu/math.hpp"

namespace softgpu::render {

enum class ToneMapOperator : std::uint8_t {
  None,               ///< exposure only (clamped to [0, 1] when clampToUnit)
  AcesNarkowicz,      ///< Narkowicz 2015's fit of the ACES curve, per channel
  AcesHill,           ///< Stephen Hill's fit of the ACES RRT + ODT (sRGB), with its color matrices
  KhronosPbrNeutral,  ///< Khronos PBR Neutral (KhronosGroup/ToneMapping, PBR_Neutral)
};

/// Narkowicz 2015, "ACES Filmic Tone Mapping Curve": x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14),
/// clamped to [0, 1]. (His post scales the input by 0.6 to match the ACES reference; here that
/// is left to the exposure.)
template <class F> F acesNarkowicz(const F& x) {
  return saturate((x * (F(2.51f) * x + F(0.03f))) / (x * (F(2.43f) * x + F(0.59f)) + F(0.14f)));
}
template <class F> vec3T<F> acesNarkowicz(const vec3T<F>& c) {
  return {acesNarkowicz(c.x), acesNarkowicz(c.y), acesNarkowicz(c.z)};
}

/// Hill's ACES fit (the "ACESFitted" of his BakingLab): sRGB -> ACES AP1-ish input matrix,
/// the rational fit of RRT + ODT, (v (v + 0.0245786) - 0.000090537) / (v (0.983729 v +
/// 0.4329510) + 0.238081), the output matrix back to linear sRGB, clamped to [0, 1].
template <class F> vec3T<F> acesHill(const vec3T<F>& c) {
  const mat3T<F> input = mat3FromRows(F(0.59719f), F(0.35458f), F(0.04823f),  //
                                      F(0.07600f), F(0.90834f), F(0.01566f),  //
                                      F(0.02840f), F(0.13383f), F(0.83777f));
  const mat3T<F> output = mat3FromRows(F(1.60475f), F(-0.53108f), F(-0.07367f),  //
                                       F(-0.10208f), F(1.10813f), F(-0.00605f),  //
                                       F(-0.00327f), F(-0.07276f), F(1.07602f));
  const vec3T<F> v = input * c;
  const auto fit = [](const F& x) {
    const F a = x * (x + F(0.0245786f)) - F(0.000090537f);
    const F b = x * (F(0.983729f) * x + F(0.4329510f)) + F(0.238081f);
    return a / b;
  };
  return saturate(output * vec3T<F>(fit(v.x), fit(v.y), fit(v.z)));
}

/// Khronos PBR Neutral, as the Khronos reference gives it: subtract a small offset (x - 6.25 x^2
/// for the darkest channel x < 0.08, else 0.04); below a peak of 0.76 the color passes as is;
/// above, the peak is compressed to 1 - d^2 / (peak + d - 0.76) (d = 0.24) and the color
/// desaturated towards it by 1 - 1 / (0.15 (peak - newPeak) + 1). Input non-negative linear Rec. 709.
template <class F> vec3T<F> khronosPbrNeutral(const vec3T<F>& color) {
  constexpr float kStartCompression = 0.8f - 0.04f;
  constexpr float kDesaturation = 0.15f;
  const F x = min(color.x, min(color.y, color.z));
  const F offset = select(x < F(0.08f), x - F(6.25f) * x * x, F(0.04f));
  const vec3T<F> c = color - vec3T<F>(offset);
  const F peak = max(c.x, max(c.y, c.z));
  constexpr float d = 1.0f - kStartCompression;
  const F compressedPeak = max(peak, F(kStartCompression));  // the branch below uses only these
  const F newPeak = F(1.0f) - F(d * d) / (compressedPeak + F(d - kStartCompression));
  const vec3T<F> scaled = c * (newPeak / compressedPeak);
  const F g = F(1.0f) - F(1.0f) / (F(kDesaturation) * (compressedPeak - newPeak) + F(1.0f));
  const vec3T<F> compressed = mix(scaled, vec3T<F>(newPeak), g);
  return select(peak < F(kStartCompression), c, compressed);
}

/// The sRGB transfer function (IEC 61966-2-1): 12.92 c for c <= 0.0031308, else
/// 1.055 c^(1/2.4) - 0.055; input clamped to [0, 1].
template <class F> F linearToSrgb(const F& linear) {
  const F c = saturate(linear);
  const F high = F(1.055f) * pow(max(c, F(0.0031308f)), F(1.0f / 2.4f)) - F(0.055f);
  return select(c <= F(0.0031308f), c * F(12.92f), high);
}
template <class F> vec3T<F> linearToSrgb(const vec3T<F>& c) { return {linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z)}; }

/// What a renderer applies to its linear radiance before writing it.
struct ToneMapping {
  ToneMapOperator op = ToneMapOperator::KhronosPbrNeutral;
  /// Linear multiplier applied first (2^EV for an exposure value EV).
  float exposure = 1.0f;
  /// Encode with the sRGB transfer function (for UNORM targets; sRGB targets encode themselves).
  bool encodeSrgb = false;
  /// Clamp to [0, 1] after ToneMapOperator::None (the other operators land in [0, 1] already).
  bool clampToUnit = true;

  /// The tone-mapped color (exposure, operator, optional encoding). Negative input is treated as 0.
  template <class F> vec3T<F> apply(const vec3T<F>& radiance) const {
    const vec3T<F> c = max(radiance * F(exposure), vec3T<F>(F(0.0f)));
    vec3T<F> mapped = c;
    switch (op) {  // a uniform, not a lane value
      case ToneMapOperator::None: mapped = clampToUnit ? saturate(c) : c; break;
      case ToneMapOperator::AcesNarkowicz: mapped = acesNarkowicz(c); break;
      case ToneMapOperator::AcesHill: mapped = acesHill(c); break;
      case ToneMapOperator::KhronosPbrNeutral: mapped = khronosPbrNeutral(c); break;
    }
    return encodeSrgb ? linearToSrgb(mapped) : mapped;
  }
};

}  // namespace softgpu::render
