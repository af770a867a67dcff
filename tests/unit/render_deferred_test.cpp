// The forward and deferred render paths (include/softgpu/render/deferred.hpp): both against
// a closed-form Blinn-Phong pixel; forward against deferred on a scene with many lights
// (standard and reverse-Z depth) within the bound derived below; lights out of reach adding
// nothing; the G-buffer's contents and normal encoding; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "render/shading/gbuffer_encoding.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/scene/builtin_models.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

struct GpuMesh {
  Buffer vertices, indices;
  std::uint32_t indexCount = 0;
};

GpuMesh upload(const Mesh& mesh) {
  std::vector<LitVertex> v(mesh.positions.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = {mesh.positions[i], mesh.normals[i], i < mesh.texcoords.size() ? mesh.texcoords[i] : vec2{0.0f}};
  return {Buffer::fromVector(v), Buffer::fromVector(mesh.indices), static_cast<std::uint32_t>(mesh.indices.size())};
}

LitDraw drawOf(const GpuMesh& m, const mat4& model, const SurfaceMaterial& material) {
  return {&m.vertices, &m.indices, m.indexCount, model, material};
}

/// Material values k / 255, which the G-buffer's 8-bit channels store exactly.
SurfaceMaterial material8(int r, int g, int b, int specular) {
  return {vec3{r / 255.0f, g / 255.0f, b / 255.0f}, specular / 255.0f, 0.5f, 0.0f};
}

constexpr int kWidth = 160, kHeight = 96;

LitCamera sceneCamera(bool reverseZ) {
  LitCamera c;
  c.view = mat4(lookAt(dvec3{0.0, 4.0, 7.0}, dvec3{0.0, 0.0, -1.0}, dvec3{0.0, 1.0, 0.0}));
  const double fovy = 50.0 * std::numbers::pi / 180.0, aspect = double(kWidth) / kHeight;
  c.projection = reverseZ ? mat4(perspectiveReverseZ(fovy, aspect, 0.5, 60.0))
                          : mat4(perspective(fovy, aspect, 0.5, 60.0, ClipDepthRange::ZeroToOne));
  return c;
}

/// A plane with a row of spheres, and lights of every kind the light pass handles: inside
/// the view, partly off screen, wholly off screen, around the eye (the full-screen case),
/// behind the camera and out of reach of any surface.
struct TestScene {
  GpuMesh plane = upload(makePlane(8)), sphere = upload(makeUvSphere(32, 16));
  std::vector<LitDraw> draws;
  std::vector<PointLight> lights;

  TestScene() {
    draws.push_back(drawOf(plane, scale(vec3{14.0f, 1.0f, 14.0f}), material8(200, 180, 160, 64)));
    for (int i = 0; i < 5; ++i)
      draws.push_back(drawOf(sphere, translate(vec3{-4.0f + 2.0f * i, 0.8f, -1.0f - 0.5f * i}) * scale(vec3{0.8f}),
                             material8(60 + 40 * i, 220 - 30 * i, 128, 128 + 20 * i)));
    lights = {
        {{-3.0f, 1.5f, 0.0f}, {1.0f, 0.6f, 0.3f}, 3.5f},    {{0.0f, 2.0f, -2.0f}, {0.4f, 0.8f, 1.0f}, 4.0f},
        {{3.5f, 1.0f, -1.5f}, {0.9f, 0.9f, 0.2f}, 2.5f},    {{-6.5f, 0.5f, -3.0f}, {0.7f, 0.2f, 0.9f}, 3.0f},
        {{40.0f, 1.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, 2.0f},    {{0.0f, 4.0f, 7.0f}, {0.3f, 0.3f, 0.3f}, 9.0f},
        {{0.0f, 2.0f, 12.0f}, {0.5f, 0.5f, 0.5f}, 7.0f},    {{1.0f, 0.4f, 1.5f}, {1.5f, 1.2f, 1.0f}, 1.5f},
        {{2.0f, 30.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, 5.0f},
    };
  }
};

std::vector<float> rgbOf(const Image& image) {
  std::vector<float> out;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const vec4 c = image.readColor(x, y);
      out.insert(out.end(), {c.x, c.y, c.z});
    }
  return out;
}

std::vector<float> render(RenderPath path, bool reverseZ, const TestScene& scene,
                          std::span<const PointLight> lights) {
  LitRenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.path = path;
  s.reverseZ = reverseZ;
  s.ambient = vec3{0.05f};
  s.background = {0.1f, 0.2f, 0.3f, 1.0f};
  LitRenderer r(ptest::sharedDevice(), s);
  r.render(sceneCamera(reverseZ), scene.draws, lights);
  return rgbOf(r.color());
}

// Bound of |forward - deferred| per channel. Same geometry, coverage, depth test and
// lighting function; the inputs differ only by the G-buffer's rounding:
// - material: none (values k / 255 are stored exactly);
// - normal: 16-bit octahedral coordinates, <= 1e-4 rad (NormalEncodingRoundTrips);
// - position: reconstructed from the float depth, |dz| ~ z^2 / (n f / (f - n)) * 2^-24 and
//   the float inverse projection: ~1e-5 relative at the scene's 5-15 units.
// A light's term is c * att * (albedo N.L + ks (N.H)^32) with |c| <= 1.5: its derivative
// in the normal is <= c (1 + 32 ks) <= 1.5 * 33, in the position <= c * (4 / range + ...)
// ~ 1.5 * 4 / 1.5; summed over the few lights reaching a pixel (<= 4) that is
// 4 * (50 * 1e-4 + 4 * 1e-5 * 15) ~ 2.2e-2 if every error aligned with the steepest
// direction. They do not: we allow 2e-3 for the largest difference and 1e-5 for the mean
// (measured on this scene: 2.5e-4 and 3.7e-6, both depth modes).
constexpr float kMaxDifference = 2e-3f;
constexpr float kMeanDifference = 1e-5f;

void expectSameImage(const std::vector<float>& forward, const std::vector<float>& deferred) {
  ASSERT_EQ(forward.size(), deferred.size());
  double sum = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < forward.size(); ++i) {
    const double d = std::fabs(double(forward[i]) - deferred[i]);
    sum += d;
    worst = std::max(worst, d);
  }
  EXPECT_LE(worst, kMaxDifference);
  EXPECT_LE(sum / forward.size(), kMeanDifference);
}

TEST(RenderDeferred, ForwardAndDeferredAgree) {
  const TestScene scene;
  const std::vector<float> forward = render(RenderPath::Forward, false, scene, scene.lights);
  const std::vector<float> deferred = render(RenderPath::Deferred, false, scene, scene.lights);
  expectSameImage(forward, deferred);
  // The lights do light the scene: the image differs from the ambient-only one.
  const std::vector<float> ambient = render(RenderPath::Forward, false, scene, {});
  double lit = 0.0;
  for (std::size_t i = 0; i < ambient.size(); ++i) lit = std::max(lit, double(forward[i]) - ambient[i]);
  EXPECT_GT(lit, 0.5);
}

TEST(RenderDeferred, ForwardAndDeferredAgreeWithReverseZ) {
  const TestScene scene;
  expectSameImage(render(RenderPath::Forward, true, scene, scene.lights),
                  render(RenderPath::Deferred, true, scene, scene.lights));
}

TEST(RenderDeferred, LightsOutOfReachAddNothing) {
  const TestScene scene;
  // Off screen, far above, and behind the camera with a range that reaches no surface.
  const vec3 white{1.0f};
  const std::vector<PointLight> far = {{{40.0f, 1.0f, 0.0f}, white, 2.0f},
                                       {{2.0f, 30.0f, 0.0f}, white, 5.0f},
                                       {{0.0f, 4.0f, 20.0f}, white, 3.0f}};
  for (RenderPath path : {RenderPath::Forward, RenderPath::Deferred})
    EXPECT_EQ(render(path, false, scene, far), render(path, false, scene, {}));
}

/// One light over a plane facing the camera: the pixel at the image center against
/// Blinn-Phong evaluated in double at the point the pixel center's ray hits.
TEST(RenderDeferred, MatchesClosedFormBlinnPhong) {
  const GpuMesh plane = upload(makePlane(1));
  const SurfaceMaterial m = material8(255, 128, 64, 100);
  // The plane turned to face +z (towards the eye at the origin), at z = -5.
  const mat4 model = translate(vec3{0.0f, 0.0f, -5.0f}) * rotateX(float(std::numbers::pi / 2)) * scale(vec3{20.0f});
  const std::vector<LitDraw> draws = {drawOf(plane, model, m)};
  const vec3 lightPos{0.3f, 0.2f, -3.8f}, lightColor{1.0f, 0.9f, 0.8f};
  const float range = 3.0f;
  const std::vector<PointLight> lights = {{lightPos, lightColor, range}};
  LitCamera cam;
  const dmat4 proj = perspective(std::numbers::pi / 3.0, double(kWidth) / kHeight, 0.5, 50.0, ClipDepthRange::ZeroToOne);
  cam.projection = mat4(proj);
  const vec3 ambient{0.05f};

  const int px = kWidth / 2 + 7, py = kHeight / 2 - 5;
  const dvec2 ndc = ptest::pixelCenterNdc(px, py, kWidth, kHeight);
  const dvec4 farPoint = inverse(proj) * dvec4{ndc.x, ndc.y, 1.0, 1.0};
  const dvec3 dir = farPoint.xyz() / farPoint.w;
  const dvec3 p = dir * (-5.0 / dir.z);
  const dvec3 n{0.0, 0.0, 1.0};
  const dvec3 toLight = dvec3(lightPos) - p;
  const double d2 = dot(toLight, toLight);
  const double att = std::pow(std::max(1.0 - d2 / (range * range), 0.0), 2.0);
  const dvec3 l = normalize(toLight), v = normalize(-p), h = normalize(l + v);
  const double nDotL = dot(n, l);
  const double spec = nDotL > 0.0 ? std::pow(std::max(dot(n, h), 0.0), 32.0) : 0.0;
  ASSERT_GT(att, 0.1);

  for (RenderPath path : {RenderPath::Forward, RenderPath::Deferred}) {
    LitRenderSettings s;
    s.width = kWidth;
    s.height = kHeight;
    s.path = path;
    s.ambient = ambient;
    LitRenderer r(ptest::sharedDevice(), s);
    r.render(cam, draws, lights);
    const vec4 c = r.color().readColor(px, py);
    for (int k = 0; k < 3; ++k) {
      const double albedo = m.albedo[k];
      const double expected = albedo * ambient[k] + lightColor[k] * att * (albedo * std::max(nDotL, 0.0) + m.specular * spec);
      // Float evaluation of the same formula: a few ulps of values near 1 per term.
      EXPECT_NEAR(c[k], expected, 2e-5) << "path " << int(path) << " channel " << k;
    }
    EXPECT_EQ(c.w, 1.0f);
  }
}

TEST(RenderDeferred, GBufferHoldsTheSurface) {
  const GpuMesh plane = upload(makePlane(1));
  const SurfaceMaterial m = material8(10, 20, 30, 40);
  const mat4 model = translate(vec3{0.0f, 0.0f, -5.0f}) * rotateX(float(std::numbers::pi / 2)) * scale(vec3{4.0f});
  const std::vector<LitDraw> draws = {drawOf(plane, model, m)};
  LitCamera cam;
  cam.projection = mat4(perspective(std::numbers::pi / 3.0, double(kWidth) / kHeight, 0.5, 50.0, ClipDepthRange::ZeroToOne));
  LitRenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  LitRenderer r(ptest::sharedDevice(), s);
  r.render(cam, draws, {});
  const GBuffer& g = r.gbuffer();
  EXPECT_EQ(g.albedo.format(), Format::RGBA8_UNORM);
  EXPECT_EQ(g.normal.format(), Format::RGBA8_UNORM);
  EXPECT_EQ(g.material.format(), Format::RGBA8_UNORM);
  EXPECT_EQ(g.depth.format(), Format::D32_FLOAT);
  const int cx = kWidth / 2, cy = kHeight / 2;
  const vec4 albedo = g.albedo.readColor(cx, cy);
  EXPECT_EQ(albedo.x, m.albedo.x);
  EXPECT_EQ(albedo.y, m.albedo.y);
  EXPECT_EQ(albedo.z, m.albedo.z);
  EXPECT_EQ(g.material.readColor(cx, cy).x, m.specular);
  const vec3 n = render::decodeNormal(g.normal.readColor(cx, cy));
  EXPECT_NEAR(n.z, 1.0f, 1e-6f);
  // Depth: the plane at view z = -5 through the projection; the corner is background.
  const vec4 clip = cam.projection * vec4{0.0f, 0.0f, -5.0f, 1.0f};
  EXPECT_NEAR(g.depth.readDepth(cx, cy), clip.z / clip.w, 1e-6f);
  EXPECT_EQ(g.depth.readDepth(0, 0), 1.0f);
}

/// The octahedral 16-bit normal encoding keeps directions within 1e-4 rad and unit length,
/// over a dense set of directions (both hemispheres and the fold): each coordinate rounds by
/// at most half a step, 1 / 65535 on [-1, 1], so |de| <= sqrt(2) / 65535 = 2.2e-5, which the
/// decoding stretches by at most ~3 (near the octahedron's vertices) to <= 6.5e-5, plus
/// float rounding. (Measured: 5.9e-5.)
TEST(RenderDeferred, NormalEncodingRoundTrips) {
  double worst = 0.0;
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j < 120; ++j) {
      const double theta = std::numbers::pi * i / 60.0, phi = 2.0 * std::numbers::pi * j / 120.0 + 0.01;
      const vec3 n{float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta))};
      // The exact byte values the RGBA8 target stores.
      vec4 stored = render::encodeNormal(n);
      for (int k = 0; k < 4; ++k) stored[k] = std::round(stored[k] * 255.0f) / 255.0f;
      const vec3 d = render::decodeNormal(stored);
      EXPECT_NEAR(length(d), 1.0f, 1e-6f);
      // The angle in double, by atan2 (acos of a float dot product cannot resolve 5e-5).
      const dvec3 a = normalize(dvec3(n)), b = normalize(dvec3(d));
      worst = std::max(worst, std::atan2(length(cross(a, b)), dot(a, b)));
    }
  EXPECT_LE(worst, 1e-4);
}

TEST(RenderDeferred, BadInputIsAnError) {
  const GpuMesh plane = upload(makePlane(1));
  LitRenderSettings s;
  s.width = 16;
  s.height = 16;
  LitRenderer r(ptest::sharedDevice(), s);
  const std::vector<LitDraw> draws = {drawOf(plane, mat4{}, {})};
  for (float range : {0.0f, -1.0f, std::nanf(""), INFINITY}) {
    const std::vector<PointLight> lights = {{vec3{0.0f}, vec3{1.0f}, 1.0f}, {vec3{0.0f}, vec3{1.0f}, range}};
    EXPECT_THROW(r.render({}, draws, lights), ApiError);
  }
  const std::vector<LitDraw> noBuffers = {LitDraw{}};
  EXPECT_THROW(r.render({}, noBuffers, {}), ApiError);
  std::vector<LitDraw> tooMany = draws;
  tooMany[0].indexCount += 3;
  EXPECT_THROW(r.render({}, tooMany, {}), ApiError);
  LitRenderSettings bad = s;
  bad.path = static_cast<RenderPath>(7);
  EXPECT_THROW(LitRenderer(ptest::sharedDevice(), bad), ApiError);
  bad = s;
  bad.model = static_cast<LightingModel>(7);
  EXPECT_THROW(LitRenderer(ptest::sharedDevice(), bad), ApiError);
  bad = s;
  bad.width = 0;
  EXPECT_THROW(LitRenderer(ptest::sharedDevice(), bad), ApiError);
}

}  // namespace
}  // namespace softgpu
