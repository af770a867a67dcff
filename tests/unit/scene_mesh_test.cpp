// Tests of the Mesh helpers: computeBounds and computeSmoothNormals (scene layer).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "softgpu/scene/mesh.hpp"

namespace softgpu {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-6f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

Mesh meshOf(std::vector<vec3> points, std::vector<std::uint32_t> indices) {
  Mesh mesh;
  for (const vec3& p : points) mesh.positions.emplace_back(p, 1.0f);
  mesh.indices = std::move(indices);
  return mesh;
}

TEST(SceneMesh, BoundsCoverReferencedFinitePositionsOnly) {
  Mesh mesh = meshOf({{0, 0, 0}, {1, 2, 3}, {-1, 0.5f, 0}, {100, 100, 100}, {kNaN, 0, 0}, {0, kInf, 0}},
                     {0, 1, 2, 0, 4, 5});  // vertex 3 is never used
  const Bounds bounds = computeBounds(mesh);
  expectNear(bounds.min, {-1, 0, 0});
  expectNear(bounds.max, {1, 2, 3});
  expectNear(bounds.center(), {0, 1, 1.5f});
  EXPECT_NEAR(bounds.radius(), std::sqrt(4.0f + 4.0f + 9.0f) * 0.5f, 1e-6f);
}

TEST(SceneMesh, BoundsOfAMeshWithNothingFiniteAreZero) {
  const Bounds empty = computeBounds(Mesh{});
  expectNear(empty.min, vec3(0.0f));
  expectNear(empty.max, vec3(0.0f));
  const Bounds allNaN = computeBounds(meshOf({{kNaN, 0, 0}, {0, kNaN, 0}, {0, 0, kNaN}}, {0, 1, 2}));
  expectNear(allNaN.min, vec3(0.0f));
  expectNear(allNaN.max, vec3(0.0f));
}

TEST(SceneMesh, SmoothNormalsAreAreaWeightedSums) {
  // Two triangles share the edge 0-1 along the y axis: one in the xy plane with area 2
  // (face normal +z), one in the yz plane with area 4 (face normal +x). The shared corners sum
  // the unnormalized face normals, (0,0,4) + (8,0,0), so they lean twice as far to +x as to +z.
  Mesh mesh = meshOf({{0, 0, 0}, {0, 2, 0}, {-2, 0, 0}, {0, 0, 4}}, {0, 1, 2, 0, 1, 3});
  computeSmoothNormals(mesh);
  ASSERT_EQ(mesh.normals.size(), 4u);
  const vec3 leaning = normalize(vec3(8, 0, 4));
  expectNear(mesh.normals[0], leaning);
  expectNear(mesh.normals[1], leaning);
  expectNear(mesh.normals[2], {0, 0, 1});
  expectNear(mesh.normals[3], {1, 0, 0});
}

TEST(SceneMesh, DegenerateAndUnusedVerticesGetTheDefaultNormal) {
  // A zero-area triangle (collinear corners) and a vertex no triangle uses.
  Mesh mesh = meshOf({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}}, {0, 1, 2});
  computeSmoothNormals(mesh);
  ASSERT_EQ(mesh.normals.size(), 4u);
  for (const vec3& n : mesh.normals) expectNear(n, {0, 0, 1});
}

TEST(SceneMesh, OppositeFacesCancelToTheDefaultNormal) {
  Mesh mesh = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 1});
  computeSmoothNormals(mesh);
  for (const vec3& n : mesh.normals) expectNear(n, {0, 0, 1});
}

TEST(SceneMesh, NonFiniteTrianglesDoNotPoisonTheirNeighbours) {
  // Triangle 0 is fine (normal +z); triangle 1 shares vertex 0 but has a NaN corner.
  Mesh mesh = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {kNaN, 0, 0}, {0, 0, kInf}}, {0, 1, 2, 0, 3, 4});
  computeSmoothNormals(mesh);
  expectNear(mesh.normals[0], {0, 0, 1});
  expectNear(mesh.normals[1], {0, 0, 1});
  expectNear(mesh.normals[3], {0, 0, 1});  // no finite face at all: the default
  for (const vec3& n : mesh.normals) EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
}

TEST(SceneMesh, OutOfRangeIndicesAreIgnored) {
  Mesh mesh = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2, 0, 1, 99});
  computeSmoothNormals(mesh);
  for (const vec3& n : mesh.normals) expectNear(n, {0, 0, 1});
  const Bounds bounds = computeBounds(mesh);
  expectNear(bounds.max, {1, 1, 0});
}

TEST(SceneMesh, SharedKeysGiveSplitVerticesOneNormal) {
  // A square folded along its diagonal, with vertex 0 split in two (as a texture seam would):
  // vertices 0 and 4 are the same point. Per vertex they would get each face's own normal;
  // with one shared key they get the sum of both.
  Mesh mesh = meshOf({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}, {0, 0, 0}}, {0, 1, 2, 4, 2, 3});
  Mesh perVertex = mesh;
  computeSmoothNormals(perVertex);
  expectNear(perVertex.normals[0], {0, 0, 1});

  const std::vector<std::uint32_t> positionKey{0, 1, 2, 3, 0};
  computeSmoothNormals(mesh, positionKey);
  const vec3 faceA = cross(vec3(1, 0, 0), vec3(1, 1, 0));  // (0, 0, 1)
  const vec3 faceB = cross(vec3(1, 1, 0), vec3(0, 1, 1));  // (1, -1, 1)
  const vec3 shared = normalize(faceA + faceB);
  expectNear(mesh.normals[0], shared);
  expectNear(mesh.normals[4], shared);
  expectNear(mesh.normals[2], shared);  // vertex 2 is in both faces anyway
  expectNear(mesh.normals[1], normalize(faceA));
}

// Each product rounded on its own, as in lpref's build (no FMA): the volatile stores keep the
// compiler from fusing them in this file, which is built with -march=native.
float productDifference(float a, float b, float c, float d) {
  volatile float ab = a * b, cd = c * d;
  return ab - cd;
}
float sumOfSquares(float x, float y, float z) {
  volatile float xx = x * x, yy = y * y, zz = z * z;
  volatile float xy = xx + yy;
  return xy + zz;
}

TEST(SceneMesh, SmoothNormalsRoundLikeTheReferenceRenderer) {
  // lpref: n = cross(b - a, c - a) (glm), n / length(n), all in float without fused
  // multiply-adds. Our normals must be bit-identical for the same triangle.
  std::uint32_t state = 12345;
  auto random = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 16777216.0f * 4.0f - 2.0f;
  };
  for (int trial = 0; trial < 1000; ++trial) {
    const vec3 a(random(), random(), random()), b(random(), random(), random()), c(random(), random(), random());
    Mesh mesh = meshOf({a, b, c}, {0, 1, 2});
    computeSmoothNormals(mesh);
    const vec3 u = b - a, v = c - a;
    const vec3 n(productDifference(u.y, v.z, v.y, u.z), productDifference(u.z, v.x, v.z, u.x),
                 productDifference(u.x, v.y, v.x, u.y));
    const float len = std::sqrt(sumOfSquares(n.x, n.y, n.z));
    const vec3 expected(n.x / len, n.y / len, n.z / len);
    ASSERT_EQ(mesh.normals[0], expected) << "trial " << trial;
  }
}

TEST(SceneMesh, NormalizeNormalsMakesUnitLengthOrTheDefault) {
  Mesh mesh;
  mesh.normals = {{0, 0, 2}, {3, 4, 0}, {0, 0, 0}, {kNaN, 1, 0}, {kInf, 0, 0}};
  normalizeNormals(mesh);
  expectNear(mesh.normals[0], {0, 0, 1});
  expectNear(mesh.normals[1], {0.6f, 0.8f, 0});
  for (int i = 2; i < 5; ++i) expectNear(mesh.normals[i], {0, 0, 1});
}

TEST(SceneMesh, SharedKeysMustCoverEveryPosition) {
  Mesh mesh = meshOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2});
  const std::vector<std::uint32_t> tooShort{0, 1};
  EXPECT_THROW(computeSmoothNormals(mesh, tooShort), std::invalid_argument);
}

}  // namespace
}  // namespace softgpu
