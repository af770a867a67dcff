// Tests of SceneFlattener on scenes built in code: world matrices through the hierarchy,
// skin joint matrices, morph weights, frustum culling, grouping by pipeline key and material,
// the back-to-front order of blended draws, triangle ids in walk order, and bad graphs.
#include <gtest/gtest.h>

#include <numbers>

#include "softgpu/error.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/render/scene_flattening.hpp"

namespace softgpu::render {
namespace {

using scene::AlphaMode;

/// A unit quad in the z = 0 plane (two triangles), with bounds.
scene::Primitive quad(int material = -1) {
  scene::Primitive p;
  p.positions = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}};
  p.normals.assign(4, vec3{0.0f, 0.0f, 1.0f});
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  p.bounds = {{-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}};
  return p;
}

int addNode(scene::Scene& s, vec3 translation, int mesh = -1, int parent = -1) {
  scene::Node n;
  n.translation = translation;
  n.mesh = mesh;
  n.parent = parent;
  s.nodes.push_back(n);
  const int index = static_cast<int>(s.nodes.size()) - 1;
  if (parent < 0) s.roots.push_back(index);
  else s.nodes[static_cast<std::size_t>(parent)].children.push_back(index);
  return index;
}

/// Camera at (0, 0, 5) looking down -z.
FlattenView frontView(bool cull = true) {
  FlattenView v;
  v.view = lookAt(vec3{0.0f, 0.0f, 5.0f}, vec3{0.0f}, vec3{0.0f, 1.0f, 0.0f});
  v.viewProjection = perspectiveReverseZ(0.8f, 1.0f, 0.1f, 100.0f) * v.view;
  v.frustumCulling = cull;
  return v;
}

void expectNear(const vec3& a, const vec3& b) {
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  EXPECT_NEAR(a.y, b.y, 1e-5f);
  EXPECT_NEAR(a.z, b.z, 1e-5f);
}

TEST(SceneFlattening, ComposesWorldMatricesParentFirst) {
  scene::Scene s;
  s.meshes.push_back({"quad", {quad()}, {}});
  const int parent = addNode(s, {1.0f, 0.0f, 0.0f});
  // Rotated a quarter turn about z, then moved by (0, 2, 0) in the parent's frame.
  const int child = addNode(s, {0.0f, 2.0f, 0.0f}, 0, parent);
  s.nodes[static_cast<std::size_t>(parent)].rotation = quat{0.0f, 0.0f, std::sin(std::numbers::pi_v<float> / 4),
                                                            std::cos(std::numbers::pi_v<float> / 4)};
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(false), flat);
  // The child's origin: parent rotation turns (0, 2, 0) into (-2, 0, 0), plus (1, 0, 0).
  const vec4 origin = flat.nodeWorld[static_cast<std::size_t>(child)] * vec4{0.0f, 0.0f, 0.0f, 1.0f};
  expectNear(origin.xyz(), {-1.0f, 0.0f, 0.0f});
  ASSERT_EQ(flat.opaque.size(), 1u);
  // The box of the rotated quad around (-1, 0, 0).
  expectNear(flat.opaque[0].boundsMin, {-1.5f, -0.5f, 0.0f});
  expectNear(flat.opaque[0].boundsMax, {-0.5f, 0.5f, 0.0f});
  EXPECT_EQ(flat.statistics.nodes, 2u);
}

TEST(SceneFlattening, CullsPrimitivesOutsideTheFrustum) {
  scene::Scene s;
  s.meshes.push_back({"quad", {quad()}, {}});
  addNode(s, {0.0f, 0.0f, 0.0f}, 0);    // in view
  addNode(s, {0.0f, 0.0f, 10.0f}, 0);   // behind the camera
  addNode(s, {50.0f, 0.0f, 0.0f}, 0);   // far to the right
  addNode(s, {0.0f, 0.0f, -200.0f}, 0); // beyond the far plane
  FlatScene flat;
  SceneFlattener flattener(s);
  flattener.flatten(frontView(), flat);
  EXPECT_EQ(flat.statistics.primitives, 4u);
  EXPECT_EQ(flat.statistics.culled, 3u);
  EXPECT_EQ(flat.statistics.draws, 1u);
  ASSERT_EQ(flat.opaque.size(), 1u);
  EXPECT_EQ(flat.opaque[0].node, 0);
  flattener.flatten(frontView(false), flat);
  EXPECT_EQ(flat.statistics.culled, 0u);
  EXPECT_EQ(flat.statistics.draws, 4u);
}

TEST(SceneFlattening, GroupsDrawsByPipelineKeyAndMaterial) {
  scene::Scene s;
  s.materials.resize(3);
  s.materials[1].doubleSided = true;   // another pipeline
  s.materials[2].alphaMode = AlphaMode::Mask;
  // Walk order alternates materials: 0 1 2 0 1 2.
  for (int i = 0; i < 6; ++i) {
    s.meshes.push_back({"m", {quad(i % 3)}, {}});
    addNode(s, {0.1f * static_cast<float>(i), 0.0f, 0.0f}, i);
  }
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(), flat);
  ASSERT_EQ(flat.opaque.size(), 6u);
  const SceneStatistics& st = flat.statistics;
  EXPECT_EQ(st.pipelineChanges, 3u);
  EXPECT_EQ(st.materialChanges, 3u);
  EXPECT_EQ(st.stateChanges, 6u);
  EXPECT_EQ(st.stateChangesUnsorted, 12u);  // every draw switches both
  for (std::size_t i = 1; i < flat.opaque.size(); ++i) {
    EXPECT_FALSE(flat.opaque[i].key < flat.opaque[i - 1].key);
    // Within a group, walk order.
    if (flat.opaque[i].key == flat.opaque[i - 1].key && flat.opaque[i].material == flat.opaque[i - 1].material) {
      EXPECT_GT(flat.opaque[i].submission, flat.opaque[i - 1].submission);
    }
  }
}

TEST(SceneFlattening, BlendedDrawsBackToFrontStableForEqualDepths) {
  scene::Scene s;
  s.materials.resize(1);
  s.materials[0].alphaMode = AlphaMode::Blend;
  s.meshes.push_back({"quad", {quad(0)}, {}});
  const float z[] = {0.0f, -2.0f, 0.0f, 1.0f, -2.0f, 0.0f};
  for (float zi : z) addNode(s, {0.0f, 0.0f, zi}, 0);
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(), flat);
  ASSERT_EQ(flat.transparent.size(), 6u);
  EXPECT_TRUE(flat.opaque.empty());
  std::vector<int> nodes;
  for (const DrawItem& d : flat.transparent) nodes.push_back(d.node);
  // Farthest (z = -2) first, in walk order among equals.
  EXPECT_EQ(nodes, (std::vector<int>{1, 4, 0, 2, 5, 3}));
  EXPECT_FLOAT_EQ(flat.transparent[0].viewDepth, 7.0f);
}

TEST(SceneFlattening, SkinJointMatricesAreRelativeToTheMeshNode) {
  scene::Scene s;
  scene::Primitive p = quad();
  p.joints.assign(4, {0, 0, 0, 0});
  p.weights.assign(4, vec4{1.0f, 0.0f, 0.0f, 0.0f});
  s.meshes.push_back({"skinned", {p}, {}});
  const int meshNode = addNode(s, {3.0f, 0.0f, 0.0f}, 0);
  const int joint = addNode(s, {0.0f, 1.0f, 0.0f});
  scene::Skin skin;
  skin.joints = {joint};
  skin.inverseBindMatrices = {translate(vec3{0.0f, 0.0f, -1.0f})};
  s.skins.push_back(skin);
  s.nodes[static_cast<std::size_t>(meshNode)].skin = 0;
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(false), flat);
  ASSERT_EQ(flat.opaque.size(), 1u);
  const DrawItem& d = flat.opaque[0];
  EXPECT_TRUE(d.key.skinned);
  ASSERT_EQ(d.jointCount, 1u);
  // world * joint = jointWorld * inverseBind: the mesh node's own (3, 0, 0) does not apply.
  const vec4 moved = d.world * flat.jointMatrices[d.firstJoint] * vec4{0.0f, 0.0f, 0.0f, 1.0f};
  expectNear(moved.xyz(), {0.0f, 1.0f, -1.0f});
  expectNear(d.boundsMin, {-0.5f, 0.5f, -1.0f});
  expectNear(d.boundsMax, {0.5f, 1.5f, -1.0f});
}

TEST(SceneFlattening, MorphWeightsFromTheNodeElseTheMeshAndBoundsGrow) {
  scene::Scene s;
  scene::Primitive p = quad();
  scene::MorphTarget t;
  t.positions.assign(4, vec3{0.0f, 0.0f, 2.0f});
  p.targets = {t, t};
  s.meshes.push_back({"morphed", {p}, {0.25f, 0.5f}});
  addNode(s, {0.0f, 0.0f, 0.0f}, 0);
  const int second = addNode(s, {0.0f, 0.0f, 0.0f}, 0);
  s.nodes[static_cast<std::size_t>(second)].weights = {1.0f, 0.0f};
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(false), flat);
  ASSERT_EQ(flat.opaque.size(), 2u);
  const DrawItem& a = flat.opaque[0];
  const DrawItem& b = flat.opaque[1];
  ASSERT_EQ(a.weightCount, 2u);
  EXPECT_EQ(flat.morphWeights[a.firstWeight], 0.25f);
  EXPECT_EQ(flat.morphWeights[a.firstWeight + 1], 0.5f);
  EXPECT_EQ(flat.morphWeights[b.firstWeight], 1.0f);
  EXPECT_EQ(flat.morphWeights[b.firstWeight + 1], 0.0f);
  // The box grows by sum |w| * reach = 0.75 * 2 on every axis (conservative).
  EXPECT_FLOAT_EQ(a.boundsMax.z, 1.5f);
  EXPECT_FLOAT_EQ(b.boundsMax.z, 2.0f);
}

TEST(SceneFlattening, TriangleIdsFollowTheDepthFirstWalk) {
  scene::Scene s;
  scene::Primitive strip = quad();
  strip.topology = Topology::TriangleStrip;
  strip.indices = {0, 1, 3, 2, 3};  // 3 triangles
  s.meshes.push_back({"two", {quad(), strip}, {}});   // 2 + 3 triangles
  s.meshes.push_back({"one", {quad()}, {}});          // 2 triangles
  const int root = addNode(s, {0.0f, 0.0f, 0.0f}, 1);
  const int childA = addNode(s, {0.0f, 0.0f, -1.0f}, 0, root);
  const int grandChild = addNode(s, {0.0f, 0.0f, -1.0f}, 1, childA);
  const int childB = addNode(s, {0.0f, 0.0f, -3.0f}, 1, root);
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(), flat);
  std::vector<std::pair<int, std::uint32_t>> ids;  // (node, first id) in walk order
  std::vector<DrawItem> all(flat.opaque);
  std::sort(all.begin(), all.end(), [](const DrawItem& a, const DrawItem& b) { return a.submission < b.submission; });
  for (const DrawItem& d : all) ids.push_back({d.node, d.firstTriangleId});
  EXPECT_EQ(ids, (std::vector<std::pair<int, std::uint32_t>>{
                     {root, 0}, {childA, 2}, {childA, 4}, {grandChild, 7}, {childB, 9}}));
}

TEST(SceneFlattening, LightsAndCamerasCarryWorldTransforms) {
  scene::Scene s;
  s.lights.push_back({});
  s.cameras.push_back({});
  const int parent = addNode(s, {0.0f, 2.0f, 0.0f});
  const int light = addNode(s, {1.0f, 0.0f, 0.0f}, -1, parent);
  s.nodes[static_cast<std::size_t>(light)].light = 0;
  // A quarter turn about x: -z turns to +y.
  s.nodes[static_cast<std::size_t>(light)].rotation = quat{std::sin(std::numbers::pi_v<float> / 4), 0.0f, 0.0f,
                                                           std::cos(std::numbers::pi_v<float> / 4)};
  const int camera = addNode(s, {0.0f, 0.0f, 4.0f}, -1, parent);
  s.nodes[static_cast<std::size_t>(camera)].camera = 0;
  FlatScene flat;
  SceneFlattener(s).flatten(frontView(), flat);
  ASSERT_EQ(flat.lights.size(), 1u);
  expectNear(flat.lights[0].position, {1.0f, 2.0f, 0.0f});
  expectNear(flat.lights[0].direction, {0.0f, 1.0f, 0.0f});
  ASSERT_EQ(flat.cameras.size(), 1u);
  expectNear((flat.cameras[0].world * vec4{0.0f, 0.0f, 0.0f, 1.0f}).xyz(), {0.0f, 2.0f, 4.0f});
  EXPECT_EQ(flat.statistics.lights, 1u);
  EXPECT_EQ(flat.statistics.cameras, 1u);
}

TEST(SceneFlattening, RejectsCyclesAndBadIndices) {
  scene::Scene s;
  addNode(s, {0.0f, 0.0f, 0.0f});
  addNode(s, {0.0f, 0.0f, 0.0f}, -1, 0);
  s.nodes[1].children.push_back(0);  // 0 -> 1 -> 0
  FlatScene flat;
  EXPECT_THROW(SceneFlattener(s).flatten(frontView(), flat), ApiError);
  scene::Scene bad;
  bad.roots = {3};
  EXPECT_THROW(SceneFlattener(bad).flatten(frontView(), flat), ApiError);
  scene::Scene badMesh;
  addNode(badMesh, {0.0f, 0.0f, 0.0f}, 5);
  EXPECT_THROW(SceneFlattener(badMesh).flatten(frontView(), flat), ApiError);
}

}  // namespace
}  // namespace softgpu::render
