// Pixel formats of images and render targets, and the conversion of one texel to and from
// linear float RGBA (sRGB formats encode and decode here, as GPUs do on write and read).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "softgpu/math/vec.hpp"

namespace softgpu {

enum class Format : std::uint8_t {
  RGBA8_UNORM,
  RGBA8_SRGB,
  R32_FLOAT,
  RGBA32_FLOAT,
  D32_FLOAT,
  D16_UNORM,
};

/// Bytes per texel.
std::size_t bytesPerTexel(Format f);
bool isDepthFormat(Format f);
std::string_view formatName(Format f);

/// Encodes linear RGBA into the texel at dst (UNORM clamps and rounds to nearest; sRGB
/// applies the sRGB transfer function to RGB; R32F keeps the red channel).
void encodeColor(Format f, const vec4& linear, std::byte* dst);
/// Decodes the texel at src into linear RGBA (missing channels read as 0, alpha as 1).
vec4 decodeColor(Format f, const std::byte* src);
/// Depth formats: encode a [0, 1] depth value (D16 rounds to nearest 1/65535) and decode it.
void encodeDepth(Format f, float depth, std::byte* dst);
float decodeDepth(Format f, const std::byte* src);

float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace softgpu
