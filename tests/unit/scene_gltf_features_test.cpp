// loadGltf on small generated files for everything besides geometry: materials with every map
// and factor, texture color spaces and samplers, KHR_texture_transform,
// KHR_materials_emissive_strength, KHR_lights_punctual, cameras, skins, morph targets,
// animations, .glb files with images in buffer views, external buffers and images, and
// generated tangents for normal-mapped primitives.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/gltf_builder.hpp"
#include "../support/gltf_scratch.hpp"
#include "softgpu/format.hpp"
#include "softgpu/io/image_file.hpp"
#include "softgpu/scene/animation.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace softgpu::scene {
namespace {

using namespace softgpu::test;

// A 4x2 RGBA8 image with distinct texels, as PNG bytes.
Image testImage() {
  Image image(Format::RGBA8_UNORM, 4, 2);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      std::byte* t = image.texel(x, y);
      t[0] = std::byte(40 * x + 10);
      t[1] = std::byte(100 * y + 20);
      t[2] = std::byte(200);
      t[3] = std::byte(255 - 30 * x);
    }
  }
  return image;
}

std::string pngBytes() {
  const std::vector<std::byte> png = encodeImage(testImage(), ImageOutputFormat::Png, "test.png");
  return std::string(reinterpret_cast<const char*>(png.data()), png.size());
}

std::string triangleMesh(GltfBuilder& b, int material, bool normals = true) {
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int uv = b.addFloats({0, 0, 1, 0, 0, 1}, "VEC2");
  std::string attributes = "\"POSITION\":" + std::to_string(pos) + ",\"TEXCOORD_0\":" + std::to_string(uv);
  if (normals) attributes += ",\"NORMAL\":" + std::to_string(b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3"));
  return "\"meshes\":[{\"primitives\":[{\"attributes\":{" + attributes + "},\"material\":" + std::to_string(material) +
         "}]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}]";
}

TEST(GltfMaterials, EveryMapFactorAndExtension) {
  GltfBuilder b;
  const std::string body =
      triangleMesh(b, 0) +
      ",\"extensionsUsed\":[\"KHR_texture_transform\",\"KHR_materials_emissive_strength\",\"EXT_made_up\"]"
      ",\"images\":[{\"uri\":\"data:image/png;base64," + base64(pngBytes()) + "\"}]"
      ",\"samplers\":[{\"magFilter\":9728,\"minFilter\":9728,\"wrapS\":33071,\"wrapT\":33648},"
      "{\"minFilter\":9729},{\"minFilter\":9985}]"
      ",\"textures\":[{\"source\":0,\"sampler\":0},{\"source\":0,\"sampler\":1},{\"source\":0,\"sampler\":2},{\"source\":0}]"
      ",\"materials\":[{\"name\":\"all\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.5,0.25,1,0.75],"
      "\"baseColorTexture\":{\"index\":0,\"extensions\":{\"KHR_texture_transform\":{\"offset\":[0.5,-1],"
      "\"rotation\":1.5,\"scale\":[2,3],\"texCoord\":1}}},\"metallicFactor\":0.3,\"roughnessFactor\":0.6,"
      "\"metallicRoughnessTexture\":{\"index\":0,\"texCoord\":1}},"
      "\"normalTexture\":{\"index\":1,\"scale\":0.8},\"occlusionTexture\":{\"index\":2,\"strength\":0.4},"
      "\"emissiveTexture\":{\"index\":3},\"emissiveFactor\":[1,0.5,0.25],"
      "\"extensions\":{\"KHR_materials_emissive_strength\":{\"emissiveStrength\":7}},"
      "\"alphaMode\":\"MASK\",\"alphaCutoff\":0.3,\"doubleSided\":true},{\"alphaMode\":\"BLEND\"}]";
  std::vector<std::string> warnings;
  const Scene s = loadGltf(writeScratch("materials.gltf", b.json(body)), warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("EXT_made_up"), std::string::npos) << warnings[0];

  ASSERT_EQ(s.materials.size(), 2u);
  const PbrMaterial& m = s.materials[0];
  EXPECT_EQ(m.name, "all");
  EXPECT_EQ(m.baseColorFactor, vec4(0.5f, 0.25f, 1, 0.75f));
  EXPECT_FLOAT_EQ(m.metallicFactor, 0.3f);
  EXPECT_FLOAT_EQ(m.roughnessFactor, 0.6f);
  EXPECT_FLOAT_EQ(m.normalScale, 0.8f);
  EXPECT_FLOAT_EQ(m.occlusionStrength, 0.4f);
  EXPECT_EQ(m.emissiveFactor, vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(m.emissiveStrength, 7.0f);
  EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
  EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(s.materials[1].alphaMode, AlphaMode::Blend);
  EXPECT_FALSE(s.materials[1].doubleSided);
  EXPECT_EQ(s.materials[1].emissiveStrength, 1.0f);

  const TextureTransform& t = m.baseColorTexture.transform;
  EXPECT_EQ(t.offset, vec2(0.5f, -1));
  EXPECT_EQ(t.rotation, 1.5f);
  EXPECT_EQ(t.scale, vec2(2, 3));
  EXPECT_EQ(t.texCoord, 1);
  EXPECT_EQ(m.metallicRoughnessTexture.texCoord, 1);
  EXPECT_TRUE(m.metallicRoughnessTexture.transform.identity());

  // Texture 0 is used as base color (sRGB) and metallic-roughness (linear): two scene textures
  // of the same image; the four refs make five (texture 3 as emissive is sRGB).
  ASSERT_EQ(s.textures.size(), 5u);
  const Texture& srgb = *s.textures[m.baseColorTexture.texture].image;
  const Texture& linear = *s.textures[m.metallicRoughnessTexture.texture].image;
  EXPECT_NE(m.baseColorTexture.texture, m.metallicRoughnessTexture.texture);
  EXPECT_EQ(srgb.format(), Format::RGBA8_SRGB);
  EXPECT_EQ(linear.format(), Format::RGBA8_UNORM);
  EXPECT_EQ(s.textures[m.emissiveTexture.texture].image->format(), Format::RGBA8_SRGB);
  EXPECT_EQ(s.textures[m.normalTexture.texture].image->format(), Format::RGBA8_UNORM);
  EXPECT_EQ(s.textures[m.normalTexture.texture].image, s.textures[m.occlusionTexture.texture].image);
  const Image image = testImage();
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::byte* texel = image.texel(x, y);
      const vec4 l = linear.readTexel(0, 0, x, y), e = srgb.readTexel(0, 0, x, y);
      EXPECT_FLOAT_EQ(l.x, std::to_integer<int>(texel[0]) / 255.0f);
      EXPECT_NEAR(e.x, srgbToLinear(std::to_integer<int>(texel[0]) / 255.0f), 1e-6f);
      EXPECT_FLOAT_EQ(e.w, std::to_integer<int>(texel[3]) / 255.0f);  // alpha stays linear
    }
  }
  EXPECT_EQ(srgb.levels(), 3);  // 4x2, 2x1, 1x1

  const SamplerState& nearest = s.textures[m.baseColorTexture.texture].sampler;
  EXPECT_EQ(nearest.magFilter, Filter::Nearest);
  EXPECT_EQ(nearest.minFilter, Filter::Nearest);
  EXPECT_EQ(nearest.maxLod, 0.0f);  // NEAREST: no mipmapping
  EXPECT_EQ(nearest.addressModeU, AddressMode::ClampToEdge);
  EXPECT_EQ(nearest.addressModeV, AddressMode::MirroredRepeat);
  const SamplerState& linearNoMips = s.textures[m.normalTexture.texture].sampler;
  EXPECT_EQ(linearNoMips.minFilter, Filter::Linear);
  EXPECT_EQ(linearNoMips.maxLod, 0.0f);
  const SamplerState& bilinearMips = s.textures[m.occlusionTexture.texture].sampler;
  EXPECT_EQ(bilinearMips.minFilter, Filter::Linear);
  EXPECT_EQ(bilinearMips.mipmapMode, MipmapMode::Nearest);
  EXPECT_GT(bilinearMips.maxLod, 10.0f);
  const SamplerState& fallback = s.textures[m.emissiveTexture.texture].sampler;  // no sampler: trilinear repeat
  EXPECT_EQ(fallback.minFilter, Filter::Linear);
  EXPECT_EQ(fallback.mipmapMode, MipmapMode::Linear);
  EXPECT_EQ(fallback.addressModeU, AddressMode::Repeat);

  // The normal map asks for tangents, which the primitive lacks: generated along +u = +x.
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.tangents.size(), 3u);
  for (const vec4& tangent : p.tangents) EXPECT_EQ(tangent, vec4(1, 0, 0, 1));
}

TEST(GltfMaterials, UnreadableImageIsAWarningAndTheTextureIsLeftOut) {
  GltfBuilder b;
  const std::string body = triangleMesh(b, 0) +
                           ",\"images\":[{\"uri\":\"missing.png\"},{\"uri\":\"data:image/png;base64,AAAA\"}],"
                           "\"textures\":[{\"source\":0},{\"source\":1}],"
                           "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}},"
                           "\"emissiveTexture\":{\"index\":1}}]";
  std::vector<std::string> warnings;
  const Scene s = loadGltf(writeScratch("missing_image.gltf", b.json(body)), warnings);
  EXPECT_FALSE(s.materials.at(0).baseColorTexture.valid());
  EXPECT_FALSE(s.materials.at(0).emissiveTexture.valid());
  EXPECT_TRUE(s.textures.empty());
  std::string all;
  for (const std::string& w : warnings) all += w + "\n";
  EXPECT_NE(all.find("missing.png"), std::string::npos) << all;
  EXPECT_NE(all.find("image 1"), std::string::npos) << all;
}

TEST(GltfFiles, GlbWithAnImageInABufferView) {
  GltfBuilder b;
  const std::string mesh = triangleMesh(b, 0);
  const int view = b.addView(pngBytes());
  const std::string body = mesh + ",\"images\":[{\"bufferView\":" + std::to_string(view) +
                           ",\"mimeType\":\"image/png\"}],\"textures\":[{\"source\":0}],"
                           "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0}}}]";
  std::vector<std::string> warnings;
  // The extension does not matter: the magic bytes say it is binary.
  const Scene s = loadGltf(writeScratch("binary.glb", b.glb(body)), warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].image->width(), 4);
  EXPECT_EQ(s.meshes.at(0).primitives.at(0).positions.size(), 3u);
}

TEST(GltfFiles, GlbWithoutABinChunk) {
  GltfBuilder b;
  const Scene s = loadGltf(writeScratch("json_only.glb", b.glb("\"nodes\":[{\"name\":\"only\"}]")));
  ASSERT_EQ(s.nodes.size(), 1u);
  EXPECT_EQ(s.nodes[0].name, "only");
}

TEST(GltfFiles, UnsupportedAttributesAreWarnings) {
  GltfBuilder b;
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int uv = b.addFloats({0, 0, 1, 0, 0, 1}, "VEC2");
  std::vector<std::string> warnings;
  const Scene s = loadGltf(writeScratch("attributes.gltf",
                                        b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                                               std::to_string(pos) + ",\"TEXCOORD_2\":" + std::to_string(uv) +
                                               ",\"_CUSTOM\":" + std::to_string(uv) + "}}]}]")),
                           warnings);
  ASSERT_EQ(warnings.size(), 1u);  // _CUSTOM is the application's own: silently ignored
  EXPECT_NE(warnings[0].find("mesh 0 primitive 0 TEXCOORD_2 is not supported"), std::string::npos) << warnings[0];
  EXPECT_EQ(s.meshes[0].primitives[0].normals.size(), 3u);  // flat
}

TEST(GltfFiles, ExternalBufferAndImageNextToTheFile) {
  GltfBuilder b;
  const std::string mesh = triangleMesh(b, 0);
  writeScratch("external.bin", b.bin);
  writeScratch("external texture.png", pngBytes());
  std::string json = b.json(mesh + ",\"images\":[{\"uri\":\"external%20texture.png\"}],\"textures\":[{\"source\":0}],"
                                   "\"materials\":[{\"occlusionTexture\":{\"index\":0}}]");
  const std::size_t uri = json.find("data:application");
  json.replace(uri, json.find('"', uri) - uri, "external.bin");
  const Scene s = loadGltf(writeScratch("external.gltf", json));
  EXPECT_EQ(s.meshes.at(0).primitives.at(0).positions[1], vec3(1, 0, 0));
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].image->format(), Format::RGBA8_UNORM);
}

TEST(GltfScene, CamerasAndPunctualLightsOnNodes) {
  GltfBuilder b;
  const std::string body =
      "\"extensionsUsed\":[\"KHR_lights_punctual\"],"
      "\"cameras\":[{\"type\":\"perspective\",\"name\":\"p\",\"perspective\":{\"yfov\":0.7,\"znear\":0.05,"
      "\"aspectRatio\":1.5}},{\"type\":\"orthographic\",\"orthographic\":{\"xmag\":2,\"ymag\":3,\"znear\":0.5,"
      "\"zfar\":9}}],"
      "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"directional\",\"color\":[1,0.5,0],"
      "\"intensity\":3},{\"type\":\"point\",\"range\":20,\"name\":\"bulb\"},{\"type\":\"spot\",\"spot\":"
      "{\"innerConeAngle\":0.2,\"outerConeAngle\":0.5}}]}},"
      "\"nodes\":[{\"camera\":1},{\"extensions\":{\"KHR_lights_punctual\":{\"light\":2}}},{\"camera\":0}]";
  const Scene s = loadGltf(writeScratch("cameras.gltf", b.json(body)));
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_EQ(s.cameras[0].type, SceneCamera::Type::Perspective);
  EXPECT_EQ(s.cameras[0].name, "p");
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
  EXPECT_FLOAT_EQ(s.cameras[0].znear, 0.05f);
  EXPECT_FLOAT_EQ(s.cameras[0].aspectRatio, 1.5f);
  EXPECT_EQ(s.cameras[0].zfar, 0.0f);  // absent: infinite
  EXPECT_EQ(s.cameras[1].type, SceneCamera::Type::Orthographic);
  EXPECT_EQ(s.cameras[1].xmag, 2.0f);
  EXPECT_EQ(s.cameras[1].ymag, 3.0f);
  EXPECT_EQ(s.cameras[1].zfar, 9.0f);
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].type, Light::Type::Directional);
  EXPECT_EQ(s.lights[0].color, vec3(1, 0.5f, 0));
  EXPECT_EQ(s.lights[0].intensity, 3.0f);
  EXPECT_EQ(s.lights[1].type, Light::Type::Point);
  EXPECT_EQ(s.lights[1].range, 20.0f);
  EXPECT_EQ(s.lights[1].name, "bulb");
  EXPECT_EQ(s.lights[1].color, vec3(1.0f));
  EXPECT_EQ(s.lights[2].type, Light::Type::Spot);
  EXPECT_FLOAT_EQ(s.lights[2].innerConeAngle, 0.2f);
  EXPECT_FLOAT_EQ(s.lights[2].outerConeAngle, 0.5f);
  EXPECT_EQ(s.nodes[0].camera, 1);
  EXPECT_EQ(s.nodes[1].light, 2);
  EXPECT_EQ(s.nodes[2].camera, 0);
  EXPECT_EQ(s.roots, (std::vector<int>{0, 1, 2}));
}

TEST(GltfScene, SkinsWithAndWithoutInverseBindMatrices) {
  GltfBuilder b;
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int joints = b.add<std::uint16_t>({0, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0}, kUnsignedShort, "VEC4");
  const int weights = b.add<std::uint8_t>({255, 0, 0, 0, 128, 127, 0, 0, 0, 255, 0, 0}, kUnsignedByte, "VEC4", true);
  const int ibm = b.addFloats({2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                               -1, -2, -3, 1}, "MAT4");
  const std::string body = "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                           ",\"JOINTS_0\":" + std::to_string(joints) + ",\"WEIGHTS_0\":" + std::to_string(weights) +
                           "}}]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{},{\"mesh\":0,\"skin\":1}],"
                           "\"skins\":[{\"joints\":[1,2],\"skeleton\":1,\"inverseBindMatrices\":" +
                           std::to_string(ibm) + "},{\"joints\":[2,1,0]}],\"scenes\":[{\"nodes\":[0,1,3]}]";
  const Scene s = loadGltf(writeScratch("skins.gltf", b.json(body)));
  ASSERT_EQ(s.skins.size(), 2u);
  EXPECT_EQ(s.skins[0].joints, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.skins[0].skeleton, 1);
  EXPECT_EQ(s.skins[0].inverseBindMatrices[0].col[0], vec4(2, 0, 0, 0));
  EXPECT_EQ(s.skins[0].inverseBindMatrices[1].col[3], vec4(-1, -2, -3, 1));
  ASSERT_EQ(s.skins[1].inverseBindMatrices.size(), 3u);
  for (const mat4& m : s.skins[1].inverseBindMatrices) EXPECT_EQ(m, mat4());
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.joints[1], (std::array<std::uint16_t, 4>{1, 0, 0, 0}));
  EXPECT_EQ(p.weights[1], vec4(128 / 255.0f, 127 / 255.0f, 0, 0));
  EXPECT_EQ(s.nodes[3].skin, 1);
}

TEST(GltfMorphTargets, TargetsDefaultWeightsAndNodeOverrides) {
  GltfBuilder b;
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int normal = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int dp = b.addFloats({0, 0, 1, 0, 0, 2, 0, 0, 3}, "VEC3");
  const int dn = b.addFloats({1, 0, 0, 1, 0, 0, 1, 0, 0}, "VEC3");
  // A sparse target on zeros: only vertex 2 moves.
  const int moves = b.addView(GltfBuilder::bytesOf(std::vector<std::uint8_t>{2, 0, 0, 0}));
  const int by = b.addView(GltfBuilder::bytesOf(std::vector<float>{5, 5, 5}));
  const int sparse = b.addAccessor(-1, kFloat, 3, "VEC3", false, 0,
                                   ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":" + std::to_string(moves) +
                                       ",\"componentType\":5121},\"values\":{\"bufferView\":" + std::to_string(by) + "}}");
  const std::string primitive = "{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"NORMAL\":" +
                                std::to_string(normal) + "},\"targets\":[{\"POSITION\":" + std::to_string(dp) +
                                ",\"NORMAL\":" + std::to_string(dn) + "},{\"POSITION\":" + std::to_string(sparse) + "}]}";
  const std::string body = "\"meshes\":[{\"primitives\":[" + primitive + "],\"weights\":[0.5,0.25]},{\"primitives\":[" +
                           primitive + "]}],\"nodes\":[{\"mesh\":0},{\"mesh\":1,\"weights\":[1,0]}]";
  const Scene s = loadGltf(writeScratch("morph.gltf", b.json(body)));
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.targets.size(), 2u);
  EXPECT_EQ(p.targets[0].positions[2], vec3(0, 0, 3));
  EXPECT_EQ(p.targets[0].normals[0], vec3(1, 0, 0));
  EXPECT_TRUE(p.targets[0].tangents.empty());
  EXPECT_EQ(p.targets[1].positions, (std::vector<vec3>{vec3(0.0f), vec3(0.0f), vec3(5.0f)}));
  EXPECT_TRUE(p.targets[1].normals.empty());
  EXPECT_EQ(s.meshes[0].weights, (std::vector<float>{0.5f, 0.25f}));
  EXPECT_EQ(s.meshes[1].weights, (std::vector<float>{0, 0}));  // absent: zeros
  EXPECT_TRUE(s.nodes[0].weights.empty());
  EXPECT_EQ(s.nodes[1].weights, (std::vector<float>{1, 0}));
}

TEST(GltfAnimations, ChannelsLoadAndSampleIntoTheNodes) {
  GltfBuilder b;
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int dp = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int times = b.addFloats({0, 2}, "SCALAR");
  const int translations = b.addFloats({0, 0, 0, 4, 2, 0}, "VEC3");
  // Rotations as normalized shorts: identity, then 180 degrees about y (0, 1, 0, 0).
  const int rotations = b.add<std::int16_t>({0, 0, 0, 32767, 0, 32767, 0, 0}, kShort, "VEC4", true);
  // Cubic spline weights, one target: in, value, out per key.
  const int weights = b.addFloats({0, 0, 0, 0, 1, 0}, "SCALAR");
  const std::string body =
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
      "},\"mode\":0,\"targets\":[{\"POSITION\":" + std::to_string(dp) + "}]}]}],"
      "\"nodes\":[{\"mesh\":0},{\"translation\":[9,9,9]}],"
      "\"animations\":[{\"name\":\"go\",\"samplers\":[{\"input\":" + std::to_string(times) + ",\"output\":" +
      std::to_string(translations) + "},{\"input\":" + std::to_string(times) + ",\"output\":" +
      std::to_string(rotations) + ",\"interpolation\":\"STEP\"},{\"input\":" + std::to_string(times) +
      ",\"output\":" + std::to_string(weights) + ",\"interpolation\":\"CUBICSPLINE\"}],"
      "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
      "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
      "{\"sampler\":2,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]";
  Scene s = loadGltf(writeScratch("animation.gltf", b.json(body)));
  ASSERT_EQ(s.animations.size(), 1u);
  const Animation& a = s.animations[0];
  EXPECT_EQ(a.name, "go");
  ASSERT_EQ(a.channels.size(), 3u);
  EXPECT_EQ(a.channels[1].path, AnimationChannel::Path::Rotation);
  EXPECT_EQ(a.samplers[0].interpolation, Interpolation::Linear);
  EXPECT_EQ(a.samplers[1].interpolation, Interpolation::Step);
  EXPECT_EQ(a.samplers[1].components, 4);
  EXPECT_EQ(a.samplers[1].output[3], 1.0f);  // 32767 / 32767
  EXPECT_EQ(a.samplers[2].interpolation, Interpolation::CubicSpline);
  EXPECT_EQ(a.samplers[2].components, 1);
  EXPECT_EQ(animationDuration(a), 2.0f);

  applyAnimations(s, 1.0f);
  EXPECT_EQ(s.nodes[1].translation, vec3(2, 1, 0));
  EXPECT_EQ(s.nodes[1].rotation.w, 1.0f);  // STEP: still the first key
  ASSERT_EQ(s.nodes[0].weights.size(), 1u);
  EXPECT_FLOAT_EQ(s.nodes[0].weights[0], 0.5f);  // zero tangents: the smoothstep 3u^2 - 2u^3 at u = 1/2
  applyAnimations(s, 2.5f);
  EXPECT_EQ(s.nodes[1].rotation.y, 1.0f);
  EXPECT_EQ(s.nodes[0].weights[0], 1.0f);
}

}  // namespace
}  // namespace softgpu::scene
