// Motion blur with composite Simpson weights (include/softgpu/render/motion_blur.hpp): the
// weights against the formula, exactness for images cubic in time (and not for quartics),
// a quad moving at constant speed whose blurred edge must be the analytic linear ramp within
// the quadrature's bound, and clear errors for bad settings and frames.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "softgpu/render/motion_blur.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

TEST(RenderMotionBlur, SimpsonWeightsFollowTheFormula) {
  for (int n : {3, 5, 7, 9, 33, 101}) {
    const std::vector<double> w = simpsonWeights(n);
    ASSERT_EQ(w.size(), std::size_t(n));
    const double h = 1.0 / (n - 1);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double c = (i == 0 || i == n - 1) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      EXPECT_NEAR(w[i], h / 3.0 * c, 1e-15) << "n " << n << " i " << i;
      sum += w[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
  }
  const std::vector<double> w3 = simpsonWeights(3);
  EXPECT_NEAR(w3[0], 1.0 / 6.0, 1e-16);
  EXPECT_NEAR(w3[1], 4.0 / 6.0, 1e-16);
}

TEST(RenderMotionBlur, BadSettingsAreErrors) {
  for (int n : {-1, 0, 1, 2, 4, 10, MotionBlurSettings::kMaxSamples + 2}) {
    EXPECT_THROW(simpsonWeights(n), ApiError) << n;
    EXPECT_THROW(MotionBlur(4, 4, {n, 0.5}), ApiError) << n;
  }
  for (double s : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(MotionBlur(4, 4, {5, s}), ApiError) << s;
  try {
    validateMotionBlur({4, 0.5});
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(MotionBlur(4, 4, {3, 0.0}));
  // A frame of the wrong size or kind.
  MotionBlur blur(4, 4, {3, 1.0});
  const Image small(Format::RGBA32_FLOAT, 3, 4), depth(Format::D32_FLOAT, 4, 4), msaa(Format::RGBA32_FLOAT, 4, 4, 4);
  for (const Image* bad : {&small, &depth, &msaa})
    EXPECT_THROW(blur.render(0.0, [&](double) -> const Image& { return *bad; }), ApiError);
}

/// Each pixel and channel follows its own polynomial in time; the blurred value must be the
/// polynomial's mean over [t0, t0 + S], which Simpson's rule gives exactly up to cubics.
struct PolynomialFrames {
  Image frame{Format::RGBA32_FLOAT, 3, 2};
  int degree = 3;

  /// Coefficients of pixel p, channel k: c_j = (p + 1) * (j + 1 - k) / 4 (varied signs).
  double coefficient(int p, int k, int j) const { return (p + 1) * (j + 1.0 - k) / 4.0; }
  double value(int p, int k, double t) const {
    double v = 0.0;
    for (int j = degree; j >= 0; --j) v = v * t + coefficient(p, k, j);
    return v;
  }
  double mean(int p, int k, double a, double b) const {
    double integral = 0.0;
    for (int j = 0; j <= degree; ++j)
      integral += coefficient(p, k, j) * (std::pow(b, j + 1) - std::pow(a, j + 1)) / (j + 1);
    return integral / (b - a);
  }
};

TEST(RenderMotionBlur, ExactForCubicsInTime) {
  const double t0 = 0.75, shutter = 1.5;
  for (int n : {3, 5, 11}) {
    PolynomialFrames frames;
    MotionBlur blur(3, 2, {n, shutter});
    const Image& out = blur.render(t0, [&](double t) -> const Image& {
      for (int p = 0; p < 6; ++p) {
        vec4 c;
        for (int k = 0; k < 4; ++k) c[k] = float(frames.value(p, k, t));
        encodeColor(Format::RGBA32_FLOAT, c, frames.frame.texel(p % 3, p / 3));
      }
      return frames.frame;
    });
    for (int p = 0; p < 6; ++p)
      for (int k = 0; k < 4; ++k) {
        const double expected = frames.mean(p, k, t0, t0 + shutter);
        // Float sub-frames and float accumulation: a few ulps of the largest term.
        EXPECT_NEAR(out.readColor(p % 3, p / 3)[k], expected, 2e-6 * (1.0 + std::fabs(expected) * 8.0))
            << "n " << n << " pixel " << p << " channel " << k;
      }
  }
}

TEST(RenderMotionBlur, NotExactForQuartics) {
  // The test above can fail: Simpson's error for t^4 over [0, 1] with n = 3 is 1/120.
  MotionBlur blur(1, 1, {3, 1.0});
  Image frame(Format::RGBA32_FLOAT, 1, 1);
  const Image& out = blur.render(0.0, [&](double t) -> const Image& {
    frame.clear(vec4{float(t * t * t * t)});
    return frame;
  });
  EXPECT_NEAR(out.readColor(0, 0).x, 0.2 + 1.0 / 120.0, 1e-6);
}

/// A white quad from a moving left edge to the image's right side, in clip space.
struct MovingQuadShader {
  template <class F> struct Varyings {};
  float offsetNdc = 0.0f;  ///< horizontal shift of the quad
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    clip.x += offsetNdc;
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = vec4T<F>(F(1.0f));
  }
};

/// The blurred image of an edge moving at `speed` pixels per time unit from x = x0 (pixels)
/// over the shutter: at pixel center c the exact time average is the fraction of the shutter
/// during which the edge has passed c, clamp((c - x0) / (speed * S), 0, 1), a linear ramp over
/// the distance moved. The quadrature of that step in time is off by at most 2h/3 of the
/// shutter (h = 1 / (n - 1): between samples the error grows linearly from -2h/3 to h/3 or from
/// -h/3 to 2h/3, since the composite weights' running sums are exact at even nodes, h/3 off
/// around them); vertex snapping to 1/256 pixel moves the edge by at most 1/512 pixel.
void expectRampProfile(int samples) {
  constexpr int kW = 96, kH = 4;
  const double x0 = 20.3, speed = 48.0, shutter = 1.0;
  Device& device = ptest::sharedDevice();
  PipelineState state = ptest::standardState();
  const Pipeline<MovingQuadShader> pipeline = device.createPipeline<MovingQuadShader>(state);
  const double left = 2.0 * x0 / kW - 1.0;
  const std::vector<ptest::Vertex> quad = {
      {{float(left), -1.0f, 0.5f, 1.0f}}, {{3.0f, -1.0f, 0.5f, 1.0f}}, {{float(left), 1.0f, 0.5f, 1.0f}},
      {{float(left), 1.0f, 0.5f, 1.0f}},  {{3.0f, -1.0f, 0.5f, 1.0f}}, {{3.0f, 1.0f, 0.5f, 1.0f}}};
  const Buffer vertices = Buffer::fromVector(quad);
  Image frame(Format::RGBA32_FLOAT, kW, kH);
  CommandBuffer commands;
  MotionBlur blur(kW, kH, {samples, shutter});
  const Image& out = blur.render(0.0, [&](double t) -> const Image& {
    ClearValues clear;
    clear.color[0] = vec4{0.0f};
    commands.reset();
    commands.beginRendering(RenderTarget::of(&frame), clear);
    commands.bindPipeline(pipeline);
    commands.setUniforms(MovingQuadShader{float(2.0 * speed * t / kW)});
    commands.bindVertexBuffer(0, vertices);
    commands.draw(6);
    commands.endRendering();
    device.queue().submit(commands).wait();
    return frame;
  });
  const double bound = 2.0 / (3.0 * (samples - 1)) + (1.0 / 512.0) / (speed * shutter) + 1e-6;
  double worst = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double c = x + 0.5;
      const double ramp = std::clamp((c - x0) / (speed * shutter), 0.0, 1.0);
      const double got = out.readColor(x, y).x;
      worst = std::max(worst, std::fabs(got - ramp));
      EXPECT_NEAR(got, ramp, bound) << "samples " << samples << " pixel " << x;
    }
  // The bound is not slack: the step's quadrature error reaches a good part of it.
  EXPECT_GT(worst, bound / 4.0);
}

TEST(RenderMotionBlur, MovingEdgeIsALinearRamp) {
  expectRampProfile(9);
  expectRampProfile(33);
  expectRampProfile(129);
}

TEST(RenderMotionBlur, ZeroShutterIsOneFrame) {
  MotionBlur blur(2, 1, {5, 0.0});
  Image frame(Format::RGBA8_UNORM, 2, 1);
  int calls = 0;
  const Image& out = blur.render(3.0, [&](double t) -> const Image& {
    ++calls;
    EXPECT_EQ(t, 3.0);
    frame.clear({0.2f, 0.4f, 0.6f, 1.0f});
    return frame;
  });
  EXPECT_EQ(calls, 1);
  EXPECT_NEAR(out.readColor(1, 0).y, 102.0 / 255.0, 1e-7);
  EXPECT_EQ(blur.sampleTime(3.0, 4), 3.0);
}

}  // namespace
}  // namespace softgpu
