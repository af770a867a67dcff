// Motion blur by temporal supersampling (issue 6, `--motion-blur SAMPLES --shutter S`): the
// frame is rendered at SAMPLES times spread evenly over the shutter interval [t0, t0 + S]
// (camera and object transforms sampled at each time by the caller's render function) and
// the sub-frames are averaged with composite Simpson's rule weights, so the result
// approximates the time average (1/S) * integral of the image over the shutter, exactly for
// images that vary as cubic polynomials in time.
//
//   MotionBlur blur(width, height, {.samples = 9, .shutter = 0.5});
//   const Image& out = blur.render(t0, [&](double t) -> const Image& {
//     renderer.render(cameraAt(t), drawsAt(t), lights);   // any renderer
//     return renderer.color();                            // width x height, a color format
//   });
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "softgpu/image.hpp"

namespace softgpu {

struct MotionBlurSettings {
  /// Sub-frames: odd and at least 3 (composite Simpson's rule needs an even number of
  /// intervals), at most kMaxSamples.
  int samples = 5;
  /// Shutter interval length S in the caller's time unit: finite and >= 0. 0 renders the
  /// single time t0 (no blur).
  double shutter = 0.5;

  static constexpr int kMaxSamples = 4097;
};

/// Throws ApiError naming the bad value: samples even, below 3 or above kMaxSamples; shutter
/// negative, NaN or infinite.
void validateMotionBlur(const MotionBlurSettings& settings);

/// Composite Simpson's rule weights for `samples` equally spaced points on an interval,
/// normalized to sum to 1: h/3 * (1, 4, 2, 4, ..., 2, 4, 1) with h = 1 / (samples - 1).
/// Throws ApiError for a sample count validateMotionBlur refuses.
std::vector<double> simpsonWeights(int samples);

/// Accumulates the sub-frames of one blurred frame. Holds its buffers, so a frame in the
/// steady state allocates nothing.
class MotionBlur {
 public:
  /// Renders the frame at time t; returns a single-sample color image of the blur's size
  /// (RGBA32_FLOAT is read directly, other color formats are decoded texel by texel).
  using FrameFunction = std::function<const Image&(double time)>;

  /// Throws ApiError for bad settings (validateMotionBlur) or sizes (Image's limits).
  MotionBlur(int width, int height, const MotionBlurSettings& settings);

  /// The weighted sum of renderFrame(sampleTime(t0, i)) * weights()[i] over the sub-frames,
  /// as RGBA32_FLOAT (all four channels blurred). Throws ApiError when a returned image has
  /// the wrong size, samples or a non-color format.
  const Image& render(double t0, const FrameFunction& renderFrame);

  /// The time of sub-frame i: t0 + S * i / (samples - 1).
  double sampleTime(double t0, int i) const;
  std::span<const double> weights() const { return weights_; }
  const MotionBlurSettings& settings() const { return settings_; }
  /// The last result of render().
  const Image& result() const { return result_; }

 private:
  void accumulate(const Image& frame, float weight);

  MotionBlurSettings settings_;
  std::vector<double> weights_;
  Image result_;
};

}  // namespace softgpu
