// Multisampling state and vocabulary (Vulkan 28.4 "Multisampling", 28.5 "Sample Shading",
// 29.3 "Sample Mask", 29.4 "Multisample Coverage", 20.4 "Resolving Multisample Images"):
// how many samples a pixel has, where they lie, and how samples become one value again.
#pragma once

#include <cstdint>

#include "softgpu/math/vec.hpp"

namespace softgpu {

/// Largest sample count of an image or pipeline.
inline constexpr int kMaxSamples = 16;

/// Whether n is a supported sample count: 1, 2, 4, 8 or 16.
constexpr bool isValidSampleCount(int n) { return n == 1 || n == 2 || n == 4 || n == 8 || n == 16; }

/// The Vulkan standard sample location of sample `index` of a pixel with `samples` samples,
/// in [0, 1)^2 from the pixel's top-left corner (Vulkan 28.4, "Standard sample locations";
/// all positions are multiples of 1/16). Throws ApiError for a bad count or index.
vec2 standardSamplePosition(int samples, int index);

/// Multisample state of a pipeline (VkPipelineMultisampleStateCreateInfo).
struct MultisampleState {
  /// Samples per pixel; must equal the sample count of the render target's attachments.
  int rasterizationSamples = 1;
  /// Sample shading: the fragment shader runs ceil(minSampleShading * samples) times per
  /// pixel at least. softgpu runs it once per pixel when that is 1 and once per covered
  /// sample otherwise (Vulkan allows shading more often than the minimum).
  bool sampleShadingEnable = false;
  float minSampleShading = 1.0f;
  /// Bit s enables sample s (ANDed into the coverage of every fragment).
  std::uint32_t sampleMask = 0xFFFFFFFFu;
  /// Alpha of color output 0 becomes a coverage mask: the first floor(alpha * samples + 0.5)
  /// samples (clamped alpha; samples in index order) stay covered. No dither, so the
  /// pattern is the same in every pixel.
  bool alphaToCoverageEnable = false;
};

/// How CommandBuffer::resolveImage turns a pixel's samples into one value (VkResolveModeFlagBits).
/// Color images take Average (sRGB formats are averaged in linear space) or SampleZero;
/// depth images take any of the four.
enum class ResolveMode : std::uint8_t { SampleZero, Average, Min, Max };

}  // namespace softgpu
