// Depth bias of triangles (Vulkan "Depth Bias"), computed once per triangle in setup and
// added to its depth plane, so every fragment of the triangle is offset by the same o.
#pragma once

#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

/// The minimum resolvable difference r of the draw's depth attachment for a primitive whose
/// window depths reach `maxAbsDepth`: 2^-16 (D16) and 2^-24 (D24) are constant; float
/// formats (and no attachment) use 2^(e - 23), e the exponent of maxAbsDepth.
double minimumResolvableDifference(const DrawContext& draw, double maxAbsDepth);

/// o = m * slopeFactor + r * constantFactor with m = sqrt(dzdx^2 + dzdy^2) (the exact form
/// the spec gives; its max(|dzdx|, |dzdy|) is only an allowed approximation), clamped by
/// bias.clamp as the spec's dbclamp does.
double depthBiasOffset(const DepthBiasState& bias, double dzdx, double dzdy, double r);

}  // namespace softgpu::detail
