// Texel encoding and decoding for every Format (see include/softgpu/format.hpp).
#include "softgpu/format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "softgpu/error.hpp"

namespace softgpu {

std::size_t bytesPerTexel(Format f) {
  switch (f) {
    case Format::RGBA8_UNORM:
    case Format::RGBA8_SRGB:
    case Format::R32_FLOAT:
    case Format::D32_FLOAT: return 4;
    case Format::RGBA32_FLOAT: return 16;
    case Format::D16_UNORM: return 2;
    case Format::D24_UNORM_S8_UINT: return 4;
    case Format::D32_FLOAT_S8_UINT: return 8;
  }
  throw ApiError("bytesPerTexel: unknown format");
}

bool isDepthFormat(Format f) {
  return f == Format::D32_FLOAT || f == Format::D16_UNORM || hasStencil(f);
}
bool hasStencil(Format f) { return f == Format::D24_UNORM_S8_UINT || f == Format::D32_FLOAT_S8_UINT; }

std::string_view formatName(Format f) {
  switch (f) {
    case Format::RGBA8_UNORM: return "RGBA8_UNORM";
    case Format::RGBA8_SRGB: return "RGBA8_SRGB";
    case Format::R32_FLOAT: return "R32_FLOAT";
    case Format::RGBA32_FLOAT: return "RGBA32_FLOAT";
    case Format::D32_FLOAT: return "D32_FLOAT";
    case Format::D16_UNORM: return "D16_UNORM";
    case Format::D24_UNORM_S8_UINT: return "D24_UNORM_S8_UINT";
    case Format::D32_FLOAT_S8_UINT: return "D32_FLOAT_S8_UINT";
  }
  return "unknown";
}

// The sRGB transfer functions of the Khronos Data Format Specification, section 13.3.
float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linearToSrgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {
// UNORM conversion (Vulkan 3.9.2): clamp to [0, 1], scale, round to nearest. NaN becomes 0.
std::uint8_t toUnorm8(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::lrint(v * 255.0f));
}
}  // namespace

void encodeColor(Format f, const vec4& c, std::byte* dst) {
  switch (f) {
    case Format::RGBA8_UNORM: {
      const std::uint8_t texel[4] = {toUnorm8(c.x), toUnorm8(c.y), toUnorm8(c.z), toUnorm8(c.w)};
      std::memcpy(dst, texel, 4);
      return;
    }
    case Format::RGBA8_SRGB: {
      const std::uint8_t texel[4] = {toUnorm8(linearToSrgb(std::clamp(c.x, 0.0f, 1.0f))),
                                     toUnorm8(linearToSrgb(std::clamp(c.y, 0.0f, 1.0f))),
                                     toUnorm8(linearToSrgb(std::clamp(c.z, 0.0f, 1.0f))), toUnorm8(c.w)};
      std::memcpy(dst, texel, 4);
      return;
    }
    case Format::R32_FLOAT: std::memcpy(dst, &c.x, 4); return;
    case Format::RGBA32_FLOAT: std::memcpy(dst, &c, 16); return;
    case Format::D32_FLOAT:
    case Format::D16_UNORM:
    case Format::D24_UNORM_S8_UINT:
    case Format::D32_FLOAT_S8_UINT: encodeDepth(f, c.x, dst); return;
  }
}

vec4 decodeColor(Format f, const std::byte* src) {
  switch (f) {
    case Format::RGBA8_UNORM:
    case Format::RGBA8_SRGB: {
      std::uint8_t t[4];
      std::memcpy(t, src, 4);
      vec4 v{t[0] / 255.0f, t[1] / 255.0f, t[2] / 255.0f, t[3] / 255.0f};
      if (f == Format::RGBA8_SRGB) v = {srgbToLinear(v.x), srgbToLinear(v.y), srgbToLinear(v.z), v.w};
      return v;
    }
    case Format::R32_FLOAT: {
      float r;
      std::memcpy(&r, src, 4);
      return {r, 0.0f, 0.0f, 1.0f};
    }
    case Format::RGBA32_FLOAT: {
      vec4 v;
      std::memcpy(&v, src, 16);
      return v;
    }
    case Format::D32_FLOAT:
    case Format::D16_UNORM:
    case Format::D24_UNORM_S8_UINT:
    case Format::D32_FLOAT_S8_UINT: return {decodeDepth(f, src), 0.0f, 0.0f, 1.0f};
  }
  return {};
}

// Depth and stencil texels (layouts in format.hpp). UNORM depth rounds the exact product
// d * (2^n - 1) (a float times a 24-bit integer is exact in double), as the backend's lanes do.
namespace {
std::uint32_t depthToUnorm(float depth, double maxValue) {
  if (!(depth > 0.0f)) return 0;
  if (depth >= 1.0f) return static_cast<std::uint32_t>(maxValue);
  return static_cast<std::uint32_t>(std::nearbyint(static_cast<double>(depth) * maxValue));
}
constexpr double kUnorm16Max = 65535.0, kUnorm24Max = 16777215.0;
constexpr std::uint32_t kDepth24Bits = 0x00ffffffu;
// Texels are little-endian words (the D24S8 stencil is byte 3).
static_assert(std::endian::native == std::endian::little);
}  // namespace

void encodeDepth(Format f, float depth, std::byte* dst) {
  switch (f) {
    case Format::D16_UNORM: {
      const auto v = static_cast<std::uint16_t>(depthToUnorm(depth, kUnorm16Max));
      std::memcpy(dst, &v, 2);
      return;
    }
    case Format::D24_UNORM_S8_UINT: {
      std::uint32_t texel;
      std::memcpy(&texel, dst, 4);
      texel = (texel & ~kDepth24Bits) | depthToUnorm(depth, kUnorm24Max);
      std::memcpy(dst, &texel, 4);
      return;
    }
    default: std::memcpy(dst, &depth, 4); return;  // D32_FLOAT, D32_FLOAT_S8_UINT
  }
}

float decodeDepth(Format f, const std::byte* src) {
  switch (f) {
    case Format::D16_UNORM: {
      std::uint16_t v;
      std::memcpy(&v, src, 2);
      return v / 65535.0f;
    }
    case Format::D24_UNORM_S8_UINT: {
      std::uint32_t texel;
      std::memcpy(&texel, src, 4);
      return static_cast<float>(texel & kDepth24Bits) / 16777215.0f;
    }
    default: {
      float d;
      std::memcpy(&d, src, 4);
      return d;
    }
  }
}

void encodeStencil(Format f, std::uint8_t stencil, std::byte* dst) {
  if (f == Format::D24_UNORM_S8_UINT) std::memcpy(dst + 3, &stencil, 1);  // bits 24..31, little endian
  if (f == Format::D32_FLOAT_S8_UINT) std::memcpy(dst + 4, &stencil, 1);
}

std::uint8_t decodeStencil(Format f, const std::byte* src) {
  std::uint8_t s = 0;
  if (f == Format::D24_UNORM_S8_UINT) std::memcpy(&s, src + 3, 1);
  if (f == Format::D32_FLOAT_S8_UINT) std::memcpy(&s, src + 4, 1);
  return s;
}

}  // namespace softgpu
