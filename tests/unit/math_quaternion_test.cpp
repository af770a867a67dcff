// Quaternions (quaternion.hpp): Hamilton product rules and order, agreement with the rotation
// matrices of transform.hpp, matrix round trips through every branch of Shepperd's method,
// and slerp's endpoints, midpoint, speed and shortest-path choice.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;  // double arithmetic on values of order 1

void expectNear(const dquat& actual, const dquat& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
  EXPECT_NEAR(actual.w, expected.w, tol);
}
// q and -q are the same rotation.
void expectSameRotation(const dquat& actual, const dquat& expected, double tol = kTol) {
  expectNear(dot(actual, expected) < 0 ? -actual : actual, expected, tol);
}
void expectNear(const dvec3& actual, const dvec3& expected, double tol = kTol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}
void expectNear(const dmat3& actual, const dmat3& expected, double tol = kTol) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tol) << "at row " << r << ", col " << c;
}

TEST(MathQuaternion, IdentityIsTheDefault) {
  expectNear(dquat(), dquat(0, 0, 0, 1));
  expectNear(dquat::identity(), dquat(0, 0, 0, 1));
  expectNear(rotate(dquat::identity(), dvec3(1, 2, 3)), dvec3(1, 2, 3));
}

TEST(MathQuaternion, FromAxisAngleByHand) {
  const double h = std::sqrt(0.5);  // sin and cos of 45 degrees, half of the quarter turn
  expectNear(dquat::fromAxisAngle(kPi / 2, dvec3(0, 0, 5)), dquat(0, 0, h, h));
  expectNear(dquat::fromAxisAngle(kPi, dvec3(1, 0, 0)), dquat(1, 0, 0, 0));
}

TEST(MathQuaternion, HamiltonProductRules) {
  const dquat i(1, 0, 0, 0), j(0, 1, 0, 0), k(0, 0, 1, 0), minusOne(0, 0, 0, -1);
  expectNear(i * i, minusOne);
  expectNear(j * j, minusOne);
  expectNear(k * k, minusOne);
  expectNear(i * j, k);
  expectNear(j * i, -k);
  expectNear(j * k, i);
  expectNear(k * i, j);
  // (1 + 2i + 3j + 4k)(5 + 6i + 7j + 8k) = -60 + 12i + 30j + 24k, multiplied out by hand.
  expectNear(dquat(2, 3, 4, 1) * dquat(6, 7, 8, 5), dquat(12, 30, 24, -60));
}

TEST(MathQuaternion, ProductAppliesTheRightFactorFirst) {
  const dquat a = dquat::fromAxisAngle(0.9, dvec3(1, 0, 0)), b = dquat::fromAxisAngle(0.4, dvec3(0, 1, 1));
  const dvec3 v(0.3, -1.2, 2.0);
  expectNear(rotate(a * b, v), rotate(a, rotate(b, v)));
  expectNear(toMat3(a * b), toMat3(a) * toMat3(b));
  // Quarter turns: about z then about x sends x to y, then to z.
  const dquat z90 = dquat::fromAxisAngle(kPi / 2, dvec3(0, 0, 1)), x90 = dquat::fromAxisAngle(kPi / 2, dvec3(1, 0, 0));
  expectNear(rotate(x90 * z90, dvec3(1, 0, 0)), dvec3(0, 0, 1));
  expectNear(rotate(z90 * x90, dvec3(1, 0, 0)), dvec3(0, 1, 0));
}

TEST(MathQuaternion, ConjugateInverseNormalizeDot) {
  const dquat q(1, -2, 3, 4);
  expectNear(conjugate(q), dquat(-1, 2, -3, 4));
  EXPECT_NEAR(dot(q, q), 30.0, kTol);
  expectNear(q * inverse(q), dquat::identity());
  expectNear(inverse(q) * q, dquat::identity());
  EXPECT_NEAR(length(normalize(q)), 1.0, kTol);
  const dquat unit = normalize(q);
  expectNear(inverse(unit), conjugate(unit));
}

TEST(MathQuaternion, RotateAgreesWithTheAxisAngleMatrix) {
  const dvec3 axis(0.2, -0.7, 1.5);
  const double angle = 2.3;
  const dquat q = dquat::fromAxisAngle(angle, axis);
  const dmat4 m = rotate(angle, axis);
  for (const dvec3& v : {dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(-3, 2, 0.5)})
    expectNear(rotate(q, v), (m * dvec4(v, 0.0)).xyz());
}

TEST(MathQuaternion, ToMatrixByHand) {
  const double h = std::sqrt(0.5);
  expectNear(toMat3(dquat(0, 0, h, h)), mat3FromRows<double>(0, -1, 0, 1, 0, 0, 0, 0, 1));  // quarter turn about z
  expectNear(toMat3(dquat(1, 0, 0, 0)), mat3FromRows<double>(1, 0, 0, 0, -1, 0, 0, 0, -1));  // half turn about x
  const dmat4 m4 = toMat4(dquat::fromAxisAngle(0.8, dvec3(1, 1, 0)));
  const dmat4 expected = rotate(0.8, dvec3(1, 1, 0));
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(m4(r, c), expected(r, c), kTol);
}

TEST(MathQuaternion, MatrixRoundTripThroughEveryShepperdBranch) {
  // Small angles take the trace branch; half turns about x, y, z make the trace -1 and pick
  // the x, y and z branches; the rest are generic.
  const dquat cases[] = {
      dquat::fromAxisAngle(0.1, dvec3(1, 2, 3)),    dquat::fromAxisAngle(kPi, dvec3(1, 0, 0)),
      dquat::fromAxisAngle(kPi, dvec3(0, 1, 0)),    dquat::fromAxisAngle(kPi, dvec3(0, 0, 1)),
      dquat::fromAxisAngle(3.0, dvec3(1, 0.1, 0)),  dquat::fromAxisAngle(3.0, dvec3(0.1, 1, 0.2)),
      dquat::fromAxisAngle(3.0, dvec3(0, 0.2, 1)),  dquat::fromAxisAngle(-2.0, dvec3(-1, 0.5, 0.25)),
      dquat::identity(),
  };
  for (const dquat& q : cases) {
    expectSameRotation(dquat::fromMat3(toMat3(q)), q);
    expectNear(toMat3(dquat::fromMat3(toMat3(q))), toMat3(q));
  }
}

TEST(MathQuaternion, SlerpEndpointsMidpointAndConstantSpeed) {
  const dvec3 axis(0, 0, 1);
  const dquat a = dquat::fromAxisAngle(0.2, axis), b = dquat::fromAxisAngle(1.8, axis);
  expectNear(slerp(a, b, 0.0), a);
  expectNear(slerp(a, b, 1.0), b);
  expectNear(slerp(a, b, 0.5), dquat::fromAxisAngle(1.0, axis));
  expectNear(slerp(a, b, 0.25), dquat::fromAxisAngle(0.6, axis));
  EXPECT_NEAR(length(slerp(a, b, 0.37)), 1.0, kTol);
}

TEST(MathQuaternion, SlerpTakesTheShortWayRound) {
  const dvec3 axis(1, 1, 0);
  const dquat a = dquat::fromAxisAngle(0.1, axis), b = dquat::fromAxisAngle(0.5, axis);
  // -b is the same rotation as b; interpolating toward it must not go the long way.
  expectSameRotation(slerp(a, -b, 0.5), dquat::fromAxisAngle(0.3, axis));
  // 170 and -170 degrees are 20 degrees apart through 180, not 340 through 0.
  const dquat p = dquat::fromAxisAngle(kPi * 170 / 180, axis), n = dquat::fromAxisAngle(-kPi * 170 / 180, axis);
  expectSameRotation(slerp(p, n, 0.5), dquat::fromAxisAngle(kPi, axis));
}

TEST(MathQuaternion, SlerpOfNearlyParallelInputsFallsBackToNlerp) {
  const dvec3 axis(0, 1, 0);
  // A rotation angle of 2e-3 is a quaternion angle of 1e-3, inside the nlerp fallback.
  const dquat a = dquat::identity(), b = dquat::fromAxisAngle(2e-3, axis);
  expectNear(slerp(a, b, 0.3), dquat::fromAxisAngle(0.6e-3, axis), 1e-10);
  expectNear(slerp(a, a, 0.5), a);  // identical inputs: no division by sin(0)
  const quat af = quat::identity(), bf = quat::fromAxisAngle(1e-7f, vec3(0, 1, 0));
  const quat mid = slerp(af, bf, 0.5f);
  EXPECT_TRUE(std::isfinite(mid.x) && std::isfinite(mid.y) && std::isfinite(mid.z) && std::isfinite(mid.w));
}

}  // namespace
}  // namespace softgpu
