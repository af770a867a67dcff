// Singular values and condition numbers (condition.hpp): known decompositions, the classic
// values (identity, rotations, flat scales, singular matrices) and the documented resolution
// limit of going through A^T A.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void expectNear(const dvec3& actual, const dvec3& expected, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}

TEST(MathCondition, IdentityAndUniformScalesHaveConditionOne) {
  EXPECT_DOUBLE_EQ(conditionNumber(dmat3()), 1.0);
  EXPECT_DOUBLE_EQ(conditionNumber(mat4()), 1.0);
  EXPECT_NEAR(conditionNumber(scale(dvec3(3, 3, 3))), 1.0, 1e-14);
  expectNear(singularValues(dmat3()), dvec3(1, 1, 1), 0.0);
}

TEST(MathCondition, FlatScale) {
  EXPECT_NEAR(conditionNumber(scale(dvec3(1, 1, 1e-4))), 1e4, 1e4 * 1e-12);
  // float: 1e-4f is 1e-4 to 7 digits.
  EXPECT_NEAR(conditionNumber(scale(vec3(1, 1, 1e-4f))), 1e4, 1e4 * 1e-6);
  expectNear(singularValues(linearPart(scale(dvec3(-5, 2, 3)))), dvec3(5, 3, 2), 1e-14);  // sign is not magnitude
}

TEST(MathCondition, RotationsHaveConditionOne) {
  for (const dmat4& r : {rotateX(0.3), rotateY(-2.0), rotateZ(3.1), rotate(1.7, dvec3(1, -2, 0.5)),
                         rotateEuler(dvec3(0.4, 1.2, -0.7), EulerOrder::ZXY)})
    EXPECT_NEAR(conditionNumber(r), 1.0, 1e-12);
  EXPECT_NEAR(conditionNumber(rotate(1.7f, vec3(1, -2, 0.5f))), 1.0, 1e-6);  // float entries
}

TEST(MathCondition, SingularValuesOfARotatedDiagonalMatrix) {
  // A = R1 diag(7, 2, 0.5) R2 has exactly those singular values.
  const dmat3 a = linearPart(rotate(0.8, dvec3(1, 2, 3)) * scale(dvec3(2, 0.5, 7)) * rotate(-1.3, dvec3(0, 1, -1)));
  expectNear(singularValues(a), dvec3(7, 2, 0.5), 1e-12);
  EXPECT_NEAR(conditionNumber(a), 14.0, 1e-11);
}

TEST(MathCondition, ShearHasTheGoldenRatioSquared) {
  // x' = x + y: the 2x2 block [[1, 1], [0, 1]] has singular values phi and 1/phi; z keeps 1.
  const double phi = (1 + std::sqrt(5.0)) / 2;
  expectNear(singularValues(linearPart(shear(1.0, 0.0, 0.0, 0.0, 0.0, 0.0))), dvec3(phi, 1, 1 / phi), 1e-14);
  EXPECT_NEAR(conditionNumber(shear(1.0, 0.0, 0.0, 0.0, 0.0, 0.0)), phi * phi, 1e-13);
}

TEST(MathCondition, TranslationDoesNotChangeTheCondition) {
  EXPECT_NEAR(conditionNumber(translate(dvec3(100, -50, 7)) * scale(dvec3(2, 1, 1))), 2.0, 1e-14);
}

TEST(MathCondition, SingularMatricesAreInfinite) {
  EXPECT_EQ(conditionNumber(dmat3(dvec3(0), dvec3(0), dvec3(0))), kInf);
  EXPECT_EQ(conditionNumber(scale(dvec3(1, 1, 0))), kInf);
  EXPECT_EQ(conditionNumber(mat3FromRows<double>(1, 2, 3, 4, 5, 6, 7, 8, 9)), kInf);  // row 2 = 2 row 1 - row 0
  EXPECT_EQ(conditionNumber(mat3FromRows<float>(1, 2, 3, 2, 4, 6, -1, -2, -3)), kInf);  // rank 1
  // Rank 2 after rotations, so no entry is zero.
  const dmat4 flat = rotate(0.7, dvec3(1, 1, 1)) * scale(dvec3(3, 2, 0)) * rotate(2.1, dvec3(1, 0, 2));
  EXPECT_EQ(conditionNumber(flat), kInf);
  EXPECT_EQ(singularValues(linearPart(flat)).z, 0.0);
}

TEST(MathCondition, ResolutionLimitOfTheNormalEquations) {
  // Documented: singular values below ~6e-8 of the largest are not resolvable through A^T A.
  EXPECT_NEAR(conditionNumber(scale(dvec3(1, 1, 1e-7))), 1e7, 1e7 * 1e-9);
  EXPECT_EQ(conditionNumber(scale(dvec3(1, 1, 1e-9))), kInf);
}

TEST(MathCondition, NonFiniteInputGivesNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(conditionNumber(scale(dvec3(1, nan, 1)))));
  EXPECT_TRUE(std::isnan(conditionNumber(scale(dvec3(1, kInf, 1)))));
  EXPECT_TRUE(std::isnan(singularValues(linearPart(scale(dvec3(nan, 1, 1)))).x));
}

}  // namespace
}  // namespace softgpu
