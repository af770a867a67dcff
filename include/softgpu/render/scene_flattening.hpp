// Scene flattening: once per frame, the default scene's node tree (scene::Scene::roots) is
// walked once and compiled into flat lists a renderer draws without looking at the graph
// again: world matrices, skin joint matrices, morph weights, frustum culling by world-space
// bounds, opaque draws grouped by pipeline key and material (few state changes), blended
// draws sorted back to front, and the lights and cameras with their world transforms.
// This is the common input of every render path (forward, deferred, shadow passes).
#pragma once

#include <compare>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "softgpu/math.hpp"
#include "softgpu/scene/scene.hpp"

namespace softgpu::render {

/// The fixed-function and shader-variant choices a draw needs: draws with equal keys share a
/// pipeline. Compared member by member, in this order, to group draws.
struct PipelineKey {
  scene::AlphaMode alphaMode = scene::AlphaMode::Opaque;
  Topology topology = Topology::TriangleList;
  bool doubleSided = false;
  /// The world matrix has a negative determinant: the winding flips (glTF 3.7.4 "Meshes").
  bool mirrored = false;
  bool skinned = false;
  bool morphed = false;
  auto operator<=>(const PipelineKey&) const = default;
};

/// One primitive of one mesh instance, ready to draw.
struct DrawItem {
  int node = -1;
  int mesh = -1;
  int primitive = -1;  ///< index into scene.meshes[mesh].primitives
  int material = -1;   ///< -1: the glTF default material
  PipelineKey key;
  mat4 world;  ///< object -> world
  /// Skinned draws: jointCount matrices from FlatScene::jointMatrices[firstJoint], each
  /// inverse(world) * jointWorld * inverseBind, so world * joint is the joint's full transform.
  std::uint32_t firstJoint = 0, jointCount = 0;
  /// Morphed draws: one weight per morph target from FlatScene::morphWeights[firstWeight].
  std::uint32_t firstWeight = 0, weightCount = 0;
  vec3 boundsMin{0.0f}, boundsMax{0.0f};  ///< world-space box (conservative for skins/morphs)
  float viewDepth = 0.0f;   ///< distance of the box center in front of the camera (-z in view space)
  /// Triangle id of the draw's first triangle (0-based) in the depth-first walk of the whole
  /// scene, culled draws included, so ids do not depend on the view.
  std::uint32_t firstTriangleId = 0;
  std::uint32_t triangleCount = 0;
  std::uint32_t submission = 0;  ///< position in the walk (draw order before sorting)
};

struct FlatLight {
  int light = -1;  ///< index into scene.lights
  int node = -1;
  mat4 world;
  vec3 position{0.0f};                 ///< world space
  vec3 direction{0.0f, 0.0f, -1.0f};   ///< world space, unit: where the light shines (node -z)
};

struct FlatCamera {
  int camera = -1;  ///< index into scene.cameras
  int node = -1;
  mat4 world;  ///< camera -> world; the view matrix is its inverse
};

/// What flattening did, for --stats.
struct SceneStatistics {
  std::uint32_t nodes = 0;             ///< nodes visited
  std::uint32_t primitives = 0;        ///< mesh primitives met in the walk (draw candidates)
  std::uint32_t draws = 0;             ///< draws left after culling (opaque + transparent)
  std::uint32_t opaqueDraws = 0;       ///< opaque and alpha-mask draws
  std::uint32_t transparentDraws = 0;  ///< alpha-blend draws
  std::uint32_t culled = 0;            ///< primitives outside the view frustum
  std::uint32_t pipelineChanges = 0;   ///< pipeline binds in draw order (the first counts)
  std::uint32_t materialChanges = 0;   ///< material switches in draw order (the first counts)
  std::uint32_t stateChanges = 0;      ///< pipelineChanges + materialChanges
  /// The same count had the draws been left in walk order: what grouping saved.
  std::uint32_t stateChangesUnsorted = 0;
  std::uint64_t triangles = 0;         ///< triangles of the draws left after culling
  std::uint32_t lights = 0, cameras = 0;
};

struct FlatScene {
  std::vector<mat4> nodeWorld;       ///< per node; identity for nodes outside the default scene
  std::vector<DrawItem> opaque;      ///< Opaque and Mask draws, grouped by key, then material
  std::vector<DrawItem> transparent; ///< Blend draws, back to front (stable: ties keep walk order)
  std::vector<mat4> jointMatrices;
  std::vector<float> morphWeights;
  std::vector<FlatLight> lights;
  std::vector<FlatCamera> cameras;   ///< in walk order: cameras[0] is the scene's first camera
  SceneStatistics statistics;

  /// Working memory of the walk, kept so that frames after the first allocate nothing.
  struct Scratch {
    std::vector<char> visited;
    std::vector<int> order;
    std::vector<std::pair<int, int>> stack;
    std::vector<DrawItem> walkOrder;
  } scratch;
};

/// What the frame looks through. Culling tests against the planes of viewProjection with
/// clip z in [0, w] (standard or reverse-Z projections alike).
struct FlattenView {
  mat4 view;
  mat4 viewProjection;
  bool frustumCulling = true;
};

/// Flattens one scene, frame after frame, reusing its memory. Construction precomputes what
/// does not change (how far each morph target can move its primitive's vertices).
class SceneFlattener {
 public:
  explicit SceneFlattener(const scene::Scene& scene);

  /// Walks scene.roots depth-first (children in array order). `nodes` overrides the scene's
  /// nodes (an animated pose, same count and hierarchy); empty = scene.nodes. Throws ApiError
  /// for a node graph with a cycle or an index out of range.
  void flatten(const FlattenView& view, FlatScene& out, std::span<const scene::Node> nodes = {}) const;

  const scene::Scene& scene() const { return scene_; }

 private:
  const scene::Scene& scene_;
  /// Per mesh, per primitive, per target: the largest |delta| on each axis.
  std::vector<std::vector<std::vector<vec3>>> morphReach_;
};

/// Triangles a primitive draws: index (or vertex) count by topology, 0 for points and lines.
std::uint32_t primitiveTriangleCount(const scene::Primitive& primitive);

/// The world-space box of a local box under `m` (conservative: the box of its 8 corners).
void transformBounds(const mat4& m, const vec3& lo, const vec3& hi, vec3& outLo, vec3& outHi);

/// Whether the box lies wholly outside one of the six clip planes of viewProjection
/// (-w <= x, y <= w, 0 <= z <= w); false means maybe visible.
bool outsideFrustum(const mat4& viewProjection, const vec3& lo, const vec3& hi);

}  // namespace softgpu::render
