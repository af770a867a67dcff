// Depth bias (see depth_bias.hpp).
#include "depth_bias.hpp"

#include <algorithm>
#include <cmath>

namespace softgpu::detail {

double minimumResolvableDifference(const DrawContext& draw, double maxAbsDepth) {
  if (draw.hasDepthAttachment) {
    if (draw.depthFormat == Format::D16_UNORM) return std::ldexp(1.0, -16);
    if (draw.depthFormat == Format::D24_UNORM_S8_UINT) return std::ldexp(1.0, -24);
  }
  // 23 mantissa bits; a primitive at depth 0 everywhere takes the smallest denormal's step.
  const float z = static_cast<float>(maxAbsDepth);
  if (!(z > 0.0f)) return std::ldexp(1.0, -149);
  return std::ldexp(1.0, std::ilogb(z) - 23);
}

double depthBiasOffset(const DepthBiasState& bias, double dzdx, double dzdy, double r) {
  const double m = std::sqrt(dzdx * dzdx + dzdy * dzdy);
  const double o = m * bias.slopeFactor + r * bias.constantFactor;
  if (bias.clamp > 0.0f) return std::min<double>(o, bias.clamp);
  if (bias.clamp < 0.0f) return std::max<double>(o, bias.clamp);
  return o;  // 0 or NaN: no clamp
}

}  // namespace softgpu::detail
