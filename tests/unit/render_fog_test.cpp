// Fog (render/fog.hpp) against OpenGL's formulas: the factors for one float and for lanes,
// and at the pixels of a rendered ground plane whose eye-space positions are recovered from
// the depth buffer; bad settings throw ApiError.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "softgpu/render/fog.hpp"
#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

double glFactor(const FogSettings& fog, double c) {
  double f = 1.0;
  switch (fog.mode) {
    case FogMode::None: f = 1.0; break;
    case FogMode::Linear: f = (fog.end - c) / (fog.end - fog.start); break;
    case FogMode::Exp: f = std::exp(-fog.density * c); break;
    case FogMode::Exp2: f = std::exp(-(fog.density * c) * (fog.density * c)); break;
  }
  return std::clamp(f, 0.0, 1.0);
}

std::vector<FogSettings> fogCases() {
  return {{.mode = FogMode::Linear, .start = 2.0f, .end = 9.0f},
          {.mode = FogMode::Linear, .start = 0.0f, .end = 5.0f, .distance = FogDistance::Planar},
          {.mode = FogMode::Exp, .density = 0.35f},
          {.mode = FogMode::Exp2, .density = 0.2f},
          {.mode = FogMode::Exp2, .density = 0.6f, .distance = FogDistance::Planar},
          {.mode = FogMode::None}};
}

TEST(Fog, FactorsAreTheOpenGLFormulasClamped) {
  for (const FogSettings& fog : fogCases()) {
    fog.validate();
    for (float c = 0.0f; c < 200.0f; c = c * 1.1f + 0.01f) {
      const double want = glFactor(fog, c);
      const float got = fogFactor(fog, c);
      EXPECT_NEAR(got, want, 2e-7 + 2e-7 * want) << int(fog.mode) << " c " << c;
      EXPECT_GE(got, 0.0f);
      EXPECT_LE(got, 1.0f);
      const Lanes lanes = fogFactor(fog, Lanes(c));
      EXPECT_EQ(lanes[0], got);
    }
  }
  // Past the end, linear fog is all fog; before the start, none.
  const FogSettings linear{.mode = FogMode::Linear, .start = 1.0f, .end = 3.0f};
  EXPECT_EQ(fogFactor(linear, 5.0f), 0.0f);
  EXPECT_EQ(fogFactor(linear, 0.5f), 1.0f);
}

TEST(Fog, DistanceIsRadialOrPlanarAndTheColorBlends) {
  const vec3 eye{3.0f, 0.0f, -4.0f};
  FogSettings fog{.mode = FogMode::Linear, .color = {0.2f, 0.4f, 0.6f}, .start = 0.0f, .end = 10.0f};
  EXPECT_FLOAT_EQ(fogDistance(fog, eye), 5.0f);
  fog.distance = FogDistance::Planar;
  EXPECT_FLOAT_EQ(fogDistance(fog, eye), 4.0f);
  const vec3 c = applyFog(fog, vec3{1.0f, 1.0f, 1.0f}, eye);  // f = 0.6
  EXPECT_NEAR(c.x, 0.6f + 0.4f * 0.2f, 1e-6f);
  EXPECT_NEAR(c.y, 0.6f + 0.4f * 0.4f, 1e-6f);
  EXPECT_NEAR(c.z, 0.6f + 0.4f * 0.6f, 1e-6f);
}

/// Writes the fog factor of the interpolated eye-space position to an R32F target.
struct FogProbe {
  template <class F> struct Varyings {
    vec3T<F> eye;
  };
  mat4 view, projection;
  FogSettings fog;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const vec4 eye = view * in.attribute(0);
    clip = projection * eye;
    return {eye.xyz()};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {fogFactor(fog, fogDistance(fog, in.varyings.eye)), F(0.0f), F(0.0f), F(1.0f)};
  }
};

TEST(Fog, RenderedPixelsMatchTheFormulaAtTheirEyeDistance) {
  Device device({.threads = 2});
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(vec3), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float3, 0}};
  state.depth = {true, true, CompareOp::Less};
  const int w = 64, h = 48;
  FogProbe probe;
  probe.view = lookAt(vec3{0.5f, 1.5f, 2.0f}, vec3{0.0f, 0.0f, -6.0f}, vec3{0.0f, 1.0f, 0.0f});
  probe.projection = perspective(1.0f, float(w) / h, 0.5f, 40.0f);
  const Pipeline<FogProbe> pipeline = device.createPipeline<FogProbe>(state, probe);
  const std::vector<vec3> ground = {{-20, 0, 3}, {20, 0, 3}, {20, 0, -30}, {-20, 0, 3}, {20, 0, -30}, {-20, 0, -30}};
  const Buffer vertices = Buffer::fromVector(ground);
  const mat4 inverseProjection = inverse(probe.projection);
  for (const FogSettings& fog : fogCases()) {
    Image color(Format::R32_FLOAT, w, h), depth(Format::D32_FLOAT, w, h);
    probe.fog = fog;
    CommandBuffer cmd;
    ClearValues clear;
    clear.color[0] = vec4(-1.0f);
    clear.depth = 1.0f;
    cmd.beginRendering(RenderTarget::of(&color, &depth), clear);
    cmd.bindPipeline(pipeline);
    cmd.setUniforms(probe);
    cmd.bindVertexBuffer(0, vertices);
    cmd.draw(6);
    cmd.endRendering();
    device.queue().submit(cmd).wait();
    int checked = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float z = depth.readDepth(x, y);
        if (z >= 1.0f) continue;
        // The pixel center's eye-space position from its depth.
        const vec4 ndc{(x + 0.5f) / w * 2.0f - 1.0f, 1.0f - (y + 0.5f) / h * 2.0f, z, 1.0f};
        const vec4 e = inverseProjection * ndc;
        const vec3 eye = e.xyz() / e.w;
        const double c = fog.distance == FogDistance::Planar ? std::fabs(eye.z) : length(eye);
        // Interpolation and the depth readback agree to about 1e-4 of the distance.
        const double slope = fog.mode == FogMode::Linear ? 1.0 / (fog.end - fog.start) : 2.0 * fog.density;
        EXPECT_NEAR(color.readColor(x, y).x, glFactor(fog, c), 1e-4 * c * slope + 1e-5) << x << " " << y;
        ++checked;
      }
    EXPECT_GT(checked, w * h / 3);
  }
}

TEST(Fog, BadSettingsThrowApiError) {
  const float nan = std::nanf("");
  EXPECT_THROW((FogSettings{.mode = FogMode::Exp, .density = nan}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.mode = FogMode::Exp2, .density = -1.0f}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.mode = FogMode::Linear, .start = 2.0f, .end = 2.0f}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.mode = FogMode::Linear, .start = nan, .end = 2.0f}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.mode = FogMode::Linear, .color = {nan, 0.0f, 0.0f}}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.mode = static_cast<FogMode>(9)}).validate(), ApiError);
  EXPECT_THROW((FogSettings{.distance = static_cast<FogDistance>(7)}).validate(), ApiError);
  EXPECT_NO_THROW((FogSettings{.mode = FogMode::Exp, .density = 0.0f}).validate());
}

}  // namespace
}  // namespace softgpu
