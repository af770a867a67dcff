// SceneRenderer's scene lights, shadows and fog on scenes built in code: a box floating over
// a ground plane under a KHR_lights_punctual light straight down shadows the square under it
// (closed form) and leaves lit pixels bit for bit as without shadows; fog at a far plane
// follows OpenGL's formula; the PBR mode shadows its first light and fogs its radiance; bad
// shadow and fog settings are ApiErrors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/render/scene_renderer.hpp"
#include "support/small_environment.hpp"

namespace softgpu::render {
namespace {

constexpr int kSize = 96;

/// -90 degrees about x: +z -> +y, -z -> -y.
const quat kFaceUp{-std::sin(std::numbers::pi_v<float> / 4.0f), 0.0f, 0.0f, std::cos(std::numbers::pi_v<float> / 4.0f)};

/// An axis-aligned box of half size h around the origin, outward normals, CCW from outside.
scene::Primitive box(float h) {
  scene::Primitive p;
  const vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (float sign : {1.0f, -1.0f}) {
      const vec3 n = axes[a] * sign;
      const vec3 u = axes[(a + 1) % 3] * sign, v = cross(n, u);
      const auto base = static_cast<std::uint32_t>(p.positions.size());
      for (auto [su, sv] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        p.positions.push_back((n + u * su + v * sv) * h);
        p.normals.push_back(n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.indices.push_back(base + i);
    }
  p.bounds = {vec3(-h), vec3(h)};
  return p;
}

scene::Primitive square(float side) {
  const float h = side * 0.5f;
  scene::Primitive p;
  p.positions = {{-h, -h, 0.0f}, {h, -h, 0.0f}, {h, h, 0.0f}, {-h, h, 0.0f}};
  p.normals.assign(4, vec3{0.0f, 0.0f, 1.0f});
  p.indices = {0, 1, 2, 0, 2, 3};
  p.bounds = {{-h, -h, 0.0f}, {h, h, 0.0f}};
  return p;
}

int addNode(scene::Scene& s, scene::Node n) {
  s.nodes.push_back(std::move(n));
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  return static_cast<int>(s.nodes.size()) - 1;
}

int addMesh(scene::Scene& s, scene::Primitive p, vec3 translation, quat rotation = {}) {
  s.meshes.push_back({"m", {std::move(p)}, {}});
  scene::Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  n.translation = translation;
  n.rotation = rotation;
  return addNode(s, n);
}

/// Ground y = 0 (8 x 8, facing up), a unit box over it from y = 1 to 2, and a directional
/// light shining straight down: the box's shadow on the ground is exactly |x|, |z| <= 0.5.
scene::Scene groundBoxScene() {
  scene::Scene s;
  addMesh(s, square(8.0f), vec3{0.0f}, kFaceUp);
  addMesh(s, box(0.5f), {0.0f, 1.5f, 0.0f});
  s.lights.push_back({});  // directional, white
  scene::Node light;
  light.light = 0;
  light.rotation = kFaceUp;  // the node's -z (where the light shines) becomes -y
  light.translation = {3.0f, 5.0f, 0.0f};
  addNode(s, light);
  return s;
}

const Camera kCamera = [] {
  Camera c;
  c.eye = {0.0f, 3.0f, 6.0f};
  c.target = {0.0f, 0.0f, 0.0f};
  c.zNear = 0.1f;
  c.zFar = 100.0f;
  return c;
}();

/// The pixel that shows world point p through the camera (window y down).
std::pair<int, int> pixelOf(const SceneViewCamera& camera, vec3 p) {
  const vec4 clip = projectionMatrix(camera.lens, 1.0f, DepthMode::Reverse) * camera.view * vec4(p, 1.0f);
  const float x = (clip.x / clip.w + 1.0f) * 0.5f * kSize, y = (1.0f - clip.y / clip.w) * 0.5f * kSize;
  return {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
}

std::array<std::uint8_t, 4> pixel(const Image& image, std::pair<int, int> xy) {
  std::array<std::uint8_t, 4> p;
  std::memcpy(p.data(), image.texel(xy.first, xy.second), 4);
  return p;
}

Image renderGroundBox(SceneRenderSettings::Shadows shadows, ShadingMode mode = ShadingMode::Phong) {
  const scene::Scene s = groundBoxScene();
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderSettings settings;
  settings.width = settings.height = kSize;
  settings.shading = mode;
  settings.shadows = shadows;
  settings.shadowResolution = 512;  // 64 texels per unit: the tested points are >= 0.1 from the edges
  SceneRenderer renderer(device, s, settings);
  renderer.renderFrame(lookAtViewCamera(kCamera));
  return renderer.color();
}

TEST(SceneShadows, BoxShadowsTheGroundUnderItAndLeavesLitPixelsUnchanged) {
  using Shadows = SceneRenderSettings::Shadows;
  const Image on = renderGroundBox(Shadows::On), off = renderGroundBox(Shadows::Off);
  const Image automatic = renderGroundBox(Shadows::Auto);
  const SceneViewCamera camera = lookAtViewCamera(kCamera);
  // Ground points seen past the box: in its shadow, and well outside it.
  for (vec3 shadowed : {vec3{0.0f, 0.0f, 0.35f}, vec3{-0.3f, 0.0f, 0.3f}, vec3{0.3f, 0.0f, 0.1f}}) {
    const auto xy = pixelOf(camera, shadowed);
    // Light straight down on an upward face: lit 0.1 + 0.7 + specular, shadowed the ambient 0.1.
    EXPECT_NEAR(pixel(on, xy)[0], 0.1 * 255.0, 1.0) << shadowed.x << "," << shadowed.z;
    EXPECT_GE(pixel(off, xy)[0], 0.8 * 255.0 - 1.0);
    EXPECT_EQ(pixel(automatic, xy), pixel(on, xy)) << "a scene with a light has shadows by default";
  }
  for (vec3 lit : {vec3{2.0f, 0.0f, 1.0f}, vec3{-1.5f, 0.0f, 2.0f}, vec3{0.0f, 0.0f, 1.2f}}) {
    const auto xy = pixelOf(camera, lit);
    EXPECT_EQ(pixel(on, xy), pixel(off, xy)) << lit.x << "," << lit.z;
    EXPECT_GE(pixel(on, xy)[0], 0.8 * 255.0 - 1.0);
  }
}

TEST(SceneShadows, FlatModeShadowsToo) {
  using Shadows = SceneRenderSettings::Shadows;
  const Image on = renderGroundBox(Shadows::On, ShadingMode::Flat), off = renderGroundBox(Shadows::Off, ShadingMode::Flat);
  const auto xy = pixelOf(lookAtViewCamera(kCamera), {0.0f, 0.0f, 0.35f});
  EXPECT_LT(pixel(on, xy)[0] + 100, pixel(off, xy)[0]);
}

TEST(SceneShadows, SpotAndPointLightsCastTheBoxShadow) {
  for (scene::Light::Type type : {scene::Light::Type::Spot, scene::Light::Type::Point}) {
    scene::Scene s = groundBoxScene();
    s.lights[0].type = type;
    s.lights[0].outerConeAngle = 1.2f;
    s.lights[0].innerConeAngle = 1.1f;
    s.nodes.back().translation = {0.0f, 6.0f, 0.0f};  // straight over the box
    Device device{DeviceOptions{.threads = 2}};
    SceneRenderSettings settings;
    settings.width = settings.height = kSize;
    settings.shadowResolution = 512;
    const SceneViewCamera camera = lookAtViewCamera(kCamera);
    const auto under = pixelOf(camera, {0.0f, 0.0f, 0.3f}), away = pixelOf(camera, {0.0f, 0.0f, 1.5f});
    SceneRenderer renderer(device, s, settings);
    renderer.renderFrame(camera);
    const auto shadowed = pixel(renderer.color(), under)[0], lit = pixel(renderer.color(), away)[0];
    // From (0, 6, 0) the box (y 1..2) shadows |x|, |z| <= 0.5 * 6 / 4 = 0.75 on the ground.
    EXPECT_NEAR(shadowed, 0.1 * 255.0, 1.0) << static_cast<int>(type);
    EXPECT_GT(lit, 150) << static_cast<int>(type);
  }
}

TEST(SceneShadows, DefaultLightGetsADirectionalShadowWhenAskedFor) {
  scene::Scene s = groundBoxScene();
  s.lights.clear();
  s.nodes.pop_back();
  s.roots.pop_back();
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderSettings settings;
  settings.width = settings.height = kSize;
  settings.shadowResolution = 512;
  const SceneViewCamera camera = lookAtViewCamera(kCamera);
  // The view-space light straight down the world's -y: view = rotation only here.
  settings.lightDir = linearPart(camera.view) * vec3{0.0f, 1.0f, 0.0f};
  const auto under = pixelOf(camera, {0.0f, 0.0f, 0.35f});
  settings.shadows = SceneRenderSettings::Shadows::Auto;  // no scene light: no shadow
  SceneRenderer noShadow(device, s, settings);
  noShadow.renderFrame(camera);
  settings.shadows = SceneRenderSettings::Shadows::On;
  SceneRenderer shadow(device, s, settings);
  shadow.renderFrame(camera);
  EXPECT_GE(pixel(noShadow.color(), under)[0], 0.8 * 255.0 - 1.0);
  EXPECT_NEAR(pixel(shadow.color(), under)[0], 0.1 * 255.0, 1.0);
}

TEST(SceneFog, FarPlaneFollowsTheFogFormula) {
  scene::Scene s;
  addMesh(s, square(100.0f), {0.0f, 0.0f, -20.0f});
  Camera c;
  c.eye = {0.0f, 0.0f, 0.0f};
  c.target = {0.0f, 0.0f, -1.0f};
  c.zFar = 1000.0f;
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderSettings settings;
  settings.width = settings.height = kSize;
  SceneRenderer clear(device, s, settings);
  clear.renderFrame(lookAtViewCamera(c));
  const auto base = pixel(clear.color(), {kSize / 2, kSize / 2});
  struct Case {
    FogMode mode;
    float start, end, density;
  };
  for (const Case& fc : {Case{FogMode::Linear, 5.0f, 30.0f, 1.0f}, Case{FogMode::Exp, 0.0f, 1.0f, 0.04f},
                         Case{FogMode::Exp2, 0.0f, 1.0f, 0.05f}}) {
    settings.fog = {.mode = fc.mode, .color = {0.2f, 0.4f, 0.9f}, .start = fc.start, .end = fc.end, .density = fc.density};
    SceneRenderer fogged(device, s, settings);
    fogged.renderFrame(lookAtViewCamera(c));
    const float d = 20.0f;  // the center pixel's distance (its offset from the axis is < 1e-4)
    const float f = fc.mode == FogMode::Linear ? (fc.end - d) / (fc.end - fc.start)
                    : fc.mode == FogMode::Exp  ? std::exp(-fc.density * d)
                                               : std::exp(-(fc.density * d) * (fc.density * d));
    const auto p = pixel(fogged.color(), {kSize / 2, kSize / 2});
    for (int k = 0; k < 3; ++k) {
      const float expected = (base[k] / 255.0f) * f + settings.fog.color[k] * (1.0f - f);
      EXPECT_NEAR(p[k] / 255.0f, expected, 1.5f / 255.0f) << static_cast<int>(fc.mode) << " channel " << k;
    }
  }
}

SceneRenderSettings pbrSettings(const Environment* environment) {
  SceneRenderSettings settings;
  settings.width = settings.height = kSize;
  settings.shadowResolution = 512;
  settings.pbr.enabled = true;
  settings.pbr.environment = environment;
  settings.pbr.toneMap = ToneMapOperator::None;
  return settings;
}

Image renderPbr(const scene::Scene& s, const SceneRenderSettings& settings, const Camera& camera = kCamera) {
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderer renderer(device, s, settings);
  renderer.renderFrame(lookAtViewCamera(camera));
  return renderer.color();
}

TEST(ScenePbrShadows, FirstLightIsShadowedAndTheEnvironmentIsNot) {
  const Environment sky = test_support::smallUniformEnvironment(vec3(0.15f));
  scene::Scene s = groundBoxScene();
  scene::PbrMaterial matte;  // white, rough, not metal (the glTF default material is metal)
  matte.baseColorFactor = {0.8f, 0.8f, 0.8f, 1.0f};
  matte.metallicFactor = 0.0f;
  matte.roughnessFactor = 0.8f;
  s.materials.push_back(matte);
  for (scene::SceneMesh& m : s.meshes) m.primitives[0].material = 0;
  s.lights[0].intensity = 3.0f;
  SceneRenderSettings settings = pbrSettings(&sky);
  settings.shadows = SceneRenderSettings::Shadows::Off;
  const Image off = renderPbr(s, settings);
  settings.shadows = SceneRenderSettings::Shadows::Auto;  // the scene has a light: on
  const Image on = renderPbr(s, settings);
  // The same scene without its light: what the environment alone gives.
  scene::Scene dark = s;
  dark.lights.clear();
  dark.nodes.pop_back();
  dark.roots.pop_back();
  const Image skyOnly = renderPbr(dark, settings);
  const SceneViewCamera camera = lookAtViewCamera(kCamera);
  for (vec3 shadowed : {vec3{0.0f, 0.0f, 0.35f}, vec3{-0.3f, 0.0f, 0.3f}, vec3{0.3f, 0.0f, 0.1f}}) {
    const auto xy = pixelOf(camera, shadowed);
    EXPECT_EQ(pixel(on, xy), pixel(skyOnly, xy)) << "in the shadow only the environment lights " << shadowed.z;
    EXPECT_GT(pixel(off, xy)[0], pixel(on, xy)[0] + 60);
  }
  for (vec3 lit : {vec3{2.0f, 0.0f, 1.0f}, vec3{-1.5f, 0.0f, 2.0f}, vec3{0.0f, 0.0f, 1.2f}}) {
    const auto xy = pixelOf(camera, lit);
    EXPECT_EQ(pixel(on, xy), pixel(off, xy)) << "lit pixels are bit for bit unshadowed " << lit.x << "," << lit.z;
  }
}

TEST(ScenePbrFog, EmissivePlaneFogsItsRadianceBeforeTheToneCurve) {
  // An emissive black plane, no lights, no environment: the radiance is the emission alone.
  scene::Scene s;
  addMesh(s, square(100.0f), {0.0f, 0.0f, -20.0f});
  scene::PbrMaterial glow;
  glow.baseColorFactor = {0.0f, 0.0f, 0.0f, 1.0f};
  glow.emissiveFactor = {0.6f, 0.3f, 0.1f};
  s.materials.push_back(glow);
  s.meshes[0].primitives[0].material = 0;
  Camera c;
  c.eye = {0.0f, 0.0f, 0.0f};
  c.target = {0.0f, 0.0f, -1.0f};
  c.zFar = 1000.0f;
  SceneRenderSettings settings = pbrSettings(nullptr);
  settings.fog = {.mode = FogMode::Exp, .color = {0.1f, 0.2f, 0.8f}, .density = 0.04f};
  const Image fogged = renderPbr(s, settings, c);
  const float f = std::exp(-0.04f * 20.0f);  // the center pixel's distance is 20
  const auto p = pixel(fogged, {kSize / 2, kSize / 2});
  const auto srgb = [](float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; };
  for (int k = 0; k < 3; ++k) {
    const float radiance = glow.emissiveFactor[k] * f + settings.fog.color[k] * (1.0f - f);
    EXPECT_NEAR(p[k] / 255.0f, srgb(radiance), 1.5f / 255.0f) << "channel " << k;
  }
}

TEST(SceneShadowsAndFog, BadSettingsAreApiErrors) {
  const scene::Scene s = groundBoxScene();
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderSettings settings;
  settings.width = settings.height = 8;
  settings.shadowResolution = 0;
  EXPECT_THROW((SceneRenderer{device, s, settings}), ApiError);
  settings.shadowResolution = 64;
  settings.shadowPcfRadius = 99;
  EXPECT_THROW((SceneRenderer{device, s, settings}), ApiError);
  settings.shadowPcfRadius = 1;
  settings.fog = {.mode = FogMode::Linear, .start = 2.0f, .end = 2.0f};
  EXPECT_THROW((SceneRenderer{device, s, settings}), ApiError);
  settings.fog = {.mode = FogMode::Exp, .density = -1.0f};
  EXPECT_THROW((SceneRenderer{device, s, settings}), ApiError);
}

}  // namespace
}  // namespace softgpu::render
