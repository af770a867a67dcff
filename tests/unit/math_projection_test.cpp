// View, projection and viewport matrices (projection.hpp): hand-written expected matrices,
// the glFrustum / glOrtho formulas for the GL depth range, where near and far land for every
// depth convention, and the y flip of the viewport.
#include <gtest/gtest.h>

#include <numbers>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;  // double arithmetic on values of order 1..10
constexpr auto kZeroToOne = ClipDepthRange::ZeroToOne;
constexpr auto kMinusOneToOne = ClipDepthRange::MinusOneToOne;

void expectNear(const dmat4& actual, const dmat4& expected, double tol = kTol) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tol) << "at row " << r << ", col " << c;
}
void expectNear(const dvec3& actual, const dvec3& expected, double tol = kTol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}
/// NDC of a view-space point: clip = proj * p, then divide by w.
dvec3 ndcOf(const dmat4& proj, const dvec3& view) {
  const dvec4 clip = proj * dvec4(view, 1.0);
  return clip.xyz() / clip.w;
}
double ndcDepthAt(const dmat4& proj, double distance) { return ndcOf(proj, dvec3(0, 0, -distance)).z; }

TEST(MathProjection, LookAtByHand) {
  expectNear(lookAt(dvec3(0, 0, 5), dvec3(0, 0, 0), dvec3(0, 1, 0)), translate(dvec3(0, 0, -5)));
  // Looking along +x from (1,2,3): side = +z, forward = +x becomes -z.
  const dmat4 v = lookAt(dvec3(1, 2, 3), dvec3(2, 2, 3), dvec3(0, 1, 0));
  expectNear(v, mat4FromRows<double>(0, 0, 1, -3, 0, 1, 0, -2, -1, 0, 0, 1, 0, 0, 0, 1));
  expectNear((v * dvec4(1, 2, 3, 1)).xyz(), dvec3(0, 0, 0));
  expectNear((v * dvec4(2, 2, 3, 1)).xyz(), dvec3(0, 0, -1));
}

TEST(MathProjection, LookAtIsARigidMotionWithTheTrueUp) {
  const dvec3 eye(3, -1, 4), target(-2, 0.5, 1);
  const dmat4 v = lookAt(eye, target, dvec3(0, 0, 1));  // z-up world
  expectNear(dmat4(linearPart(v) * transpose(linearPart(v))), dmat4());
  EXPECT_NEAR(determinant(v), 1.0, kTol);
  const dvec3 t = (v * dvec4(target, 1.0)).xyz();
  expectNear(t, dvec3(0, 0, -length(target - eye)));
  EXPECT_GT((v * dvec4(0, 0, 1, 0)).y, 0.0);  // world up stays up on screen
}

TEST(MathProjection, PerspectiveByHand) {
  // fovy 90 degrees: focal length 1; aspect 2 halves x. n = 1, f = 3.
  expectNear(perspective(kPi / 2, 2.0, 1.0, 3.0),
             mat4FromRows<double>(0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1.5, -1.5, 0, 0, -1, 0));
  // gluPerspective: (f + n) / (n - f) = -2 and 2 f n / (n - f) = -3.
  expectNear(perspective(kPi / 2, 2.0, 1.0, 3.0, kMinusOneToOne),
             mat4FromRows<double>(0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, -2, -3, 0, 0, -1, 0));
}

TEST(MathProjection, NearAndFarLandOnTheEndsOfEachDepthRange) {
  const double fovy = 1.0, aspect = 1.5, n = 0.1, f = 100.0;
  const dmat4 zeroToOne = perspective(fovy, aspect, n, f);
  EXPECT_NEAR(ndcDepthAt(zeroToOne, n), 0.0, kTol);
  EXPECT_NEAR(ndcDepthAt(zeroToOne, f), 1.0, kTol);
  const dmat4 gl = perspective(fovy, aspect, n, f, kMinusOneToOne);
  EXPECT_NEAR(ndcDepthAt(gl, n), -1.0, kTol);
  EXPECT_NEAR(ndcDepthAt(gl, f), 1.0, kTol);
  const dmat4 reverse = perspectiveReverseZ(fovy, aspect, n, f);
  EXPECT_NEAR(ndcDepthAt(reverse, n), 1.0, kTol);
  EXPECT_NEAR(ndcDepthAt(reverse, f), 0.0, kTol);
  EXPECT_GT(ndcDepthAt(reverse, 1.0), ndcDepthAt(reverse, 2.0));  // decreasing with distance
  // x, y rows do not depend on the depth convention.
  for (const dmat4* m : {&gl, &reverse})
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ((*m)(0, c), zeroToOne(0, c));
      EXPECT_EQ((*m)(1, c), zeroToOne(1, c));
      EXPECT_EQ((*m)(3, c), zeroToOne(3, c));
    }
}

TEST(MathProjection, InfiniteFarPlanes) {
  const double fovy = 1.2, aspect = 1.0, n = 0.5;
  const dmat4 inf = perspectiveInfinite(fovy, aspect, n);
  EXPECT_NEAR(ndcDepthAt(inf, n), 0.0, kTol);
  EXPECT_NEAR(ndcDepthAt(inf, 1e9), 1.0, 1e-8);
  EXPECT_LT(ndcDepthAt(inf, 1e6), 1.0);
  const dmat4 infGl = perspectiveInfinite(fovy, aspect, n, kMinusOneToOne);
  EXPECT_NEAR(ndcDepthAt(infGl, n), -1.0, kTol);
  EXPECT_NEAR(ndcDepthAt(infGl, 1e9), 1.0, 1e-8);
  const dmat4 reverseInf = perspectiveReverseZInfinite(fovy, aspect, n);
  EXPECT_NEAR(ndcDepthAt(reverseInf, n), 1.0, kTol);
  EXPECT_NEAR(ndcDepthAt(reverseInf, 50.0), n / 50.0, kTol);  // depth = zNear / distance
  expectNear(reverseInf, mat4FromRows<double>(inf(0, 0), 0, 0, 0, 0, inf(1, 1), 0, 0, 0, 0, 0, n, 0, 0, -1, 0));
  // The infinite matrices are the limit of the finite ones.
  expectNear(perspective(fovy, aspect, n, 1e12), inf, 1e-11);
  expectNear(perspectiveReverseZ(fovy, aspect, n, 1e12), reverseInf, 1e-11);
}

TEST(MathProjection, FrustumIsTheGlFrustumFormula) {
  const double l = -1, r = 3, b = -2, t = 1, n = 2, f = 10;
  // glFrustum, OpenGL 2.1 reference page, written out entry by entry.
  const dmat4 glFrustum = mat4FromRows<double>(2 * n / (r - l), 0, (r + l) / (r - l), 0,
                                               0, 2 * n / (t - b), (t + b) / (t - b), 0,
                                               0, 0, -(f + n) / (f - n), -2 * f * n / (f - n),
                                               0, 0, -1, 0);
  expectNear(frustum(l, r, b, t, n, f, kMinusOneToOne), glFrustum);
  // Here: 2n/(r-l) = 1, (r+l)/(r-l) = 0.5, 2n/(t-b) = 4/3, (t+b)/(t-b) = -1/3, -12/8, -40/8.
  expectNear(glFrustum, mat4FromRows<double>(1, 0, 0.5, 0, 0, 4.0 / 3, -1.0 / 3, 0, 0, 0, -1.5, -5, 0, 0, -1, 0));
  // Zero-to-one keeps the x, y, w rows and maps n -> 0, f -> 1: -f/(f-n) = -1.25, -fn/(f-n) = -2.5.
  dmat4 zeroToOne = glFrustum;
  zeroToOne(2, 2) = -1.25;
  zeroToOne(2, 3) = -2.5;
  expectNear(frustum(l, r, b, t, n, f), zeroToOne);
  // The near rectangle's corners go to the NDC corners.
  expectNear(ndcOf(frustum(l, r, b, t, n, f), dvec3(l, b, -n)), dvec3(-1, -1, 0));
  expectNear(ndcOf(frustum(l, r, b, t, n, f), dvec3(r, t, -n)), dvec3(1, 1, 0));
}

TEST(MathProjection, SymmetricFrustumIsPerspective) {
  const double fovy = 0.8, aspect = 16.0 / 9.0, n = 0.3, f = 40;
  const double t = n * std::tan(fovy / 2), r = t * aspect;
  for (ClipDepthRange range : {kZeroToOne, kMinusOneToOne})
    expectNear(frustum(-r, r, -t, t, n, f, range), perspective(fovy, aspect, n, f, range));
}

TEST(MathProjection, OrthographicIsTheGlOrthoFormula) {
  const double l = -4, r = 2, b = -1, t = 3, n = 1, f = 5;
  // glOrtho: 2/(r-l) = 1/3, -(r+l)/(r-l) = 1/3, 2/(t-b) = 1/2, -(t+b)/(t-b) = -1/2,
  // -2/(f-n) = -1/2, -(f+n)/(f-n) = -3/2.
  const dmat4 glOrtho = mat4FromRows<double>(1.0 / 3, 0, 0, 1.0 / 3, 0, 0.5, 0, -0.5, 0, 0, -0.5, -1.5, 0, 0, 0, 1);
  expectNear(orthographic(l, r, b, t, n, f, kMinusOneToOne), glOrtho);
  EXPECT_NEAR(ndcDepthAt(glOrtho, n), -1.0, kTol);
  EXPECT_NEAR(ndcDepthAt(glOrtho, f), 1.0, kTol);
  // Zero-to-one: -1/(f-n) = -1/4, -n/(f-n) = -1/4.
  dmat4 zeroToOne = glOrtho;
  zeroToOne(2, 2) = -0.25;
  zeroToOne(2, 3) = -0.25;
  const dmat4 ortho = orthographic(l, r, b, t, n, f);
  expectNear(ortho, zeroToOne);
  EXPECT_NEAR(ndcDepthAt(ortho, n), 0.0, kTol);
  EXPECT_NEAR(ndcDepthAt(ortho, f), 1.0, kTol);
  expectNear(ndcOf(ortho, dvec3(l, t, -3)), dvec3(-1, 1, 0.5));
}

TEST(MathProjection, ViewportMatrixByHand) {
  // 640x480 at (10, 20), depth [0.25, 0.75]: half sizes 320, 240; y flipped.
  expectNear(viewportMatrix(10.0, 20.0, 640.0, 480.0, 0.25, 0.75),
             mat4FromRows<double>(320, 0, 0, 330, 0, -240, 0, 260, 0, 0, 0.5, 0.25, 0, 0, 0, 1));
  expectNear(viewportMatrix(10.0, 20.0, 640.0, 480.0, 0.25, 0.75, kMinusOneToOne),
             mat4FromRows<double>(320, 0, 0, 330, 0, -240, 0, 260, 0, 0, 0.25, 0.5, 0, 0, 0, 1));
}

TEST(MathProjection, ViewportMapsNdcCornersToWindowCornersWithYFlipped) {
  const double x = 10, y = 20, w = 640, h = 480;
  const dmat4 vp = viewportMatrix(x, y, w, h);
  auto window = [&](double nx, double ny, double nz) { return (vp * dvec4(nx, ny, nz, 1.0)).xyz(); };
  expectNear(window(-1, 1, 0), dvec3(x, y, 0));          // NDC top-left (+y up) -> window top-left
  expectNear(window(1, 1, 0), dvec3(x + w, y, 0));       // top-right
  expectNear(window(-1, -1, 1), dvec3(x, y + h, 1));     // bottom-left, far
  expectNear(window(1, -1, 1), dvec3(x + w, y + h, 1));  // bottom-right
  expectNear(window(0, 0, 0.5), dvec3(x + w / 2, y + h / 2, 0.5));
  // GL range: NDC depth -1..1 covers [minDepth, maxDepth].
  const dmat4 gl = viewportMatrix(x, y, w, h, 0.2, 0.9, kMinusOneToOne);
  EXPECT_NEAR((gl * dvec4(0, 0, -1, 1)).z, 0.2, kTol);
  EXPECT_NEAR((gl * dvec4(0, 0, 1, 1)).z, 0.9, kTol);
}

TEST(MathProjection, ViewportCommutesWithThePerspectiveDivide) {
  const dmat4 vp = viewportMatrix(0.0, 0.0, 800.0, 600.0);
  const dvec4 clip(0.3, -1.2, 0.8, 2.0);
  const dvec4 viaClip = vp * clip;
  expectNear(viaClip.xyz() / viaClip.w, (vp * dvec4(clip.xyz() / clip.w, 1.0)).xyz());
}

TEST(MathProjection, FloatVersionsAgreeWithDouble) {
  const mat4 f = perspective(1.0f, 1.5f, 0.1f, 100.0f) * lookAt(vec3(1, 2, 3), vec3(0, 0, 0), vec3(0, 1, 0));
  const dmat4 d = perspective(1.0, 1.5, 0.1, 100.0) * lookAt(dvec3(1, 2, 3), dvec3(0, 0, 0), dvec3(0, 1, 0));
  expectNear(dmat4(f), d, 1e-5);  // float rounding of entries up to ~1
}

}  // namespace
}  // namespace softgpu
