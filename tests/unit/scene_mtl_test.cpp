// OBJ materials: `mtllib` / `usemtl` in loadObj and MTL parsing in loadMtl, on small files the
// tests write into a fresh directory: per-triangle material indices, Kd, d / Tr, map_Kd paths
// (relative to the MTL, with options, with `\`), warnings for what is missing and errors
// naming the file and line for malformed MTL lines.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "softgpu/scene/mtl_loader.hpp"
#include "softgpu/scene/obj_loader.hpp"

namespace softgpu {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kNone = Mesh::kDefaultMaterial;

class MtlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("softgpu_mtl_" + std::string(info->name()) + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = dir / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  /// Expects loadMtl to throw LoadError whose message names the file and `line N`.
  void expectMtlError(const std::string& text, int line, const std::string& mentions) {
    const fs::path path = write("bad.mtl", text);
    std::vector<std::string> warnings;
    try {
      loadMtl(path, warnings);
      ADD_FAILURE() << "no LoadError for:\n" << text;
    } catch (const LoadError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      EXPECT_NE(message.find("line " + std::to_string(line) + ":"), std::string::npos) << message;
      EXPECT_NE(message.find(mentions), std::string::npos) << message;
    }
  }

  fs::path dir;
};

// Two triangles, a quad (two triangles) and one more triangle, with materials switching between.
const std::string kObjFaces =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "f 1 2 3\n"        // triangle 0: before any usemtl
    "usemtl red\n"
    "f 1 2 3 4\n"      // triangles 1, 2
    "usemtl blue\n"
    "f 1 3 4\n"        // triangle 3
    "usemtl red\n"
    "f 2 3 4\n";       // triangle 4

TEST_F(MtlTest, UsemtlSetsEachTrianglesMaterial) {
  write("tex/red.png", "not read by the loader");
  write("mat/lib.mtl",
        "# two materials\n"
        "newmtl blue\nKd 0 0 1\nTr 0.25\n"
        "newmtl red\nKa 0.1 0.1 0.1\nKd 1 0.5 0.25\nd 0.5\nmap_Kd ../tex/red.png\nillum 2\n");
  const fs::path obj = write("model.obj", "mtllib mat/lib.mtl\n" + kObjFaces);
  std::vector<std::string> warnings;
  const Mesh mesh = loadObj(obj, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.materials[0].name, "blue");
  EXPECT_EQ(mesh.materials[0].diffuse, vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(mesh.materials[0].opacity, 0.75f);
  EXPECT_TRUE(mesh.materials[0].diffuseTexture.empty());
  EXPECT_EQ(mesh.materials[1].name, "red");
  EXPECT_EQ(mesh.materials[1].diffuse, vec3(1.0f, 0.5f, 0.25f));
  EXPECT_EQ(mesh.materials[1].opacity, 0.5f);
  EXPECT_TRUE(fs::equivalent(mesh.materials[1].diffuseTexture, dir / "tex/red.png"));
  EXPECT_EQ(mesh.triangleMaterials, (std::vector<std::uint32_t>{kNone, 1, 1, 0, 1}));
  ASSERT_EQ(mesh.triangleCount(), 5u);
  // The one-argument loadObj gives the same mesh.
  EXPECT_EQ(loadObj(obj).triangleMaterials, mesh.triangleMaterials);
}

TEST_F(MtlTest, ModelWithoutMaterialsHasNone) {
  const Mesh mesh = loadObj(write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_TRUE(mesh.materials.empty());
  EXPECT_TRUE(mesh.triangleMaterials.empty());
}

TEST_F(MtlTest, SeveralLibrariesOnOneLineAndANameWithSpaces) {
  write("a.mtl", "newmtl red\nKd 1 0 0\n");
  write("b.mtl", "newmtl blue\nKd 0 0 1\nnewmtl red\nKd 0 1 0\n");  // the first "red" wins
  write("my lib.mtl", "newmtl green\nKd 0.5\n");
  const fs::path obj = write("m.obj", "mtllib a.mtl b.mtl\nmtllib my lib.mtl\n"
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                      "usemtl blue\nf 1 2 3\nusemtl red\nf 1 2 3\nusemtl green\nf 1 2 3\n");
  std::vector<std::string> warnings;
  const Mesh mesh = loadObj(obj, warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(mesh.materials.size(), 4u);
  ASSERT_EQ(mesh.triangleMaterials.size(), 3u);
  EXPECT_EQ(mesh.materials[mesh.triangleMaterials[0]].diffuse, vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(mesh.materials[mesh.triangleMaterials[1]].diffuse, vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(mesh.materials[mesh.triangleMaterials[2]].diffuse, vec3(0.5f));  // one Kd value: gray
}

TEST_F(MtlTest, MissingLibraryIsAWarningAndFacesGetTheDefault) {
  const fs::path obj = write("m.obj", "mtllib gone.mtl\n" + kObjFaces);
  std::vector<std::string> warnings;
  const Mesh mesh = loadObj(obj, warnings);
  ASSERT_EQ(warnings.size(), 3u);  // the library, then the two names it would have defined
  EXPECT_NE(warnings[0].find("gone.mtl"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find(obj.string()), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("red"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[2].find("blue"), std::string::npos) << warnings[2];
  EXPECT_TRUE(mesh.triangleMaterials.empty());
  EXPECT_EQ(mesh.triangleCount(), 5u);
}

TEST_F(MtlTest, UndefinedMaterialNameIsAWarning) {
  write("lib.mtl", "newmtl red\nKd 1 0 0\n");
  std::vector<std::string> warnings;
  const Mesh mesh = loadObj(write("m.obj", "mtllib lib.mtl\n" + kObjFaces), warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("blue"), std::string::npos) << warnings[0];
  EXPECT_EQ(mesh.triangleMaterials, (std::vector<std::uint32_t>{kNone, 0, 0, kNone, 0}));
}

TEST_F(MtlTest, MissingTextureIsAWarningAndTheColorStays) {
  const fs::path mtl = write("lib.mtl", "newmtl red\nKd 1 0 0\nmap_Kd missing.png\n");
  std::vector<std::string> warnings;
  const std::vector<Material> materials = loadMtl(mtl, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("missing.png"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("line 3"), std::string::npos) << warnings[0];
  ASSERT_EQ(materials.size(), 1u);
  EXPECT_TRUE(materials[0].diffuseTexture.empty());
  EXPECT_EQ(materials[0].diffuse, vec3(1.0f, 0.0f, 0.0f));
}

TEST_F(MtlTest, TextureOptionsSpacesAndBackslashes) {
  write("textures/my wood.png", "x");
  write("textures/stone.png", "x");
  const fs::path mtl = write("lib.mtl",
                             "newmtl wood\nmap_Kd -s 2 2 1 -o 0.5 -clamp on -mm 0 1 textures/my wood.png\n"
                             "newmtl stone\r\nmap_Kd textures\\stone.png\r\n");
  std::vector<std::string> warnings;
  const std::vector<Material> materials = loadMtl(mtl, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(materials.size(), 2u);
  EXPECT_TRUE(fs::equivalent(materials[0].diffuseTexture, dir / "textures/my wood.png"));
  EXPECT_EQ(materials[1].name, "stone");  // CRLF line ends
  EXPECT_TRUE(fs::equivalent(materials[1].diffuseTexture, dir / "textures/stone.png"));
}

TEST_F(MtlTest, OpacityIsClampedAndDHaloIsRead) {
  const fs::path mtl = write("lib.mtl", "newmtl a\nd 1.5\nnewmtl b\nd -halo 0.25\nnewmtl c\nTr -1\n");
  std::vector<std::string> warnings;
  const std::vector<Material> materials = loadMtl(mtl, warnings);
  ASSERT_EQ(materials.size(), 3u);
  EXPECT_EQ(materials[0].opacity, 1.0f);
  EXPECT_EQ(materials[1].opacity, 0.25f);
  EXPECT_EQ(materials[2].opacity, 1.0f);
}

TEST_F(MtlTest, MalformedLinesAreErrorsNamingFileAndLine) {
  expectMtlError("newmtl a\nKd 1 x 0\n", 2, "Kd");
  expectMtlError("newmtl a\n\nKd\n", 3, "Kd");
  expectMtlError("newmtl a\nKd 1 1\n", 2, "Kd");
  expectMtlError("newmtl a\nKd 1 nan 0\n", 2, "finite");
  expectMtlError("newmtl a\nd\n", 2, "d needs one number");
  expectMtlError("newmtl a\nTr 0.5 0.5\n", 2, "Tr");
  expectMtlError("# comment\nnewmtl\n", 2, "newmtl needs a material name");
  expectMtlError("Kd 1 0 0\nnewmtl a\n", 1, "before any newmtl");
  expectMtlError("newmtl a\nmap_Kd\n", 2, "map_Kd needs a file name");
  expectMtlError("newmtl a\nmap_Kd -s 1 2 3\n", 2, "map_Kd needs a file name");
  expectMtlError("newmtl a\nmap_Kd -zz a.png\n", 2, "unknown map_Kd option -zz");
  expectMtlError("newmtl a\nmap_Kd -s x a.png\n", 2, "-s needs 1 number");
}

TEST_F(MtlTest, MalformedLibraryFailsTheObjLoad) {
  const fs::path mtl = write("lib.mtl", "newmtl a\nKd one two three\n");
  const fs::path obj = write("m.obj", "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  try {
    loadObj(obj);
    ADD_FAILURE() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find(mtl.string() + ": line 2:"), std::string::npos) << e.what();
  }
}

TEST_F(MtlTest, MissingOrBinaryMtlFileIsAnError) {
  std::vector<std::string> warnings;
  EXPECT_THROW(loadMtl(dir / "none.mtl", warnings), LoadError);
  EXPECT_THROW(loadMtl(dir, warnings), LoadError);
  EXPECT_THROW(loadMtl(write("bin.mtl", std::string("newmtl a\n\0\x01", 11)), warnings), LoadError);
}

}  // namespace
}  // namespace softgpu
