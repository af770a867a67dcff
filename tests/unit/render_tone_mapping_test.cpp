// Tone mapping (render/tone_mapping.hpp) against the published formulas, written out here in
// double: Narkowicz's ACES fit, Hill's ACES fit, Khronos PBR Neutral, and the sRGB transfer
// function's piecewise definition; each for F = float and F = Lanes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "softgpu/format.hpp"
#include "softgpu/render/tone_mapping.hpp"

namespace softgpu {
namespace {

double narkowicz(double x) {
  return std::clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

dvec3 hill(const dvec3& c) {
  const double in[3][3] = {{0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
  const double out[3][3] = {{1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
  double v[3], f[3];
  for (int r = 0; r < 3; ++r) v[r] = in[r][0] * c.x + in[r][1] * c.y + in[r][2] * c.z;
  for (int r = 0; r < 3; ++r)
    f[r] = (v[r] * (v[r] + 0.0245786) - 0.000090537) / (v[r] * (0.983729 * v[r] + 0.4329510) + 0.238081);
  dvec3 o;
  for (int r = 0; r < 3; ++r) o[r] = std::clamp(out[r][0] * f[0] + out[r][1] * f[1] + out[r][2] * f[2], 0.0, 1.0);
  return o;
}

dvec3 pbrNeutral(dvec3 c) {
  const double start = 0.8 - 0.04, desaturation = 0.15;
  const double x = std::min({c.x, c.y, c.z});
  const double offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  c = c - dvec3(offset);
  const double peak = std::max({c.x, c.y, c.z});
  if (peak < start) return c;
  const double d = 1.0 - start;
  const double newPeak = 1.0 - d * d / (peak + d - start);
  c = c * (newPeak / peak);
  const double g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
  return c * (1.0 - g) + dvec3(newPeak) * g;
}

double srgbEncode(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

/// Colors spanning the interesting ranges: black, the toe, the linear part, the shoulder, HDR.
std::vector<dvec3> sampleColors() {
  std::vector<dvec3> colors;
  const std::array<double, 12> v{0.0, 0.001, 0.01, 0.05, 0.079, 0.1, 0.3, 0.7, 0.76, 1.0, 3.0, 40.0};
  for (double a : v)
    for (double b : {0.0, 0.02, 0.5, 2.0}) colors.push_back({a, b, 0.5 * (a + b)});
  return colors;
}

vec3T<Lanes> splat(const dvec3& c) { return vec3T<Lanes>(vec3(c)); }

void expectNear(const vec3& got, const dvec3& want, double tolerance, const char* what, const dvec3& input) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(got[i], want[i], tolerance) << what << " of (" << input.x << ", " << input.y << ", " << input.z
                                            << ") channel " << i;
}

// Tolerances: the curves are evaluated in float; 2e-6 absolute on values in [0, 1] is a few
// float ulps of the intermediate quotients (40.0 inputs make the largest ones).
TEST(ToneMapping, AcesNarkowiczMatchesItsFormula) {
  for (const dvec3& c : sampleColors()) {
    const dvec3 want(narkowicz(c.x), narkowicz(c.y), narkowicz(c.z));
    expectNear(render::acesNarkowicz(vec3(c)), want, 2e-6, "narkowicz", c);
    const vec3T<Lanes> wide = render::acesNarkowicz(splat(c));
    expectNear({wide.x[0], wide.y[0], wide.z[0]}, want, 2e-6, "narkowicz lanes", c);
  }
}

TEST(ToneMapping, AcesHillMatchesItsFormula) {
  for (const dvec3& c : sampleColors()) {
    const dvec3 want = hill(c);
    expectNear(render::acesHill(vec3(c)), want, 4e-6, "hill", c);
    const vec3T<Lanes> wide = render::acesHill(splat(c));
    expectNear({wide.x[kLaneCount - 1], wide.y[kLaneCount - 1], wide.z[kLaneCount - 1]}, want, 4e-6, "hill lanes", c);
  }
}

TEST(ToneMapping, KhronosPbrNeutralMatchesTheReference) {
  for (const dvec3& c : sampleColors()) {
    const dvec3 want = pbrNeutral(c);
    expectNear(render::khronosPbrNeutral(vec3(c)), want, 2e-6, "neutral", c);
    const vec3T<Lanes> wide = render::khronosPbrNeutral(splat(c));
    expectNear({wide.x[0], wide.y[0], wide.z[0]}, want, 2e-6, "neutral lanes", c);
  }
  // Its defining property: colors below the compression start come out unchanged but for the
  // offset (0.04 once the darkest channel is past 0.08).
  const vec3 mid = render::khronosPbrNeutral(vec3(0.5f, 0.3f, 0.1f));
  EXPECT_NEAR(mid.x, 0.46f, 1e-6f);
  EXPECT_NEAR(mid.z, 0.06f, 1e-6f);
}

TEST(ToneMapping, LanesMixDifferentBranchesPerLane) {
  // One batch whose lanes take both sides of PBR Neutral's branch and its offset's.
  vec3T<Lanes> c;
  c.x = Lanes([](auto i) { return 0.05f * static_cast<float>(i) * static_cast<float>(i); });
  c.y = Lanes([](auto i) { return 0.01f * static_cast<float>(i); });
  c.z = Lanes(0.2f);
  const vec3T<Lanes> got = render::khronosPbrNeutral(c);
  for (int i = 0; i < kLaneCount; ++i) {
    const dvec3 in(c.x[i], c.y[i], c.z[i]);
    expectNear({got.x[i], got.y[i], got.z[i]}, pbrNeutral(in), 2e-6, "neutral lane", in);
  }
}

TEST(ToneMapping, SrgbEncodingIsThePiecewiseFunction) {
  for (double c : {-1.0, 0.0, 0.001, 0.0031308, 0.0032, 0.01, 0.1, 0.2140, 0.5, 0.9, 1.0, 2.0}) {
    EXPECT_NEAR(render::linearToSrgb(static_cast<float>(c)), srgbEncode(c), 1e-6) << c;
    EXPECT_NEAR(render::linearToSrgb(Lanes(static_cast<float>(c)))[0], srgbEncode(c), 1e-6) << c;
  }
  // And it agrees with the pipeline's own RGBA8_SRGB encoding to the nearest code.
  for (int i = 0; i <= 100; ++i) {
    const float c = static_cast<float>(i) / 100.0f;
    std::array<std::byte, 4> texel{};
    encodeColor(Format::RGBA8_SRGB, {c, c, c, 1.0f}, texel.data());
    EXPECT_NEAR(static_cast<int>(texel[0]), render::linearToSrgb(c) * 255.0f, 0.5f + 1e-3f) << c;
  }
}

TEST(ToneMapping, ApplyAppliesExposureThenTheOperatorThenTheEncoding) {
  render::ToneMapping t;
  t.exposure = 2.0f;
  t.op = render::ToneMapOperator::AcesNarkowicz;
  const vec3 c = t.apply(vec3(0.1f, 0.4f, 3.0f));
  EXPECT_NEAR(c.x, narkowicz(0.2), 2e-6);
  EXPECT_NEAR(c.z, narkowicz(6.0), 2e-6);
  t.encodeSrgb = true;
  EXPECT_NEAR(t.apply(vec3(0.1f)).x, srgbEncode(narkowicz(0.2)), 2e-6);
  t = {};
  t.op = render::ToneMapOperator::None;
  t.clampToUnit = false;
  EXPECT_FLOAT_EQ(t.apply(vec3(7.5f)).x, 7.5f);
  t.clampToUnit = true;
  EXPECT_FLOAT_EQ(t.apply(vec3(7.5f)).x, 1.0f);
  EXPECT_FLOAT_EQ(t.apply(vec3(-1.0f)).x, 0.0f);
}

}  // namespace
}  // namespace softgpu
