// The core vector and matrix operations (vec.hpp, mat.hpp): hand-computed products, inverses,
// determinants and the normal matrix; and the same code run with F = Lanes (the SIMD type),
// checked lane by lane against F = float.
#include <gtest/gtest.h>

#include "softgpu/math.hpp"

namespace softgpu {
namespace {

constexpr double kTol = 1e-12;  // double arithmetic on small integers and fractions

void expectNear(const dmat4& actual, const dmat4& expected, double tol = kTol) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tol) << "at row " << r << ", col " << c;
}
void expectNear(const dmat3& actual, const dmat3& expected, double tol = kTol) {
  expectNear(dmat4(actual), dmat4(expected), tol);
}
void expectNear(const dvec3& actual, const dvec3& expected, double tol = kTol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}

// --- scalar -------------------------------------------------------------------------------

TEST(MathVecMat, VectorProductsByHand) {
  const dvec3 a(1, 2, 3), b(4, -5, 6);
  EXPECT_EQ(dot(a, b), 12.0);
  EXPECT_EQ(cross(a, b), dvec3(27, 6, -13));
  EXPECT_EQ(cross(dvec3(1, 0, 0), dvec3(0, 1, 0)), dvec3(0, 0, 1));  // right-handed
  EXPECT_EQ(length(dvec3(2, 3, 6)), 7.0);
  expectNear(normalize(dvec3(2, 3, 6)), dvec3(2.0 / 7, 3.0 / 7, 6.0 / 7));
  EXPECT_EQ(reflect(dvec3(1, -1, 0), dvec3(0, 1, 0)), dvec3(1, 1, 0));
}

TEST(MathVecMat, FromRowsIsRowMajorOnPaperAndColumnMajorInMemory) {
  const dmat4 m = mat4FromRows<double>(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
  EXPECT_EQ(m(0, 1), 2.0);
  EXPECT_EQ(m(1, 0), 5.0);
  EXPECT_EQ(m.col[1], dvec4(2, 6, 10, 14));
  EXPECT_EQ(m * dvec4(1, 0, 0, 0), dvec4(1, 5, 9, 13));  // M e0 = column 0
}

TEST(MathVecMat, MatrixProductByHand) {
  const dmat3 a = mat3FromRows<double>(1, 2, 0, 0, 1, 0, 0, 0, 1), b = mat3FromRows<double>(1, 0, 0, 3, 1, 0, 0, 0, 2);
  expectNear(a * b, mat3FromRows<double>(7, 2, 0, 3, 1, 0, 0, 0, 2));
  expectNear(b * a, mat3FromRows<double>(1, 2, 0, 3, 7, 0, 0, 0, 2));
}

TEST(MathVecMat, TransposeByHandAndOfAProduct) {
  const dmat4 a = mat4FromRows<double>(1, 2, 3, 4, 5, 6, 7, 8, 2, 6, 4, 8, 3, 1, 1, 2);
  expectNear(transpose(a), mat4FromRows<double>(1, 5, 2, 3, 2, 6, 6, 1, 3, 7, 4, 1, 4, 8, 8, 2));
  const dmat4 b = translate(dvec3(1, 2, 3)) * scale(dvec3(2, 3, 4));
  expectNear(transpose(a * b), transpose(b) * transpose(a));
  expectNear(transpose(transpose(a)), a);
}

TEST(MathVecMat, DeterminantAndInverseByHand) {
  const dmat4 a = mat4FromRows<double>(1, 2, 3, 4, 5, 6, 7, 8, 2, 6, 4, 8, 3, 1, 1, 2);
  EXPECT_NEAR(determinant(a), 72.0, kTol);
  // The adjugate over the determinant, cofactors computed by hand (exact fractions).
  const dmat4 adjugate = mat4FromRows<double>(-12, 4, -4, 24, -60, 20, 16, -24, 12, 20, -20, -24, 42, -26, 8, 24);
  dmat4 expected;
  for (int c = 0; c < 4; ++c) expected.col[c] = adjugate.col[c] * (1.0 / 72);
  expectNear(inverse(a), expected);
  expectNear(a * inverse(a), dmat4());

  const dmat3 b = mat3FromRows<double>(2, 1, 0, 1, 3, 1, 0, 1, 4);
  EXPECT_NEAR(determinant(b), 18.0, kTol);
  const dmat3 bAdjugate = mat3FromRows<double>(11, -4, 1, -4, 8, -2, 1, -2, 5);
  expectNear(inverse(b), dmat3(bAdjugate.col[0] / 18.0, bAdjugate.col[1] / 18.0, bAdjugate.col[2] / 18.0));
  // An affine transform: inverse scale, then inverse translation.
  expectNear(inverse(mat4FromRows<double>(2, 0, 0, 1, 0, 3, 0, 2, 0, 0, 4, 3, 0, 0, 0, 1)),
             mat4FromRows<double>(0.5, 0, 0, -0.5, 0, 1.0 / 3, 0, -2.0 / 3, 0, 0, 0.25, -0.75, 0, 0, 0, 1));
}

TEST(MathVecMat, NormalMatrixKeepsNormalsPerpendicularUnderNonUniformScale) {
  // A plane with normal (1, 1, 0) / sqrt 2 and tangent (1, -1, 0), squashed 4:1 along x.
  const dmat4 m = translate(dvec3(5, 0, 0)) * scale(dvec3(4, 1, 1));
  const dvec3 normal = normalize(dvec3(1, 1, 0)), tangent(1, -1, 0);
  const dvec3 movedTangent = linearPart(m) * tangent;                  // (4, -1, 0)
  EXPECT_NEAR(dot(linearPart(m) * normal, movedTangent), 15 / std::sqrt(2.0), kTol);  // naive: not perpendicular
  const dvec3 movedNormal = normalMatrix(m) * normal;                  // (1/4, 1, 0) / sqrt 2
  expectNear(movedNormal, dvec3(0.25, 1, 0) / std::sqrt(2.0));
  EXPECT_NEAR(dot(movedNormal, movedTangent), 0.0, kTol);
  // For a rotation the normal matrix is the rotation itself.
  const dmat4 r = rotate(0.9, dvec3(1, 2, -1));
  expectNear(normalMatrix(r), linearPart(r));
}

// --- lanes --------------------------------------------------------------------------------

/// A Lanes value whose lane i holds value(i).
template <class PerLane> Lanes lanesOf(PerLane value) {
  return Lanes([&](auto i) { return float(value(int(i))); });
}
template <class PerLane> vec3T<Lanes> vec3Lanes(PerLane value) {
  return {lanesOf([&](int i) { return value(i).x; }), lanesOf([&](int i) { return value(i).y; }),
          lanesOf([&](int i) { return value(i).z; })};
}
template <class PerLane> mat4T<Lanes> mat4Lanes(PerLane value) {
  mat4T<Lanes> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = lanesOf([&](int i) { return value(i)(r, c); });
  return m;
}
vec3 laneOf(const vec3T<Lanes>& v, int i) { return {v.x[i], v.y[i], v.z[i]}; }
vec4 laneOf(const vec4T<Lanes>& v, int i) { return {v.x[i], v.y[i], v.z[i], v.w[i]}; }
mat4 laneOf(const mat4T<Lanes>& m, int i) {
  return {laneOf(m.col[0], i), laneOf(m.col[1], i), laneOf(m.col[2], i), laneOf(m.col[3], i)};
}
mat3 laneOf(const mat3T<Lanes>& m, int i) { return {laneOf(m.col[0], i), laneOf(m.col[1], i), laneOf(m.col[2], i)}; }

// SIMD and scalar code may round differently (fused multiply-add, reassociation), so compare
// to a few float ulps of the magnitudes involved (up to ~30 here) rather than bitwise.
constexpr float kLaneTol = 2e-5f;
void expectLaneEq(const vec3& simd, const vec3& scalar, int lane) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(simd[k], scalar[k], kLaneTol) << "lane " << lane << " component " << k;
}
void expectLaneEq(const mat4& simd, const mat4& scalar, int lane) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(simd(r, c), scalar(r, c), kLaneTol) << "lane " << lane << " at " << r << ", " << c;
}

vec3 laneVectorA(int i) { return {1.0f + i, 2.0f - 0.5f * i, 0.25f * i - 1.0f}; }
vec3 laneVectorB(int i) { return {0.5f * i, -1.0f, 3.0f - 0.125f * i}; }
mat4 laneMatrix(int i) {
  return translate(vec3(float(i), 1, -2)) * rotate(0.2f * float(i + 1), vec3(1, 2, 3)) *
         scale(vec3(1.0f + 0.1f * i, 2, 0.5f));
}

TEST(MathVecMatLanes, VectorOpsMatchScalarLaneByLane) {
  const vec3T<Lanes> a = vec3Lanes(laneVectorA), b = vec3Lanes(laneVectorB);
  const vec3T<Lanes> sum = a + b, diff = a - b, prod = a * b, scaled = a * Lanes(2.5f), crossed = cross(a, b);
  const vec3T<Lanes> unit = normalize(a), reflected = reflect(a, normalize(b)), mixed = mix(a, b, Lanes(0.25f));
  const vec3T<Lanes> lo = min(a, b), hi = max(a, b), magnitude = abs(a);
  const vec3T<Lanes> picked = select(a.x > b.x, a, b);
  const Lanes dots = dot(a, b), lengths = length(a);
  for (int i = 0; i < kLaneCount; ++i) {
    const vec3 sa = laneVectorA(i), sb = laneVectorB(i);
    expectLaneEq(laneOf(sum, i), sa + sb, i);
    expectLaneEq(laneOf(diff, i), sa - sb, i);
    expectLaneEq(laneOf(prod, i), sa * sb, i);
    expectLaneEq(laneOf(scaled, i), sa * 2.5f, i);
    expectLaneEq(laneOf(crossed, i), cross(sa, sb), i);
    expectLaneEq(laneOf(unit, i), normalize(sa), i);
    expectLaneEq(laneOf(reflected, i), reflect(sa, normalize(sb)), i);
    expectLaneEq(laneOf(mixed, i), mix(sa, sb, 0.25f), i);
    expectLaneEq(laneOf(lo, i), min(sa, sb), i);
    expectLaneEq(laneOf(hi, i), max(sa, sb), i);
    expectLaneEq(laneOf(magnitude, i), abs(sa), i);
    expectLaneEq(laneOf(picked, i), sa.x > sb.x ? sa : sb, i);
    EXPECT_NEAR(dots[i], dot(sa, sb), kLaneTol) << "lane " << i;
    EXPECT_NEAR(lengths[i], length(sa), kLaneTol) << "lane " << i;
  }
}

TEST(MathVecMatLanes, MatrixOpsMatchScalarLaneByLane) {
  const mat4T<Lanes> m = mat4Lanes(laneMatrix), other = mat4Lanes([](int i) { return laneMatrix(i + 3); });
  const vec3T<Lanes> v = vec3Lanes(laneVectorA);
  const mat4T<Lanes> product = m * other, inv = inverse(m), tr = transpose(m);
  const vec4T<Lanes> applied = m * vec4T<Lanes>(v, Lanes(1.0f));
  const mat3T<Lanes> normals = normalMatrix(m);
  const Lanes det = determinant(m);
  for (int i = 0; i < kLaneCount; ++i) {
    const mat4 sm = laneMatrix(i), so = laneMatrix(i + 3);
    expectLaneEq(laneOf(product, i), sm * so, i);
    expectLaneEq(laneOf(inv, i), inverse(sm), i);
    expectLaneEq(laneOf(tr, i), transpose(sm), i);
    expectLaneEq(laneOf(applied, i).xyz(), (sm * vec4(laneVectorA(i), 1.0f)).xyz(), i);
    expectLaneEq(mat4(laneOf(normals, i)), mat4(normalMatrix(sm)), i);
    EXPECT_NEAR(det[i], determinant(sm), kLaneTol) << "lane " << i;
  }
}

TEST(MathVecMatLanes, DefaultMatrixIsIdentityInEveryLane) {
  const mat4T<Lanes> identity;
  for (int i = 0; i < kLaneCount; ++i) expectLaneEq(laneOf(identity, i), mat4(), i);
}

}  // namespace
}  // namespace softgpu
