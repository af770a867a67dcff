// The demonstration shader (src/render/shading/shadowed_phong_shader.hpp) rendering a ground
// plane under a shadow-casting square: seen from straight above, pixels inside the
// closed-form shadow are ambient only, pixels outside lit, for a directional and a point
// light; no acne at a grazing sun; fog blends the lit color with the formula's factor.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/shading/shadowed_phong_shader.hpp"
#include "softgpu/render/fog.hpp"
#include "softgpu/render/shadow_map.hpp"
#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

using render::MeshVertex;
using render::ShadowedPhongShader;
using render::ShadowedPhongUniforms;

constexpr int kSize = 96;
constexpr float kHalf = 3.0f;  // the ground spans [-3, 3]^2, and so does the camera's view

/// A horizontal square at height y, as MeshVertex (normal up) and indices.
struct Square {
  Buffer vertices, indices;
  Square(float y, float x0, float z0, float x1, float z1) {
    const vec3 n{0.0f, 1.0f, 0.0f};
    const std::vector<MeshVertex> v = {{{x0, y, z0, 1.0f}, n, {}}, {{x1, y, z0, 1.0f}, n, {}},
                                       {{x1, y, z1, 1.0f}, n, {}}, {{x0, y, z1, 1.0f}, n, {}}};
    vertices = Buffer::fromVector(v);
    indices = Buffer::fromVector(std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2});
  }
  ShadowCaster caster() const {
    ShadowCaster c;
    c.vertices = &vertices;
    c.stride = sizeof(MeshVertex);
    c.positionFormat = VertexFormat::Float4;
    c.indices = &indices;
    c.count = 6;
    return c;
  }
};

PipelineState meshState() {
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(MeshVertex), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, offsetof(MeshVertex, position)},
                                   {1, 0, VertexFormat::Float3, offsetof(MeshVertex, normal)}};
  state.depth = {true, true, CompareOp::Less};
  return state;
}

/// Camera straight above the origin looking down, -z up on screen, orthographic over the ground.
ShadowedPhongUniforms topDownUniforms() {
  ShadowedPhongUniforms u;
  const vec3 eye{0.0f, 10.0f, 0.0f};
  u.view = lookAt(eye, vec3{0.0f}, vec3{0.0f, 0.0f, -1.0f});
  u.viewProjection = orthographic(-kHalf, kHalf, -kHalf, kHalf, 1.0f, 20.0f) * u.view;
  u.cameraPosition = eye;
  u.color = {1.0f, 0.5f, 0.25f};
  return u;
}

/// The ground point at the center of pixel (x, y).
vec3 groundAt(int x, int y) {
  return {((x + 0.5f) / kSize * 2.0f - 1.0f) * kHalf, 0.0f, ((y + 0.5f) / kSize * 2.0f - 1.0f) * kHalf};
}

template <ShadowLightType L> Image renderGround(Device& device, const ShadowedPhongUniforms& u, const Square& ground) {
  const Pipeline<ShadowedPhongShader<L>> pipeline = device.createPipeline<ShadowedPhongShader<L>>(meshState());
  Image color(Format::RGBA32_FLOAT, kSize, kSize), depth(Format::D32_FLOAT, kSize, kSize);
  CommandBuffer cmd;
  ClearValues clear;
  clear.color[0] = vec4(-1.0f);
  clear.depth = 1.0f;
  cmd.beginRendering(RenderTarget::of(&color, &depth), clear);
  cmd.bindPipeline(pipeline);
  cmd.setUniforms(ShadowedPhongShader<L>{u});
  cmd.bindVertexBuffer(0, ground.vertices);
  cmd.bindIndexBuffer(ground.indices, IndexType::U32);
  cmd.drawIndexed(6);
  cmd.endRendering();
  device.queue().submit(cmd).wait();
  return color;
}

/// The rectangle [x0, x1] x [z0, z1] shrunk (margin > 0) or grown (margin < 0).
bool insideRect(const vec3& p, float x0, float z0, float x1, float z1, float margin) {
  return p.x > x0 + margin && p.x < x1 - margin && p.z > z0 + margin && p.z < z1 - margin;
}

TEST(ShadowedPhong, DirectionalShadowOfASquareOnTheGround) {
  Device device({.threads = 2});
  ShadowMapRenderer shadows(device);
  const Square ground(0.0f, -kHalf, -kHalf, kHalf, kHalf), occluder(1.0f, -0.5f, -0.6f, 0.7f, 0.4f);
  const vec3 direction = normalize(vec3{0.4f, -1.0f, 0.0f});
  ShadowMap map(DirectionalShadowLight{direction, {{-kHalf, 0.0f, -kHalf}, {kHalf, 1.0f, kHalf}}}, {.resolution = 512});
  const std::vector<ShadowCaster> casters{ground.caster(), occluder.caster()};
  shadows.render(map, casters);
  ShadowedPhongUniforms u = topDownUniforms();
  u.light.direction = direction;
  u.shadow2D = map.shadow2D();
  const Image image = renderGround<ShadowLightType::Directional>(device, u, ground);
  u.shadows = false;
  const Image unshadowed = renderGround<ShadowLightType::Directional>(device, u, ground);
  const float shift = -direction.x / direction.y;  // the shadow is the square moved along +x
  const float margin = 4.0f * map.shadow2D().texelWorldPerW + 2.0f * kHalf / kSize;
  int inside = 0, outside = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const vec3 p = groundAt(x, y);
      const vec4 c = image.readColor(x, y), lit = unshadowed.readColor(x, y);
      EXPECT_GT(lit.x, render::kAmbient + 0.5f);
      if (insideRect(p, -0.5f + shift, -0.6f, 0.7f + shift, 0.4f, margin)) {
        ++inside;
        EXPECT_NEAR(c.x, render::kAmbient * u.color.x, 1e-5f) << x << " " << y;
        EXPECT_NEAR(c.z, render::kAmbient * u.color.z, 1e-5f) << x << " " << y;
      } else if (!insideRect(p, -0.5f + shift, -0.6f, 0.7f + shift, 0.4f, -margin)) {
        ++outside;
        EXPECT_NEAR(c.x, lit.x, 1e-5f) << x << " " << y;  // the PCF weights sum to 1 up to rounding
      } else {
        EXPECT_GE(c.x, render::kAmbient * u.color.x - 1e-6f);
        EXPECT_LE(c.x, lit.x + 1e-6f);
      }
    }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 5000);
}

TEST(ShadowedPhong, PointLightShadowOfASquareOnTheGround) {
  Device device({.threads = 2});
  ShadowMapRenderer shadows(device);
  const Square ground(0.0f, -kHalf, -kHalf, kHalf, kHalf), occluder(0.6f, -0.5f, 0.2f, 0.1f, 0.6f);
  const vec3 light{0.1f, 1.2f, 0.2f};
  const ShadowDepthRange range = fitShadowDepthRange(light, {{-kHalf, 0.0f, -kHalf}, {kHalf, 1.0f, kHalf}});
  ShadowMap map(PointShadowLight{light, range.zNear, range.zFar}, {.resolution = 256});
  const std::vector<ShadowCaster> casters{ground.caster(), occluder.caster()};
  shadows.render(map, casters);
  ShadowedPhongUniforms u = topDownUniforms();
  u.light.position = light;
  u.shadowCube = map.shadowCube();
  const Image image = renderGround<ShadowLightType::Point>(device, u, ground);
  const float scale = light.y / (light.y - 0.6f);  // the occluder's shadow grows by this from the light
  const auto shadowX = [&](float x) { return light.x + (x - light.x) * scale; };
  const auto shadowZ = [&](float z) { return light.z + (z - light.z) * scale; };
  const float margin = 4.0f * u.shadowCube.texelSize * light.y + 2.0f * kHalf / kSize;
  int inside = 0, outside = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const vec3 p = groundAt(x, y);
      const vec4 c = image.readColor(x, y);
      const bool in = insideRect(p, shadowX(-0.5f), shadowZ(0.2f), shadowX(0.1f), shadowZ(0.6f), margin);
      const bool out = !insideRect(p, shadowX(-0.5f), shadowZ(0.2f), shadowX(0.1f), shadowZ(0.6f), -margin);
      if (in) {
        ++inside;
        EXPECT_NEAR(c.x, render::kAmbient * u.color.x, 1e-5f) << x << " " << y;
      } else if (out) {
        ++outside;
        EXPECT_GT(c.x, render::kAmbient * u.color.x + 0.05f) << x << " " << y;
      }
    }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 5000);
}

TEST(ShadowedPhong, GrazingSunLeavesNoAcneWithBiasAndAcneWithout) {
  Device device({.threads = 2});
  ShadowMapRenderer shadows(device);
  const Square ground(0.0f, -kHalf, -kHalf, kHalf, kHalf);
  const std::vector<ShadowCaster> casters{ground.caster()};
  const vec3 direction = normalize(vec3{0.98f, -0.17f, 0.1f});  // 80 degrees from the normal
  const Bounds bounds{{-kHalf, 0.0f, -kHalf}, {kHalf, 0.0f, kHalf}};
  for (bool biased : {true, false}) {
    ShadowMapSettings settings{.resolution = 256};
    if (!biased) settings = {.resolution = 256, .constantBias = 0.0f, .slopeBias = 0.0f, .normalOffset = 0.0f};
    ShadowMap map(DirectionalShadowLight{direction, bounds}, settings);
    shadows.render(map, casters);
    ShadowedPhongUniforms u = topDownUniforms();
    u.light.direction = direction;
    u.shadow2D = map.shadow2D();
    const Image image = renderGround<ShadowLightType::Directional>(device, u, ground);
    u.shadows = false;
    const Image lit = renderGround<ShadowLightType::Directional>(device, u, ground);
    int darker = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        if (image.readColor(x, y).x < lit.readColor(x, y).x - 1e-5f) ++darker;
    if (biased) EXPECT_EQ(darker, 0);
    else EXPECT_GT(darker, kSize * kSize / 5);
  }
}

TEST(ShadowedPhong, FogBlendsTheLitColorByTheFormula) {
  Device device({.threads = 2});
  const Square ground(0.0f, -kHalf, -kHalf, kHalf, kHalf);
  ShadowedPhongUniforms u = topDownUniforms();
  u.shadows = false;
  const Image clear = renderGround<ShadowLightType::Directional>(device, u, ground);
  for (const FogSettings& fog : {FogSettings{.mode = FogMode::Linear, .color = {0.3f, 0.6f, 0.9f}, .start = 9.5f, .end = 11.0f},
                                 FogSettings{.mode = FogMode::Exp, .color = {0.3f, 0.6f, 0.9f}, .density = 0.08f},
                                 FogSettings{.mode = FogMode::Exp2, .color = {0.3f, 0.6f, 0.9f}, .density = 0.09f}}) {
    u.fog = fog;
    const Image fogged = renderGround<ShadowLightType::Directional>(device, u, ground);
    for (int y = 0; y < kSize; y += 5)
      for (int x = 0; x < kSize; x += 5) {
        const double c = length(groundAt(x, y) - u.cameraPosition);  // radial eye distance
        double f = fog.mode == FogMode::Linear ? (fog.end - c) / (fog.end - fog.start)
                   : fog.mode == FogMode::Exp  ? std::exp(-fog.density * c)
                                               : std::exp(-std::pow(fog.density * c, 2.0));
        f = std::clamp(f, 0.0, 1.0);
        const vec4 a = clear.readColor(x, y), b = fogged.readColor(x, y);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(b[k], f * a[k] + (1.0 - f) * fog.color[k], 1e-4) << int(fog.mode) << " " << x << " " << y;
      }
  }
}

}  // namespace
}  // namespace softgpu
