// loadGltf on the glTF samples of the shared model collection (Box, BoxTextured,
// DamagedHelmet): counts, materials, textures and samplers as the files give them, and the
// helmet's triangles against damaged-helmet.obj, the same mesh converted independently with
// its node transform applied and its triangles in the same order.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "softgpu/io/image_file.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/scene/gltf_loader.hpp"
#include "softgpu/scene/obj_loader.hpp"

namespace softgpu::scene {
namespace {

namespace fs = std::filesystem;

fs::path sharedModel(const std::string& relative) {
  const fs::path path = fs::path(SOFTGPU_SHARED_MODELS) / relative;
  return path;
}

#define REQUIRE_SHARED_MODEL(path) \
  if (std::string(SOFTGPU_SHARED_MODELS).empty() || !fs::exists(path)) GTEST_SKIP() << "no " << (path)

// The world matrix of a node: its ancestors' local matrices composed root first.
mat4 worldMatrix(const Scene& scene, int node) {
  mat4 m = scene.nodes[node].localMatrix();
  for (int p = scene.nodes[node].parent; p >= 0; p = scene.nodes[p].parent) m = scene.nodes[p].localMatrix() * m;
  return m;
}

TEST(GltfModels, BoxHasOneRedIndexedPrimitiveUnderARotatedRoot) {
  const fs::path path = sharedModel("gltf/Box/Box.gltf");
  REQUIRE_SHARED_MODEL(path);
  std::vector<std::string> warnings;
  const Scene scene = loadGltf(path, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  // Box.gltf: nodes [{children [1], matrix}, {mesh 0}], scene 0 = [0].
  ASSERT_EQ(scene.nodes.size(), 2u);
  EXPECT_EQ(scene.roots, std::vector<int>{0});
  EXPECT_TRUE(scene.nodes[0].hasMatrix);
  EXPECT_EQ(scene.nodes[0].children, std::vector<int>{1});
  EXPECT_EQ(scene.nodes[1].parent, 0);
  EXPECT_EQ(scene.nodes[1].mesh, 0);
  // The root's matrix turns +y into -z... as written, column-major: column 1 is (0, 0, -1, 0).
  EXPECT_EQ(scene.nodes[0].matrix.col[1], vec4(0, 0, -1, 0));
  EXPECT_EQ(scene.nodes[0].matrix.col[2], vec4(0, 1, 0, 0));
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.meshes[0].primitives.size(), 1u);
  const Primitive& p = scene.meshes[0].primitives[0];
  EXPECT_EQ(p.topology, Topology::TriangleList);
  EXPECT_EQ(p.positions.size(), 24u);  // accessor 1: 24 VEC3
  EXPECT_EQ(p.normals.size(), 24u);
  EXPECT_EQ(p.indices.size(), 36u);  // accessor 0: 36 SCALAR
  EXPECT_TRUE(p.tangents.empty());   // no normal map: none generated
  EXPECT_EQ(p.material, 0);
  // The accessor's min/max: [-0.5, 0.5] on each axis.
  EXPECT_EQ(p.bounds.min, vec3(-0.5f));
  EXPECT_EQ(p.bounds.max, vec3(0.5f));
  ASSERT_EQ(scene.materials.size(), 1u);
  const PbrMaterial& m = scene.materials[0];
  EXPECT_EQ(m.name, "Red");
  EXPECT_EQ(m.baseColorFactor, vec4(0.800000011920929f, 0, 0, 1));
  EXPECT_EQ(m.metallicFactor, 0.0f);
  EXPECT_EQ(m.roughnessFactor, 1.0f);
  EXPECT_FALSE(m.baseColorTexture.valid());
  EXPECT_TRUE(scene.textures.empty());
}

TEST(GltfModels, BoxTexturedHasAnSrgbMipmappedTextureWithItsSampler) {
  const fs::path path = sharedModel("gltf/BoxTextured/BoxTextured.gltf");
  REQUIRE_SHARED_MODEL(path);
  const Scene scene = loadGltf(path);
  ASSERT_EQ(scene.textures.size(), 1u);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0].baseColorTexture.texture, 0);
  EXPECT_EQ(scene.materials[0].baseColorTexture.texCoord, 0);
  EXPECT_TRUE(scene.materials[0].baseColorTexture.transform.identity());
  const SceneTexture& t = scene.textures[0];
  ASSERT_TRUE(t.image);
  // The image file itself, read independently.
  const Image png = loadImage(path.parent_path() / "CesiumLogoFlat.png", {.srgb = true});
  EXPECT_EQ(t.image->format(), Format::RGBA8_SRGB);
  EXPECT_EQ(t.image->width(), png.width());
  EXPECT_EQ(t.image->height(), png.height());
  EXPECT_EQ(t.image->levels(), Texture::fullMipCount(png.width(), png.height()));
  for (int y : {0, 77, png.height() - 1}) {
    for (int x : {0, 130, png.width() - 1}) {
      const vec4 expected = png.readColor(x, y), actual = t.image->readTexel(0, 0, x, y);
      EXPECT_EQ(actual, expected) << x << "," << y;
    }
  }
  // Sampler 0: magFilter LINEAR, minFilter NEAREST_MIPMAP_LINEAR, REPEAT both ways.
  EXPECT_EQ(t.sampler.magFilter, Filter::Linear);
  EXPECT_EQ(t.sampler.minFilter, Filter::Nearest);
  EXPECT_EQ(t.sampler.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(t.sampler.addressModeU, AddressMode::Repeat);
  EXPECT_EQ(t.sampler.addressModeV, AddressMode::Repeat);
  const Primitive& p = scene.meshes.at(0).primitives.at(0);
  EXPECT_EQ(p.texcoords[0].size(), 24u);
  EXPECT_TRUE(p.texcoords[1].empty());
}

class GltfHelmet : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path path = sharedModel("gltf/DamagedHelmet/DamagedHelmet.gltf");
    if (std::string(SOFTGPU_SHARED_MODELS).empty() || !fs::exists(path)) return;
    scene_ = new Scene(loadGltf(path, warnings_));
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  void SetUp() override {
    if (!scene_) GTEST_SKIP() << "no DamagedHelmet in " << SOFTGPU_SHARED_MODELS;
  }
  static Scene* scene_;
  static std::vector<std::string> warnings_;
};
Scene* GltfHelmet::scene_ = nullptr;
std::vector<std::string> GltfHelmet::warnings_;

TEST_F(GltfHelmet, MaterialUsesFiveTexturesInTheirColorSpaces) {
  EXPECT_TRUE(warnings_.empty()) << warnings_.front();
  const Scene& s = *scene_;
  ASSERT_EQ(s.materials.size(), 1u);
  const PbrMaterial& m = s.materials[0];
  EXPECT_EQ(m.name, "Material_MR");
  EXPECT_EQ(m.emissiveFactor, vec3(1.0f));
  ASSERT_EQ(s.textures.size(), 5u);
  const auto format = [&](const TextureRef& r) { return s.textures.at(r.texture).image->format(); };
  EXPECT_EQ(format(m.baseColorTexture), Format::RGBA8_SRGB);
  EXPECT_EQ(format(m.emissiveTexture), Format::RGBA8_SRGB);
  EXPECT_EQ(format(m.metallicRoughnessTexture), Format::RGBA8_UNORM);
  EXPECT_EQ(format(m.normalTexture), Format::RGBA8_UNORM);
  EXPECT_EQ(format(m.occlusionTexture), Format::RGBA8_UNORM);
  for (const SceneTexture& t : s.textures) {
    EXPECT_EQ(t.image->width(), 2048);
    EXPECT_EQ(t.image->levels(), 12);
    // Sampler 0 is {}: the default trilinear repeat.
    EXPECT_EQ(t.sampler.minFilter, Filter::Linear);
    EXPECT_EQ(t.sampler.mipmapMode, MipmapMode::Linear);
    EXPECT_EQ(t.sampler.addressModeU, AddressMode::Repeat);
  }
}

TEST_F(GltfHelmet, TrianglesMatchTheConvertedObjInOrder) {
  const fs::path objPath = sharedModel("damaged-helmet.obj");
  REQUIRE_SHARED_MODEL(objPath);
  const Mesh obj = loadObj(objPath);
  const Scene& s = *scene_;
  ASSERT_EQ(s.roots, std::vector<int>{0});
  const Primitive& p = s.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.indices.size(), 46356u);
  ASSERT_EQ(p.positions.size(), 14556u);
  ASSERT_EQ(p.indices.size(), obj.indices.size());
  const mat4 world = worldMatrix(s, 0);
  float worst = 0.0f;
  for (std::size_t i = 0; i < p.indices.size(); ++i) {
    const vec3 ours = (world * vec4(p.positions[p.indices[i]], 1.0f)).xyz();
    const vec3 theirs = obj.positions[obj.indices[i]].xyz();
    worst = std::fmax(worst, length(ours - theirs));
  }
  // The OBJ prints 9 significant digits; the rotation adds a few ulps.
  EXPECT_LT(worst, 1e-6f);
}

TEST_F(GltfHelmet, NormalMapGetsUnitTangentsOrthogonalToTheNormals) {
  const Primitive& p = scene_->meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.tangents.size(), p.positions.size());
  for (std::size_t i = 0; i < p.tangents.size(); ++i) {
    const vec3 t = p.tangents[i].xyz();
    ASSERT_NEAR(length(t), 1.0f, 1e-5f) << i;
    ASSERT_NEAR(dot(t, normalize(p.normals[i])), 0.0f, 1e-5f) << i;
    ASSERT_TRUE(p.tangents[i].w == 1.0f || p.tangents[i].w == -1.0f) << i;
  }
}

}  // namespace
}  // namespace softgpu::scene
