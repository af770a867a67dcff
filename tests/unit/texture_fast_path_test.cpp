// The fast path of 2D RGBA8 bilinear and trilinear sampling (texture_fast_path.hpp) against
// the general kernel it stands in for (texture_sampling.hpp, itself tested against closed
// forms in texture_filter_test.cpp): the same values for one fragment and for SIMD lanes, over
// formats, layouts, odd sizes, address modes, mipmap modes and LODs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

Texture randomRgba8(Format format, int w, int h, TextureLayout layout, bool mips, unsigned seed) {
  Texture t({.format = format, .width = w, .height = h, .levels = mips ? 0 : 1, .layout = layout});
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(w) * h * 4);
  for (auto& b : texels) b = static_cast<std::uint8_t>(rng() & 255);
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  if (mips) t.generateMipmaps();
  return t;
}

/// The general kernel on the same request, bypassing the fast path.
template <class F>
vec4T<F> generalKernel(const SampledTexture& st, const vec2T<F>& p, const vec2T<F>& dx, const vec2T<F>& dy) {
  const vec4T<F> z{F(0.0f)};
  const detail::SampleRequest<F> r = detail::makeRequest<F>(st, {p.x, p.y, F(0.0f), F(0.0f)}, detail::LodSource::Gradient,
                                                            F(0.0f), {dx.x, dx.y, z.z, z.w}, {dy.x, dy.y, z.z, z.w});
  const detail::LodResult<F> lod = detail::computeLod(st.sampler(), *st.texture(), 2, r);
  return detail::sampleWithLod<F, 2>(st, r, lod);
}

/// The compiler fuses multiplies and adds (FMA) differently in the two code shapes, so a texel
/// coordinate u * width - 0.5 may differ in its last bit: at 3 * 64 texels that is 1.5e-5 of a
/// texel, which moves a bilinear weight (and the value) by as much. A wrong texel or weight
/// shows as differences of 1/255 times a weight and more.
constexpr float kTolerance = 3e-5f;

TEST(TextureFastPath, AppliesToPlainLinearRgba8SamplersOnly) {
  const Texture rgba = randomRgba8(Format::RGBA8_SRGB, 8, 8, TextureLayout::Tiled, true, 1);
  SamplerState s;  // linear, linear, linear, repeat
  EXPECT_TRUE(detail::fastBilinearRgba8(rgba, s));
  s.addressModeV = AddressMode::ClampToBorder;
  EXPECT_FALSE(detail::fastBilinearRgba8(rgba, s));
  s = {};
  s.minFilter = Filter::Nearest;
  EXPECT_FALSE(detail::fastBilinearRgba8(rgba, s));
  s = {};
  s.anisotropyEnable = true;
  s.maxAnisotropy = 4.0f;
  EXPECT_FALSE(detail::fastBilinearRgba8(rgba, s));
  const Texture floats({.format = Format::RGBA32_FLOAT, .width = 8, .height = 8});
  EXPECT_FALSE(detail::fastBilinearRgba8(floats, SamplerState{}));
  const Texture array({.type = TextureType::Tex2DArray, .format = Format::RGBA8_UNORM, .width = 8, .height = 8, .layers = 2});
  EXPECT_FALSE(detail::fastBilinearRgba8(array, SamplerState{}));
}

TEST(TextureFastPath, GivesTheGeneralKernelsValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-2.0f, 3.0f), logScale(-9.0f, 2.0f), unit(0.0f, 1.0f);
  int compared = 0;
  for (Format format : {Format::RGBA8_UNORM, Format::RGBA8_SRGB})
    for (TextureLayout layout : {TextureLayout::Tiled, TextureLayout::Linear})
      for (const auto& size : {std::array{13, 7}, std::array{64, 32}, std::array{1, 1}})
        for (bool mips : {false, true}) {
          const Texture tex = randomRgba8(format, size[0], size[1], layout, mips, static_cast<unsigned>(compared));
          for (AddressMode u : {AddressMode::Repeat, AddressMode::MirroredRepeat, AddressMode::ClampToEdge})
            for (AddressMode v : {AddressMode::Repeat, AddressMode::ClampToEdge, AddressMode::MirroredRepeat})
              for (MipmapMode mip : {MipmapMode::Linear, MipmapMode::Nearest}) {
                SamplerState state;
                state.addressModeU = u;
                state.addressModeV = v;
                state.mipmapMode = mip;
                state.mipLodBias = unit(rng) < 0.3f ? 0.75f : 0.0f;
                const SampledTexture st(tex, Sampler(state));
                ASSERT_TRUE(detail::fastBilinearRgba8(tex, state));
                const std::string what = "format " + std::to_string(static_cast<int>(format)) + " layout " +
                                         std::to_string(static_cast<int>(layout)) + " size " +
                                         std::to_string(size[0]) + "x" + std::to_string(size[1]) + " modes " +
                                         std::to_string(static_cast<int>(u)) + "," + std::to_string(static_cast<int>(v));
                // Lanes at random points and footprints (magnified to far minified), each lane
                // its own LOD; lane 0 also through the scalar path.
                alignas(64) std::array<float, kLaneCount> px, py, ddx, ddy, ddxy;
                for (int i = 0; i < kLaneCount; ++i) {
                  px[i] = coord(rng);
                  py[i] = coord(rng);
                  ddx[i] = std::exp2(logScale(rng));
                  ddy[i] = std::exp2(logScale(rng));
                  ddxy[i] = (unit(rng) - 0.5f) * ddx[i];
                }
                const auto lanes = [](const std::array<float, kLaneCount>& a) { return Lanes(a.data(), stdx::vector_aligned); };
                const vec2T<Lanes> p{lanes(px), lanes(py)}, dx{lanes(ddx), lanes(ddxy)}, dy{lanes(ddxy), lanes(ddy)};
                const vec4T<Lanes> fast = textureGrad(st, p, dx, dy);
                const vec4T<Lanes> general = generalKernel<Lanes>(st, p, dx, dy);
                for (int i = 0; i < kLaneCount; ++i)
                  for (int c = 0; c < 4; ++c)
                    ASSERT_NEAR(fast[c][i], general[c][i], kTolerance) << what << " lane " << i << " channel " << c;
                const vec2 p0{px[0], py[0]}, dx0{ddx[0], ddxy[0]}, dy0{ddxy[0], ddy[0]};
                const vec4 fastScalar = textureGrad(st, p0, dx0, dy0);
                const vec4 generalScalar = generalKernel<float>(st, p0, dx0, dy0);
                for (int c = 0; c < 4; ++c) ASSERT_NEAR(fastScalar[c], generalScalar[c], kTolerance) << what << " scalar";
                ++compared;
              }
        }
  EXPECT_EQ(compared, 2 * 2 * 3 * 2 * 3 * 3 * 2);
}

// Lanes as a fragment batch has them: four 2x2 quads side by side or in a 2x2 square, one
// footprint scale for all, so that every lane reads the same level (the random lanes of the
// test above mostly read different ones), turned by random angles, across the edges of the
// levels of odd and tall sizes.
TEST(TextureFastPath, BatchesOfNearbyQuadsGiveTheGeneralKernelsValues) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coord(-1.0f, 2.0f), unit(0.0f, 1.0f);
  int compared = 0;
  for (Format format : {Format::RGBA8_UNORM, Format::RGBA8_SRGB})
    for (const auto& size : {std::array{256, 256}, std::array{64, 32}, std::array{13, 7}, std::array{6, 300}}) {
      const Texture tex = randomRgba8(format, size[0], size[1], TextureLayout::Tiled, true, static_cast<unsigned>(compared));
      for (AddressMode mode : {AddressMode::Repeat, AddressMode::MirroredRepeat, AddressMode::ClampToEdge})
        for (float texelsPerPixel : {0.3f, 1.0f, 1.7f, 3.0f, 6.0f})
          for (bool square : {false, true})
            for (int trial = 0; trial < 8; ++trial) {
              SamplerState state;
              state.addressModeU = state.addressModeV = mode;
              const SampledTexture st(tex, Sampler(state));
              // Pixel offsets of the lanes from the batch's corner, and the step of one pixel in
              // u and v (texelsPerPixel texels of level 0), turned by a random angle.
              const float angle = unit(rng) * 6.2831853f;
              const vec2 stepX{std::cos(angle) * texelsPerPixel / size[0], std::sin(angle) * texelsPerPixel / size[1]};
              const vec2 stepY{-std::sin(angle) * texelsPerPixel / size[0], std::cos(angle) * texelsPerPixel / size[1]};
              const vec2 corner{coord(rng), coord(rng)};
              alignas(64) std::array<float, kLaneCount> u, v;
              for (int i = 0; i < kLaneCount; ++i) {
                const int quad = i / 4;
                const float x = (square ? 2.0f * (quad & 1) : 2.0f * quad) + (i & 1) + 0.5f;
                const float y = (square ? 2.0f * (quad >> 1) : 0.0f) + ((i >> 1) & 1) + 0.5f;
                u[i] = corner.x + x * stepX.x + y * stepY.x;
                v[i] = corner.y + x * stepX.y + y * stepY.y;
              }
              const auto lanes = [](const std::array<float, kLaneCount>& a) { return Lanes(a.data(), stdx::vector_aligned); };
              const vec2T<Lanes> p{lanes(u), lanes(v)};
              const vec2T<Lanes> dx{Lanes(stepX.x), Lanes(stepX.y)}, dy{Lanes(stepY.x), Lanes(stepY.y)};
              const vec4T<Lanes> fast = textureGrad(st, p, dx, dy);
              const vec4T<Lanes> general = generalKernel<Lanes>(st, p, dx, dy);
              for (int i = 0; i < kLaneCount; ++i)
                for (int c = 0; c < 4; ++c)
                  ASSERT_NEAR(fast[c][i], general[c][i], kTolerance)
                      << "size " << size[0] << "x" << size[1] << " mode " << static_cast<int>(mode) << " scale "
                      << texelsPerPixel << " square " << square << " lane " << i << " channel " << c;
              ++compared;
            }
    }
  EXPECT_EQ(compared, 2 * 4 * 3 * 5 * 2 * 8);
}

// Repeat on a power-of-two texture wraps in integers (a mask of the low bits) where a lane's
// texel coordinate fits int32, else in float: both give the general kernel's texels, checked
// far from the origin. The coordinates are k + 1/2 texels (or k for k beyond 2^24, where
// k - 1/2 rounds to k), so that u * width - 1/2 is exact however it is computed.
TEST(TextureFastPath, PowerOfTwoRepeatGivesTheGeneralKernelsTexelsFarFromTheOrigin) {
  const Texture tex = randomRgba8(Format::RGBA8_UNORM, 1024, 8, TextureLayout::Tiled, true, 11);
  SamplerState state;
  state.addressModeU = state.addressModeV = AddressMode::Repeat;
  const SampledTexture st(tex, Sampler(state));
  ASSERT_TRUE(detail::fastBilinearRgba8(tex, state));
  // Beyond 2^31 float texel coordinates are multiples of 256, not all of 1024 (the width).
  const double ks[] = {5, 1000, -77777, 8388611, 16777232, 1073741888, -1073741952, 2147483392, 2147483648.0,
                       2147483904.0, -2147483648.0, -2147484416.0, 4294967808.0, 1e12};
  // level 0 (rho 1) and levels 1 and 2 blended (rho 2^1.5); texels per unit of u and v: 1024 and 8.
  for (float rho : {1.0f, 2.828427f}) {
    int k = 0;
    alignas(64) std::array<float, kLaneCount> us, vs;
    for (double texel : ks) {
      const double offset = std::abs(texel) < 16777216.0 ? 0.5 : 0.0;
      const float u = static_cast<float>((texel + offset) / 1024.0), v = static_cast<float>((texel / 3 + offset) / 8.0);
      // One batch at this coordinate (every lane's int32 holds it, or none does)...
      const vec2T<Lanes> p{Lanes(u), Lanes(v)};
      const vec2T<Lanes> dx{Lanes(rho / 1024.0f), Lanes(0.0f)}, dy{Lanes(0.0f), Lanes(rho / 8.0f)};
      const vec4T<Lanes> fast = textureGrad(st, p, dx, dy), general = generalKernel<Lanes>(st, p, dx, dy);
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(fast[c][0], general[c][0], kTolerance) << texel << " rho " << rho;
      us[k % kLaneCount] = u;
      vs[k % kLaneCount] = v;
      ++k;
    }
    for (int i = k; i < kLaneCount; ++i) us[i] = vs[i] = 0.25f;
    // ... and one batch of them all (some lanes beyond int32: the float path for all).
    const vec2T<Lanes> p{Lanes(us.data(), stdx::vector_aligned), Lanes(vs.data(), stdx::vector_aligned)};
    const vec2T<Lanes> dx{Lanes(rho / 1024.0f), Lanes(0.0f)}, dy{Lanes(0.0f), Lanes(rho / 8.0f)};
    const vec4T<Lanes> fast = textureGrad(st, p, dx, dy), general = generalKernel<Lanes>(st, p, dx, dy);
    for (int i = 0; i < kLaneCount; ++i)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(fast[c][i], general[c][i], kTolerance) << "lane " << i << " rho " << rho;
  }
}

TEST(TextureFastPath, HugeAndNonFiniteCoordinatesReadInsideTheTexture) {
  const Texture tex = randomRgba8(Format::RGBA8_SRGB, 13, 7, TextureLayout::Tiled, true, 3);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (AddressMode mode : {AddressMode::Repeat, AddressMode::MirroredRepeat, AddressMode::ClampToEdge}) {
    SamplerState state;
    state.addressModeU = state.addressModeV = mode;
    const SampledTexture st(tex, Sampler(state));
    for (float c : {1e30f, -1e30f, 3e9f, inf, -inf, nan}) {
      // Out-of-range addresses would show as crashes or sanitizer reports; the values are
      // those of some texels (or NaN where the weights are NaN), never beyond [0, 1].
      const vec4 a = texture(st, vec2{c, 0.5f});
      const vec4 b = textureLod(st, vec2{0.25f, c}, 1.5f);
      for (int k = 0; k < 4; ++k) {
        EXPECT_TRUE(std::isnan(a[k]) || (a[k] >= 0.0f && a[k] <= 1.0f)) << c;
        EXPECT_TRUE(std::isnan(b[k]) || (b[k] >= 0.0f && b[k] <= 1.0f)) << c;
      }
    }
  }
}

// log2Lanes (the level of detail's logarithm, a polynomial without division) against
// std::log2 over the floats from the smallest normal to the largest: within 2e-7 absolute of the
// mantissa's logarithm (the polynomial's 5e-8 and float rounding, a few units in the last place
// of values up to 1/2), exact at powers of two, -inf for 0 and denormals, inf and NaN kept.
TEST(TextureLodLogarithm, MatchesStdLog2) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> exponent(-126.0f, 127.9f);
  double worst = 0.0;
  for (int batch = 0; batch < 4000; ++batch) {
    alignas(64) std::array<float, kLaneCount> v;
    for (float& x : v) x = std::exp2(exponent(rng));
    const Lanes r = detail::log2Lanes(Lanes(v.data(), stdx::vector_aligned));
    for (int i = 0; i < kLaneCount; ++i) worst = std::max(worst, std::abs(double(r[i]) - std::log2(double(v[i]))));
  }
  // The exponent adds up to 128 in float: the sum rounds by up to half an ulp of it (7.6e-6).
  EXPECT_LT(worst, 8e-6) << worst;
  for (int e = -126; e <= 127; ++e) EXPECT_EQ(detail::log2Lanes(std::ldexp(1.0f, e)), float(e)) << e;
  // Near 1 the mantissa's own error shows: within 2e-7 of log2 over [1/2, 2).
  double nearOne = 0.0;
  for (float x = 0.5f; x < 2.0f; x = std::nextafter(x, 3.0f) + 1e-6f)
    nearOne = std::max(nearOne, std::abs(double(detail::log2Lanes(x)) - std::log2(double(x))));
  EXPECT_LT(nearOne, 2e-7) << nearOne;
  EXPECT_EQ(detail::log2Lanes(0.0f), -std::numeric_limits<float>::infinity());
  EXPECT_EQ(detail::log2Lanes(1e-40f), -std::numeric_limits<float>::infinity());
  EXPECT_EQ(detail::log2Lanes(std::numeric_limits<float>::infinity()), std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(detail::log2Lanes(std::numeric_limits<float>::quiet_NaN())));
}

// The fast path takes the level d_hi from the exponent of rho^2 before the logarithm is
// computed (LodResult::floorLambda); it must read the levels selectLevels does from the computed
// LOD, where it matters most: footprints at and one float step around powers of two (LOD at
// integers and half integers), magnified and beyond the last level, with minLod and maxLod
// clamps at and between integers, and NaN or infinite derivatives.
TEST(TextureFastPath, LevelsFromTheExponentAreTheLogarithmsLevels) {
  const Texture tex = randomRgba8(Format::RGBA8_UNORM, 64, 64, TextureLayout::Tiled, true, 3);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> scales;  // rho in texels of level 0
  for (int e = -8; e <= 16; ++e) {
    const float rho = std::ldexp(1.0f, e) * (e % 2 ? 1.41421356f : 1.0f);
    scales.insert(scales.end(), {rho, std::nextafter(rho, 0.0f), std::nextafter(rho, inf), rho * 1.3f});
  }
  const std::array<float, 2> clamps[] = {{0.0f, 1000.0f}, {1.0f, 3.0f}, {1.5f, 2.5f}, {0.3f, 0.7f}, {4.0f, 4.0f}, {-2.0f, 9.5f}};
  int compared = 0;
  for (const auto& [minLod, maxLod] : clamps)
    for (AddressMode mode : {AddressMode::Repeat, AddressMode::ClampToEdge}) {
      SamplerState state;
      state.minLod = minLod;
      state.maxLod = maxLod;
      state.addressModeU = state.addressModeV = mode;
      const SampledTexture st(tex, Sampler(state));
      ASSERT_TRUE(detail::fastBilinearRgba8(tex, state));
      for (std::size_t first = 0; first < scales.size(); first += kLaneCount) {
        alignas(64) std::array<float, kLaneCount> u, v, d;
        for (int i = 0; i < kLaneCount; ++i) {
          u[i] = 0.1f + 0.037f * i;
          v[i] = 0.6f - 0.021f * i;
          d[i] = scales[std::min(first + i, scales.size() - 1)] / 64.0f;
        }
        const auto lanes = [](const std::array<float, kLaneCount>& a) { return Lanes(a.data(), stdx::vector_aligned); };
        const vec2T<Lanes> p{lanes(u), lanes(v)}, dx{lanes(d), Lanes(0.0f)}, dy{Lanes(0.0f), lanes(d)};
        const vec4T<Lanes> fast = textureGrad(st, p, dx, dy), general = generalKernel<Lanes>(st, p, dx, dy);
        for (int i = 0; i < kLaneCount; ++i)
          for (int c = 0; c < 4; ++c)
            ASSERT_NEAR(fast[c][i], general[c][i], kTolerance)
                << "rho " << d[i] * 64.0f << " lod clamp " << minLod << ".." << maxLod << " channel " << c;
        ++compared;
      }
      // Derivatives that are NaN or infinite in one lane: the logarithm's levels for all.
      for (float bad : {nan, inf}) {
        const vec2T<Lanes> p{Lanes(0.3f), Lanes(0.4f)};
        Lanes d(2.0f / 64.0f);
        d[5] = bad;
        const vec2T<Lanes> dx{d, Lanes(0.0f)}, dy{Lanes(0.0f), d};
        const vec4T<Lanes> fast = textureGrad(st, p, dx, dy), general = generalKernel<Lanes>(st, p, dx, dy);
        for (int i = 0; i < kLaneCount; ++i)
          for (int c = 0; c < 4; ++c) ASSERT_NEAR(fast[c][i], general[c][i], kTolerance) << "bad " << bad << " lane " << i;
      }
    }
  const int batches = static_cast<int>((scales.size() + kLaneCount - 1) / kLaneCount);  // 7 of 16 lanes, 13 of 8
  EXPECT_EQ(compared, 6 * 2 * batches);
}

}  // namespace
}  // namespace softgpu
