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
  /// 32 bits per texel: depth in bits 0..23 (UNORM), stencil in bits 24..31.
  D24_UNORM_S8_UINT,
  /// 8 bytes per texel: bytes 0..3 the float depth, byte 4 the stencil, bytes 5..7 zero.
  D32_FLOAT_S8_UINT,
};

/// Bytes per texel.
std::size_t bytesPerTexel(Format f);
/// Depth formats, with or without stencil: the formats a depth/stencil attachment may have.
bool isDepthFormat(Format f);
/// D24_UNORM_S8_UINT and D32_FLOAT_S8_UINT: depth formats with an 8-bit stencil aspect.
bool hasStencil(Format f);
std::string_view formatName(Format f);

/// Encodes linear RGBA into the texel at dst (UNORM clamps and rounds to nearest; sRGB
/// applies the sRGB transfer function to RGB; R32F keeps the red channel).
void encodeColor(Format f, const vec4& linear, std::byte* dst);
/// Decodes the texel at src into linear RGBA (missing channels read as 0, alpha as 1).
vec4 decodeColor(Format f, const std::byte* src);
/// Depth formats: encode a [0, 1] depth value and decode it. UNORM depth (D16, D24) clamps
/// to [0, 1] and rounds d * (2^n - 1) to nearest, ties to even (computed exactly, in double);
/// float depth is stored as is. Only the depth bits of the texel are written, so a combined
/// depth/stencil texel keeps its stencil.
void encodeDepth(Format f, float depth, std::byte* dst);
float decodeDepth(Format f, const std::byte* src);
/// Stencil of a format with a stencil aspect; writes only the stencil bits. Formats without
/// stencil: encodeStencil does nothing and decodeStencil reads 0.
void encodeStencil(Format f, std::uint8_t stencil, std::byte* dst);
std::uint8_t decodeStencil(Format f, const std::byte* src);

float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace softgpu
