// Animation sampling (scene/animation.hpp) against closed forms: step, linear, slerp along the
// shorter arc, the cubic Hermite spline of glTF 2.0 Appendix C with tangents scaled by the key
// interval, clamping outside the keys, and writing the results into nodes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softgpu/scene/animation.hpp"

namespace softgpu::scene {
namespace {

AnimationSampler sampler(Interpolation interpolation, std::vector<float> input, std::vector<float> output,
                         int components) {
  AnimationSampler s;
  s.interpolation = interpolation;
  s.input = std::move(input);
  s.output = std::move(output);
  s.components = components;
  return s;
}

std::vector<float> sample(const AnimationSampler& s, float t, bool rotation = false) {
  std::vector<float> out(s.components, -1.0f);
  sampleAnimationSampler(s, t, rotation, out);
  return out;
}

TEST(AnimationSampling, StepHoldsTheLastKeyAtOrBeforeT) {
  const AnimationSampler s = sampler(Interpolation::Step, {1, 2, 4}, {10, 20, 40}, 1);
  EXPECT_EQ(sample(s, 0.0f)[0], 10.0f);   // before the first key: clamped
  EXPECT_EQ(sample(s, 1.0f)[0], 10.0f);
  EXPECT_EQ(sample(s, 1.99f)[0], 10.0f);
  EXPECT_EQ(sample(s, 2.0f)[0], 20.0f);
  EXPECT_EQ(sample(s, 3.5f)[0], 20.0f);
  EXPECT_EQ(sample(s, 4.0f)[0], 40.0f);
  EXPECT_EQ(sample(s, 100.0f)[0], 40.0f);  // after the last: clamped
}

TEST(AnimationSampling, LinearInterpolatesEachComponent) {
  const AnimationSampler s = sampler(Interpolation::Linear, {0, 2, 3}, {0, 0, 0, 4, -2, 8, 5, -2, 9}, 3);
  for (const float t : {0.0f, 0.5f, 1.5f, 2.0f, 2.25f, 3.0f}) {
    const std::vector<float> v = sample(s, t);
    const float x = t <= 2 ? 2 * t : 4 + (t - 2);
    const float y = t <= 2 ? -t : -2;
    const float z = t <= 2 ? 4 * t : 8 + (t - 2);
    EXPECT_FLOAT_EQ(v[0], x) << t;
    EXPECT_FLOAT_EQ(v[1], y) << t;
    EXPECT_FLOAT_EQ(v[2], z) << t;
  }
  EXPECT_EQ(sample(s, -1.0f), (std::vector<float>{0, 0, 0}));
  EXPECT_EQ(sample(s, 7.0f), (std::vector<float>{5, -2, 9}));
}

TEST(AnimationSampling, LinearRotationIsSlerpAlongTheShorterArc) {
  constexpr float kPi = std::numbers::pi_v<float>;
  // From 0 to 120 degrees about z, the second key stored negated (the same rotation): slerp must
  // still turn +120 degrees at constant speed, not -240.
  const float h = 2 * kPi / 3 / 2;
  const AnimationSampler s =
      sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, 0, 0, -std::sin(h), -std::cos(h)}, 4);
  for (const float t : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
    const std::vector<float> q = sample(s, t, true);
    const float angle = 2 * kPi / 3 * t;
    // The sampled quaternion is +-(0, 0, sin(angle/2), cos(angle/2)).
    const float sign = q[3] < 0 ? -1.0f : 1.0f;
    EXPECT_NEAR(q[0], 0.0f, 1e-6f);
    EXPECT_NEAR(q[1], 0.0f, 1e-6f);
    EXPECT_NEAR(sign * q[2], std::sin(angle / 2), 1e-6f) << t;
    EXPECT_NEAR(sign * q[3], std::cos(angle / 2), 1e-6f) << t;
  }
}

TEST(AnimationSampling, CubicSplineIsTheHermiteCurveWithTangentsScaledByTheInterval) {
  // Keys at t = 1 and t = 3 (interval 2): values 1 and 5, out-tangent of key 0 = 3, in-tangent of
  // key 1 = -1; the other tangents must not matter. Layout per key: in, value, out.
  const AnimationSampler s = sampler(Interpolation::CubicSpline, {1, 3}, {100, 1, 3, -1, 5, 200}, 1);
  for (const float t : {1.0f, 1.5f, 2.0f, 2.7f, 3.0f}) {
    const float u = (t - 1) / 2, dt = 2;
    const float expected = (2 * u * u * u - 3 * u * u + 1) * 1 + dt * (u * u * u - 2 * u * u + u) * 3 +
                           (-2 * u * u * u + 3 * u * u) * 5 + dt * (u * u * u - u * u) * -1;
    EXPECT_NEAR(sample(s, t)[0], expected, 1e-5f) << t;
  }
  EXPECT_EQ(sample(s, 0.0f)[0], 1.0f);  // the value, not a tangent
  EXPECT_EQ(sample(s, 9.0f)[0], 5.0f);
  // The curve's slope at the start is the out-tangent itself (in value per second).
  const float e = 1e-3f;
  EXPECT_NEAR((sample(s, 1 + e)[0] - sample(s, 1)[0]) / e, 3.0f, 1e-2f);
}

TEST(AnimationSampling, CubicSplineRotationsAreNormalized) {
  // Two identity-ish keys with large tangents: the raw spline leaves the unit sphere.
  const AnimationSampler s = sampler(Interpolation::CubicSpline, {0, 1},
                                     {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 5, 0, /**/ 0, 0, -5, 0, 0, 0, 0, 1, 0, 0, 0, 0}, 4);
  const std::vector<float> q = sample(s, 0.5f, true);
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-6f);
  EXPECT_GT(q[2], 0.1f);
}

TEST(AnimationApply, WritesTrsAndWeightsOfTheTargetedNodes) {
  Scene scene;
  scene.nodes.resize(2);
  scene.nodes[1].hasMatrix = true;
  Animation a;
  a.samplers.push_back(sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 2, 4, 6}, 3));
  a.samplers.push_back(sampler(Interpolation::Step, {0, 1}, {0.25f, 0.75f, 1, 0}, 2));
  a.channels.push_back({0, 1, AnimationChannel::Path::Translation});
  a.channels.push_back({1, 0, AnimationChannel::Path::Weights});
  a.channels.push_back({0, 7, AnimationChannel::Path::Scale});  // no node 7: skipped
  scene.animations.push_back(a);
  EXPECT_EQ(animationDuration(a), 1.0f);
  applyAnimations(scene, 0.5f);
  EXPECT_EQ(scene.nodes[1].translation, vec3(1, 2, 3));
  EXPECT_FALSE(scene.nodes[1].hasMatrix);
  EXPECT_EQ(scene.nodes[0].weights, (std::vector<float>{0.25f, 0.75f}));
  EXPECT_EQ(scene.nodes[0].translation, vec3(0.0f));
  applyAnimation(scene, scene.animations[0], 1.0f);
  EXPECT_EQ(scene.nodes[0].weights, (std::vector<float>{1, 0}));
}

}  // namespace
}  // namespace softgpu::scene
