// loadGltf's accessors and primitives on small generated files: component types and
// `normalized` (glTF 2.0 section 3.11's formulas), byte strides, matrix column padding,
// sparse accessors, accessors without a buffer view, every primitive mode, indexed and not,
// flat normals for primitives without NORMAL, and bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/gltf_builder.hpp"
#include "../support/gltf_scratch.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace softgpu::scene {
namespace {

using namespace softgpu::test;

const std::string kOneNodeScene = "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0";

std::string meshWith(const std::string& primitive) {
  return "\"meshes\":[{\"primitives\":[" + primitive + "]}]," + kOneNodeScene;
}

Scene load(const GltfBuilder& b, const std::string& body, const std::string& name,
           std::vector<std::string>* warnings = nullptr) {
  std::vector<std::string> w;
  Scene s = loadGltf(writeScratch(name, b.json(body)), warnings ? *warnings : w);
  return s;
}

const Primitive& firstPrimitive(const Scene& s) { return s.meshes.at(0).primitives.at(0); }

// Three positions making a triangle in z = 0 with counter-clockwise winding seen from +z.
const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

TEST(GltfAccessors, NormalizedIntegersFollowTheSpecFormulas) {
  GltfBuilder b;
  const int pos = b.addFloats(kTriangle, "VEC3");
  // TEXCOORD_0 as normalized unsigned bytes, TEXCOORD_1 as normalized unsigned shorts.
  const int uv0 = b.add<std::uint8_t>({0, 255, 128, 64, 1, 254}, kUnsignedByte, "VEC2", true);
  const int uv1 = b.add<std::uint16_t>({0, 65535, 32768, 1, 7, 65534}, kUnsignedShort, "VEC2", true);
  // COLOR_0 as normalized VEC3 unsigned shorts (alpha becomes 1).
  const int color = b.add<std::uint16_t>({65535, 0, 32768, 1, 2, 3, 0, 0, 65535}, kUnsignedShort, "VEC3", true);
  // NORMAL as normalized signed bytes (KHR_mesh_quantization): -128 and -127 both map to -1.
  const int normal = b.add<std::int8_t>({0, 0, 127, -128, 0, 0, 0, -127, 64}, kByte, "VEC3", true);
  // JOINTS_0 as unsigned bytes, WEIGHTS_0 as floats.
  const int joints = b.add<std::uint8_t>({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, kUnsignedByte, "VEC4");
  const int weights = b.addFloats({1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 0.25f, 0.25f, 0.25f, 0.25f}, "VEC4");
  const Scene s = load(b,
                       meshWith("{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"TEXCOORD_0\":" +
                                std::to_string(uv0) + ",\"TEXCOORD_1\":" + std::to_string(uv1) + ",\"COLOR_0\":" +
                                std::to_string(color) + ",\"NORMAL\":" + std::to_string(normal) + ",\"JOINTS_0\":" +
                                std::to_string(joints) + ",\"WEIGHTS_0\":" + std::to_string(weights) + "}}"),
                       "normalized.gltf");
  const Primitive& p = firstPrimitive(s);
  ASSERT_EQ(p.texcoords[0].size(), 3u);
  EXPECT_EQ(p.texcoords[0][0], vec2(0.0f, 1.0f));
  EXPECT_EQ(p.texcoords[0][1], vec2(128 / 255.0f, 64 / 255.0f));
  EXPECT_EQ(p.texcoords[0][2], vec2(1 / 255.0f, 254 / 255.0f));
  EXPECT_EQ(p.texcoords[1][0], vec2(0.0f, 1.0f));
  EXPECT_EQ(p.texcoords[1][1], vec2(32768 / 65535.0f, 1 / 65535.0f));
  EXPECT_EQ(p.texcoords[1][2], vec2(7 / 65535.0f, 65534 / 65535.0f));
  ASSERT_EQ(p.colors.size(), 3u);
  EXPECT_EQ(p.colors[0], vec4(1.0f, 0.0f, 32768 / 65535.0f, 1.0f));
  EXPECT_EQ(p.colors[2], vec4(0.0f, 0.0f, 1.0f, 1.0f));
  ASSERT_EQ(p.normals.size(), 3u);
  EXPECT_EQ(p.normals[0], vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(p.normals[1], vec3(-1.0f, 0.0f, 0.0f));      // -128 clamps to -1
  EXPECT_EQ(p.normals[2], vec3(0.0f, -1.0f, 64 / 127.0f));  // -127 / 127 = -1
  ASSERT_EQ(p.joints.size(), 3u);
  EXPECT_EQ(p.joints[2], (std::array<std::uint16_t, 4>{8, 9, 10, 11}));
  EXPECT_EQ(p.weights[1], vec4(0.5f, 0.5f, 0, 0));
}

TEST(GltfAccessors, QuantizedPositionsKeepTheirIntegerValues) {
  GltfBuilder b;
  // KHR_mesh_quantization: non-normalized shorts are their integer values.
  const int pos = b.add<std::int16_t>({-3, 0, 0, 5, 0, 0, 0, 7, 0, 0}, kShort, "VEC3");
  b.accessors[pos] = "{\"bufferView\":0,\"componentType\":5122,\"count\":3,\"type\":\"VEC3\"}";
  const Scene s = load(b, meshWith("{\"attributes\":{\"POSITION\":0}}"), "quantized.gltf");
  const Primitive& p = firstPrimitive(s);
  ASSERT_EQ(p.positions.size(), 3u);
  EXPECT_EQ(p.positions[0], vec3(-3, 0, 0));
  EXPECT_EQ(p.positions[1], vec3(5, 0, 0));
  EXPECT_EQ(p.positions[2], vec3(0, 7, 0));
  EXPECT_EQ(p.bounds.min, vec3(-3, 0, 0));
  EXPECT_EQ(p.bounds.max, vec3(5, 7, 0));
}

TEST(GltfAccessors, InterleavedViewWithByteStride) {
  GltfBuilder b;
  // One view of 3 vertices, 32 bytes apart: position at 0, normal at 12, 8 bytes of padding.
  std::vector<float> interleaved;
  for (int v = 0; v < 3; ++v) {
    for (int c = 0; c < 3; ++c) interleaved.push_back(kTriangle[3 * v + c]);
    interleaved.insert(interleaved.end(), {0.0f, 0.0f, 1.0f, -99.0f, -99.0f});
  }
  const int view = b.addView(GltfBuilder::bytesOf(interleaved), 32);
  const int pos = b.addAccessor(view, kFloat, 3, "VEC3");
  const int normal = b.addAccessor(view, kFloat, 3, "VEC3", false, 12);
  const Scene s = load(b,
                       meshWith("{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                                ",\"NORMAL\":" + std::to_string(normal) + "}}"),
                       "stride.gltf");
  const Primitive& p = firstPrimitive(s);
  for (int v = 0; v < 3; ++v) {
    EXPECT_EQ(p.positions[v], vec3(kTriangle[3 * v], kTriangle[3 * v + 1], kTriangle[3 * v + 2]));
    EXPECT_EQ(p.normals[v], vec3(0, 0, 1));
  }
}

TEST(GltfAccessors, SparseAccessorReplacesElementsOfItsBaseOrOfZeros) {
  GltfBuilder b;
  const int base = b.addView(GltfBuilder::bytesOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}));
  const int indices = b.addView(GltfBuilder::bytesOf(std::vector<std::uint16_t>{1, 3}));
  const int values = b.addView(GltfBuilder::bytesOf(std::vector<float>{5, 6, 7, 8, 9, 10}));
  const std::string sparse = ",\"sparse\":{\"count\":2,\"indices\":{\"bufferView\":" + std::to_string(indices) +
                             ",\"componentType\":5123},\"values\":{\"bufferView\":" + std::to_string(values) + "}}";
  const int withBase = b.addAccessor(base, kFloat, 4, "VEC3", false, 0, sparse);
  const int onZeros = b.addAccessor(-1, kFloat, 4, "VEC3", false, 0, sparse);
  const int zeros = b.addAccessor(-1, kFloat, 4, "VEC3");
  const Scene s = load(b,
                       "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(withBase) +
                           ",\"NORMAL\":" + std::to_string(zeros) + "},\"mode\":0},{\"attributes\":{\"POSITION\":" +
                           std::to_string(onZeros) + "},\"mode\":0}]}]," + kOneNodeScene,
                       "sparse.gltf");
  const Primitive& a = s.meshes[0].primitives[0];
  EXPECT_EQ(a.positions, (std::vector<vec3>{{0, 0, 0}, {5, 6, 7}, {0, 1, 0}, {8, 9, 10}}));
  EXPECT_EQ(a.normals, std::vector<vec3>(4, vec3(0.0f)));
  const Primitive& z = s.meshes[0].primitives[1];
  EXPECT_EQ(z.positions, (std::vector<vec3>{{0, 0, 0}, {5, 6, 7}, {0, 0, 0}, {8, 9, 10}}));
  EXPECT_EQ(z.topology, Topology::PointList);
  EXPECT_TRUE(z.normals.empty());  // points get no flat normals
}

TEST(GltfAccessors, MatrixColumnsArePaddedToFourBytes) {
  GltfBuilder b;
  // MAT4 floats need no padding: a translation matrix, column-major.
  std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 3, 4, 1};
  const int ibm = b.addFloats(m, "MAT4");
  const int pos = b.addFloats(kTriangle, "VEC3");
  const Scene s = load(b,
                       "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                           "}}]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{}],\"skins\":[{\"joints\":[1],"
                           "\"inverseBindMatrices\":" + std::to_string(ibm) + "}],\"scenes\":[{\"nodes\":[0,1]}]",
                       "mat4.gltf");
  ASSERT_EQ(s.skins.size(), 1u);
  EXPECT_EQ(s.skins[0].inverseBindMatrices.at(0).col[3], vec4(2, 3, 4, 1));
}

struct ModeCase {
  int mode;
  Topology topology;
  bool indexed;
};

class GltfModes : public testing::TestWithParam<ModeCase> {};

TEST_P(GltfModes, MapToTopologiesKeepingVertexOrder) {
  const ModeCase c = GetParam();
  GltfBuilder b;
  // Five vertices along a zigzag, normals given (so nothing is unwelded).
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};
  const int pos = b.addFloats(positions, "VEC3");
  const int normal = b.addFloats(std::vector<float>(15, 0.0f), "VEC3");
  std::string primitive = "{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"NORMAL\":" +
                          std::to_string(normal) + "},\"mode\":" + std::to_string(c.mode);
  const std::vector<std::uint32_t> order = {4, 3, 2, 1, 0, 1};  // six indices
  if (c.indexed) primitive += ",\"indices\":" + std::to_string(b.add<std::uint8_t>({4, 3, 2, 1, 0, 1}, kUnsignedByte, "SCALAR"));
  std::vector<std::string> warnings;
  const Scene s = load(b, meshWith(primitive + "}"), "mode" + std::to_string(c.mode) + ".gltf", &warnings);
  const Primitive& p = firstPrimitive(s);
  EXPECT_EQ(p.topology, c.topology);
  std::vector<std::uint32_t> expected;
  if (c.indexed) expected = order;
  if (c.mode == 2) {  // LINE_LOOP: a strip back to the first vertex
    if (!c.indexed) expected = {0, 1, 2, 3, 4};
    expected.push_back(expected.front());
  }
  if (c.mode == 4 && !c.indexed) {
    // Five vertices are one triangle and two left over: the incomplete one is dropped.
    expected = {0, 1, 2};
    EXPECT_EQ(warnings.size(), 1u);
  } else if (c.mode == 1 && !c.indexed) {
    expected = {0, 1, 2, 3};  // two lines, the fifth vertex dropped
    EXPECT_EQ(warnings.size(), 1u);
  } else {
    EXPECT_TRUE(warnings.empty()) << warnings.front();
  }
  EXPECT_EQ(p.indices, expected);
  EXPECT_EQ(p.positions.size(), 5u);
}

INSTANTIATE_TEST_SUITE_P(Gltf, GltfModes,
                         testing::Values(ModeCase{0, Topology::PointList, false}, ModeCase{0, Topology::PointList, true},
                                         ModeCase{1, Topology::LineList, false}, ModeCase{1, Topology::LineList, true},
                                         ModeCase{2, Topology::LineStrip, false}, ModeCase{2, Topology::LineStrip, true},
                                         ModeCase{3, Topology::LineStrip, false}, ModeCase{3, Topology::LineStrip, true},
                                         ModeCase{4, Topology::TriangleList, false},
                                         ModeCase{4, Topology::TriangleList, true},
                                         ModeCase{5, Topology::TriangleStrip, false},
                                         ModeCase{5, Topology::TriangleStrip, true},
                                         ModeCase{6, Topology::TriangleFan, false},
                                         ModeCase{6, Topology::TriangleFan, true}));

// Flat normals: strips and fans are unwelded into lists with the glTF (= Vulkan) vertex order
// of each triangle, so every triangle keeps its place and its winding.
TEST(GltfFlatNormals, StripAndFanUnweldInDrawOrder) {
  // A strip over a square: (0,0) (1,0) (0,1) (1,1): triangles (0,1,2) and (1,3,2), both facing +z.
  for (const int mode : {5, 6}) {
    GltfBuilder b;
    const std::vector<float> strip = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    // The fan (0,0) (1,0) (1,1) (0,1): triangles (1,2,0) and (2,3,0), both facing +z.
    const std::vector<float> fan = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const int pos = b.addFloats(mode == 5 ? strip : fan, "VEC3");
    const int uv = b.addFloats({0, 0, 1, 0, 0, 1, 1, 1}, "VEC2");
    const Scene s = load(b,
                         meshWith("{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"TEXCOORD_0\":" +
                                  std::to_string(uv) + "},\"mode\":" + std::to_string(mode) + "}"),
                         "flat" + std::to_string(mode) + ".gltf");
    const Primitive& p = firstPrimitive(s);
    EXPECT_EQ(p.topology, Topology::TriangleList);
    EXPECT_TRUE(p.indices.empty());
    ASSERT_EQ(p.positions.size(), 6u);
    const std::vector<int> order = mode == 5 ? std::vector<int>{0, 1, 2, 1, 3, 2} : std::vector<int>{1, 2, 0, 2, 3, 0};
    const std::vector<float>& src = mode == 5 ? strip : fan;
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(p.positions[i], vec3(src[3 * order[i]], src[3 * order[i] + 1], src[3 * order[i] + 2])) << i;
      EXPECT_EQ(p.normals[i], vec3(0, 0, 1)) << i;
    }
    const std::vector<vec2> uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(p.texcoords[0][i], uvs[order[i]]) << i;
  }
}

TEST(GltfFlatNormals, IndexedTrianglesGetTheirFaceNormals) {
  GltfBuilder b;
  // Two triangles sharing an edge, one in z = 0 (normal +z), one in x = 0 (normal +x).
  const int pos = b.addFloats({0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1}, "VEC3");
  const int idx = b.add<std::uint16_t>({0, 2, 1, 0, 1, 3}, kUnsignedShort, "SCALAR");
  const Scene s = load(b,
                       meshWith("{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                                "},\"indices\":" + std::to_string(idx) + "}"),
                       "flat_indexed.gltf");
  const Primitive& p = firstPrimitive(s);
  ASSERT_EQ(p.normals.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.normals[i], vec3(0, 0, 1));
  for (int i = 3; i < 6; ++i) EXPECT_EQ(p.normals[i], vec3(1, 0, 0));
  EXPECT_EQ(p.positions[5], vec3(0, 0, 1));
}

TEST(GltfAccessors, UnsignedIntIndicesAreExact) {
  GltfBuilder b;
  const int pos = b.addFloats(kTriangle, "VEC3");
  const int normal = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int idx = b.add<std::uint32_t>({2, 0, 1}, kUnsignedInt, "SCALAR");
  const Scene s = load(b,
                       meshWith("{\"attributes\":{\"POSITION\":" + std::to_string(pos) + ",\"NORMAL\":" +
                                std::to_string(normal) + "},\"indices\":" + std::to_string(idx) + "}"),
                       "u32.gltf");
  EXPECT_EQ(firstPrimitive(s).indices, (std::vector<std::uint32_t>{2, 0, 1}));
}

TEST(GltfScene, RootsAreSceneZeroWithoutSceneAndParentlessNodesWithoutScenes) {
  GltfBuilder b;
  // Nodes 0 and 2 are parentless; scene 1 lists node 2 only.
  const std::string nodes = "\"nodes\":[{\"children\":[1]},{},{}]";
  {
    const Scene s = load(b, nodes + ",\"scenes\":[{\"nodes\":[0]},{\"nodes\":[2]}]", "roots_absent.gltf");
    EXPECT_EQ(s.roots, std::vector<int>{0});
  }
  {
    const Scene s = load(b, nodes + ",\"scenes\":[{\"nodes\":[0]},{\"nodes\":[2]}],\"scene\":1", "roots_one.gltf");
    EXPECT_EQ(s.roots, std::vector<int>{2});
  }
  {
    const Scene s = load(b, nodes, "roots_none.gltf");
    EXPECT_EQ(s.roots, (std::vector<int>{0, 2}));
    EXPECT_EQ(s.nodes[1].parent, 0);
  }
}

TEST(GltfScene, NodeTransformsAsTrsOrMatrix) {
  GltfBuilder b;
  const Scene s = load(b,
                       "\"nodes\":[{\"translation\":[1,2,3],\"rotation\":[0,0,0.7071068,0.7071068],\"scale\":[2,2,2]},"
                       "{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,5,6,7,1]}]",
                       "trs.gltf");
  const Node& trs = s.nodes[0];
  EXPECT_FALSE(trs.hasMatrix);
  EXPECT_EQ(trs.translation, vec3(1, 2, 3));
  EXPECT_EQ(trs.scale, vec3(2, 2, 2));
  // T * R * S applied to (1, 0, 0): scaled to 2, rotated 90 degrees about z to (0, 2), moved by (1, 2, 3).
  const vec4 p = trs.localMatrix() * vec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 1.0f, 1e-6f);
  EXPECT_NEAR(p.y, 4.0f, 1e-6f);
  EXPECT_NEAR(p.z, 3.0f, 1e-6f);
  EXPECT_TRUE(s.nodes[1].hasMatrix);
  EXPECT_EQ(s.nodes[1].localMatrix() * vec4(0, 0, 0, 1), vec4(5, 6, 7, 1));
}

}  // namespace
}  // namespace softgpu::scene
