// SceneFlattener: the per-frame walk of the node tree into draw lists
// (include/softgpu/render/scene_flattening.hpp).
#include "softgpu/render/scene_flattening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu::render {

namespace {

using scene::AlphaMode;

float maxAbs(float a, float b) { return std::max(std::fabs(a), std::fabs(b)); }

/// Counts pipeline and material switches of draws in the given order, after `previous`.
void countChanges(std::span<const DrawItem> draws, std::uint32_t& pipelines, std::uint32_t& materials,
                  const DrawItem* previous = nullptr) {
  for (const DrawItem& d : draws) {
    if (!previous || d.key != previous->key) ++pipelines;
    if (!previous || d.material != previous->material) ++materials;
    previous = &d;
  }
}

/// The world matrix of a node outside the walked tree (a joint elsewhere): up its parents.
mat4 worldByParents(std::span<const scene::Node> nodes, int index) {
  mat4 m = nodes[static_cast<std::size_t>(index)].localMatrix();
  int guard = 0;
  for (int p = nodes[static_cast<std::size_t>(index)].parent; p >= 0 && p < static_cast<int>(nodes.size());
       p = nodes[static_cast<std::size_t>(p)].parent) {
    if (++guard > static_cast<int>(nodes.size())) throw ApiError("scene flattening: the node parents form a cycle");
    m = nodes[static_cast<std::size_t>(p)].localMatrix() * m;
  }
  return m;
}

}  // namespace

std::uint32_t primitiveTriangleCount(const scene::Primitive& p) {
  const std::size_t n = p.indices.empty() ? p.positions.size() : p.indices.size();
  switch (p.topology) {
    case Topology::TriangleList: return static_cast<std::uint32_t>(n / 3);
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return n >= 3 ? static_cast<std::uint32_t>(n - 2) : 0u;
    default: return 0;
  }
}

void transformBounds(const mat4& m, const vec3& lo, const vec3& hi, vec3& outLo, vec3& outHi) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  outLo = vec3(kInf);
  outHi = vec3(-kInf);
  for (int corner = 0; corner < 8; ++corner) {
    const vec4 p{corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z, 1.0f};
    const vec4 q = m * p;
    // Affine world matrices keep w = 1; dividing keeps a projective one honest too.
    const vec3 r = q.w != 0.0f && q.w != 1.0f ? q.xyz() / q.w : q.xyz();
    outLo = min(outLo, r);
    outHi = max(outHi, r);
  }
}

bool outsideFrustum(const mat4& vp, const vec3& lo, const vec3& hi) {
  // Clip planes as rows of vp (Gribb and Hartmann): w +- x, w +- y, z, w - z.
  const auto row = [&vp](int r) { return vec4{vp(r, 0), vp(r, 1), vp(r, 2), vp(r, 3)}; };
  const vec4 x = row(0), y = row(1), z = row(2), w = row(3);
  const vec4 planes[6] = {w + x, w - x, w + y, w - y, z, w - z};
  for (const vec4& pl : planes) {
    // The box corner farthest along the plane normal: if even it is outside, all are.
    const vec3 p{pl.x >= 0.0f ? hi.x : lo.x, pl.y >= 0.0f ? hi.y : lo.y, pl.z >= 0.0f ? hi.z : lo.z};
    if (pl.x * p.x + pl.y * p.y + pl.z * p.z + pl.w < 0.0f) return true;
  }
  return false;
}

SceneFlattener::SceneFlattener(const scene::Scene& scene) : scene_(scene) {
  morphReach_.resize(scene.meshes.size());
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const auto& prims = scene.meshes[m].primitives;
    morphReach_[m].resize(prims.size());
    for (std::size_t p = 0; p < prims.size(); ++p)
      for (const scene::MorphTarget& t : prims[p].targets) {
        vec3 reach{0.0f};
        for (const vec3& d : t.positions) reach = {maxAbs(reach.x, d.x), maxAbs(reach.y, d.y), maxAbs(reach.z, d.z)};
        morphReach_[m][p].push_back(reach);
      }
  }
}

void SceneFlattener::flatten(const FlattenView& view, FlatScene& out, std::span<const scene::Node> nodeOverride) const {
  const scene::Scene& s = scene_;
  const std::span<const scene::Node> nodes = nodeOverride.empty() ? std::span<const scene::Node>(s.nodes) : nodeOverride;
  if (nodes.size() != s.nodes.size())
    throw ApiError("scene flattening: the pose has " + std::to_string(nodes.size()) + " nodes, the scene " +
                   std::to_string(s.nodes.size()));
  const int nodeCount = static_cast<int>(nodes.size());
  out.nodeWorld.assign(nodes.size(), mat4{});
  out.opaque.clear();
  out.transparent.clear();
  out.jointMatrices.clear();
  out.morphWeights.clear();
  out.lights.clear();
  out.cameras.clear();
  out.statistics = {};
  SceneStatistics& stats = out.statistics;

  // Depth-first, children in array order, with an explicit stack so deep trees cannot
  // overflow the call stack; `visited` catches a node reached twice (not a tree).
  std::vector<char>& visited = out.scratch.visited;
  visited.assign(nodes.size(), 0);
  std::vector<int>& order = out.scratch.order;  // nodes in walk order
  order.clear();
  std::vector<std::pair<int, int>>& stack = out.scratch.stack;  // (node, parent)
  stack.clear();
  for (auto r = s.roots.rbegin(); r != s.roots.rend(); ++r) stack.push_back({*r, -1});
  while (!stack.empty()) {
    const auto [n, parent] = stack.back();
    stack.pop_back();
    if (n < 0 || n >= nodeCount) throw ApiError("scene flattening: node index " + std::to_string(n) + " out of range");
    if (visited[static_cast<std::size_t>(n)])
      throw ApiError("scene flattening: node " + std::to_string(n) + " is reached twice (a cycle or a shared child)");
    visited[static_cast<std::size_t>(n)] = 1;
    const scene::Node& node = nodes[static_cast<std::size_t>(n)];
    const mat4 local = node.localMatrix();
    out.nodeWorld[static_cast<std::size_t>(n)] = parent < 0 ? local : out.nodeWorld[static_cast<std::size_t>(parent)] * local;
    order.push_back(n);
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.push_back({*c, n});
  }
  stats.nodes = static_cast<std::uint32_t>(order.size());

  const auto jointWorld = [&](int j) {
    if (j < 0 || j >= nodeCount) throw ApiError("scene flattening: joint node " + std::to_string(j) + " out of range");
    return visited[static_cast<std::size_t>(j)] ? out.nodeWorld[static_cast<std::size_t>(j)] : worldByParents(nodes, j);
  };

  std::vector<DrawItem>& walkOrder = out.scratch.walkOrder;  // visible draws in walk order (unsorted count)
  walkOrder.clear();
  std::uint32_t triangleId = 0, submission = 0;
  for (int n : order) {
    const scene::Node& node = nodes[static_cast<std::size_t>(n)];
    const mat4& world = out.nodeWorld[static_cast<std::size_t>(n)];
    if (node.camera >= 0 && node.camera < static_cast<int>(s.cameras.size())) out.cameras.push_back({node.camera, n, world});
    if (node.light >= 0 && node.light < static_cast<int>(s.lights.size())) {
      FlatLight l{node.light, n, world, (world * vec4{0.0f, 0.0f, 0.0f, 1.0f}).xyz(), {0.0f, 0.0f, -1.0f}};
      const vec3 d = (world * vec4{0.0f, 0.0f, -1.0f, 0.0f}).xyz();
      if (length(d) > 0.0f) l.direction = normalize(d);
      out.lights.push_back(l);
    }
    if (node.mesh < 0) continue;
    if (node.mesh >= static_cast<int>(s.meshes.size()))
      throw ApiError("scene flattening: node " + std::to_string(n) + " names mesh " + std::to_string(node.mesh) +
                     ", out of range");
    const scene::SceneMesh& mesh = s.meshes[static_cast<std::size_t>(node.mesh)];

    // Skin: joint matrices relative to the mesh node (glTF 3.7.3 "Skins": the skinned mesh
    // node's own transform is replaced by the joints', hence inverse(world) here).
    std::uint32_t firstJoint = 0, jointCount = 0;
    const bool skinned = node.skin >= 0 && node.skin < static_cast<int>(s.skins.size());
    vec3 skinLo{0.0f}, skinHi{0.0f};
    if (skinned) {
      const scene::Skin& skin = s.skins[static_cast<std::size_t>(node.skin)];
      const mat4 toNode = inverse(world);
      firstJoint = static_cast<std::uint32_t>(out.jointMatrices.size());
      jointCount = static_cast<std::uint32_t>(skin.joints.size());
      for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        const mat4 inverseBind = j < skin.inverseBindMatrices.size() ? skin.inverseBindMatrices[j] : mat4{};
        out.jointMatrices.push_back(toNode * jointWorld(skin.joints[j]) * inverseBind);
      }
    }
    // Morph weights: the node's, else the mesh's (glTF 3.7.2.2 "Morph Targets").
    const std::vector<float>& weights = !node.weights.empty() ? node.weights : mesh.weights;

    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const scene::Primitive& prim = mesh.primitives[p];
      ++stats.primitives;
      DrawItem d;
      d.node = n;
      d.mesh = node.mesh;
      d.primitive = static_cast<int>(p);
      d.material = prim.material >= 0 && prim.material < static_cast<int>(s.materials.size()) ? prim.material : -1;
      const scene::PbrMaterial* material = d.material >= 0 ? &s.materials[static_cast<std::size_t>(d.material)] : nullptr;
      d.key.alphaMode = material ? material->alphaMode : AlphaMode::Opaque;
      d.key.doubleSided = material && material->doubleSided;
      d.key.topology = prim.topology;
      d.key.mirrored = determinant(linearPart(world)) < 0.0f;
      d.key.skinned = skinned && !prim.joints.empty() && !prim.weights.empty();
      d.world = world;
      d.triangleCount = primitiveTriangleCount(prim);
      d.firstTriangleId = triangleId;
      triangleId += d.triangleCount;
      d.submission = submission++;

      // Local box, grown by how far the weighted targets can move a vertex.
      vec3 lo = prim.bounds.min, hi = prim.bounds.max;
      if (!prim.targets.empty()) {
        d.key.morphed = true;
        d.firstWeight = static_cast<std::uint32_t>(out.morphWeights.size());
        d.weightCount = static_cast<std::uint32_t>(prim.targets.size());
        vec3 grow{0.0f};
        const auto& reach = morphReach_[static_cast<std::size_t>(node.mesh)][p];
        for (std::size_t t = 0; t < prim.targets.size(); ++t) {
          const float w = t < weights.size() ? weights[t] : 0.0f;
          out.morphWeights.push_back(w);
          grow = grow + reach[t] * std::fabs(w);
        }
        lo = lo - grow;
        hi = hi + grow;
      }
      if (d.key.skinned) {
        // A skinned vertex is a convex combination of its joints' images of it (weights sum
        // to 1), so it lies in the box around every joint's image of the local box.
        constexpr float kInf = std::numeric_limits<float>::infinity();
        skinLo = vec3(kInf);
        skinHi = vec3(-kInf);
        for (std::uint32_t j = 0; j < jointCount; ++j) {
          vec3 a, b;
          transformBounds(world * out.jointMatrices[firstJoint + j], lo, hi, a, b);
          skinLo = min(skinLo, a);
          skinHi = max(skinHi, b);
        }
        d.firstJoint = firstJoint;
        d.jointCount = jointCount;
        d.boundsMin = skinLo;
        d.boundsMax = skinHi;
      } else {
        transformBounds(world, lo, hi, d.boundsMin, d.boundsMax);
      }
      const vec3 center = (d.boundsMin + d.boundsMax) * 0.5f;
      d.viewDepth = -(view.view * vec4{center, 1.0f}).z;

      if (view.frustumCulling && outsideFrustum(view.viewProjection, d.boundsMin, d.boundsMax)) {
        ++stats.culled;
        continue;
      }
      stats.triangles += d.triangleCount;
      walkOrder.push_back(d);
      if (d.key.alphaMode == AlphaMode::Blend) out.transparent.push_back(d);
      else out.opaque.push_back(d);
    }
  }

  // Opaque: grouped by pipeline key, then material; stable, so a group keeps walk order.
  std::stable_sort(out.opaque.begin(), out.opaque.end(), [](const DrawItem& a, const DrawItem& b) {
    if (a.key != b.key) return a.key < b.key;
    return a.material < b.material;
  });
  // Blended: the painter's algorithm, farthest first; equal depths keep walk order, so
  // coplanar layers never swap between frames.
  std::stable_sort(out.transparent.begin(), out.transparent.end(),
                   [](const DrawItem& a, const DrawItem& b) { return a.viewDepth > b.viewDepth; });

  stats.opaqueDraws = static_cast<std::uint32_t>(out.opaque.size());
  stats.transparentDraws = static_cast<std::uint32_t>(out.transparent.size());
  stats.draws = stats.opaqueDraws + stats.transparentDraws;
  // Opaque draws run first, then the blended ones: count across the boundary as a renderer binds.
  countChanges(out.opaque, stats.pipelineChanges, stats.materialChanges);
  countChanges(out.transparent, stats.pipelineChanges, stats.materialChanges,
               out.opaque.empty() ? nullptr : &out.opaque.back());
  stats.stateChanges = stats.pipelineChanges + stats.materialChanges;
  std::uint32_t unsortedPipelines = 0, unsortedMaterials = 0;
  countChanges(walkOrder, unsortedPipelines, unsortedMaterials);
  stats.stateChangesUnsorted = unsortedPipelines + unsortedMaterials;
  stats.lights = static_cast<std::uint32_t>(out.lights.size());
  stats.cameras = static_cast<std::uint32_t>(out.cameras.size());
}

}  // namespace softgpu::render
