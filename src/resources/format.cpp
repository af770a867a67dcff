// Texel encoding and decoding for every Format (see include/softgpu/format.hpp for the rules).
#include "softgpu/format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "softgpu/error.hpp"

namespace softgpu {

namespace {

struct FormatInfo {
  std::string_view name;
  std::uint8_t bytes;
  std::uint8_t channels;
  std::array<std::uint8_t, 4> bits;
  FormatClass kind;
};

FormatInfo infoOf(Format f) {
  using C = FormatClass;
  switch (f) {
    case Format::RGBA8_UNORM: return {"RGBA8_UNORM", 4, 4, {8, 8, 8, 8}, C::Unorm};
    case Format::RGBA8_SRGB: return {"RGBA8_SRGB", 4, 4, {8, 8, 8, 8}, C::Srgb};
    case Format::R32_FLOAT: return {"R32_FLOAT", 4, 1, {32, 0, 0, 0}, C::Float};
    case Format::RGBA32_FLOAT: return {"RGBA32_FLOAT", 16, 4, {32, 32, 32, 32}, C::Float};
    case Format::D32_FLOAT: return {"D32_FLOAT", 4, 1, {32, 0, 0, 0}, C::Depth};
    case Format::D16_UNORM: return {"D16_UNORM", 2, 1, {16, 0, 0, 0}, C::Depth};
    case Format::R8_UNORM: return {"R8_UNORM", 1, 1, {8, 0, 0, 0}, C::Unorm};
    case Format::R8_SRGB: return {"R8_SRGB", 1, 1, {8, 0, 0, 0}, C::Srgb};
    case Format::R8_UINT: return {"R8_UINT", 1, 1, {8, 0, 0, 0}, C::Uint};
    case Format::RG8_UNORM: return {"RG8_UNORM", 2, 2, {8, 8, 0, 0}, C::Unorm};
    case Format::RG8_SRGB: return {"RG8_SRGB", 2, 2, {8, 8, 0, 0}, C::Srgb};
    case Format::RG8_UINT: return {"RG8_UINT", 2, 2, {8, 8, 0, 0}, C::Uint};
    case Format::RGBA8_UINT: return {"RGBA8_UINT", 4, 4, {8, 8, 8, 8}, C::Uint};
    case Format::RGB10A2_UNORM: return {"RGB10A2_UNORM", 4, 4, {10, 10, 10, 2}, C::Unorm};
    case Format::R16_FLOAT: return {"R16_FLOAT", 2, 1, {16, 0, 0, 0}, C::Float};
    case Format::RG16_FLOAT: return {"RG16_FLOAT", 4, 2, {16, 16, 0, 0}, C::Float};
    case Format::RGBA16_FLOAT: return {"RGBA16_FLOAT", 8, 4, {16, 16, 16, 16}, C::Float};
    case Format::RG32_FLOAT: return {"RG32_FLOAT", 8, 2, {32, 32, 0, 0}, C::Float};
    case Format::R32_UINT: return {"R32_UINT", 4, 1, {32, 0, 0, 0}, C::Uint};
  }
  return {"unknown", 0, 0, {0, 0, 0, 0}, C::Unorm};
}

FormatInfo checkedInfo(Format f, const char* what) {
  const FormatInfo info = infoOf(f);
  if (info.bytes == 0)
    throw ApiError(std::string(what) + ": unknown format " + std::to_string(static_cast<int>(f)));
  return info;
}

// UNORM conversion (Vulkan "Conversion from Floating-Point to Normalized Fixed-Point"):
// clamp to [0, 1], scale, round to nearest. NaN becomes 0.
std::uint32_t toUnorm(float v, int bits) {
  const std::uint32_t maxCode = (1u << bits) - 1u;
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return maxCode;
  return static_cast<std::uint32_t>(std::lrint(v * static_cast<float>(maxCode)));
}
float fromUnorm(std::uint32_t code, int bits) {
  return static_cast<float>(code) / static_cast<float>((1u << bits) - 1u);
}

// UINT: the float's value rounded to nearest even and clamped to the channel's range.
std::uint32_t toUint(float v, int bits) {
  const double maxValue = bits == 32 ? 4294967295.0 : static_cast<double>((1u << bits) - 1u);
  if (!(v > 0.0f)) return 0;
  const double r = std::nearbyint(static_cast<double>(v));
  return static_cast<std::uint32_t>(std::min(r, maxValue));
}

double srgbToLinearExact(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

template <class T> void storeChannels(std::byte* dst, const T* values, int count) {
  std::memcpy(dst, values, sizeof(T) * static_cast<std::size_t>(count));
}

}  // namespace

namespace detail {
const std::array<float, 256> kSrgbDecode = [] {
  std::array<float, 256> t{};
  for (int i = 0; i < 256; ++i) t[i] = static_cast<float>(srgbToLinearExact(i / 255.0));
  return t;
}();
const std::array<float, 257> kSrgbEncodeThreshold = [] {
  std::array<float, 257> t{};
  t[256] = std::numeric_limits<float>::infinity();
  // Code k covers sRGB values from (k - 0.5) / 255: its range begins at that value's linear
  // value, rounded up so that "v >= threshold" is exactly "v's sRGB value >= (k - 0.5) / 255"
  // up to the precision of double.
  for (int k = 1; k < 256; ++k) {
    const double linear = srgbToLinearExact((k - 0.5) / 255.0);
    float f = static_cast<float>(linear);
    if (static_cast<double>(f) < linear) f = std::nextafter(f, 2.0f);
    t[k] = f;
  }
  return t;
}();

const std::array<std::uint8_t, kSrgbBucketCount> kSrgbBucketCode = [] {
  std::array<std::uint8_t, kSrgbBucketCount> codes{};
  for (int b = 0; b < kSrgbBucketCount; ++b) {
    const auto lowBits = static_cast<std::uint32_t>(kSrgbFirstBucket + b) << kSrgbBucketShift;
    const float low = std::bit_cast<float>(lowBits);
    const float high = std::bit_cast<float>(lowBits + (1u << kSrgbBucketShift) - 1u);
    codes[b] = linearToSrgb8(low);
    // The lane path compares against this many thresholds after the bucket's code.
    if (linearToSrgb8(high) - codes[b] > kSrgbMaxThresholdsPerBucket) std::abort();
  }
  return codes;
}();

std::uint8_t linearToSrgb8(float v) {
  int code = 0;
  for (int step = 128; step > 0; step /= 2)
    if (v >= kSrgbEncodeThreshold[code + step]) code += step;
  return static_cast<std::uint8_t>(code);
}
}  // namespace detail

std::size_t bytesPerTexel(Format f) { return checkedInfo(f, "bytesPerTexel").bytes; }
bool isDepthFormat(Format f) { return f == Format::D32_FLOAT || f == Format::D16_UNORM; }
FormatClass formatClass(Format f) { return checkedInfo(f, "formatClass").kind; }
int channelCount(Format f) { return checkedInfo(f, "channelCount").channels; }
int channelBits(Format f, int channel) {
  return channel >= 0 && channel < 4 ? checkedInfo(f, "channelBits").bits[channel] : 0;
}
std::string_view formatName(Format f) { return infoOf(f).name; }
bool isValidFormat(Format f) { return infoOf(f).bytes != 0; }

// The sRGB transfer functions of the Khronos Data Format Specification, section 13.3.
float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linearToSrgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

std::uint16_t floatToHalf(float value) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = (bits >> 16) & 0x8000u;
  const int exponent = static_cast<int>((bits >> 23) & 0xffu);
  const std::uint32_t mantissa = bits & 0x7fffffu;
  if (exponent == 255)  // infinity, or NaN kept quiet with its high payload bits
    return static_cast<std::uint16_t>(sign | 0x7c00u | (mantissa != 0 ? 0x200u | (mantissa >> 13) : 0u));
  const int e = exponent - 127 + 15;  // the binary16 biased exponent
  if (e >= 31) return static_cast<std::uint16_t>(sign | 0x7c00u);
  // Rounds `m >> shift` to nearest, ties to even.
  const auto roundShift = [](std::uint32_t m, int shift) {
    const std::uint32_t kept = m >> shift, rest = m & ((1u << shift) - 1u), half = 1u << (shift - 1);
    return kept + ((rest > half || (rest == half && (kept & 1u))) ? 1u : 0u);
  };
  if (e <= 0) {
    if (e < -10) return static_cast<std::uint16_t>(sign);  // below half the smallest subnormal
    // Subnormal: the value in units of 2^-24; a carry into 0x400 is the smallest normal.
    return static_cast<std::uint16_t>(sign | roundShift(mantissa | 0x800000u, 14 - e));
  }
  // A carry out of the mantissa bumps the exponent, and 0x7c00 (infinity) on overflow.
  return static_cast<std::uint16_t>(sign | roundShift((static_cast<std::uint32_t>(e) << 23) | mantissa, 13));
}

float halfToFloat(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const std::uint32_t exponent = (h >> 10) & 31u, mantissa = h & 0x3ffu;
  if (exponent == 0) {
    const float magnitude = std::ldexp(static_cast<float>(mantissa), -24);
    return sign ? -magnitude : magnitude;
  }
  if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mantissa << 13));
  return std::bit_cast<float>(sign | ((exponent - 15 + 127) << 23) | (mantissa << 13));
}

void encodeColor(Format f, const vec4& c, std::byte* dst) {
  const FormatInfo info = checkedInfo(f, "encodeColor");
  const int n = info.channels;
  switch (f) {
    case Format::D32_FLOAT:
    case Format::D16_UNORM: encodeDepth(f, c.x, dst); return;
    case Format::RGB10A2_UNORM: {
      const std::uint32_t word = toUnorm(c.x, 10) | (toUnorm(c.y, 10) << 10) | (toUnorm(c.z, 10) << 20) |
                                 (toUnorm(c.w, 2) << 30);
      std::memcpy(dst, &word, 4);
      return;
    }
    default: break;
  }
  switch (info.kind) {
    case FormatClass::Unorm:
    case FormatClass::Srgb: {  // 8-bit channels
      std::uint8_t t[4];
      for (int ch = 0; ch < n; ++ch)
        t[ch] = info.kind == FormatClass::Srgb && ch < 3 ? detail::linearToSrgb8(c[ch])
                                                           : static_cast<std::uint8_t>(toUnorm(c[ch], 8));
      storeChannels(dst, t, n);
      return;
    }
    case FormatClass::Uint: {
      if (info.bits[0] == 32) {
        const std::uint32_t v = toUint(c.x, 32);
        std::memcpy(dst, &v, 4);
        return;
      }
      std::uint8_t t[4];
      for (int ch = 0; ch < n; ++ch) t[ch] = static_cast<std::uint8_t>(toUint(c[ch], 8));
      storeChannels(dst, t, n);
      return;
    }
    case FormatClass::Float: {
      if (info.bits[0] == 16) {
        std::uint16_t t[4];
        for (int ch = 0; ch < n; ++ch) t[ch] = floatToHalf(c[ch]);
        storeChannels(dst, t, n);
      } else {
        storeChannels(dst, &c.x, n);
      }
      return;
    }
    case FormatClass::Depth: return;
  }
}

vec4 decodeColor(Format f, const std::byte* src) {
  const FormatInfo info = checkedInfo(f, "decodeColor");
  const int n = info.channels;
  vec4 v{0.0f, 0.0f, 0.0f, 1.0f};
  switch (f) {
    case Format::D32_FLOAT:
    case Format::D16_UNORM: return {decodeDepth(f, src), 0.0f, 0.0f, 1.0f};
    case Format::RGB10A2_UNORM: {
      std::uint32_t w;
      std::memcpy(&w, src, 4);
      return {fromUnorm(w & 1023u, 10), fromUnorm((w >> 10) & 1023u, 10), fromUnorm((w >> 20) & 1023u, 10),
              fromUnorm(w >> 30, 2)};
    }
    default: break;
  }
  switch (info.kind) {
    case FormatClass::Unorm:
    case FormatClass::Srgb: {
      std::uint8_t t[4];
      std::memcpy(t, src, static_cast<std::size_t>(n));
      for (int ch = 0; ch < n; ++ch)
        v[ch] = info.kind == FormatClass::Srgb && ch < 3 ? detail::kSrgbDecode[t[ch]] : fromUnorm(t[ch], 8);
      return v;
    }
    case FormatClass::Uint: {
      const std::array<std::uint32_t, 4> u = decodeUint(f, src);
      return {static_cast<float>(u[0]), static_cast<float>(u[1]), static_cast<float>(u[2]), static_cast<float>(u[3])};
    }
    case FormatClass::Float: {
      if (info.bits[0] == 16) {
        std::uint16_t t[4];
        std::memcpy(t, src, 2 * static_cast<std::size_t>(n));
        for (int ch = 0; ch < n; ++ch) v[ch] = halfToFloat(t[ch]);
      } else {
        std::memcpy(&v.x, src, 4 * static_cast<std::size_t>(n));
      }
      return v;
    }
    case FormatClass::Depth: break;
  }
  return v;
}

std::array<std::uint32_t, 4> decodeUint(Format f, const std::byte* src) {
  const FormatInfo info = checkedInfo(f, "decodeUint");
  if (info.kind != FormatClass::Uint)
    throw ApiError("decodeUint: " + std::string(info.name) + " is not an integer format");
  std::array<std::uint32_t, 4> u{0, 0, 0, 1};
  if (info.bits[0] == 32) {
    std::memcpy(u.data(), src, 4);
    return u;
  }
  std::uint8_t t[4];
  std::memcpy(t, src, info.channels);
  for (int ch = 0; ch < info.channels; ++ch) u[ch] = t[ch];
  return u;
}

void encodeDepth(Format f, float depth, std::byte* dst) {
  if (f == Format::D16_UNORM) {
    const auto v = static_cast<std::uint16_t>(toUnorm(depth, 16));
    std::memcpy(dst, &v, 2);
  } else {
    std::memcpy(dst, &depth, 4);
  }
}

float decodeDepth(Format f, const std::byte* src) {
  if (f == Format::D16_UNORM) {
    std::uint16_t v;
    std::memcpy(&v, src, 2);
    return v / 65535.0f;
  }
  float d;
  std::memcpy(&d, src, 4);
  return d;
}

}  // namespace softgpu
