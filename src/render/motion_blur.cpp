// Motion blur by composite Simpson's rule over the shutter interval
// (include/softgpu/render/motion_blur.hpp).
#include "softgpu/render/motion_blur.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

void validateMotionBlur(const MotionBlurSettings& s) {
  if (s.samples < 3 || s.samples % 2 == 0 || s.samples > MotionBlurSettings::kMaxSamples)
    throw ApiError("motion blur: SAMPLES must be an odd number from 3 to " +
                   std::to_string(MotionBlurSettings::kMaxSamples) + " (composite Simpson's rule), got " +
                   std::to_string(s.samples));
  if (!(std::isfinite(s.shutter) && s.shutter >= 0.0))
    throw ApiError("motion blur: the shutter interval S must be a finite number >= 0, got " + std::to_string(s.shutter));
}

std::vector<double> simpsonWeights(int samples) {
  validateMotionBlur({samples, 0.0});
  // h/3 (1, 4, 2, ..., 4, 1) with h = 1 / (n - 1): the ends 1, odd points 4, even interior 2.
  const double third = 1.0 / (3.0 * (samples - 1));
  std::vector<double> w(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) w[i] = (i == 0 || i == samples - 1 ? 1.0 : (i % 2 ? 4.0 : 2.0)) * third;
  return w;
}

MotionBlur::MotionBlur(int width, int height, const MotionBlurSettings& settings)
    : settings_(settings), weights_((validateMotionBlur(settings), simpsonWeights(settings.samples))),
      result_(Format::RGBA32_FLOAT, width, height) {}

double MotionBlur::sampleTime(double t0, int i) const {
  return t0 + settings_.shutter * static_cast<double>(i) / static_cast<double>(settings_.samples - 1);
}

void MotionBlur::accumulate(const Image& frame, float weight) {
  if (frame.width() != result_.width() || frame.height() != result_.height() || frame.samples() != 1 ||
      isDepthFormat(frame.format()))
    throw ApiError("motion blur: the frame function returned a " + std::to_string(frame.width()) + "x" +
                   std::to_string(frame.height()) + " " + std::string(formatName(frame.format())) + " image with " +
                   std::to_string(frame.samples()) + " sample(s); expected a " + std::to_string(result_.width()) +
                   "x" + std::to_string(result_.height()) + " single-sample color image");
  const int w = result_.width(), h = result_.height();
  for (int y = 0; y < h; ++y) {
    float* out = reinterpret_cast<float*>(result_.texel(0, y));
    if (frame.format() == Format::RGBA32_FLOAT) {
      const std::byte* in = frame.texel(0, y);
      for (int k = 0; k < 4 * w; ++k) {
        float v;
        std::memcpy(&v, in + 4 * k, 4);
        out[k] += weight * v;
      }
      continue;
    }
    for (int x = 0; x < w; ++x) {
      const vec4 c = decodeColor(frame.format(), frame.texel(x, y));
      for (int k = 0; k < 4; ++k) out[4 * x + k] += weight * c[k];
    }
  }
}

const Image& MotionBlur::render(double t0, const FrameFunction& renderFrame) {
  result_.clear(vec4{0.0f});
  if (settings_.shutter == 0.0) {  // one instant: every sub-frame would be the same image
    accumulate(renderFrame(t0), 1.0f);
    return result_;
  }
  for (int i = 0; i < settings_.samples; ++i) accumulate(renderFrame(sampleTime(t0, i)), static_cast<float>(weights_[i]));
  return result_;
}

}  // namespace softgpu
