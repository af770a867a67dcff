// SceneRenderer's PBR mode on scenes built in code: a plane under one KHR_lights_punctual
// directional light with no image-based light, each pixel checked against the glTF BRDF
// (GGX, height-correlated Smith, Schlick) written out here in double; vertex colors; the
// settings' errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <numbers>

#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/render/scene_renderer.hpp"
#include "support/small_environment.hpp"

namespace softgpu::render {
namespace {

constexpr int kSize = 48;
constexpr double kFovY = 42.0 * std::numbers::pi / 180.0;
constexpr double kEyeZ = 3.0;
constexpr double kLightTilt = 0.6;  // radians about x: the light shines along (0, sin, -cos)
constexpr double kLux = 2.5;

struct PlaneMaterial {
  dvec3 base{0.8, 0.35, 0.2};
  double metallic = 0.3, roughness = 0.45;
};

/// A 40 x 40 plane at z = 0 facing +z (fills the view), material 0, plus a light node.
scene::Scene litPlane(const PlaneMaterial& mat, bool vertexColors) {
  scene::Scene s;
  scene::PbrMaterial m;
  m.baseColorFactor = {1.0f, 1.0f, 1.0f, 1.0f};
  const vec3 base(mat.base);
  if (!vertexColors) m.baseColorFactor = vec4(base, 1.0f);
  m.metallicFactor = static_cast<float>(mat.metallic);
  m.roughnessFactor = static_cast<float>(mat.roughness);
  s.materials.push_back(m);
  scene::Primitive p;
  p.positions = {{-20.0f, -20.0f, 0.0f}, {20.0f, -20.0f, 0.0f}, {20.0f, 20.0f, 0.0f}, {-20.0f, 20.0f, 0.0f}};
  p.normals.assign(4, vec3{0.0f, 0.0f, 1.0f});
  if (vertexColors) p.colors.assign(4, vec4{base, 1.0f});
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = 0;
  p.bounds = {{-20.0f, -20.0f, 0.0f}, {20.0f, 20.0f, 0.0f}};
  s.meshes.push_back({"plane", {std::move(p)}, {}});
  scene::Node mesh;
  mesh.mesh = 0;
  s.nodes.push_back(mesh);
  scene::Light light;
  light.intensity = static_cast<float>(kLux);
  s.lights.push_back(light);
  scene::Node lightNode;
  lightNode.light = 0;
  lightNode.rotation = quat{static_cast<float>(std::sin(kLightTilt / 2)), 0.0f, 0.0f,
                            static_cast<float>(std::cos(kLightTilt / 2))};
  s.nodes.push_back(lightNode);
  s.roots = {0, 1};
  return s;
}

SceneRenderSettings pbrSettings() {
  SceneRenderSettings s;
  s.width = s.height = kSize;
  s.pbr.enabled = true;
  s.pbr.environment = nullptr;  // no image-based light: the light alone
  s.pbr.toneMap = ToneMapOperator::None;
  return s;
}

SceneViewCamera camera() {
  Camera c;
  c.eye = {0.0f, 0.0f, static_cast<float>(kEyeZ)};
  c.target = vec3{0.0f};
  c.fovYDegrees = static_cast<float>(kFovY * 180.0 / std::numbers::pi);
  c.zNear = 0.1f;
  c.zFar = 100.0f;
  return lookAtViewCamera(c);
}

/// glTF 2.0 Appendix B for one directional light, in double: the linear radiance at the
/// point of the plane seen through the center of pixel (px, py).
dvec3 expectedRadiance(const PlaneMaterial& m, int px, int py) {
  const double t = std::tan(kFovY / 2.0);
  const dvec3 ray = normalize(dvec3((2.0 * (px + 0.5) / kSize - 1.0) * t, (1.0 - 2.0 * (py + 0.5) / kSize) * t, -1.0));
  const dvec3 eye(0.0, 0.0, kEyeZ);
  const dvec3 hit = eye + ray * (-kEyeZ / ray.z);
  const dvec3 n(0.0, 0.0, 1.0), v = normalize(eye - hit);
  const dvec3 l(0.0, -std::sin(kLightTilt), std::cos(kLightTilt));
  const dvec3 h = normalize(l + v);
  const double nl = dot(n, l), nv = dot(n, v), nh = dot(n, h), vh = dot(v, h);
  const double a = m.roughness * m.roughness, a2 = a * a;
  const double dd = nh * nh * (a2 - 1.0) + 1.0;
  const double d = a2 / (std::numbers::pi * dd * dd);
  const double vis = 0.5 / (nl * std::sqrt(nv * nv * (1.0 - a2) + a2) + nv * std::sqrt(nl * nl * (1.0 - a2) + a2));
  const dvec3 f0 = dvec3(0.04) * (1.0 - m.metallic) + m.base * m.metallic;
  const dvec3 fresnel = f0 + (dvec3(1.0) - f0) * std::pow(1.0 - vh, 5.0);
  const dvec3 cdiff = m.base * (1.0 - m.metallic);
  const dvec3 brdf = (dvec3(1.0) - fresnel) * cdiff / std::numbers::pi + fresnel * (d * vis);
  return brdf * (kLux * nl);
}

double srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

void expectClosedForm(bool vertexColors) {
  const PlaneMaterial m;
  const scene::Scene s = litPlane(m, vertexColors);
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderer renderer(device, s, pbrSettings());
  renderer.renderFrame(camera());
  int checked = 0;
  for (int py = 2; py < kSize; py += 7)
    for (int px = 3; px < kSize; px += 7) {
      const dvec3 e = expectedRadiance(m, px, py);
      const std::uint8_t* p = reinterpret_cast<const std::uint8_t*>(renderer.color().texel(px, py));
      for (int c = 0; c < 3; ++c) {
        ASSERT_LT(e[c], 1.0) << "keep the expected values below the clamp";
        EXPECT_NEAR(p[c], 255.0 * srgb(e[c]), 1.5) << "pixel " << px << "," << py << " channel " << c;
      }
      ++checked;
    }
  EXPECT_GT(checked, 40);
}

TEST(SceneRendererPbr, PlaneUnderOneDirectionalLightMatchesTheGltfBrdf) { expectClosedForm(false); }

TEST(SceneRendererPbr, VertexColorsMultiplyTheBaseColor) { expectClosedForm(true); }

TEST(SceneRendererPbr, EnvironmentLightAddsToTheDirectLight) {
  const scene::Scene s = litPlane(PlaneMaterial{}, false);
  Device device{DeviceOptions{.threads = 2}};
  const Environment sky = test_support::smallUniformEnvironment(vec3(0.2f));
  SceneRenderSettings lit = pbrSettings();
  SceneRenderer direct(device, s, lit);
  lit.pbr.environment = &sky;
  SceneRenderer withSky(device, s, lit);
  direct.renderFrame(camera());
  withSky.renderFrame(camera());
  const auto* a = reinterpret_cast<const std::uint8_t*>(direct.color().texel(kSize / 2, kSize / 2));
  const auto* b = reinterpret_cast<const std::uint8_t*>(withSky.color().texel(kSize / 2, kSize / 2));
  for (int c = 0; c < 3; ++c) EXPECT_GT(b[c], a[c] + 5) << "channel " << c;
}

TEST(SceneRendererPbr, BadExposureAndIntensityAreApiErrors) {
  const scene::Scene s = litPlane(PlaneMaterial{}, false);
  Device device{DeviceOptions{.threads = 1}};
  for (float exposure : {0.0f, -1.0f, std::numeric_limits<float>::infinity(), std::nanf("")}) {
    SceneRenderSettings settings = pbrSettings();
    settings.pbr.exposure = exposure;
    EXPECT_THROW(SceneRenderer(device, s, settings), ApiError) << exposure;
  }
  SceneRenderSettings settings = pbrSettings();
  settings.pbr.environmentIntensity = -1.0f;
  EXPECT_THROW(SceneRenderer(device, s, settings), ApiError);
}

}  // namespace
}  // namespace softgpu::render
