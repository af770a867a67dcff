// Model transforms (transform.hpp) against matrices written out by hand, plus the algebra
// they must obey: composition order, inverses, and translation as a shear of 4D space.
#include <gtest/gtest.h>

#include <numbers>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kPi = std::numbers::pi;
// Double-precision inputs: errors are a few ulps of values of order 1.
constexpr double kTol = 1e-12;

void expectNear(const dmat4& actual, const dmat4& expected, double tol = kTol) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tol) << "at row " << r << ", col " << c;
}
void expectNear(const dvec4& actual, const dvec4& expected, double tol = kTol) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}
dvec4 point(double x, double y, double z) { return {x, y, z, 1.0}; }
dvec4 direction(double x, double y, double z) { return {x, y, z, 0.0}; }

TEST(MathTransform, TranslateMatrix) {
  expectNear(translate(dvec3(2, -3, 5)), mat4FromRows<double>(1, 0, 0, 2, 0, 1, 0, -3, 0, 0, 1, 5, 0, 0, 0, 1));
}

TEST(MathTransform, TranslationIsA4DShearFixingTheDirectionHyperplane) {
  const dvec3 t(2, -3, 5);
  const dmat4 m = translate(t);
  // Directions (w = 0) form the fixed hyperplane: unchanged.
  expectNear(m * direction(1, 7, -4), direction(1, 7, -4));
  // Every vector moves parallel to that hyperplane by t times its w: a shear.
  for (double w : {1.0, 2.0, -0.5}) {
    const dvec4 v(1, 7, -4, w);
    expectNear(m * v - v, dvec4(t * w, 0.0));
  }
  expectNear(m * point(1, 1, 1), point(3, -2, 6));
  EXPECT_NEAR(determinant(m), 1.0, kTol);  // shears preserve 4D volume
}

TEST(MathTransform, ScaleMatrix) {
  expectNear(scale(dvec3(2, 3, 4)), mat4FromRows<double>(2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 0, 0, 0, 1));
  expectNear(scale(dvec3(2, 3, 4)) * point(1, 1, 1), point(2, 3, 4));
}

TEST(MathTransform, AxisRotationMatrices) {
  const double a = 0.3, c = std::cos(a), s = std::sin(a);
  expectNear(rotateX(a), mat4FromRows<double>(1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1));
  expectNear(rotateY(a), mat4FromRows<double>(c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1));
  expectNear(rotateZ(a), mat4FromRows<double>(c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1));
}

TEST(MathTransform, QuarterTurnsAreRightHanded) {
  expectNear(rotateX(kPi / 2) * direction(0, 1, 0), direction(0, 0, 1));
  expectNear(rotateY(kPi / 2) * direction(0, 0, 1), direction(1, 0, 0));
  expectNear(rotateZ(kPi / 2) * direction(1, 0, 0), direction(0, 1, 0));
}

TEST(MathTransform, AxisAngleMatchesAxisRotationsAndGlRotate) {
  const double a = 0.7;
  expectNear(rotate(a, dvec3(1, 0, 0)), rotateX(a));
  expectNear(rotate(a, dvec3(0, 2, 0)), rotateY(a));  // the axis is normalized
  expectNear(rotate(a, dvec3(0, 0, 1)), rotateZ(a));
  // A third of a turn about (1,1,1) cycles the axes x -> y -> z -> x.
  expectNear(rotate(2 * kPi / 3, dvec3(1, 1, 1)), mat4FromRows<double>(0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1));
}

TEST(MathTransform, RotationsAreOrthonormalWithUnitDeterminant) {
  const dmat4 r = rotate(1.1, dvec3(0.3, -2, 0.5));
  expectNear(transpose(r) * r, dmat4());
  expectNear(inverse(r), transpose(r));
  EXPECT_NEAR(determinant(r), 1.0, kTol);
}

TEST(MathTransform, EulerOrderNamesTheFirstRotationFirst) {
  const dvec3 angles(0.1, 0.2, 0.3);
  const dmat4 rx = rotateX(angles.x), ry = rotateY(angles.y), rz = rotateZ(angles.z);
  expectNear(rotateEuler(angles, EulerOrder::XYZ), rz * ry * rx);
  expectNear(rotateEuler(angles, EulerOrder::XZY), ry * rz * rx);
  expectNear(rotateEuler(angles, EulerOrder::YXZ), rz * rx * ry);
  expectNear(rotateEuler(angles, EulerOrder::YZX), rx * rz * ry);
  expectNear(rotateEuler(angles, EulerOrder::ZXY), ry * rx * rz);
  expectNear(rotateEuler(angles, EulerOrder::ZYX), rx * ry * rz);
  // By hand: quarter turns about x and y. XYZ: x turns y into z, then y turns z into x.
  const dvec3 quarterXY(kPi / 2, kPi / 2, 0);
  expectNear(rotateEuler(quarterXY, EulerOrder::XYZ) * direction(0, 1, 0), direction(1, 0, 0));
  // ZYX: y leaves y alone, then x turns it into z.
  expectNear(rotateEuler(quarterXY, EulerOrder::ZYX) * direction(0, 1, 0), direction(0, 0, 1));
}

TEST(MathTransform, ShearMatrix) {
  const dmat4 m = shear(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
  expectNear(m, mat4FromRows<double>(1, 1, 2, 0, 3, 1, 4, 0, 5, 6, 1, 0, 0, 0, 0, 1));
  // x' = x + 1y + 2z, y' = y + 3x + 4z, z' = z + 5x + 6y at (1, 2, 3).
  expectNear(m * point(1, 2, 3), point(9, 17, 20));
}

TEST(MathTransform, ReflectionMirrorsAboutThePlane) {
  const dmat4 m = reflection(dvec3(0, 0, 1), 2.0);  // the plane z = 2
  expectNear(m, mat4FromRows<double>(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 4, 0, 0, 0, 1));
  expectNear(m * point(1, 2, 5), point(1, 2, -1));
  expectNear(m * point(7, 8, 2), point(7, 8, 2));  // points on the plane stay
  expectNear(m * direction(0, 0, 1), direction(0, 0, -1));
  expectNear(m * m, dmat4());
  EXPECT_NEAR(determinant(m), -1.0, kTol);
  // Oblique plane x = y through the origin swaps x and y.
  const dmat4 diagonal = reflection(normalize(dvec3(1, -1, 0)), 0.0);
  expectNear(diagonal * point(1, 0, 3), point(0, 1, 3));
}

TEST(MathTransform, CompositionAppliesRightToLeft) {
  const dmat4 t = translate(dvec3(1, 0, 0)), r = rotateZ(kPi / 2);
  const dvec4 p = point(1, 0, 0);
  expectNear((t * r) * p, t * (r * p));
  expectNear((t * r) * p, point(1, 1, 0));  // rotate to (0,1,0), then move
  expectNear((r * t) * p, point(0, 2, 0));  // move to (2,0,0), then rotate
  EXPECT_GT(std::abs((t * r)(1, 3) - (r * t)(1, 3)), 0.5);  // T*R != R*T
}

TEST(MathTransform, InverseOfACompositionReversesTheOrder) {
  const dmat4 t = translate(dvec3(1, -2, 3)), r = rotate(0.4, dvec3(1, 2, 3)), s = scale(dvec3(2, 0.5, 4));
  const dmat4 m = t * r * s;
  expectNear(inverse(m), inverse(s) * inverse(r) * inverse(t));
  expectNear(inverse(t), translate(dvec3(-1, 2, -3)));
  expectNear(inverse(s), scale(dvec3(0.5, 2, 0.25)));
  expectNear(m * inverse(m), dmat4());
}

TEST(MathTransform, FloatOverloadsAgreeWithDouble) {
  const mat4 f = translate(vec3(1, 2, 3)) * rotate(0.5f, vec3(0, 1, 1)) *
                 rotateEuler(vec3(0.1f, 0.2f, 0.3f), EulerOrder::YZX) * shear(0.1f, 0.f, 0.f, 0.2f, 0.f, 0.f);
  const dmat4 d = translate(dvec3(1, 2, 3)) * rotate(0.5, dvec3(0, 1, 1)) *
                  rotateEuler(dvec3(0.1, 0.2, 0.3), EulerOrder::YZX) * shear(0.1, 0., 0., 0.2, 0., 0.);
  expectNear(dmat4(f), d, 1e-6);  // float rounding of values of order 1
}

}  // namespace
}  // namespace softgpu
