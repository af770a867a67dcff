// Tests of SceneRenderer on scenes built in code: reverse-Z against standard 24-bit depth on
// nearly coplanar far planes, the draw order and image of coplanar transparent quads over
// frames and camera moves, alpha mask, back-face culling, skinning and morphing against
// the same geometry placed by a node, vertex colors, KHR_texture_transform in the unlit and
// pbr modes, the ids of the id mode, and keepDepth off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <set>

#include "softgpu/device.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/render/scene_renderer.hpp"

namespace softgpu::render {
namespace {

using scene::AlphaMode;

constexpr int kSize = 64;

/// A square of side `side` in the z = 0 plane facing +z (counter-clockwise seen from +z).
scene::Primitive square(float side, int material) {
  const float h = side * 0.5f;
  scene::Primitive p;
  p.positions = {{-h, -h, 0.0f}, {h, -h, 0.0f}, {h, h, 0.0f}, {-h, h, 0.0f}};
  p.normals.assign(4, vec3{0.0f, 0.0f, 1.0f});
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  p.bounds = {{-h, -h, 0.0f}, {h, h, 0.0f}};
  return p;
}

int addMaterial(scene::Scene& s, vec4 color, AlphaMode mode = AlphaMode::Opaque) {
  scene::PbrMaterial m;
  m.baseColorFactor = color;
  m.alphaMode = mode;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size()) - 1;
}

int addMeshNode(scene::Scene& s, scene::Primitive p, vec3 translation = vec3{0.0f}) {
  s.meshes.push_back({"m", {std::move(p)}, {}});
  scene::Node n;
  n.mesh = static_cast<int>(s.meshes.size()) - 1;
  n.translation = translation;
  s.nodes.push_back(n);
  s.roots.push_back(static_cast<int>(s.nodes.size()) - 1);
  return static_cast<int>(s.nodes.size()) - 1;
}

Camera cameraAt(vec3 eye, vec3 target = vec3{0.0f}, float zNear = 0.1f, float zFar = 100.0f) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.zNear = zNear;
  c.zFar = zFar;
  return c;
}

SceneRenderSettings unlitSettings(int size = kSize) {
  SceneRenderSettings s;
  s.width = s.height = size;
  s.shading = ShadingMode::Unlit;
  return s;
}

std::array<std::uint8_t, 4> pixel(const Image& image, int x, int y) {
  std::array<std::uint8_t, 4> p;
  std::memcpy(p.data(), image.texel(x, y), 4);
  return p;
}

std::vector<std::byte> bytes(const Image& image) {
  std::vector<std::byte> b;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) b.insert(b.end(), image.texel(x, y), image.texel(x, y) + 4);
  return b;
}

// --- depth precision -----------------------------------------------------------------------

/// Counts pixels showing the far (green) plane where the near (red) one must win, for two
/// planes 0.01 apart about 1000 units away, tilted so depth varies across the image. The far
/// plane is drawn first, so wherever the depth buffer cannot tell the two apart it stays.
int wrongPixels(DepthMode mode) {
  scene::Scene s;
  const int green = addMaterial(s, {0.0f, 1.0f, 0.0f, 1.0f});
  const int red = addMaterial(s, {1.0f, 0.0f, 0.0f, 1.0f});
  for (auto [material, z] : {std::pair{green, -1000.01f}, std::pair{red, -1000.0f}}) {
    const int node = addMeshNode(s, square(4000.0f, material), {0.0f, 0.0f, z});
    s.nodes[static_cast<std::size_t>(node)].rotation =
        quat{std::sin(0.5f), 0.0f, 0.0f, std::cos(0.5f)};  // 1 radian about x
  }
  // Same rotation about the planes' own centers keeps them parallel, 0.01 apart along z.
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderSettings settings = unlitSettings(128);
  settings.depthMode = mode;
  settings.background = {0.0f, 0.0f, 1.0f};
  SceneRenderer renderer(device, s, settings);
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 0.1f, 10000.0f)));
  int wrong = 0, covered = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const auto p = pixel(renderer.color(), x, y);
      if (p[2] == 255) continue;  // background
      ++covered;
      if (p[1] == 255) ++wrong;
    }
  EXPECT_GT(covered, 128 * 128 / 2) << "the planes should fill most of the view";
  return wrong;
}

TEST(SceneRendererDepth, ReverseZFloatSeparatesPlanesThatZFightInStandard24Bit) {
  const int standard = wrongPixels(DepthMode::Standard);
  const int reverse = wrongPixels(DepthMode::Reverse);
  RecordProperty("standard_wrong_pixels", standard);
  RecordProperty("reverse_wrong_pixels", reverse);
  EXPECT_EQ(reverse, 0);
  // Where the tilted planes are farthest, 0.01 units are far below a D24 step of standard
  // depth, so both round to one value there: measured 1664 wrong pixels of 16384 (10%);
  // reverse-Z float depth gets every pixel right.
  EXPECT_GT(standard, 128 * 128 / 20);
}

TEST(SceneRendererDepth, DepthModesOrderOrdinarySurfacesAlike) {
  scene::Scene s;
  addMeshNode(s, square(1.0f, addMaterial(s, {0.0f, 1.0f, 0.0f, 1.0f})), {0.0f, 0.0f, -1.0f});
  addMeshNode(s, square(1.0f, addMaterial(s, {1.0f, 0.0f, 0.0f, 1.0f})), {0.0f, 0.0f, 0.0f});
  Device device{DeviceOptions{.threads = 1}};
  for (DepthMode mode : {DepthMode::Reverse, DepthMode::Standard}) {
    SceneRenderSettings settings = unlitSettings();
    settings.depthMode = mode;
    SceneRenderer renderer(device, s, settings);
    renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 3.0f})));
    EXPECT_EQ(pixel(renderer.color(), kSize / 2, kSize / 2), (std::array<std::uint8_t, 4>{255, 0, 0, 255}))
        << depthModeName(mode);
  }
}

TEST(SceneRendererDepth, WithoutKeepDepthTheColorIsTheSameAndDepthIsNotWritten) {
  scene::Scene s;
  addMeshNode(s, square(1.0f, addMaterial(s, {1.0f, 0.0f, 0.0f, 1.0f})));
  Device device{DeviceOptions{.threads = 2}};
  for (const int samples : {1, 4}) {
    SCOPED_TRACE(samples);
    const auto render = [&](bool keepDepth) {
      SceneRenderSettings settings = unlitSettings();
      settings.samples = samples;
      settings.depthMode = DepthMode::Standard;  // cleared to 1, the initial zeros stand out
      settings.keepDepth = keepDepth;
      SceneRenderer renderer(device, s, settings);
      renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 3.0f})));
      return std::pair{bytes(renderer.color()), renderer.depth().readFloats()};
    };
    const auto [keptColor, keptDepth] = render(true);
    const auto [color, depth] = render(false);
    EXPECT_EQ(color, keptColor);
    EXPECT_EQ(std::count(keptDepth.begin(), keptDepth.end(), 0.0f), 0);  // drawn or cleared everywhere
    EXPECT_EQ(std::count(depth.begin(), depth.end(), 0.0f), static_cast<long>(depth.size()));  // never written
  }
}

// --- transparency ----------------------------------------------------------------------------

TEST(SceneRendererTransparency, CoplanarQuadsKeepSubmissionOrderEveryFrame) {
  // Eight identical squares in one plane (equal view depth from anywhere), each a different
  // half-transparent color: the result depends on the order they blend in.
  scene::Scene s;
  std::vector<vec4> colors;
  for (int i = 0; i < 8; ++i) {
    const vec4 c{float(i & 1), float((i >> 1) & 1), float(i >= 4 ? 1 : 0) * 0.5f + 0.25f, 0.5f};
    colors.push_back(c);
    addMeshNode(s, square(2.0f, addMaterial(s, c, AlphaMode::Blend)));
  }
  // The color an RGBA8 target holds after blending them in order, each step rounded to 8 bits.
  vec3 expected{0.0f};
  for (const vec4& c : colors) {
    const vec3 v = c.xyz() * c.w + expected * (1.0f - c.w);
    expected = {std::round(v.x * 255.0f) / 255.0f, std::round(v.y * 255.0f) / 255.0f, std::round(v.z * 255.0f) / 255.0f};
  }
  Device device{DeviceOptions{.threads = 2}};
  SceneRenderer renderer(device, s, unlitSettings());
  const std::array<Camera, 3> cameras{cameraAt({0.0f, 0.0f, 4.0f}), cameraAt({1.5f, 0.5f, 3.0f}),
                                      cameraAt({-2.0f, -1.0f, 3.5f})};
  std::array<std::vector<std::byte>, 3> firstImage;
  for (int frame = 0; frame < 9; ++frame) {
    const int c = frame % 3;
    renderer.renderFrame(lookAtViewCamera(cameras[static_cast<std::size_t>(c)]));
    const FlatScene& flat = renderer.flatScene();
    ASSERT_EQ(flat.transparent.size(), 8u);
    for (std::uint32_t i = 0; i < 8; ++i) EXPECT_EQ(flat.transparent[i].submission, i) << "frame " << frame;
    const auto p = pixel(renderer.color(), kSize / 2, kSize / 2);
    EXPECT_NEAR(p[0], expected.x * 255.0f, 1.0f);
    EXPECT_NEAR(p[1], expected.y * 255.0f, 1.0f);
    EXPECT_NEAR(p[2], expected.z * 255.0f, 1.0f);
    if (frame < 3) firstImage[static_cast<std::size_t>(c)] = bytes(renderer.color());
    else EXPECT_EQ(bytes(renderer.color()), firstImage[static_cast<std::size_t>(c)]) << "frame " << frame;
  }
}

TEST(SceneRendererTransparency, BlendedDrawsComeAfterOpaqueAndBackToFront) {
  scene::Scene s;
  const int glass = addMaterial(s, {1.0f, 1.0f, 1.0f, 0.5f}, AlphaMode::Blend);
  addMeshNode(s, square(2.0f, glass), {0.0f, 0.0f, 0.5f});   // nearer glass, first in the walk
  addMeshNode(s, square(2.0f, addMaterial(s, {0.0f, 0.0f, 1.0f, 1.0f})), {0.0f, 0.0f, -0.5f});  // opaque blue
  addMeshNode(s, square(2.0f, addMaterial(s, {1.0f, 0.0f, 0.0f, 0.5f}, AlphaMode::Blend)));      // red glass, middle
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderer renderer(device, s, unlitSettings());
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
  ASSERT_EQ(renderer.flatScene().transparent.size(), 2u);
  EXPECT_EQ(renderer.flatScene().transparent[0].node, 2);  // farther first
  // blue, then red over it (0.5), then white over that (0.5): about (191, 128, 191).
  const auto p = pixel(renderer.color(), kSize / 2, kSize / 2);
  EXPECT_NEAR(p[0], 191, 1);
  EXPECT_NEAR(p[1], 128, 1);
  EXPECT_NEAR(p[2], 191, 1);
}

// --- materials and geometry ------------------------------------------------------------------

TEST(SceneRendererMaterials, AlphaMaskDiscardsBelowTheCutoff) {
  Device device{DeviceOptions{.threads = 1}};
  for (float alpha : {0.3f, 0.7f}) {
    scene::Scene s;
    addMeshNode(s, square(2.0f, addMaterial(s, {1.0f, 1.0f, 1.0f, alpha}, AlphaMode::Mask)));
    SceneRenderer renderer(device, s, unlitSettings());
    renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
    EXPECT_EQ(pixel(renderer.color(), kSize / 2, kSize / 2)[0], alpha > 0.5f ? 255 : 0) << alpha;
  }
}

TEST(SceneRendererMaterials, SingleSidedCullsBackFacesDoubleSidedDoesNot) {
  Device device{DeviceOptions{.threads = 1}};
  for (bool doubleSided : {false, true}) {
    scene::Scene s;
    addMeshNode(s, square(2.0f, addMaterial(s, {1.0f, 1.0f, 1.0f, 1.0f})));
    s.materials[0].doubleSided = doubleSided;
    SceneRenderer renderer(device, s, unlitSettings());
    renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
    EXPECT_EQ(pixel(renderer.color(), kSize / 2, kSize / 2)[0], 255);  // front: always drawn
    renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, -4.0f})));
    EXPECT_EQ(pixel(renderer.color(), kSize / 2, kSize / 2)[0], doubleSided ? 255 : 0);
  }
}

TEST(SceneRendererMaterials, VertexColorsMultiplyTheBaseColor) {
  scene::Scene s;
  scene::Primitive p = square(2.0f, addMaterial(s, {1.0f, 0.5f, 1.0f, 1.0f}));
  p.colors.assign(4, vec4{0.5f, 1.0f, 0.0f, 1.0f});
  addMeshNode(s, p);
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderer renderer(device, s, unlitSettings());
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
  EXPECT_EQ(pixel(renderer.color(), kSize / 2, kSize / 2), (std::array<std::uint8_t, 4>{128, 128, 0, 255}));
}

/// A square showing a 2 x 1 nearest-filtered texture, red texel left, green right, as its
/// base color (unlit) and as its emissive map on black (pbr), under `transform`.
scene::Scene texturedSquare(const scene::TextureTransform& transform) {
  scene::Scene s;
  auto image = std::make_shared<Texture>(TextureDesc{.width = 2, .height = 1});
  const std::uint8_t texels[8] = {255, 0, 0, 255, 0, 255, 0, 255};
  image->upload(0, 0, std::as_bytes(std::span(texels)));
  scene::SceneTexture t;
  t.image = image;
  t.sampler.magFilter = t.sampler.minFilter = Filter::Nearest;
  t.sampler.addressModeU = t.sampler.addressModeV = AddressMode::ClampToEdge;
  s.textures.push_back(t);
  scene::PbrMaterial m;
  m.baseColorTexture = {0, 0, transform};
  m.emissiveTexture = {0, 0, transform};
  m.emissiveFactor = vec3{1.0f};
  s.materials.push_back(m);
  scene::Primitive p = square(2.0f, 0);
  p.texcoords[0] = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};  // v down, as glTF
  addMeshNode(s, p);
  return s;
}

TEST(SceneRendererMaterials, TextureTransformMovesTheTextureInUnlitAndPbr) {
  scene::TextureTransform half;  // u' = 0.5 u: the left (red) texel across the whole square
  half.scale = {0.5f, 1.0f};
  scene::TextureTransform shifted;  // u' = u + 0.5: the right (green) texel across it
  shifted.offset = {0.5f, 0.0f};
  for (const bool pbr : {false, true}) {
    SceneRenderSettings settings = unlitSettings();
    settings.pbr.enabled = pbr;
    settings.pbr.environment = nullptr;
    settings.pbr.toneMap = ToneMapOperator::None;
    Device device{DeviceOptions{.threads = 1}};
    const auto colorAt = [&](const scene::TextureTransform& transform, int x) {
      const scene::Scene s = texturedSquare(transform);
      SceneRenderer renderer(device, s, settings);
      renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 2.0f})));
      const auto p = pixel(renderer.color(), x, kSize / 2);
      return std::array<int, 2>{p[0], p[1]};
    };
    const int left = kSize / 2 - 8, right = kSize / 2 + 8;
    using RG = std::array<int, 2>;
    EXPECT_EQ(colorAt({}, left), (RG{255, 0})) << "pbr " << pbr;
    EXPECT_EQ(colorAt({}, right), (RG{0, 255})) << "pbr " << pbr;
    EXPECT_EQ(colorAt(half, right), (RG{255, 0})) << "pbr " << pbr;
    EXPECT_EQ(colorAt(shifted, left), (RG{0, 255})) << "pbr " << pbr;
  }
}

/// Renders `s` and returns the image, for comparing two ways of placing the same geometry.
std::vector<std::byte> render(const scene::Scene& s, std::span<const scene::Node> pose = {}) {
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderer renderer(device, s, unlitSettings());
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})), pose);
  return bytes(renderer.color());
}

TEST(SceneRendererAnimation, SkinnedSquareMatchesTheSquareMovedByItsJoint) {
  const vec3 offset{0.5f, -0.25f, 0.0f};
  scene::Scene placed;
  addMeshNode(placed, square(1.0f, addMaterial(placed, vec4{1.0f})), offset);

  scene::Scene skinned;
  scene::Primitive p = square(1.0f, addMaterial(skinned, vec4{1.0f}));
  // Two joints, half weight each: one at 2 * offset, one at the origin.
  p.joints.assign(4, {0, 1, 0, 0});
  p.weights.assign(4, vec4{0.5f, 0.5f, 0.0f, 0.0f});
  const int meshNode = addMeshNode(skinned, p, {3.0f, 3.0f, 0.0f});  // ignored for skinned meshes
  scene::Node joint0, joint1;
  joint0.translation = offset * 2.0f;
  skinned.nodes.push_back(joint0);
  skinned.nodes.push_back(joint1);
  skinned.roots.push_back(1);
  skinned.roots.push_back(2);
  skinned.skins.push_back({"skin", {1, 2}, {mat4{}, mat4{}}, -1});
  skinned.nodes[static_cast<std::size_t>(meshNode)].skin = 0;
  EXPECT_EQ(render(skinned), render(placed));

  // A pose that moves joint 0 back to the origin puts the square at the center.
  std::vector<scene::Node> pose = skinned.nodes;
  pose[1].translation = vec3{0.0f};
  scene::Scene centered;
  addMeshNode(centered, square(1.0f, addMaterial(centered, vec4{1.0f})));
  EXPECT_EQ(render(skinned, pose), render(centered));
}

TEST(SceneRendererAnimation, MorphTargetsBlendOnTheCpu) {
  const vec3 offset{-0.5f, 0.5f, 0.0f};
  scene::Scene placed;
  addMeshNode(placed, square(1.0f, addMaterial(placed, vec4{1.0f})), offset);

  scene::Scene morphed;
  scene::Primitive p = square(1.0f, addMaterial(morphed, vec4{1.0f}));
  scene::MorphTarget up, left;
  up.positions.assign(4, vec3{0.0f, 1.0f, 0.0f});
  left.positions.assign(4, vec3{-1.0f, 0.0f, 0.0f});
  p.targets = {up, left};
  addMeshNode(morphed, p);
  morphed.meshes[0].weights = {0.5f, 0.5f};
  EXPECT_EQ(render(morphed), render(placed));
  std::vector<scene::Node> pose = morphed.nodes;
  pose[0].weights = {0.0f, 0.0f};
  scene::Scene centered;
  addMeshNode(centered, square(1.0f, addMaterial(centered, vec4{1.0f})));
  EXPECT_EQ(render(morphed, pose), render(centered));
}

TEST(SceneRendererId, IdsContinueAcrossNodesInWalkOrder) {
  scene::Scene s;
  const int material = addMaterial(s, vec4{1.0f});
  addMeshNode(s, square(1.0f, material), {-1.0f, 0.0f, 0.0f});  // triangles 1, 2
  addMeshNode(s, square(1.0f, material), {1.0f, 0.0f, 0.0f});   // triangles 3, 4
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderSettings settings = unlitSettings();
  settings.shading = ShadingMode::Id;
  SceneRenderer renderer(device, s, settings);
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
  std::set<int> ids;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const auto p = pixel(renderer.color(), x, y);
      ids.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  EXPECT_EQ(ids, (std::set<int>{0, 1, 2, 3, 4}));
  // The right square (x > center) holds ids 3 and 4.
  const auto right = pixel(renderer.color(), kSize * 3 / 4, kSize / 2);
  EXPECT_GE(right[2], 3);
}

TEST(SceneRendererStatistics, CountsDrawsCulledAndPipelineWork) {
  scene::Scene s;
  const int material = addMaterial(s, vec4{1.0f});
  addMeshNode(s, square(1.0f, material));
  addMeshNode(s, square(1.0f, material), {0.0f, 0.0f, 50.0f});  // behind the camera
  Device device{DeviceOptions{.threads = 1}};
  SceneRenderer renderer(device, s, unlitSettings());
  renderer.renderFrame(lookAtViewCamera(cameraAt({0.0f, 0.0f, 4.0f})));
  EXPECT_EQ(renderer.sceneStatistics().draws, 1u);
  EXPECT_EQ(renderer.sceneStatistics().culled, 1u);
  EXPECT_EQ(renderer.statistics().primitivesIn, 2u);
}

TEST(SceneRendererErrors, InconsistentPrimitivesAndSettingsAreApiErrors) {
  Device device{DeviceOptions{.threads = 1}};
  scene::Scene s;
  scene::Primitive p = square(1.0f, -1);
  p.normals.pop_back();
  addMeshNode(s, p);
  EXPECT_THROW(SceneRenderer(device, s, unlitSettings()), ApiError);
  scene::Scene t;
  scene::Primitive q = square(1.0f, -1);
  q.indices.push_back(7);
  addMeshNode(t, q);
  EXPECT_THROW(SceneRenderer(device, t, unlitSettings()), ApiError);
  scene::Scene ok;
  addMeshNode(ok, square(1.0f, -1));
  SceneRenderSettings bad = unlitSettings();
  bad.samples = 3;
  EXPECT_THROW(SceneRenderer(device, ok, bad), ApiError);
}

}  // namespace
}  // namespace softgpu::render
