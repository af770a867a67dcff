// Tests of loadObj: triangle order as in lpref, corner merging, w, groups, normals, and a
// LoadError that names the file for every kind of bad input (tests/data/obj/*.obj).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "softgpu/scene/obj_loader.hpp"

namespace softgpu {
namespace {

namespace fs = std::filesystem;

fs::path objFile(const std::string& name) { return fs::path(SOFTGPU_TEST_DATA) / "obj" / name; }

// A scratch directory for files the tests write themselves (binary data, huge faces).
fs::path scratchFile(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / "softgpu_scene_obj_test";
  fs::create_directories(dir);
  return dir / name;
}

fs::path writeFile(const std::string& name, const std::string& bytes) {
  const fs::path path = scratchFile(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-6f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// loadObj must throw a LoadError whose message starts with the path and contains `detail`.
void expectLoadError(const fs::path& path, const std::string& detail) {
  SCOPED_TRACE(path.string());
  try {
    loadObj(path);
    ADD_FAILURE() << "no LoadError";
  } catch (const LoadError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(detail), std::string::npos) << message;
  }
}

TEST(SceneObj, QuadIsFanSplitInFaceOrder) {
  const Mesh mesh = loadObj(objFile("quad.obj"));
  EXPECT_EQ(mesh.triangleCount(), 2u);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.positions[2], vec4(1, 1, 0, 1));
  // The file's normal (0, 0, 2) is normalized; the texcoords are the file's.
  ASSERT_EQ(mesh.normals.size(), 4u);
  for (const vec3& n : mesh.normals) expectNear(n, {0, 0, 1});
  ASSERT_EQ(mesh.texcoords.size(), 4u);
  EXPECT_EQ(mesh.texcoords[2], vec2(1, 1));
}

TEST(SceneObj, PolygonIsFanSplitAroundItsFirstCorner) {
  const Mesh mesh = loadObj(objFile("pentagon.obj"));
  // lpref: (0, i, i+1) for i = 1 .. n-2, so triangle i is lpref's id i + 1.
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
  EXPECT_TRUE(mesh.texcoords.empty());
  ASSERT_EQ(mesh.normals.size(), 5u);
  for (const vec3& n : mesh.normals) expectNear(n, {0, 0, 1}, 1e-5f);  // computed: the file has none
}

TEST(SceneObj, NegativeIndicesCountBackFromTheLastVertex) {
  const Mesh mesh = loadObj(objFile("negative_indices.obj"));
  ASSERT_EQ(mesh.triangleCount(), 2u);
  EXPECT_EQ(mesh.positions[mesh.indices[0]], vec4(0, 0, 0, 1));
  EXPECT_EQ(mesh.positions[mesh.indices[2]], vec4(1, 1, 0, 1));
  EXPECT_EQ(mesh.positions[mesh.indices[3]], vec4(0, 0, 1, 1));
  EXPECT_EQ(mesh.positions[mesh.indices[5]], vec4(1, 1, 1, 1));
  // The first face has no vt/vn, so neither is used for any face.
  EXPECT_TRUE(mesh.texcoords.empty());
  EXPECT_EQ(mesh.positions.size(), 6u);
}

TEST(SceneObj, FourthVertexValueIsW) {
  const Mesh mesh = loadObj(objFile("vertex_w.obj"));
  ASSERT_EQ(mesh.positions.size(), 3u);
  EXPECT_EQ(mesh.positions[0], vec4(1, 2, 3, 0.5f));
  EXPECT_EQ(mesh.positions[1], vec4(4, 5, 6, 1));
  EXPECT_EQ(mesh.positions[2], vec4(-1, -2, -3, 2));
}

TEST(SceneObj, SixNumbersAreAVertexColorNotW) {
  const Mesh mesh = loadObj(writeFile("vertex_colors.obj", "v 0 0 0 0.5 0.25 1\nv 1 0 0 1 1 1\nv 0 1 0 0 0 0\nf 1 2 3\n"));
  for (const vec4& p : mesh.positions) EXPECT_EQ(p.w, 1.0f);
}

TEST(SceneObj, CornersAreMergedByVertexTexcoordAndNormal) {
  const Mesh mesh = loadObj(objFile("shared_corners.obj"));
  // Corners 1/1, 2/2, 3/3, 4/4 are shared between faces; 1/5 is the same position with
  // another texcoord, so it is a vertex of its own.
  ASSERT_EQ(mesh.positions.size(), 5u);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 4, 3, 1}));
  EXPECT_EQ(mesh.positions[4], mesh.positions[0]);
  EXPECT_EQ(mesh.texcoords[4], vec2(0.5f, 0.5f));
}

TEST(SceneObj, MissingNormalsAreSmoothedPerFilePosition) {
  const Mesh mesh = loadObj(objFile("missing_normals.obj"));
  // Corners: 1/1, 2/1, 3/1, 1/2, 3/2, 4/2 -> six vertices with texcoords (every corner has one).
  ASSERT_EQ(mesh.positions.size(), 6u);
  ASSERT_EQ(mesh.texcoords.size(), 6u);
  ASSERT_EQ(mesh.normals.size(), 6u);
  // Face normals, unnormalized: (0,0,4) for the first triangle, (8,0,0) for the second.
  // Positions 1 and 3 are in both faces; summed per position (as lpref does), both of their
  // vertices get normalize(8, 0, 4), although each vertex is in one face only.
  const vec3 shared = normalize(vec3(8, 0, 4));
  expectNear(mesh.normals[0], shared);  // position 1, texcoord 1 (first face only)
  expectNear(mesh.normals[3], shared);  // position 1, texcoord 2 (second face only)
  expectNear(mesh.normals[2], shared);
  expectNear(mesh.normals[4], shared);
  expectNear(mesh.normals[1], {0, 0, 1});  // position 2: first face only
  expectNear(mesh.normals[5], {1, 0, 0});  // position 4: second face only
}

TEST(SceneObj, GroupsFollowGAndOStatements) {
  const Mesh mesh = loadObj(objFile("groups.obj"));
  ASSERT_EQ(mesh.triangleCount(), 5u);
  ASSERT_EQ(mesh.groups.size(), 3u);
  // Faces before any `g` form a group with an empty name; "second" has no faces of its own
  // (the `o third` right after it starts a new group), so it is not listed.
  EXPECT_EQ(mesh.groups[0].name, "");
  EXPECT_EQ(mesh.groups[0].firstTriangle, 0u);
  EXPECT_EQ(mesh.groups[0].triangleCount, 1u);
  EXPECT_EQ(mesh.groups[1].name, "first");
  EXPECT_EQ(mesh.groups[1].firstTriangle, 1u);
  EXPECT_EQ(mesh.groups[1].triangleCount, 2u);
  EXPECT_EQ(mesh.groups[2].name, "third");
  EXPECT_EQ(mesh.groups[2].firstTriangle, 3u);
  EXPECT_EQ(mesh.groups[2].triangleCount, 2u);
}

TEST(SceneObj, NonFiniteCoordinatesAreKept) {
  const Mesh mesh = loadObj(objFile("non_finite.obj"));
  ASSERT_EQ(mesh.triangleCount(), 2u);
  EXPECT_TRUE(std::isnan(mesh.positions[mesh.indices[0]].x));
  EXPECT_EQ(mesh.positions[mesh.indices[1]].y, std::numeric_limits<float>::infinity());
  EXPECT_EQ(mesh.positions[mesh.indices[2]].z, -std::numeric_limits<float>::infinity());
  for (const vec3& n : mesh.normals) EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
  const Bounds bounds = computeBounds(mesh);  // only the finite second triangle counts
  expectNear(bounds.min, {0, 0, 0});
  expectNear(bounds.max, {1, 1, 0});
}

TEST(SceneObj, NumbersOutOfFloatRangeBecomeInfinityOrZero) {
  // As strtof (and so lpref) reads them.
  const Mesh mesh = loadObj(writeFile("range.obj", "v 1e39 -1e400 1e-50\nv -1e-4000 +2.5 1e-40\nv 0 1 0\nf 1 2 3\n"));
  constexpr float kInf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(mesh.positions[0], vec4(kInf, -kInf, 0, 1));
  EXPECT_EQ(mesh.positions[1].x, 0.0f);
  EXPECT_TRUE(std::signbit(mesh.positions[1].x));
  EXPECT_EQ(mesh.positions[1].y, 2.5f);
  EXPECT_EQ(mesh.positions[1].z, 1e-40f);  // a subnormal float, kept
}

TEST(SceneObj, WindowsLineEndingsLoadTheSame) {
  const Mesh mesh = loadObj(writeFile("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0 0.5\r\nf 1 2 3 4\r\n"));
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(mesh.positions[3], vec4(0, 1, 0, 0.5f));
}

TEST(SceneObj, SkinWeightLinesAreIgnoredWithAWarning) {
  // tinyobjloader's `vw` extension; its parser would convert the joint id 1e10 to int unchecked.
  std::vector<std::string> warnings;
  const fs::path path = writeFile("vw.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvw 0 1e10 0.5\n\t vw 1 3 0.5\nf 1 2 3\n");
  const Mesh mesh = loadObj(path, warnings);
  EXPECT_EQ(mesh.triangleCount(), 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path.string() + ": line 4: 2 `vw` lines (skin weights, a tinyobjloader extension) are ignored");
}

TEST(SceneObj, SpotLoadsWithItsTriangleCountAndFrame) {
  const Mesh mesh = loadObj(fs::path(SOFTGPU_TEST_DATA) / "spot.obj");
  EXPECT_EQ(mesh.triangleCount(), 5856u);  // what `lpref camera --obj spot.obj` reports
  EXPECT_EQ(mesh.texcoords.size(), mesh.positions.size());
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const vec3& n : mesh.normals) EXPECT_NEAR(length(n), 1.0f, 1e-5f);
  // lpref's auto camera for spot.obj (tests/data/README.md): target = bbox center and
  // eye.z - target.z = 2.5 * radius.
  const Bounds bounds = computeBounds(mesh);
  expectNear(bounds.center(), {0.0f, 0.108431011f, 0.190045506f}, 1e-6f);
  EXPECT_NEAR(bounds.radius(), (3.42515809f - 0.190045506f) / 2.5f, 1e-5f);
}

TEST(SceneObj, MissingFileIsALoadError) { expectLoadError(objFile("does_not_exist.obj"), "no such file"); }

TEST(SceneObj, DirectoryIsALoadError) { expectLoadError(objFile(""), "directory"); }

TEST(SceneObj, EmptyFileIsALoadError) { expectLoadError(objFile("empty.obj"), "is empty"); }

TEST(SceneObj, FileWithoutFacesIsALoadError) { expectLoadError(objFile("no_faces.obj"), "no faces"); }

TEST(SceneObj, TextGarbageIsALoadError) { expectLoadError(objFile("text_garbage.obj"), "no faces"); }

TEST(SceneObj, BinaryDataIsALoadError) {
  std::string bytes = "\x89PNG\r\n\x1a\n";
  bytes += std::string("\0\0\0\rIHDR", 8);
  expectLoadError(writeFile("binary.obj", bytes), "binary");
}

TEST(SceneObj, OutOfRangeIndexIsALoadError) {
  expectLoadError(objFile("bad_index.obj"), "line 5: position index");
  expectLoadError(objFile("negative_out_of_range.obj"), "line 5: a relative position index reaches back");
  expectLoadError(objFile("bad_normal_index.obj"), "line 6: normal index");
}

TEST(SceneObj, ZeroIndexIsALoadError) { expectLoadError(objFile("zero_index.obj"), "line 5"); }

TEST(SceneObj, TruncatedLinesAreLoadErrors) {
  expectLoadError(objFile("truncated_face.obj"), "line 5: a face needs at least 3 corners");
  expectLoadError(objFile("truncated_vertex.obj"), "line 4: `v` needs three numbers");
  expectLoadError(objFile("bad_number.obj"), "line 3: `v` needs three numbers");
}

TEST(SceneObj, FaceWithTooManyCornersIsALoadError) {
  // tinyobjloader counts a face's corners in 8 bits; a larger face must not wrap around.
  std::ostringstream text;
  for (int i = 0; i < 300; ++i) text << "v " << std::cos(i * 0.02) << ' ' << std::sin(i * 0.02) << " 0\n";
  text << 'f';
  for (int i = 1; i <= 300; ++i) text << ' ' << i;
  text << '\n';
  expectLoadError(writeFile("huge_face.obj", text.str()), "300 corners");
}

TEST(SceneObj, WeirdButValidInputDoesNotCrash) {
  // A very long comment, blank lines, tabs, unknown statements, lines and points.
  std::string text = "#" + std::string(1 << 20, 'x') + "\n\n\t\n";
  text += "mtllib nowhere.mtl\nusemtl missing\ns off\nvp 0.5\n";
  text += "v\t0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\np 3\n\tf  1 2\t3  \n";
  const Mesh mesh = loadObj(writeFile("weird.obj", text));
  EXPECT_EQ(mesh.triangleCount(), 1u);
}

}  // namespace
}  // namespace softgpu
