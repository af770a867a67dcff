// glTF meshes -> SceneMesh (gltf_meshes.hpp).
#include "gltf_meshes.hpp"

#include <cmath>
#include <limits>
#include <numeric>

#include "gltf_accessors.hpp"
#include "softgpu/scene/tangents.hpp"
#include "../triangle_walk.hpp"

namespace softgpu::scene::gltf {

namespace {

Topology topologyOf(const Context& context, int mode, const std::string& what) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return Topology::PointList;
    case TINYGLTF_MODE_LINE: return Topology::LineList;
    case TINYGLTF_MODE_LINE_LOOP:  // drawn as a strip that returns to its first vertex
    case TINYGLTF_MODE_LINE_STRIP: return Topology::LineStrip;
    case -1:  // absent: the default
    case TINYGLTF_MODE_TRIANGLES: return Topology::TriangleList;
    case TINYGLTF_MODE_TRIANGLE_STRIP: return Topology::TriangleStrip;
    case TINYGLTF_MODE_TRIANGLE_FAN: return Topology::TriangleFan;
    default: context.fail(what + ": unknown mode " + std::to_string(mode));
  }
}

bool isTriangles(Topology t) {
  return t == Topology::TriangleList || t == Topology::TriangleStrip || t == Topology::TriangleFan;
}

template <class V> std::vector<V> toVectors(const std::vector<float>& f, int components) {
  std::vector<V> out(f.size() / components);
  for (std::size_t i = 0; i < out.size(); ++i) {
    float* dst = &out[i].x;
    for (int c = 0; c < components; ++c) dst[c] = f[i * components + c];
  }
  return out;
}

// Reads attribute `accessor` of `type` (a TINYGLTF_TYPE_VECn), which must have `count` elements.
template <class V>
std::vector<V> readAttribute(Context& context, int accessor, int type, std::size_t count, const std::string& what) {
  const tinygltf::Accessor& a = accessorOfType(context, accessor, {type}, what);
  if (a.count != count) {
    context.fail(what + ": accessor " + std::to_string(accessor) + " has " + std::to_string(a.count) +
                 " elements, POSITION has " + std::to_string(count));
  }
  return toVectors<V>(readFloats(context, accessor, what), componentCount(type));
}

std::vector<vec4> readColors(Context& context, int accessor, std::size_t count, const std::string& what) {
  const tinygltf::Accessor& a = accessorOfType(context, accessor, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, what);
  if (a.count != count) {
    context.fail(what + ": accessor " + std::to_string(accessor) + " has " + std::to_string(a.count) +
                 " elements, POSITION has " + std::to_string(count));
  }
  const std::vector<float> f = readFloats(context, accessor, what);
  if (a.type == TINYGLTF_TYPE_VEC4) return toVectors<vec4>(f, 4);
  std::vector<vec4> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = vec4(f[3 * i], f[3 * i + 1], f[3 * i + 2], 1.0f);
  return out;
}

std::vector<std::array<std::uint16_t, 4>> readJoints(Context& context, int accessor, std::size_t count,
                                                     const std::string& what) {
  const tinygltf::Accessor& a = accessorOfType(context, accessor, {TINYGLTF_TYPE_VEC4}, what);
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    context.fail(what + ": joints must be UNSIGNED_BYTE or UNSIGNED_SHORT");
  }
  if (a.count != count) {
    context.fail(what + ": accessor " + std::to_string(accessor) + " has " + std::to_string(a.count) +
                 " elements, POSITION has " + std::to_string(count));
  }
  const std::vector<std::uint32_t> u = readUnsigned(context, accessor, what);
  std::vector<std::array<std::uint16_t, 4>> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 4; ++c) out[i][c] = static_cast<std::uint16_t>(u[4 * i + c]);
  }
  return out;
}

template <class T> std::vector<T> gather(const std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return v;
  std::vector<T> out(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
  return out;
}

// glTF 2.0 section 3.7.2.1: "When normals are not specified, client implementations MUST
// calculate flat normals". Each triangle gets its own three vertices (the primitive becomes a
// non-indexed TriangleList, triangles in the same order) and its face normal.
void makeFlatNormals(Context& context, Primitive& p, const std::string& what) {
  std::vector<std::uint32_t> order;
  const std::size_t triangles = triangleCount(p.topology, p.indices.empty() ? p.positions.size() : p.indices.size());
  context.charge(triangles * 3 * (sizeof(std::uint32_t) + 2 * sizeof(vec3)), what + " flat normals");
  order.reserve(triangles * 3);
  forEachTriangle(p.topology, p.positions.size(), p.indices, [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    order.insert(order.end(), {a, b, c});
  });
  // Every attribute is unwelded along with the positions.
  std::size_t vertexBytes = sizeof(vec3) * 2 + (p.tangents.empty() ? 0 : sizeof(vec4)) +
                            (p.colors.empty() ? 0 : sizeof(vec4)) + (p.weights.empty() ? 0 : sizeof(vec4) + 8) +
                            (p.texcoords[0].empty() ? 0 : sizeof(vec2)) + (p.texcoords[1].empty() ? 0 : sizeof(vec2)) +
                            p.targets.size() * 3 * sizeof(vec3);
  context.charge(order.size() * vertexBytes, what + " flat normals");
  p.positions = gather(p.positions, order);
  p.tangents = gather(p.tangents, order);
  p.texcoords[0] = gather(p.texcoords[0], order);
  p.texcoords[1] = gather(p.texcoords[1], order);
  p.colors = gather(p.colors, order);
  p.joints = gather(p.joints, order);
  p.weights = gather(p.weights, order);
  for (MorphTarget& t : p.targets) {
    t.positions = gather(t.positions, order);
    t.normals = gather(t.normals, order);
    t.tangents = gather(t.tangents, order);
  }
  p.normals.resize(p.positions.size());
  for (std::size_t i = 0; i + 2 < p.positions.size(); i += 3) {
    const vec3 n = cross(p.positions[i + 1] - p.positions[i], p.positions[i + 2] - p.positions[i]);
    const float l = length(n);
    const vec3 unit = l > 0.0f && std::isfinite(l) ? n / l : vec3(0, 0, 1);
    p.normals[i] = p.normals[i + 1] = p.normals[i + 2] = unit;
  }
  p.indices.clear();
  p.topology = Topology::TriangleList;
}

Bounds boundsOf(const std::vector<vec3>& positions) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  vec3 lo(kInf), hi(-kInf);
  for (const vec3& p : positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    lo = min(lo, p);
    hi = max(hi, p);
  }
  if (lo.x > hi.x) return Bounds{};
  return Bounds{lo, hi};
}

int attributeAccessor(const std::map<std::string, int>& attributes, const char* name) {
  const auto found = attributes.find(name);
  return found == attributes.end() ? -1 : found->second;
}

Primitive loadPrimitive(Context& context, const Scene& scene, const tinygltf::Primitive& in, const std::string& what) {
  Primitive p;
  p.topology = topologyOf(context, in.mode, what);
  if (in.material >= 0) context.at(scene.materials, in.material, what + " material");
  p.material = in.material;

  const int position = attributeAccessor(in.attributes, "POSITION");
  if (position < 0) {
    context.warn(what + " has no POSITION; it draws nothing");
    return p;
  }
  accessorOfType(context, position, {TINYGLTF_TYPE_VEC3}, what + " POSITION");
  p.positions = toVectors<vec3>(readFloats(context, position, what + " POSITION"), 3);
  const std::size_t n = p.positions.size();

  for (const auto& [name, accessor] : in.attributes) {
    const std::string attribute = what + " " + name;
    if (name == "POSITION") continue;
    if (name == "NORMAL") p.normals = readAttribute<vec3>(context, accessor, TINYGLTF_TYPE_VEC3, n, attribute);
    else if (name == "TANGENT") p.tangents = readAttribute<vec4>(context, accessor, TINYGLTF_TYPE_VEC4, n, attribute);
    else if (name == "TEXCOORD_0") p.texcoords[0] = readAttribute<vec2>(context, accessor, TINYGLTF_TYPE_VEC2, n, attribute);
    else if (name == "TEXCOORD_1") p.texcoords[1] = readAttribute<vec2>(context, accessor, TINYGLTF_TYPE_VEC2, n, attribute);
    else if (name == "COLOR_0") p.colors = readColors(context, accessor, n, attribute);
    else if (name == "JOINTS_0") p.joints = readJoints(context, accessor, n, attribute);
    else if (name == "WEIGHTS_0") p.weights = readAttribute<vec4>(context, accessor, TINYGLTF_TYPE_VEC4, n, attribute);
    else if (!name.empty() && name[0] == '_') continue;  // application-specific, ignored by design
    else context.warn(attribute + " is not supported and is ignored");
  }
  if (p.joints.empty() != p.weights.empty()) context.fail(what + ": JOINTS_0 and WEIGHTS_0 come together");

  for (std::size_t t = 0; t < in.targets.size(); ++t) {
    MorphTarget target;
    for (const auto& [name, accessor] : in.targets[t]) {
      const std::string attribute = what + " target " + std::to_string(t) + " " + name;
      if (name == "POSITION") target.positions = readAttribute<vec3>(context, accessor, TINYGLTF_TYPE_VEC3, n, attribute);
      else if (name == "NORMAL") target.normals = readAttribute<vec3>(context, accessor, TINYGLTF_TYPE_VEC3, n, attribute);
      else if (name == "TANGENT") target.tangents = readAttribute<vec3>(context, accessor, TINYGLTF_TYPE_VEC3, n, attribute);
      else context.warn(attribute + " is not supported and is ignored");
    }
    p.targets.push_back(std::move(target));
  }

  if (in.indices >= 0) {
    accessorOfType(context, in.indices, {TINYGLTF_TYPE_SCALAR}, what + " indices");
    p.indices = readUnsigned(context, in.indices, what + " indices");
    for (std::size_t i = 0; i < p.indices.size(); ++i) {
      if (p.indices[i] >= n) {
        context.fail(what + ": index " + std::to_string(p.indices[i]) + " (at " + std::to_string(i) +
                     ") is >= the vertex count " + std::to_string(n));
      }
    }
  }

  if (in.mode == TINYGLTF_MODE_LINE_LOOP) {
    if (p.indices.empty()) {
      context.charge((n + 1) * sizeof(std::uint32_t), what + " line loop");
      p.indices.resize(n);
      std::iota(p.indices.begin(), p.indices.end(), 0u);
    }
    if (p.indices.size() >= 2) p.indices.push_back(p.indices.front());
  }

  // An incomplete last primitive is invalid; it is dropped so that renderers never see one.
  const std::size_t count = p.indices.empty() ? n : p.indices.size();
  const std::size_t group = p.topology == Topology::TriangleList ? 3 : p.topology == Topology::LineList ? 2 : 1;
  if (count % group != 0) {
    context.warn(what + ": " + std::to_string(count) + " vertices are not a whole number of " +
                 (group == 3 ? "triangles" : "lines") + "; the last incomplete one is dropped");
    if (p.indices.empty()) {
      p.indices.resize(n);
      std::iota(p.indices.begin(), p.indices.end(), 0u);
    }
    p.indices.resize(count - count % group);
  }

  if (p.normals.empty() && isTriangles(p.topology)) makeFlatNormals(context, p, what);

  if (p.tangents.empty() && isTriangles(p.topology) && p.material >= 0) {
    const TextureRef& normalMap = scene.materials[p.material].normalTexture;
    if (normalMap.valid()) {
      const int set = normalMap.transform.texCoord >= 0 ? normalMap.transform.texCoord : normalMap.texCoord;
      if (set >= 0 && set < 2 && p.texcoords[set].size() == n) {
        context.charge(n * (sizeof(vec4) + 2 * sizeof(vec3)), what + " tangents");
        p.tangents = generateTangents(p.topology, p.positions, p.normals, p.texcoords[set], p.indices);
      } else {
        context.warn(what + ": its normal map needs TEXCOORD_" + std::to_string(set) +
                     " for tangents, which the primitive lacks");
      }
    }
  }
  p.bounds = boundsOf(p.positions);
  return p;
}

}  // namespace

void loadMeshes(Context& context, Scene& scene) {
  const auto& meshes = context.model.meshes;
  scene.meshes.reserve(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const tinygltf::Mesh& in = meshes[m];
    SceneMesh mesh;
    mesh.name = in.name;
    std::size_t targets = 0;
    for (std::size_t i = 0; i < in.primitives.size(); ++i) {
      const std::string what = "mesh " + std::to_string(m) + " primitive " + std::to_string(i);
      mesh.primitives.push_back(loadPrimitive(context, scene, in.primitives[i], what));
      const std::size_t count = mesh.primitives.back().targets.size();
      if (i > 0 && count != targets) {
        context.fail(what + " has " + std::to_string(count) + " morph targets, primitive 0 has " + std::to_string(targets));
      }
      targets = count;
    }
    mesh.weights.assign(in.weights.begin(), in.weights.end());
    if (mesh.weights.empty()) mesh.weights.assign(targets, 0.0f);
    if (mesh.weights.size() != targets) {
      context.fail("mesh " + std::to_string(m) + " has " + std::to_string(mesh.weights.size()) +
                   " weights for " + std::to_string(targets) + " morph targets");
    }
    scene.meshes.push_back(std::move(mesh));
  }
}

}  // namespace softgpu::scene::gltf
