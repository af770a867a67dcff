// project / unproject / pixelRay (camera_math.hpp): hand-computed window positions, round
// trips for every projection and depth convention, and rays that pass through the unprojected
// near and far points of their pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr auto kZeroToOne = ClipDepthRange::ZeroToOne;
constexpr auto kMinusOneToOne = ClipDepthRange::MinusOneToOne;

void expectNear(const dvec3& actual, const dvec3& expected, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}

/// One camera setup: projection, the depth range it produces, which window depths are its
/// near and far planes (after a viewport with depth [0, 1]), and whether the far one lies at
/// infinity.
struct Camera {
  std::string name;
  dmat4 proj;
  ClipDepthRange range;
  double nearDepth, farDepth;
  bool farAtInfinity = false;
};

std::vector<Camera> cameras() {
  const double fovy = 1.0, aspect = 4.0 / 3.0, n = 0.5, f = 50.0;
  return {
      {"perspective", perspective(fovy, aspect, n, f), kZeroToOne, 0.0, 1.0},
      {"perspectiveGl", perspective(fovy, aspect, n, f, kMinusOneToOne), kMinusOneToOne, 0.0, 1.0},
      {"reverseZ", perspectiveReverseZ(fovy, aspect, n, f), kZeroToOne, 1.0, 0.0},
      {"infinite", perspectiveInfinite(fovy, aspect, n), kZeroToOne, 0.0, 1.0, true},
      {"infiniteGl", perspectiveInfinite(fovy, aspect, n, kMinusOneToOne), kMinusOneToOne, 0.0, 1.0, true},
      {"reverseZInfinite", perspectiveReverseZInfinite(fovy, aspect, n), kZeroToOne, 1.0, 0.0, true},
      {"frustum", frustum(-0.3, 0.5, -0.2, 0.4, n, f), kZeroToOne, 0.0, 1.0},
      {"ortho", orthographic(-4.0, 4.0, -3.0, 3.0, n, f), kZeroToOne, 0.0, 1.0},
      {"orthoGl", orthographic(-4.0, 4.0, -3.0, 3.0, n, f, kMinusOneToOne), kMinusOneToOne, 0.0, 1.0},
  };
}

const dvec4 kViewport(16, 8, 640, 480);
const dmat4 kView = lookAt(dvec3(2, 3, 10), dvec3(0, 0, 0), dvec3(0, 1, 0));
const dmat4 kModel = translate(dvec3(0.5, -1, 2)) * rotate(0.6, dvec3(1, 1, 0)) * scale(dvec3(1, 2, 0.5));

TEST(MathCamera, ProjectByHand) {
  // fovy 90, aspect 1, n 1, f 3: view point (1, 0.5, -2) has w = 2, NDC (0.5, 0.25, 0.75).
  const dmat4 proj = perspective(kPi / 2, 1.0, 1.0, 3.0);
  const dvec4 viewport(0, 0, 200, 100);
  const dvec3 window = project(dvec3(1, 0.5, -2), dmat4(), proj, viewport);
  expectNear(window, dvec3((0.5 + 1) * 100, (1 - 0.25) * 50, 0.75), 1e-12);  // NDC +y up is window -y
  // Depth range [0.2, 0.6] scales the 0.75.
  expectNear(project(dvec3(1, 0.5, -2), dmat4(), proj, viewport, kZeroToOne, 0.2, 0.6),
             dvec3(150, 37.5, 0.2 + 0.75 * 0.4), 1e-12);
  // The point straight ahead lands in the middle of the viewport.
  expectNear(project(dvec3(0, 0, -2), dmat4(), proj, dvec4(10, 20, 200, 100)), dvec3(110, 70, 0.75), 1e-12);
}

TEST(MathCamera, UnprojectInvertsProjectForEveryCamera) {
  const dmat4 modelView = kView * kModel;
  const dvec3 points[] = {{0, 0, 0}, {1, -2, 0.5}, {-3, 1, 4}, {0.2, 0.1, -1}};
  for (const Camera& cam : cameras()) {
    SCOPED_TRACE(cam.name);
    for (const dvec3& p : points) {
      const dvec3 window = project(p, modelView, cam.proj, kViewport, cam.range, 0.1, 0.9);
      expectNear(unproject(window, modelView, cam.proj, kViewport, cam.range, 0.1, 0.9), p, 1e-9);
    }
  }
}

TEST(MathCamera, FloatRoundTripIsWithinFloatDepthResolution) {
  const mat4 view = lookAt(vec3(2, 3, 10), vec3(0, 0, 0), vec3(0, 1, 0));
  const vec4 viewport(0, 0, 800, 600);
  const vec3 p(1, -2, 0.5);  // about 10.5 units away
  // Window depth is stored as float: ~6e-8 near depth 1 for the standard projection, which at
  // distance d with near n is d^2 / n * 6e-8 ~ 1e-4 in distance; reverse-Z keeps depth near 0,
  // where floats are dense, and does better. Tolerances are about 10x those estimates.
  struct Case { mat4 proj; ClipDepthRange range; float tol; };
  const Case cases[] = {{perspective(1.0f, 4.0f / 3.0f, 0.1f, 100.0f), kZeroToOne, 1e-3f},
                        {perspective(1.0f, 4.0f / 3.0f, 0.1f, 100.0f, kMinusOneToOne), kMinusOneToOne, 1e-3f},
                        {perspectiveReverseZInfinite(1.0f, 4.0f / 3.0f, 0.1f), kZeroToOne, 1e-4f}};
  for (const Case& c : cases) {
    const vec3 back = unproject(project(p, view, c.proj, viewport, c.range), view, c.proj, viewport, c.range);
    EXPECT_NEAR(back.x, p.x, c.tol);
    EXPECT_NEAR(back.y, p.y, c.tol);
    EXPECT_NEAR(back.z, p.z, c.tol);
  }
}

TEST(MathCamera, PixelRayPassesThroughTheUnprojectedNearAndFarPoints) {
  const double px = 100.5, py = 37.5;
  for (const Camera& cam : cameras()) {
    SCOPED_TRACE(cam.name);
    const dRay ray = pixelRay(px, py, kView, cam.proj, kViewport, cam.range);
    EXPECT_NEAR(length(ray.direction), 1.0, 1e-12);
    const dvec3 nearPoint = unproject(dvec3(px, py, cam.nearDepth), kView, cam.proj, kViewport, cam.range);
    expectNear(ray.origin, nearPoint, 1e-9);
    // The far plane of an infinite projection is at infinity: unprojected, its homogeneous w
    // is 0 in exact arithmetic and whatever rounding leaves in floating point (0, or 1e-16 of
    // either sign, a point far out on the ray or behind the eye), so only depths part way
    // there are checked.
    const double deepDepth = cam.farDepth * 0.75 + cam.nearDepth * 0.25;
    for (double depth : {cam.farDepth, deepDepth}) {
      if (cam.farAtInfinity && depth == cam.farDepth) continue;
      const dvec3 farPoint = unproject(dvec3(px, py, depth), kView, cam.proj, kViewport, cam.range);
      const double t = length(farPoint - ray.origin);
      EXPECT_GT(t, 0.0);
      expectNear(ray.at(t), farPoint, 1e-9 * (1 + t));
    }
    // The pixel's ray projects back onto the pixel at every depth along it.
    const dvec3 onRay = project(ray.at(3.0), kView, cam.proj, kViewport, cam.range);
    EXPECT_NEAR(onRay.x, px, 1e-9);
    EXPECT_NEAR(onRay.y, py, 1e-9);
  }
}

TEST(MathCamera, PerspectiveRaysStartFromTheEyeAndOrthographicRaysAreParallel) {
  const dvec3 eye(2, 3, 10), forward = normalize(dvec3(0, 0, 0) - eye);
  const dmat4 persp = perspective(1.0, 4.0 / 3.0, 0.5, 50.0), ortho = orthographic(-4.0, 4.0, -3.0, 3.0, 0.5, 50.0);
  for (const dvec3& pixel : {dvec3(0.5, 0.5, 0), dvec3(600.5, 400.5, 0)}) {
    const dRay pr = pixelRay(pixel.x, pixel.y, kView, persp, kViewport);
    expectNear(normalize(pr.origin - eye), pr.direction, 1e-9);  // eye, near point, direction in line
    const dRay orr = pixelRay(pixel.x, pixel.y, kView, ortho, kViewport);
    expectNear(orr.direction, forward, 1e-12);
  }
  // The viewport center looks straight at the target.
  const dvec4 vp = kViewport;
  expectNear(pixelRay(vp.x + vp.z / 2, vp.y + vp.w / 2, kView, persp, vp).direction, forward, 1e-12);
}

TEST(MathCamera, PixelRayTopLeftPixelLooksUpAndLeft) {
  // Window y is down: the top-left pixel of an identity view sees -x and +y.
  const dRay ray = pixelRay(0.5, 0.5, dmat4(), perspective(1.0, 1.0, 0.1, 10.0), dvec4(0, 0, 64, 64));
  EXPECT_LT(ray.direction.x, 0.0);
  EXPECT_GT(ray.direction.y, 0.0);
  EXPECT_LT(ray.direction.z, 0.0);
  EXPECT_NEAR(ray.origin.z, -0.1, 1e-12);  // on the near plane
}

TEST(MathCamera, FloatPixelRay) {
  const mat4 view = lookAt(vec3(0, 0, 5), vec3(0, 0, 0), vec3(0, 1, 0));
  const mat4 proj = perspectiveReverseZInfinite(0.9f, 4.0f / 3.0f, 0.1f);
  const Ray ray = pixelRay(320.0f, 240.0f, view, proj, vec4(0, 0, 640, 480));
  EXPECT_NEAR(ray.origin.z, 4.9f, 1e-5f);
  EXPECT_NEAR(ray.direction.z, -1.0f, 1e-6f);
}

}  // namespace
}  // namespace softgpu
