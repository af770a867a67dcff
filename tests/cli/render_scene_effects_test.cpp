// End-to-end tests of the scene options --shadows, --fog and --motion-blur on glTF files
// written by the test: a ground quad with a floating quad over it under a directional
// KHR_lights_punctual light (the shadow is where the closed form puts it), and a quad whose
// animation slides it sideways (motion blur gives its edge intermediate values).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u,
                        b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

template <class T> void append(std::vector<std::uint8_t>& out, std::initializer_list<T> values) {
  for (T v : values) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
  }
}

/// The buffer every scene here shares: a unit quad in z = 0 facing +z (positions, normals,
/// uint16 indices), then animation times 0, 1 and translations (0,0,0), (1,0,0).
std::string quadBufferJson() {
  std::vector<std::uint8_t> b;
  append<float>(b, {-0.5f, -0.5f, 0.0f, 0.5f, -0.5f, 0.0f, 0.5f, 0.5f, 0.0f, -0.5f, 0.5f, 0.0f});  // 0: 48 bytes
  append<float>(b, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});                                        // 48: 48
  append<std::uint16_t>(b, {0, 1, 2, 0, 2, 3});                                                  // 96: 12
  append<float>(b, {0.0f, 1.0f});                                                                // 108: 8
  append<float>(b, {0, 0, 0, 1, 0, 0});                                                          // 116: 24
  return R"("buffers":[{"byteLength":)" + std::to_string(b.size()) +
         R"(,"uri":"data:application/octet-stream;base64,)" + base64(b) + R"("}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":48},
    {"buffer":0,"byteOffset":96,"byteLength":12},{"buffer":0,"byteOffset":108,"byteLength":8},
    {"buffer":0,"byteOffset":116,"byteLength":24}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-0.5,-0.5,0],"max":[0.5,0.5,0]},
    {"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"},
    {"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"},
    {"bufferView":3,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},
    {"bufferView":4,"componentType":5126,"count":2,"type":"VEC3"}],
  "meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2}]}])";
}

constexpr float kPi = std::numbers::pi_v<float>;
/// The camera of the shadow scene: at (0, 3, 6) looking at the origin (pitched down by atan(1/2)).
const float kPitch = std::atan(0.5f);
constexpr float kFov = 0.8f;

/// Ground quad scaled to 8 x 8 in y = 0 facing up, a unit quad over it at y = 1, a directional
/// light straight down (its shadow on the ground: |x|, |z| <= 0.5) and the camera.
std::string shadowSceneJson() {
  const std::string up = "[" + std::to_string(-std::sin(kPi / 4)) + ",0,0," + std::to_string(std::cos(kPi / 4)) + "]";
  const std::string pitch = "[" + std::to_string(-std::sin(kPitch / 2)) + ",0,0," + std::to_string(std::cos(kPitch / 2)) + "]";
  return R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],
  "extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional"}]}},
  "scene":0,"scenes":[{"nodes":[0,1,2,3]}],
  "nodes":[{"mesh":0,"rotation":)" + up + R"(,"scale":[8,8,8]},{"mesh":0,"rotation":)" + up + R"(,"translation":[0,1,0]},
    {"rotation":)" + up + R"(,"extensions":{"KHR_lights_punctual":{"light":0}}},
    {"camera":0,"translation":[0,3,6],"rotation":)" + pitch + R"(}],
  "cameras":[{"type":"perspective","perspective":{"yfov":)" + std::to_string(kFov) + R"(,"znear":0.1,"zfar":100}}],
  )" + quadBufferJson() + "}";
}

/// The pixel (64 x 64) where the shadow scene's camera sees ground point (x, 0, z).
std::pair<int, int> groundPixel(float x, float z) {
  // View space: translate by -eye, then rotate by -pitch about x (the inverse of the camera's).
  const float py = 0.0f - 3.0f, pz = z - 6.0f;
  const float c = std::cos(kPitch), s = std::sin(kPitch);
  const float vy = py * c - pz * s, vz = py * s + pz * c;
  const float t = std::tan(kFov / 2);
  const float ndcX = x / (-vz * t), ndcY = vy / (-vz * t);
  return {static_cast<int>((ndcX + 1) * 32), static_cast<int>((1 - ndcY) * 32)};
}

using RenderSceneEffects = CliTest;

TEST_F(RenderSceneEffects, ShadowsDarkenTheClosedFormShadowOnly) {
  writeFile(dir / "shadow.gltf", shadowSceneJson());
  for (const char* mode : {"on", "off"}) {
    const RunResult r = run({"render", "shadow.gltf", "--size", "64x64", "--shading", "phong", "--shadows", mode, "-o",
                             std::string(mode) + ".png"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  ASSERT_EQ(run({"render", "shadow.gltf", "--size", "64x64", "--shading", "phong", "-o", "default.png"}).exitCode, 0);
  const RgbImage on = readPng(dir / "on.png"), off = readPng(dir / "off.png"), byDefault = readPng(dir / "default.png");
  ASSERT_FALSE(on.empty());
  ASSERT_FALSE(off.empty());
  for (auto [x, z] : {std::pair{0.0f, 0.3f}, {0.25f, 0.1f}}) {
    const auto [px, py] = groundPixel(x, z);
    EXPECT_LT(on.at(px, py)[0] + 100, off.at(px, py)[0]) << "shadowed ground at " << x << "," << z;
    EXPECT_NEAR(on.at(px, py)[0], 0.1 * 255, 1.5);
    EXPECT_EQ(byDefault.at(px, py)[0], on.at(px, py)[0]) << "shadows are on by default with a scene light";
  }
  for (auto [x, z] : {std::pair{2.0f, 1.0f}, {0.0f, 1.5f}, {-1.5f, 0.0f}}) {
    const auto [px, py] = groundPixel(x, z);
    EXPECT_EQ(std::memcmp(on.at(px, py), off.at(px, py), 3), 0) << "lit ground at " << x << "," << z;
    EXPECT_GT(off.at(px, py)[0], 190);
  }
}

TEST_F(RenderSceneEffects, FogBlendsFarPixelsTowardsTheFogColor) {
  writeFile(dir / "shadow.gltf", shadowSceneJson());
  ASSERT_EQ(run({"render", "shadow.gltf", "--size", "64x64", "--shading", "phong", "--shadows", "off", "-o", "clear.png"}).exitCode, 0);
  const RunResult r = run({"render", "shadow.gltf", "--size", "64x64", "--shading", "phong", "--shadows", "off", "--fog", "exp",
                           "--fog-density", "0.2", "--fog-color", "0,0,1", "-o", "fog.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RgbImage clear = readPng(dir / "clear.png"), fog = readPng(dir / "fog.png");
  const float x = 2.0f, z = -3.0f;  // a far ground point
  const auto [px, py] = groundPixel(x, z);
  const float distance = std::sqrt(x * x + 9.0f + (z - 6.0f) * (z - 6.0f));
  const float f = std::exp(-0.2f * distance);
  // The pixel center is not exactly the point: allow the fog factor's change over a pixel.
  EXPECT_NEAR(fog.at(px, py)[0], clear.at(px, py)[0] * f, 3.0);
  EXPECT_NEAR(fog.at(px, py)[2], clear.at(px, py)[2] * f + 255.0f * (1.0f - f), 3.0);
}

TEST_F(RenderSceneEffects, PbrShadowsAndFogToo) {
  writeFile(dir / "shadow.gltf", shadowSceneJson());
  for (const char* mode : {"on", "off"}) {
    const RunResult r = run({"render", "shadow.gltf", "--size", "64x64", "--shadows", mode, "-o", std::string(mode) + ".png"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const RunResult fogged = run({"render", "shadow.gltf", "--size", "64x64", "--shadows", "off", "--fog", "exp",
                                "--fog-density", "0.5", "--fog-color", "0,0,1", "-o", "fog.png"});
  ASSERT_EQ(fogged.exitCode, 0) << fogged.err;
  const RgbImage on = readPng(dir / "on.png"), off = readPng(dir / "off.png"), fog = readPng(dir / "fog.png");
  ASSERT_FALSE(on.empty());
  const auto [sx, sy] = groundPixel(0.0f, 0.3f);
  // The default material is a rough metal, lit mostly by the default sky: a smaller step.
  EXPECT_LT(on.at(sx, sy)[0] + 15, off.at(sx, sy)[0]) << "pbr (the glTF default) shadows the ground under the box";
  const auto [lx, ly] = groundPixel(2.0f, 1.0f);
  EXPECT_EQ(std::memcmp(on.at(lx, ly), off.at(lx, ly), 3), 0) << "lit ground is unchanged";
  const auto [fx, fy] = groundPixel(2.0f, -3.0f);  // far ground: mostly fog
  EXPECT_GT(fog.at(fx, fy)[2], off.at(fx, fy)[2] + 40);
  EXPECT_LT(fog.at(fx, fy)[0] + 40, off.at(fx, fy)[0]);
}

TEST_F(RenderSceneEffects, MotionBlurGivesAMovingEdgeIntermediateValues) {
  // A unit quad sliding from x = 0 to x = 1 over one second, an orthographic camera showing
  // x, y in [-2, 2] (16 pixels per unit), unlit white on black.
  writeFile(dir / "slide.gltf", R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
    "nodes":[{"mesh":0},{"camera":0,"translation":[0,0,5]}],
    "cameras":[{"type":"orthographic","orthographic":{"xmag":2,"ymag":2,"znear":0.1,"zfar":100}}],
    "animations":[{"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}],
      "samplers":[{"input":3,"output":4,"interpolation":"LINEAR"}]}],
    )" + quadBufferJson() + "}");
  const std::vector<std::string> common{"render", "slide.gltf", "--size", "64x64", "--shading", "unlit"};
  auto withArgs = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(run(withArgs({"-o", "sharp.png"})).exitCode, 0);
  ASSERT_EQ(run(withArgs({"--time", "0.5", "-o", "half.png"})).exitCode, 0);
  const RunResult r = run(withArgs({"--motion-blur", "9", "--shutter", "1", "-o", "blur.png"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const RunResult frames = run(withArgs({"--motion-blur", "5", "--shutter", "0.5", "--frames", "0-1", "--fps", "2",
                                         "-o", "f%d.png"}));
  ASSERT_EQ(frames.exitCode, 0) << frames.err;
  const RgbImage sharp = readPng(dir / "sharp.png"), blur = readPng(dir / "blur.png");
  const RgbImage f0 = readPng(dir / "f0.png"), f1 = readPng(dir / "f1.png"), half = readPng(dir / "half.png");
  ASSERT_FALSE(sharp.empty());
  ASSERT_FALSE(blur.empty());
  const int row = 32;
  // --time 0.5 samples the animation halfway: the quad spans x in [0, 1] instead of [-0.5, 0.5].
  ASSERT_FALSE(half.empty());
  EXPECT_EQ(sharp.at(28, row)[0], 255);  // x = -0.22
  EXPECT_EQ(half.at(28, row)[0], 0);
  EXPECT_EQ(sharp.at(44, row)[0], 0);    // x = 0.78
  EXPECT_EQ(half.at(44, row)[0], 255);
  // World x = 1 (pixel 48): outside the quad at t = 0, inside for the second half of the shutter.
  EXPECT_EQ(sharp.at(48, row)[0], 0);
  EXPECT_GT(blur.at(48, row)[0], 60);
  EXPECT_LT(blur.at(48, row)[0], 200);
  // World x = 0.75 (pixel 44): covered from t = 0.25 on: brighter than x = 1.
  EXPECT_GT(blur.at(44, row)[0], blur.at(48, row)[0]);
  // Left of the start x = -0.5: never covered; x = 0.53 (pixel 40): all but the first sample.
  EXPECT_EQ(blur.at(20, row)[0], 0);
  EXPECT_GT(blur.at(40, row)[0], 235);
  EXPECT_LT(blur.at(40, row)[0], 255);
  // --frames with blur: frame 1 (t = 0.5, shutter to 1) is the quad from x = 0.5 on, blurred.
  ASSERT_FALSE(f0.empty());
  ASSERT_FALSE(f1.empty());
  EXPECT_GT(f1.at(48, row)[0], 200);  // x = 1 covered from t = 0.5 on
  EXPECT_GT(f1.at(34, row)[0], 60);   // x = 0.16: covered until t = 0.66 only
  EXPECT_LT(f1.at(34, row)[0], 160);
  EXPECT_GT(f0.at(42, row)[0], 0);    // x = 0.625: covered from t = 0.125 on
  EXPECT_LT(f0.at(42, row)[0], 255);
}

}  // namespace
}  // namespace softgpu::clitest
