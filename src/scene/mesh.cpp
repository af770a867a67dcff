// Mesh helpers every loader and generator shares: bounds for framing a model, and smooth
// normals for meshes whose source has none. Scene layer, before meshes become buffers.
#include "softgpu/scene/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace softgpu {

namespace {

bool isFinite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The fallback for a zero or non-finite sum is the one lpref uses, so both renderers agree.
vec3 normalizedOrDefault(const vec3& v) {
  const float len = length(v);
  return len > 0.0f && std::isfinite(len) ? v / len : vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace

Bounds computeBounds(const Mesh& mesh) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  vec3 lo(kInf), hi(-kInf);
  for (const std::uint32_t index : mesh.indices) {
    if (index >= mesh.positions.size()) continue;
    const vec3 p = mesh.positions[index].xyz();
    if (!isFinite(p)) continue;  // the pipeline skips such triangles; they must not blow up framing
    lo = min(lo, p);
    hi = max(hi, p);
  }
  if (lo.x > hi.x) return Bounds{};  // no finite referenced position at all
  return Bounds{lo, hi};
}

void computeSmoothNormals(Mesh& mesh, std::span<const std::uint32_t> sharedNormalKey) {
  if (sharedNormalKey.size() != mesh.positions.size())
    throw std::invalid_argument("computeSmoothNormals: need one shared-normal key per position");
  std::uint32_t keyCount = 0;
  for (const std::uint32_t key : sharedNormalKey) keyCount = std::max(keyCount, key + 1);

  // Summed in float, triangle by triangle and corner by corner, in the same order as lpref's
  // loader, so that for finite meshes both produce the same normals.
  std::vector<vec3> sums(keyCount, vec3(0.0f));
  const std::size_t vertexCount = mesh.positions.size();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    if (i0 >= vertexCount || i1 >= vertexCount || i2 >= vertexCount) continue;
    const vec3 a = mesh.positions[i0].xyz(), b = mesh.positions[i1].xyz(), c = mesh.positions[i2].xyz();
    // Unnormalized: its length is twice the triangle's area, which is the area weighting.
    const vec3 faceNormal = cross(b - a, c - a);
    // A triangle with a NaN/inf corner would poison the normals of its finite neighbours too;
    // the pipeline drops such triangles, so they get no say in the shading of the others.
    if (!isFinite(faceNormal)) continue;
    for (const std::uint32_t corner : {i0, i1, i2}) sums[sharedNormalKey[corner]] += faceNormal;
  }
  mesh.normals.resize(vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v) mesh.normals[v] = normalizedOrDefault(sums[sharedNormalKey[v]]);
}

void computeSmoothNormals(Mesh& mesh) {
  std::vector<std::uint32_t> ownKey(mesh.positions.size());
  for (std::size_t v = 0; v < ownKey.size(); ++v) ownKey[v] = static_cast<std::uint32_t>(v);
  computeSmoothNormals(mesh, ownKey);
}

}  // namespace softgpu
