// Pixel formats of images and render targets, and the conversion of one texel to and from
// linear float RGBA (sRGB formats encode and decode here, as GPUs do on write and read).
//
// Conversions (Vulkan "Fixed-Point Data Conversions" and "Floating Point Numbers"):
// - UNORM: clamp to [0, 1] (NaN -> 0), scale by 2^n - 1, round to nearest (ties to even);
//   decode c / (2^n - 1).
// - SRGB: R, G, B go through the sRGB transfer function (Khronos Data Format spec 13.3)
//   before 8-bit UNORM encoding, rounded to the nearest code in sRGB space (exactly: a
//   code's range begins at the linear value of code - 0.5, computed in double); alpha is
//   plain UNORM. Decoding is a table of the exact (double, then rounded) linear values.
// - 16-bit float: IEEE binary16, rounded to nearest even, overflow to infinity, NaN kept a
//   (quiet) NaN, subnormals kept.
// - UINT: a shader writes integers as float values (out.color = {F(7.0f), ...}): the value
//   is rounded to the nearest integer (ties to even) and clamped to [0, 2^n - 1], NaN -> 0.
//   So every integer a float holds exactly (all up to 2^24) is stored exactly. Decoding
//   gives the integer as a float; Image::readUint gives it exactly.
// - Missing channels read as 0, a missing alpha as 1.
#pragma once

#include <array>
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
  // More color formats (channels in memory order, R first).
  R8_UNORM,
  R8_SRGB,
  R8_UINT,
  RG8_UNORM,
  RG8_SRGB,
  RG8_UINT,
  RGBA8_UINT,
  RGB10A2_UNORM,  ///< one 32-bit word: R bits 0..9, G 10..19, B 20..29, A 30..31 (Vulkan A2B10G10R10_UNORM_PACK32)
  R16_FLOAT,
  RG16_FLOAT,
  RGBA16_FLOAT,
  RG32_FLOAT,
  R32_UINT,
};

/// How a color format stores its channels, which decides how blending and logic ops treat
/// it (Vulkan: blending for UNORM, sRGB and float; logic ops for UNORM and UINT).
enum class FormatClass : std::uint8_t { Unorm, Srgb, Float, Uint, Depth };

/// Bytes per texel.
std::size_t bytesPerTexel(Format f);
bool isDepthFormat(Format f);
FormatClass formatClass(Format f);
/// Number of color channels stored (1 to 4; depth formats 1).
int channelCount(Format f);
/// Bits of channel `channel` (0 = R .. 3 = A); 0 for a channel the format lacks.
int channelBits(Format f, int channel);
std::string_view formatName(Format f);
/// Whether f is one of the enumerators (bad values from casts are not).
bool isValidFormat(Format f);

/// Encodes linear RGBA into the texel at dst (see the conversions above).
void encodeColor(Format f, const vec4& linear, std::byte* dst);
/// Decodes the texel at src into linear RGBA (missing channels read as 0, alpha as 1).
vec4 decodeColor(Format f, const std::byte* src);
/// Integer formats: the stored integers of the texel (missing channels 0, alpha 1).
std::array<std::uint32_t, 4> decodeUint(Format f, const std::byte* src);
/// Depth formats: encode a [0, 1] depth value (D16 rounds to nearest 1/65535) and decode it.
void encodeDepth(Format f, float depth, std::byte* dst);
float decodeDepth(Format f, const std::byte* src);

float srgbToLinear(float c);
float linearToSrgb(float c);

/// IEEE binary16 conversions: round to nearest even; infinities and NaN are kept.
std::uint16_t floatToHalf(float value);
float halfToFloat(std::uint16_t bits);

namespace detail {
/// The linear value of each 8-bit sRGB code.
extern const std::array<float, 256> kSrgbDecode;
/// kSrgbEncodeThreshold[k] (1 <= k <= 255) is the smallest linear value that encodes to
/// code k or more; entry 0 is 0 and entry 256 is +infinity. The encoded code of v is the
/// number of entries 1..255 with v >= them.
extern const std::array<float, 257> kSrgbEncodeThreshold;
/// The lane path's shortcut: linear values in [2^-13, 1) fall into buckets by their float
/// bits >> kSrgbBucketShift (the exponent and 6 mantissa bits); kSrgbBucketCode[bucket -
/// kSrgbFirstBucket] is the code of the bucket's lowest value, and no bucket holds more than
/// kSrgbMaxThresholdsPerBucket thresholds, so that many comparisons finish the encoding.
inline constexpr int kSrgbBucketShift = 17;
inline constexpr std::uint32_t kSrgbFirstBucket = 0x39000000u >> kSrgbBucketShift;  // 2^-13
inline constexpr int kSrgbBucketCount = static_cast<int>((0x3f800000u >> kSrgbBucketShift) - kSrgbFirstBucket);
inline constexpr int kSrgbMaxThresholdsPerBucket = 2;
extern const std::array<std::uint8_t, kSrgbBucketCount> kSrgbBucketCode;
/// The 8-bit sRGB code of a linear value (the rule above; NaN and v <= 0 give 0).
std::uint8_t linearToSrgb8(float v);
}  // namespace detail

}  // namespace softgpu
