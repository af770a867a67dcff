// loadGltf on bad files: each must give a LoadError whose message starts with the file's path
// and says what is wrong, never a crash or an allocation driven by a count in the file.
#include <gtest/gtest.h>

#include "../support/gltf_builder.hpp"
#include "../support/gltf_scratch.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace softgpu::scene {
namespace {

using namespace softgpu::test;

struct ErrorCase {
  std::string name;
  std::string bytes;
  std::string detail;  // a part of the message
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

std::string triangle(GltfBuilder& b) {
  const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  return std::to_string(pos);
}

std::vector<ErrorCase> cases() {
  std::vector<ErrorCase> c;
  c.push_back({"empty", "", "empty file"});
  c.push_back({"not_json", "hello", "JSON"});
  c.push_back({"truncated_json", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[", "JSON"});
  c.push_back({"deep_json", "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') + "}",
               "nested deeper"});
  c.push_back({"no_version", "{\"asset\":{}}", "version"});
  c.push_back({"version_1", "{\"asset\":{\"version\":\"1.0\"}}", "only 2.x"});
  c.push_back({"required_extension",
               "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
               "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"]}",
               "requires the extension KHR_draco_mesh_compression"});
  c.push_back({"missing_buffer_file",
               "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":12,\"uri\":\"nowhere.bin\"}]}",
               "nowhere.bin"});
  c.push_back({"short_data_buffer",
               "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":100,"
               "\"uri\":\"data:application/octet-stream;base64,AAAA\"}]}",
               "buffer"});
  c.push_back({"short_glb", "glTF\x02", "glTF Binary"});
  // A header claiming 0x0fffffff bytes in a 28-byte file.
  c.push_back({"bad_glb", std::string("glTF\x02\0\0\0\xff\xff\xff\x0f\x08\0\0\0JSON{}      ", 28),
               "Invalid glTF binary"});
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    b.views[0] = "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":4000}";
    c.push_back({"view_beyond_buffer",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + pos + "}}]}]"),
                 "bufferView 0 (bytes 0 to 4000) exceeds buffer 0"});
  }
  {
    GltfBuilder b;
    const int view = b.addView(std::string(36, '\0'));
    b.addAccessor(view, kFloat, 3, "VEC3", false, 4);  // 4 + 36 > 36
    c.push_back({"accessor_beyond_view", b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]"),
                 "exceed the buffer view"});
  }
  {
    GltfBuilder b;
    const int view = b.addView(std::string(36, '\0'));
    b.addAccessor(view, kFloat, 1000000000000ull, "VEC3");
    c.push_back({"huge_count", b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]"),
                 "count 1000000000000 exceeds its buffer view"});
  }
  {
    GltfBuilder b;
    b.addAccessor(-1, kFloat, 1000000000000ull, "VEC3");
    c.push_back({"huge_count_without_view",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]"), "without a bufferView"});
  }
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    c.push_back({"missing_accessor", b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":7}}]}]"),
                 "mesh 0 primitive 0 POSITION refers to index 7, but there are 1"});
  }
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    const int idx = b.add<std::uint16_t>({0, 1, 3}, kUnsignedShort, "SCALAR");
    c.push_back({"index_out_of_range",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + pos +
                        "},\"indices\":" + std::to_string(idx) + "}]}]"),
                 "index 3 (at 2) is >= the vertex count 3"});
  }
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    const int idx = b.addFloats({0, 1, 2}, "SCALAR");
    c.push_back({"float_indices",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + pos +
                        "},\"indices\":" + std::to_string(idx) + "}]}]"),
                 "unsigned integer"});
  }
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    const int uv = b.addFloats({0, 0, 1, 1}, "VEC2");
    c.push_back({"attribute_count_mismatch",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + pos + ",\"TEXCOORD_0\":" +
                        std::to_string(uv) + "}}]}]"),
                 "TEXCOORD_0: accessor 1 has 2 elements, POSITION has 3"});
  }
  {
    GltfBuilder b;
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0}, "VEC2");
    c.push_back({"position_not_vec3",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "}}]}]"),
                 "is VEC2, expected VEC3"});
  }
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    const int idx = b.addView(GltfBuilder::bytesOf(std::vector<std::uint8_t>{5, 0, 0, 0}));
    const int val = b.addView(std::string(12, '\0'));
    b.addAccessor(0, kFloat, 3, "VEC3", false, 0,
                  ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":" + std::to_string(idx) +
                      ",\"componentType\":5121},\"values\":{\"bufferView\":" + std::to_string(val) + "}}");
    c.push_back({"sparse_index_out_of_range",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":1}}]}]"),
                 "sparse index 5 is >= the accessor's count 3"});
  }
  c.push_back({"two_parents", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[2]},{\"children\":[2]},{}]}",
               "node 2 has more than one parent"});
  c.push_back({"cycle", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[1]},{\"children\":[0]}]}",
               "cycle"});
  c.push_back({"self_child", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[0]}]}", "more than one parent"});
  c.push_back({"bad_child", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[4]}]}",
               "node 0 child refers to index 4"});
  c.push_back({"bad_scene_node", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}],\"scenes\":[{\"nodes\":[3]}]}",
               "scene 0 node refers to index 3"});
  c.push_back({"bad_default_scene", "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{}],\"scene\":2}", "default scene"});
  c.push_back({"bad_mesh_ref", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"mesh\":0}]}", "node 0 mesh"});
  c.push_back({"bad_material_ref",
               "{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{\"primitives\":[{\"attributes\":{},\"material\":3}]}]}",
               "material refers to index 3"});
  c.push_back({"bad_texture_ref",
               "{\"asset\":{\"version\":\"2.0\"},\"materials\":[{\"emissiveTexture\":{\"index\":1}}]}",
               "material 0 emissiveTexture refers to index 1"});
  c.push_back({"bad_alpha_mode", "{\"asset\":{\"version\":\"2.0\"},\"materials\":[{\"alphaMode\":\"FUZZY\"}]}",
               "unknown alphaMode 'FUZZY'"});
  c.push_back({"bad_camera", "{\"asset\":{\"version\":\"2.0\"},\"cameras\":[{\"type\":\"fisheye\"}]}",
               "Invalid camera type"});
  c.push_back({"bad_light_ref",
               "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}}}]}",
               "node 0 light refers to index 0"});
  c.push_back({"bad_skin_joint", "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}],\"skins\":[{\"joints\":[0,5]}]}",
               "skin 0 joint refers to index 5"});
  {
    GltfBuilder b;
    const std::string pos = triangle(b);
    const int joints = b.add<std::uint8_t>({0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0}, kUnsignedByte, "VEC4");
    const int weights = b.addFloats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4");
    c.push_back({"joint_beyond_skin",
                 b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + pos + ",\"JOINTS_0\":" +
                        std::to_string(joints) + ",\"WEIGHTS_0\":" + std::to_string(weights) +
                        "}}]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{}],\"skins\":[{\"joints\":[1]}]"),
                 "uses joint 3, beyond skin 0's 1 joints"});
  }
  {
    GltfBuilder b;
    const int times = b.addFloats({0, 1}, "SCALAR");
    const int values = b.addFloats({0, 0, 0}, "VEC3");
    c.push_back({"animation_value_count",
                 b.json("\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":" + std::to_string(times) +
                        ",\"output\":" + std::to_string(values) +
                        "}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]"),
                 "3 values for 2 keys, expected 6"});
  }
  {
    GltfBuilder b;
    const int times = b.addFloats({1, 0}, "SCALAR");
    const int values = b.addFloats({0, 0, 0, 1, 1, 1}, "VEC3");
    c.push_back({"animation_times_decreasing",
                 b.json("\"nodes\":[{}],\"animations\":[{\"samplers\":[{\"input\":" + std::to_string(times) +
                        ",\"output\":" + std::to_string(values) +
                        "}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]"),
                 "strictly increasing"});
  }
  c.push_back({"animation_bad_sampler",
               "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}],\"animations\":[{\"samplers\":[],"
               "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]}",
               "animation 0 channel 0 sampler refers to index 0"});
  return c;
}

/// loadGltf(path) must throw a LoadError whose message starts with the path and contains `detail`.
void expectLoadError(const std::filesystem::path& path, const std::string& detail) {
  try {
    loadGltf(path);
    ADD_FAILURE() << "no LoadError";
  } catch (const LoadError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(detail), std::string::npos) << message;
  }
}

class GltfErrors : public testing::TestWithParam<ErrorCase> {};

TEST_P(GltfErrors, NameTheFileAndTheProblem) {
  const ErrorCase& c = GetParam();
  expectLoadError(writeScratch("error_" + c.name + ".gltf", c.bytes), c.detail);
}

INSTANTIATE_TEST_SUITE_P(Gltf, GltfErrors, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<ErrorCase>& info) { return info.param.name; });

TEST(GltfErrorsFiles, MissingFileAndDirectory) {
  for (const auto& path : {std::filesystem::path(testing::TempDir()) / "no_such_file.gltf",
                           std::filesystem::path(testing::TempDir())}) {
    try {
      loadGltf(path);
      ADD_FAILURE() << "no LoadError for " << path;
    } catch (const LoadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(GltfErrorsFiles, ParserExceptionsBecomeLoadErrors) {
  // tinygltf throws std::out_of_range on this GLB (tests/data/README.md).
  expectLoadError(std::filesystem::path(SOFTGPU_TEST_DATA) / "gltf" / "tinygltf_out_of_range.glb",
                  "malformed glTF: the parser failed");
}

TEST(GltfErrorsFiles, DecodedDataBeyondTheLimitIsRefused) {
  GltfBuilder b;
  const int pos = b.addFloats(std::vector<float>(3000, 1.0f), "VEC3");
  const auto path = writeScratch("limit.gltf", b.json("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" +
                                                      std::to_string(pos) + "},\"mode\":0}]}]"));
  GltfLoadOptions options;
  options.maxBytes = 100000;  // the file (16 kB) fits; its 12 kB of positions do too
  std::vector<std::string> warnings;
  EXPECT_NO_THROW(loadGltf(path, options, warnings));
  options.maxBytes = 20000;  // the file fits, the positions with it do not
  try {
    loadGltf(path, options, warnings);
    ADD_FAILURE() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softgpu::scene
