// Tests of the built-in models: counts, normals, outward winding and closedness of the teapot,
// cube, UV sphere and plane, and the name table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include "softgpu/error.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace softgpu {
namespace {

vec3 corner(const Mesh& mesh, std::size_t triangle, int k) { return mesh.positions[mesh.indices[3 * triangle + k]].xyz(); }

vec3 faceNormal(const Mesh& mesh, std::size_t t) {
  const vec3 a = corner(mesh, t, 0), b = corner(mesh, t, 1), c = corner(mesh, t, 2);
  return cross(b - a, c - a);
}

// Divergence theorem: positive for a closed surface whose triangles wind counter-clockwise
// seen from outside. In double, for a stable sum.
double signedVolume(const Mesh& mesh) {
  double volume = 0.0;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
    volume += dot(dvec3(corner(mesh, t, 0)), cross(dvec3(corner(mesh, t, 1)), dvec3(corner(mesh, t, 2)))) / 6.0;
  return volume;
}

// Edges keyed by their two end POSITIONS (not vertex indices), so that seams between vertices
// with different normals or texcoords still count as shared; value = how many triangles use it.
std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> edgeUses(const Mesh& mesh) {
  std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> uses;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const vec3 p = corner(mesh, t, k), q = corner(mesh, t, (k + 1) % 3);
      auto a = std::make_tuple(p.x, p.y, p.z), b = std::make_tuple(q.x, q.y, q.z);
      ++uses[std::minmax(a, b)];
    }
  return uses;
}

// Every edge that two triangles share is walked once in each direction: the triangles on both
// sides of it (also across patch seams) wind the same way round, none is flipped.
void expectConsistentOrientation(const Mesh& mesh) {
  std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> directedUses;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const vec3 p = corner(mesh, t, k), q = corner(mesh, t, (k + 1) % 3);
      ++directedUses[{std::make_tuple(p.x, p.y, p.z), std::make_tuple(q.x, q.y, q.z)}];
    }
  for (const auto& [edge, uses] : directedUses) {
    ASSERT_EQ(uses, 1) << "an edge walked twice in the same direction";
  }
}

int countEdgesUsed(const Mesh& mesh, int times) {
  int count = 0;
  for (const auto& [edge, uses] : edgeUses(mesh)) count += uses == times;
  return count;
}

void expectWellFormed(const Mesh& mesh) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  if (!mesh.texcoords.empty()) {
    ASSERT_EQ(mesh.texcoords.size(), mesh.positions.size());
  }
  for (const std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
  for (const vec4& p : mesh.positions) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    ASSERT_EQ(p.w, 1.0f);
  }
  for (const vec3& n : mesh.normals) ASSERT_NEAR(length(n), 1.0f, 1e-5f);
  for (const vec2& uv : mesh.texcoords) {
    ASSERT_GE(uv.x, 0.0f);
    ASSERT_LE(uv.x, 1.0f);
    ASSERT_GE(uv.y, 0.0f);
    ASSERT_LE(uv.y, 1.0f);
  }
}

// Every triangle has area and winds counter-clockwise about its corners' normals.
void expectWindingFollowsNormals(const Mesh& mesh) {
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const vec3 geometric = faceNormal(mesh, t);
    ASSERT_GT(length(geometric), 0.0f) << "triangle " << t;
    for (int k = 0; k < 3; ++k)
      ASSERT_GT(dot(normalize(geometric), mesh.normals[mesh.indices[3 * t + k]]), 0.0f) << "triangle " << t;
  }
}

// --- teapot ------------------------------------------------------------------------------

// 32 patches of n x n quads, 2 triangles each, less one triangle per quad along the 8 patch
// edges that collapse to a point (4 at the top of the lid knob, 4 at the center of the bottom).
std::size_t expectedTeapotTriangles(int n) { return 32u * 2 * n * n - 8u * n; }

TEST(SceneTeapot, TriangleCountDropsOnlyThePoleTriangles) {
  for (const int n : {1, 2, 5, 12}) {
    SCOPED_TRACE(n);
    const Mesh mesh = makeTeapot(n);
    EXPECT_EQ(mesh.triangleCount(), expectedTeapotTriangles(n));
    EXPECT_EQ(mesh.positions.size(), 32u * (n + 1) * (n + 1));
  }
  EXPECT_EQ(makeTeapot().triangleCount(), 9120u);  // the default, tessellation 12
}

TEST(SceneTeapot, IsWellFormedWithUnitNormalsAndNoNaN) {
  const Mesh mesh = makeTeapot(12);
  expectWellFormed(mesh);
  expectWindingFollowsNormals(mesh);
}

TEST(SceneTeapot, StandsOnYZeroWithTheSpoutAlongPlusX) {
  const Bounds bounds = computeBounds(makeTeapot(16));
  EXPECT_NEAR(bounds.min.y, 0.0f, 1e-6f);   // the bottom
  EXPECT_NEAR(bounds.max.y, 3.15f, 1e-5f);  // the top of the lid knob
  EXPECT_NEAR(bounds.min.z, -2.0f, 1e-5f);  // the widest part of the body, radius 2
  EXPECT_NEAR(bounds.max.z, 2.0f, 1e-5f);
  EXPECT_NEAR(bounds.min.x, -2.0f - 1.0f, 0.02f);   // the handle
  EXPECT_NEAR(bounds.max.x, 2.0f + 1.43f, 0.02f);   // the spout's tip
}

TEST(SceneTeapot, GroupsNameThePartsInOrder) {
  const Mesh mesh = makeTeapot(4);
  const char* names[] = {"rim", "body", "handle", "spout", "lid", "bottom"};
  ASSERT_EQ(mesh.groups.size(), 6u);
  std::uint32_t next = 0;
  for (std::size_t g = 0; g < 6; ++g) {
    EXPECT_EQ(mesh.groups[g].name, names[g]);
    EXPECT_EQ(mesh.groups[g].firstTriangle, next);
    EXPECT_GT(mesh.groups[g].triangleCount, 0u);
    next += mesh.groups[g].triangleCount;
  }
  EXPECT_EQ(next, mesh.triangleCount());
}

TEST(SceneTeapot, EnclosesAPositiveVolume) {
  // Not quite closed (the lid rests inside the rim with a gap, the handle and spout end on the
  // body), but close: an outward surface encloses the body's roughly 26 cubic units.
  const double volume = signedVolume(makeTeapot(12));
  EXPECT_GT(volume, 20.0);
  EXPECT_LT(volume, 40.0);
}

TEST(SceneTeapot, EveryPatchFacesOutward) {
  // Two facts together rule out an inverted patch. (1) Across every seam and every inner edge
  // the orientation is consistent. (2) In each part, at the vertex that lies farthest in a
  // direction d (a support point, where the outward normal of a smooth surface is d), the
  // normal never points against d, and it points along d for most of the six axis directions.
  // With normals agreeing with the winding (checked above), the triangles then face outward.
  const Mesh mesh = makeTeapot(12);
  expectConsistentOrientation(mesh);
  const vec3 directions[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const MeshGroup& part : mesh.groups) {
    SCOPED_TRACE(part.name);
    float alignment = 0.0f;
    for (const vec3& d : directions) {
      float farthest = -1e30f;
      std::uint32_t support = 0;
      for (std::size_t i = 3 * part.firstTriangle; i < 3 * (part.firstTriangle + part.triangleCount); ++i)
        if (const float reach = dot(mesh.positions[mesh.indices[i]].xyz(), d); reach > farthest) {
          farthest = reach;
          support = mesh.indices[i];
        }
      // 0 where the support point is on an open border (the handle's ends, the bottom edge).
      EXPECT_GT(dot(mesh.normals[support], d), -0.01f);
      alignment += dot(mesh.normals[support], d);
    }
    EXPECT_GT(alignment, 4.0f);
  }
}

TEST(SceneTeapot, PatchSeamsAreSharedExactly) {
  // With positions welded across patch seams, the only edges used once are the teapot's real
  // open borders, each n edges long per patch: the rim's inner lip and the lid's outer edge
  // (4 patches each), the two ends of the handle and of the spout (2 patches each, per end).
  for (const int n : {3, 12}) {
    SCOPED_TRACE(n);
    const Mesh mesh = makeTeapot(n);
    EXPECT_EQ(countEdgesUsed(mesh, 1), 16 * n);
    EXPECT_EQ(countEdgesUsed(mesh, 2) + countEdgesUsed(mesh, 1), static_cast<int>(edgeUses(mesh).size()));
  }
}

TEST(SceneTeapot, PoleNormalsPointAlongTheAxis) {
  // Where a patch edge collapses to a point the cross product of the partial derivatives is
  // zero; the normal must still be the limit one, straight up at the knob, down at the bottom.
  const int n = 8;
  const Mesh mesh = makeTeapot(n);
  int knobTop = 0, bottomCenter = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const vec4& p = mesh.positions[v];
    if (p.x != 0.0f || p.z != 0.0f) continue;
    if (p.y == 3.15f) {
      ++knobTop;
      EXPECT_GT(mesh.normals[v].y, 0.9999f);
    } else if (p.y == 0.0f) {
      ++bottomCenter;
      EXPECT_LT(mesh.normals[v].y, -0.9999f);
    }
  }
  EXPECT_EQ(knobTop, 4 * (n + 1));  // one collapsed row of n + 1 vertices in each of 4 patches
  EXPECT_EQ(bottomCenter, 4 * (n + 1));
}

TEST(SceneTeapot, RejectsBadTessellation) {
  EXPECT_THROW(makeTeapot(0), ApiError);
  EXPECT_THROW(makeTeapot(-3), ApiError);
  EXPECT_THROW(makeTeapot(100000), ApiError);
}

// --- cube, sphere, plane -----------------------------------------------------------------

TEST(SceneCube, HasTwentyFourVerticesWithFaceNormals) {
  const Mesh mesh = makeCube();
  expectWellFormed(mesh);
  EXPECT_EQ(mesh.positions.size(), 24u);
  EXPECT_EQ(mesh.triangleCount(), 12u);
  for (std::size_t v = 0; v < 24; ++v) {
    const vec3 p = mesh.positions[v].xyz(), n = mesh.normals[v];
    EXPECT_EQ(std::abs(p.x), 0.5f);
    EXPECT_EQ(std::abs(p.y), 0.5f);
    EXPECT_EQ(std::abs(p.z), 0.5f);
    EXPECT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);  // an axis
    EXPECT_FLOAT_EQ(dot(p, n), 0.5f);                                // on the face it faces
  }
  expectWindingFollowsNormals(mesh);
  for (std::size_t t = 0; t < 12; ++t)  // the face normal is exactly the vertex normal
    EXPECT_FLOAT_EQ(dot(normalize(faceNormal(mesh, t)), mesh.normals[mesh.indices[3 * t]]), 1.0f);
  expectConsistentOrientation(mesh);
  EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-6);
  EXPECT_EQ(countEdgesUsed(mesh, 2), 18);  // closed: 12 cube edges + 6 face diagonals, each twice
  EXPECT_EQ(countEdgesUsed(mesh, 1), 0);
}

TEST(SceneSphere, CountsNormalsAndWinding) {
  const int slices = 16, stacks = 8;
  const Mesh mesh = makeUvSphere(slices, stacks);
  expectWellFormed(mesh);
  EXPECT_EQ(mesh.positions.size(), static_cast<std::size_t>((slices + 1) * (stacks + 1)));
  EXPECT_EQ(mesh.triangleCount(), static_cast<std::size_t>(2 * slices * (stacks - 1)));
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const vec3 p = mesh.positions[v].xyz();
    EXPECT_NEAR(length(p), 1.0f, 1e-6f);
    EXPECT_NEAR(length(p - mesh.normals[v]), 0.0f, 1e-6f);
  }
  expectWindingFollowsNormals(mesh);
  expectConsistentOrientation(mesh);
  EXPECT_EQ(countEdgesUsed(mesh, 1), 0);  // closed, the texture seam included
  const double volume = signedVolume(mesh);
  EXPECT_GT(volume, 0.85 * 4.0 / 3.0 * std::numbers::pi);
  EXPECT_LT(volume, 4.0 / 3.0 * std::numbers::pi);
  const Bounds bounds = computeBounds(mesh);
  EXPECT_FLOAT_EQ(bounds.max.y, 1.0f);
  EXPECT_FLOAT_EQ(bounds.min.y, -1.0f);
}

TEST(SceneSphere, DefaultIsSixtyFourByThirtyTwo) {
  EXPECT_EQ(makeUvSphere().triangleCount(), 2u * 64 * 31);
  EXPECT_THROW(makeUvSphere(2, 8), ApiError);
  EXPECT_THROW(makeUvSphere(8, 1), ApiError);
}

TEST(ScenePlane, FacesUpAndWindsCounterClockwiseFromAbove) {
  for (const int n : {1, 3}) {
    const Mesh mesh = makePlane(n);
    expectWellFormed(mesh);
    EXPECT_EQ(mesh.positions.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
    EXPECT_EQ(mesh.triangleCount(), static_cast<std::size_t>(2 * n * n));
    for (const vec3& normal : mesh.normals) EXPECT_EQ(normal, vec3(0, 1, 0));
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) EXPECT_GT(faceNormal(mesh, t).y, 0.0f);
    const Bounds bounds = computeBounds(mesh);
    EXPECT_EQ(bounds.min, vec3(-0.5f, 0.0f, -0.5f));
    EXPECT_EQ(bounds.max, vec3(0.5f, 0.0f, 0.5f));
  }
  EXPECT_THROW(makePlane(0), ApiError);
}

TEST(SceneBuiltinModels, EveryNameMakesAModel) {
  const auto names = builtinModelNames();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "teapot");
  EXPECT_EQ(names[1], "cube");
  EXPECT_EQ(names[2], "sphere");
  EXPECT_EQ(names[3], "plane");
  for (const std::string_view name : names) {
    const std::optional<Mesh> mesh = makeBuiltinModel(name);
    ASSERT_TRUE(mesh.has_value()) << name;
    EXPECT_GT(mesh->triangleCount(), 0u) << name;
  }
  EXPECT_EQ(makeBuiltinModel("teapot")->triangleCount(), makeTeapot().triangleCount());
  EXPECT_FALSE(makeBuiltinModel("dodecahedron").has_value());
  EXPECT_FALSE(makeBuiltinModel("").has_value());
}

}  // namespace
}  // namespace softgpu
