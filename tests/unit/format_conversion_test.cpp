// Texel conversions of every color format against the rules of Vulkan's "Fixed-Point Data
// Conversions" and IEEE binary16, computed here independently: UNORM round to nearest,
// sRGB to the nearest code in sRGB space, float16 round to nearest even with infinities,
// NaN and subnormals, UINT from float values; missing channels; clears and readback.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "softgpu/detail/color_output.hpp"
#include "softgpu/softgpu.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

const Format kColorFormats[] = {Format::RGBA8_UNORM, Format::RGBA8_SRGB,   Format::R32_FLOAT,     Format::RGBA32_FLOAT,
                                Format::R8_UNORM,    Format::R8_SRGB,      Format::R8_UINT,       Format::RG8_UNORM,
                                Format::RG8_SRGB,    Format::RG8_UINT,     Format::RGBA8_UINT,    Format::RGB10A2_UNORM,
                                Format::R16_FLOAT,   Format::RG16_FLOAT,   Format::RGBA16_FLOAT,  Format::RG32_FLOAT,
                                Format::R32_UINT};

double srgbEncode(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }
double srgbDecode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

TEST(FormatConversion, SizesChannelsAndNames) {
  EXPECT_EQ(bytesPerTexel(Format::R8_UNORM), 1u);
  EXPECT_EQ(bytesPerTexel(Format::RG8_UINT), 2u);
  EXPECT_EQ(bytesPerTexel(Format::RGB10A2_UNORM), 4u);
  EXPECT_EQ(bytesPerTexel(Format::R16_FLOAT), 2u);
  EXPECT_EQ(bytesPerTexel(Format::RG16_FLOAT), 4u);
  EXPECT_EQ(bytesPerTexel(Format::RGBA16_FLOAT), 8u);
  EXPECT_EQ(bytesPerTexel(Format::RG32_FLOAT), 8u);
  EXPECT_EQ(bytesPerTexel(Format::R32_UINT), 4u);
  for (Format f : kColorFormats) {
    EXPECT_NE(formatName(f), "unknown");
    int bits = 0;
    for (int ch = 0; ch < 4; ++ch) bits += channelBits(f, ch);
    EXPECT_EQ(static_cast<std::size_t>(bits), 8 * bytesPerTexel(f)) << formatName(f);
    EXPECT_FALSE(isDepthFormat(f));
  }
  EXPECT_THROW(bytesPerTexel(static_cast<Format>(250)), ApiError);
  EXPECT_THROW(Image(static_cast<Format>(250), 4, 4), ApiError);
}

TEST(FormatConversion, Unorm8RoundsToNearestAndClamps) {
  for (Format f : {Format::RGBA8_UNORM, Format::R8_UNORM, Format::RG8_UNORM}) {
    std::byte t[4]{};
    for (int k = 0; k < 256; ++k) {
      encodeColor(f, vec4{k / 255.0f}, t);
      ASSERT_EQ(std::to_integer<int>(t[0]), k);
      ASSERT_EQ(decodeColor(f, t).x, static_cast<float>(k / 255.0)) << k;
      if (k < 255) {
        encodeColor(f, vec4{static_cast<float>((k + 0.49) / 255.0)}, t);
        ASSERT_EQ(std::to_integer<int>(t[0]), k);
        encodeColor(f, vec4{static_cast<float>((k + 0.51) / 255.0)}, t);
        ASSERT_EQ(std::to_integer<int>(t[0]), k + 1);
      }
    }
    for (const auto& [v, code] : {std::pair{-1.0f, 0}, {2.0f, 255}, {std::nanf(""), 0},
                                  {std::numeric_limits<float>::infinity(), 255}}) {
      encodeColor(f, vec4{v}, t);
      EXPECT_EQ(std::to_integer<int>(t[0]), code) << v;
    }
  }
}

TEST(FormatConversion, Rgb10A2PacksRFromBitZero) {
  std::uint32_t w;
  encodeColor(Format::RGB10A2_UNORM, {1.0f, 0.0f, 0.0f, 0.0f}, reinterpret_cast<std::byte*>(&w));
  EXPECT_EQ(w, 1023u);
  encodeColor(Format::RGB10A2_UNORM, {0.0f, 1.0f, 0.0f, 0.0f}, reinterpret_cast<std::byte*>(&w));
  EXPECT_EQ(w, 1023u << 10);
  encodeColor(Format::RGB10A2_UNORM, {0.0f, 0.0f, 1.0f, 0.0f}, reinterpret_cast<std::byte*>(&w));
  EXPECT_EQ(w, 1023u << 20);
  encodeColor(Format::RGB10A2_UNORM, {0.0f, 0.0f, 0.0f, 2.0f / 3.0f}, reinterpret_cast<std::byte*>(&w));
  EXPECT_EQ(w, 2u << 30);
  for (std::uint32_t k = 0; k < 1024; ++k) {
    const std::uint32_t word = k | ((1023 - k) << 10) | ((k ^ 0x155) << 20) | ((k & 3) << 30);
    const vec4 v = decodeColor(Format::RGB10A2_UNORM, reinterpret_cast<const std::byte*>(&word));
    EXPECT_EQ(v.x, static_cast<float>(k / 1023.0));
    EXPECT_EQ(v.w, static_cast<float>((k & 3) / 3.0));
    std::uint32_t back;
    encodeColor(Format::RGB10A2_UNORM, v, reinterpret_cast<std::byte*>(&back));
    ASSERT_EQ(back, word);
    // Half a code below the next one still rounds down.
    encodeColor(Format::RGB10A2_UNORM, {static_cast<float>((k + 0.49) / 1023.0), 0.0f, 0.0f, 0.0f},
                reinterpret_cast<std::byte*>(&back));
    ASSERT_EQ(back & 1023u, std::min(k, 1023u));
  }
}

TEST(FormatConversion, SrgbEncodesToTheNearestCodeAndDecodesExactly) {
  for (Format f : {Format::RGBA8_SRGB, Format::R8_SRGB, Format::RG8_SRGB}) {
    std::byte t[4]{};
    for (int k = 0; k < 256; ++k) {
      t[0] = std::byte(k);
      const float linear = decodeColor(f, t).x;
      ASSERT_EQ(linear, static_cast<float>(srgbDecode(k / 255.0))) << k;
      encodeColor(f, vec4{linear}, t);
      ASSERT_EQ(std::to_integer<int>(t[0]), k);
    }
    // A dense sweep of linear values against the closed form, away from code boundaries.
    for (int i = 0; i <= 100000; ++i) {
      const float v = static_cast<float>(i) / 100000.0f;
      const double exact = srgbEncode(v) * 255.0;
      if (std::abs(exact - std::floor(exact) - 0.5) < 1e-4) continue;
      encodeColor(f, vec4{v, v, v, v}, t);
      ASSERT_EQ(std::to_integer<int>(t[0]), static_cast<int>(std::lround(exact))) << v;
    }
  }
  // Alpha is linear UNORM.
  std::byte t[4];
  encodeColor(Format::RGBA8_SRGB, {0.5f, 0.5f, 0.5f, 0.5f}, t);
  EXPECT_EQ(std::to_integer<int>(t[3]), 128);
  EXPECT_EQ(std::to_integer<int>(t[0]), static_cast<int>(std::lround(srgbEncode(0.5) * 255.0)));
}

TEST(FormatConversion, SrgbLaneEncodingMatchesTheScalarRuleOnEveryFloatUpToOne) {
  // The RGBA8_SRGB fast path (bucket table + threshold comparisons) against encodeColor's
  // rule: float bit patterns from 0 to 1 at a prime stride (every bucket, varied offsets),
  // the floats on both sides of every code threshold, and specials.
  std::vector<float> values;
  for (std::uint32_t bits = 0; bits <= 0x3f800000u; bits += 1021) values.push_back(std::bit_cast<float>(bits));
  for (int k = 1; k < 256; ++k) {
    const float t = detail::kSrgbEncodeThreshold[k];
    values.insert(values.end(), {std::nextafter(t, 0.0f), t, std::nextafter(t, 2.0f)});
  }
  for (float v : {-0.0f, -1.0f, 1.0f, 1.5f, 1e30f, std::numeric_limits<float>::infinity(), std::nanf(""),
                  -std::numeric_limits<float>::infinity()})
    values.push_back(v);
  for (std::size_t i = 0; i < values.size(); i += kLaneCount) {
    const Lanes v([&](auto lane) { return values[std::min(values.size() - 1, i + lane)]; });
    const LaneInts codes = detail::srgbEncodeLanes(v);
    for (int lane = 0; lane < kLaneCount; ++lane)
      ASSERT_EQ(codes[lane], detail::linearToSrgb8(v[lane])) << v[lane];
  }
}

/// binary16 rounding written from the format: the representable neighbours of v, nearest,
/// ties to the even mantissa.
float referenceHalf(float v) {
  const double a = std::abs(static_cast<double>(v));
  if (a >= 65520.0) return std::copysign(std::numeric_limits<float>::infinity(), v);  // 65520: tie to 2^16
  int e;
  std::frexp(a, &e);                                 // a = m * 2^e, m in [0.5, 1)
  const double ulp = std::ldexp(1.0, std::max(e - 11, -24));  // 11 significant bits; subnormals 2^-24
  const double q = a / ulp;
  double r = std::floor(q);
  if (q - r > 0.5 || (q - r == 0.5 && std::fmod(r, 2.0) == 1.0)) r += 1.0;
  return static_cast<float>(std::copysign(r * ulp, v));
}

TEST(FormatConversion, HalfFloatRoundsToNearestEvenWithSpecials) {
  // Every half round-trips; NaNs stay NaN.
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const float f = halfToFloat(static_cast<std::uint16_t>(h));
    if (std::isnan(f)) {
      ASSERT_TRUE((h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0);
      ASSERT_TRUE(std::isnan(halfToFloat(floatToHalf(f))));
      continue;
    }
    ASSERT_EQ(floatToHalf(f), h) << h;
    // Exact values: 2^-24 subnormals, normals (1 + m / 1024) 2^(e - 15).
    const int e = static_cast<int>((h >> 10) & 31u), m = static_cast<int>(h & 1023u);
    const double want = e == 0 ? std::ldexp(m, -24) : e == 31 ? INFINITY : std::ldexp(1024 + m, e - 25);
    ASSERT_EQ(std::abs(f), want) << h;
  }
  // Rounding of floats between halves, including ties, subnormals and overflow.
  ptest::Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(rng.range(0, 0xffffffffll)));
    if (std::isnan(v)) continue;
    const float got = halfToFloat(floatToHalf(v)), want = referenceHalf(v);
    ASSERT_TRUE(got == want && std::signbit(got) == std::signbit(want)) << v << " got " << got << " want " << want;
  }
  for (float v : {1.0f + 1.0f / 2048.0f, 1.0f + 3.0f / 2048.0f, 65504.0f, 65519.0f, 65520.0f, 1e-8f, 2.9802322e-8f,
                  2.98023259e-8f, 6.1035156e-5f, 6.0975552e-5f, -0.0f, 1e30f})
    EXPECT_EQ(halfToFloat(floatToHalf(v)), referenceHalf(v)) << v;
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7c00u);
  EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::infinity()), 0xfc00u);
  EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(std::nanf("")))));
  // Through the formats: R16F keeps red, RGBA16F every channel.
  std::byte t[8];
  encodeColor(Format::RGBA16_FLOAT, {1.0f / 3.0f, -2.5f, 1e6f, 0.0f}, t);
  const vec4 back = decodeColor(Format::RGBA16_FLOAT, t);
  EXPECT_EQ(back.x, referenceHalf(1.0f / 3.0f));
  EXPECT_EQ(back.y, -2.5f);
  EXPECT_TRUE(std::isinf(back.z));
  encodeColor(Format::R16_FLOAT, {0.1f, 9.0f, 9.0f, 9.0f}, t);
  EXPECT_EQ(decodeColor(Format::R16_FLOAT, t), (vec4{referenceHalf(0.1f), 0.0f, 0.0f, 1.0f}));
}

TEST(FormatConversion, UintStoresRoundedClampedValues) {
  std::byte t[4];
  const auto u8 = [&](float v) {
    encodeColor(Format::R8_UINT, vec4{v}, t);
    return std::to_integer<int>(t[0]);
  };
  EXPECT_EQ(u8(7.0f), 7);
  EXPECT_EQ(u8(7.5f), 8);  // ties to even
  EXPECT_EQ(u8(6.5f), 6);
  EXPECT_EQ(u8(6.4f), 6);
  EXPECT_EQ(u8(-3.0f), 0);
  EXPECT_EQ(u8(300.0f), 255);
  EXPECT_EQ(u8(std::nanf("")), 0);
  const auto u32 = [&](float v) {
    encodeColor(Format::R32_UINT, vec4{v}, t);
    return decodeUint(Format::R32_UINT, t)[0];
  };
  EXPECT_EQ(u32(16777216.0f), 16777216u);
  EXPECT_EQ(u32(4294967040.0f), 4294967040u);
  EXPECT_EQ(u32(4294967296.0f), 4294967295u);
  EXPECT_EQ(u32(1e20f), 4294967295u);
  encodeColor(Format::RGBA8_UINT, {1.0f, 2.0f, 254.6f, 255.0f}, t);
  EXPECT_EQ(decodeUint(Format::RGBA8_UINT, t), (std::array<std::uint32_t, 4>{1, 2, 255, 255}));
  EXPECT_EQ(decodeColor(Format::RGBA8_UINT, t), (vec4{1.0f, 2.0f, 255.0f, 255.0f}));
  encodeColor(Format::RG8_UINT, {9.0f, 10.0f, 11.0f, 12.0f}, t);
  EXPECT_EQ(decodeUint(Format::RG8_UINT, t), (std::array<std::uint32_t, 4>{9, 10, 0, 1}));
  EXPECT_THROW(decodeUint(Format::RGBA8_UNORM, t), ApiError);
}

TEST(FormatConversion, EveryFormatClearsAndReadsBack) {
  // A value every format holds exactly in the channels it has: 0.5 is not exact in UNORM,
  // so use codes; UINT formats store integers.
  for (Format f : kColorFormats) {
    const FormatClass kind = formatClass(f);
    const vec4 value = kind == FormatClass::Uint ? vec4{3.0f, 7.0f, 11.0f, 13.0f}
                       : f == Format::RGB10A2_UNORM ? vec4{0.0f, 1.0f, 1.0f / 1023.0f, 1.0f / 3.0f}
                                                    : vec4{0.0f, 1.0f, 0.25f, 0.75f};
    Image image(f, 5, 3);
    image.clear(value);
    const int n = channelCount(f);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) {
        const vec4 got = image.readColor(x, y);
        for (int ch = 0; ch < 4; ++ch) {
          const float want = ch < n ? value[ch] : (ch == 3 ? (kind == FormatClass::Uint ? 1.0f : 1.0f) : 0.0f);
          if (kind == FormatClass::Unorm && f != Format::RGB10A2_UNORM && ch < n)
            EXPECT_NEAR(got[ch], want, 0.5 / 255.0) << formatName(f) << " channel " << ch;
          else if (kind == FormatClass::Srgb && ch < n)
            EXPECT_NEAR(got[ch], want, 0.01) << formatName(f) << " channel " << ch;
          else
            EXPECT_FLOAT_EQ(got[ch], want) << formatName(f) << " channel " << ch;
        }
      }
    const std::vector<std::uint8_t> rgba8 = image.readRGBA8();
    ASSERT_EQ(rgba8.size(), 5u * 3u * 4u);
    if (kind == FormatClass::Unorm || kind == FormatClass::Float) {
      for (int ch = 0; ch < 4; ++ch) {
        const float want = ch < n ? std::min(std::max(value[ch], 0.0f), 1.0f) : (ch == 3 ? 1.0f : 0.0f);
        EXPECT_EQ(rgba8[ch], static_cast<std::uint8_t>(std::lrint(want * 255.0f))) << formatName(f) << " " << ch;
      }
    }
    if (kind == FormatClass::Srgb) {
      EXPECT_EQ(rgba8[0], std::to_integer<std::uint8_t>(image.texel(0, 0)[0]));
    }
    if (kind == FormatClass::Uint) {
      const auto u = image.readUint(4, 2);
      for (int ch = 0; ch < n; ++ch) EXPECT_EQ(u[ch], static_cast<std::uint32_t>(value[ch]));
    } else {
      EXPECT_THROW(image.readUint(0, 0), ApiError);
    }
  }
}

}  // namespace
}  // namespace softgpu
