// glTF nodes, cameras, lights and skins (gltf_nodes.hpp).
#include "gltf_nodes.hpp"

#include <algorithm>
#include <cmath>

#include "gltf_accessors.hpp"

namespace softgpu::scene::gltf {

namespace {

float finiteOr(double v, float fallback) { return std::isfinite(v) ? static_cast<float>(v) : fallback; }

}  // namespace

void loadCameras(Context& context, Scene& scene) {
  const auto& cameras = context.model.cameras;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const tinygltf::Camera& in = cameras[i];
    SceneCamera c;
    c.name = in.name;
    if (in.type == "perspective") {
      c.type = SceneCamera::Type::Perspective;
      c.yfov = finiteOr(in.perspective.yfov, c.yfov);
      c.aspectRatio = finiteOr(in.perspective.aspectRatio, 0.0f);
      c.znear = finiteOr(in.perspective.znear, c.znear);
      c.zfar = finiteOr(in.perspective.zfar, 0.0f);
      if (!(c.yfov > 0.0f) || !(c.znear > 0.0f) || c.aspectRatio < 0.0f || (c.zfar != 0.0f && c.zfar <= c.znear)) {
        context.fail("camera " + std::to_string(i) + ": invalid perspective (yfov and znear must be > 0, zfar > znear)");
      }
    } else if (in.type == "orthographic") {
      c.type = SceneCamera::Type::Orthographic;
      c.xmag = finiteOr(in.orthographic.xmag, 0.0f);
      c.ymag = finiteOr(in.orthographic.ymag, 0.0f);
      c.znear = finiteOr(in.orthographic.znear, 0.0f);
      c.zfar = finiteOr(in.orthographic.zfar, 0.0f);
      if (c.xmag == 0.0f || c.ymag == 0.0f || c.znear < 0.0f || !(c.zfar > c.znear)) {
        context.fail("camera " + std::to_string(i) +
                     ": invalid orthographic (xmag, ymag non-zero, znear >= 0, zfar > znear)");
      }
    } else {
      context.fail("camera " + std::to_string(i) + ": unknown type '" + in.type + "'");
    }
    scene.cameras.push_back(std::move(c));
  }
}

void loadLights(Context& context, Scene& scene) {
  const auto& lights = context.model.lights;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const tinygltf::Light& in = lights[i];
    const std::string what = "KHR_lights_punctual light " + std::to_string(i);
    Light l;
    l.name = in.name;
    if (in.type == "directional") l.type = Light::Type::Directional;
    else if (in.type == "point") l.type = Light::Type::Point;
    else if (in.type == "spot") l.type = Light::Type::Spot;
    else context.fail(what + ": unknown type '" + in.type + "'");
    if (in.color.size() == 3) l.color = vec3(finiteOr(in.color[0], 1), finiteOr(in.color[1], 1), finiteOr(in.color[2], 1));
    l.intensity = finiteOr(in.intensity, 1.0f);
    l.range = finiteOr(in.range, 0.0f);
    if (l.range < 0.0f) context.fail(what + ": negative range");
    if (l.type == Light::Type::Spot) {
      l.innerConeAngle = finiteOr(in.spot.innerConeAngle, 0.0f);
      l.outerConeAngle = finiteOr(in.spot.outerConeAngle, 0.7853982f);
      if (l.innerConeAngle < 0.0f || l.innerConeAngle >= l.outerConeAngle || l.outerConeAngle > 1.5707964f) {
        context.fail(what + ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
      }
    }
    scene.lights.push_back(std::move(l));
  }
}

void loadNodes(Context& context, Scene& scene) {
  const auto& nodes = context.model.nodes;
  const int count = static_cast<int>(nodes.size());
  scene.nodes.resize(nodes.size());
  for (int i = 0; i < count; ++i) {
    const tinygltf::Node& in = nodes[i];
    const std::string what = "node " + std::to_string(i);
    Node& n = scene.nodes[i];
    n.name = in.name;
    if (!in.matrix.empty()) {
      if (in.matrix.size() != 16) context.fail(what + ": matrix must have 16 numbers");
      n.hasMatrix = true;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) n.matrix(r, c) = static_cast<float>(in.matrix[4 * c + r]);  // column-major
      }
    }
    if (!in.translation.empty()) {
      if (in.translation.size() != 3) context.fail(what + ": translation must have 3 numbers");
      n.translation = vec3(float(in.translation[0]), float(in.translation[1]), float(in.translation[2]));
    }
    if (!in.rotation.empty()) {
      if (in.rotation.size() != 4) context.fail(what + ": rotation must have 4 numbers");
      n.rotation = quat(float(in.rotation[0]), float(in.rotation[1]), float(in.rotation[2]), float(in.rotation[3]));
    }
    if (!in.scale.empty()) {
      if (in.scale.size() != 3) context.fail(what + ": scale must have 3 numbers");
      n.scale = vec3(float(in.scale[0]), float(in.scale[1]), float(in.scale[2]));
    }
    if (in.mesh >= 0) context.at(scene.meshes, in.mesh, what + " mesh");
    if (in.camera >= 0) context.at(scene.cameras, in.camera, what + " camera");
    n.mesh = in.mesh;
    n.camera = in.camera;
    n.skin = in.skin;  // checked by loadSkins
    n.weights.assign(in.weights.begin(), in.weights.end());
    if (!n.weights.empty() && (n.mesh < 0 || n.weights.size() != scene.meshes[n.mesh].weights.size())) {
      context.fail(what + ": its " + std::to_string(n.weights.size()) +
                   " morph weights do not match its mesh's morph targets");
    }
    if (const auto light = in.extensions.find("KHR_lights_punctual"); light != in.extensions.end()) {
      const tinygltf::Value& index = light->second.Get("light");
      if (!index.IsInt()) context.fail(what + ": KHR_lights_punctual without a light index");
      context.at(scene.lights, index.GetNumberAsInt(), what + " light");
      n.light = index.GetNumberAsInt();
    }
    for (int child : in.children) {
      context.at(nodes, child, what + " child");
      if (scene.nodes[child].parent >= 0 || child == i) {
        context.fail("node " + std::to_string(child) + " has more than one parent (nodes " +
                     std::to_string(scene.nodes[child].parent) + " and " + std::to_string(i) + ")");
      }
      scene.nodes[child].parent = i;
      n.children.push_back(child);
    }
  }
  // With at most one parent each, a cycle is a parent chain that never ends: walk each chain,
  // marking nodes finished once their chain is known to reach a root.
  std::vector<char> state(nodes.size(), 0);  // 0 unvisited, 1 on the current chain, 2 reaches a root
  for (int i = 0; i < count; ++i) {
    std::vector<int> chain;
    int at = i;
    while (at >= 0 && state[at] == 0) {
      state[at] = 1;
      chain.push_back(at);
      at = scene.nodes[at].parent;
    }
    if (at >= 0 && state[at] == 1) context.fail("node " + std::to_string(at) + " is its own ancestor (a cycle)");
    for (int c : chain) state[c] = 2;
  }

  const auto& scenes = context.model.scenes;
  if (scenes.empty()) {
    for (int i = 0; i < count; ++i) {
      if (scene.nodes[i].parent < 0) scene.roots.push_back(i);
    }
    return;
  }
  const int which = context.model.defaultScene >= 0 ? context.model.defaultScene : 0;
  const tinygltf::Scene& chosen = context.at(scenes, which, "the default scene");
  scene.name = chosen.name;
  for (int root : chosen.nodes) {
    context.at(nodes, root, "scene " + std::to_string(which) + " node");
    if (scene.nodes[root].parent >= 0) {
      context.fail("scene " + std::to_string(which) + " lists node " + std::to_string(root) +
                   ", which is not a root (its parent is node " + std::to_string(scene.nodes[root].parent) + ")");
    }
    scene.roots.push_back(root);
  }
}

void loadSkins(Context& context, Scene& scene) {
  const auto& skins = context.model.skins;
  for (std::size_t i = 0; i < skins.size(); ++i) {
    const tinygltf::Skin& in = skins[i];
    const std::string what = "skin " + std::to_string(i);
    Skin s;
    s.name = in.name;
    if (in.joints.empty()) context.fail(what + " has no joints");
    for (int joint : in.joints) context.at(scene.nodes, joint, what + " joint");
    s.joints = in.joints;
    if (in.skeleton >= 0) context.at(scene.nodes, in.skeleton, what + " skeleton");
    s.skeleton = in.skeleton;
    if (in.inverseBindMatrices >= 0) {
      const std::string ibm = what + " inverseBindMatrices";
      const tinygltf::Accessor& a = accessorOfType(context, in.inverseBindMatrices, {TINYGLTF_TYPE_MAT4}, ibm);
      if (a.count < in.joints.size()) {
        context.fail(ibm + ": " + std::to_string(a.count) + " matrices for " + std::to_string(in.joints.size()) + " joints");
      }
      const std::vector<float> m = readFloats(context, in.inverseBindMatrices, ibm);
      s.inverseBindMatrices.resize(in.joints.size());
      for (std::size_t j = 0; j < in.joints.size(); ++j) {
        for (int c = 0; c < 4; ++c) {
          for (int r = 0; r < 4; ++r) s.inverseBindMatrices[j](r, c) = m[16 * j + 4 * c + r];
        }
      }
    } else {
      s.inverseBindMatrices.assign(in.joints.size(), mat4());
    }
    scene.skins.push_back(std::move(s));
  }
  // A joint index past the skin's joint list would read beyond the joint matrices when skinning.
  std::vector<int> maxJoint(scene.meshes.size(), -1);
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    for (const Primitive& p : scene.meshes[m].primitives) {
      for (const auto& joints : p.joints) {
        for (std::uint16_t j : joints) maxJoint[m] = std::max(maxJoint[m], int(j));
      }
    }
  }
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const Node& n = scene.nodes[i];
    if (n.skin < 0) continue;
    const Skin& skin = context.at(scene.skins, n.skin, "node " + std::to_string(i) + " skin");
    if (n.mesh >= 0 && maxJoint[n.mesh] >= static_cast<int>(skin.joints.size())) {
      context.fail("mesh " + std::to_string(n.mesh) + " (of node " + std::to_string(i) + ") uses joint " +
                   std::to_string(maxJoint[n.mesh]) + ", beyond skin " + std::to_string(n.skin) + "'s " +
                   std::to_string(skin.joints.size()) + " joints");
    }
  }
}

}  // namespace softgpu::scene::gltf
