// Mesh helpers every loader and generator shares: bounds for framing a model, and smooth or
// normalized normals. Scene layer, before meshes become vertex and index buffers.
#include "softgpu/scene/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// The reference renderer (shared/anchors/lpref) is built without -march, so without FMA. Built
// with -march=native, GCC would fuse the a*b - c*d of cross and dot products into FMAs here and
// our normals would differ from lpref's in the last bit (they did, on most of spot.obj's
// vertices). Keeping every product rounded on its own makes them bit-identical. The helpers
// below spell the arithmetic out on scalars, so no inlined header code escapes the setting.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace softgpu {

namespace {

bool isFinite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// cross(b - a, c - a) with glm's operation order, as lpref computes it.
vec3 faceNormalOf(const vec3& a, const vec3& b, const vec3& c) {
  const float ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const float vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  return vec3(uy * vz - vy * uz, uz * vx - vz * ux, ux * vy - vx * uy);
}

// lpref: l = length(n); n = l > 0 ? n / l : (0, 0, 1). A NaN length fails "l > 0" there too.
vec3 unitOrDefault(const vec3& n) {
  const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (!(len > 0.0f) || !std::isfinite(len)) return vec3(0.0f, 0.0f, 1.0f);
  return vec3(n.x / len, n.y / len, n.z / len);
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

  // Summed in float, triangle by triangle and corner by corner: lpref's order, so the sums
  // round alike.
  std::vector<vec3> sums(keyCount, vec3(0.0f));
  const std::size_t vertexCount = mesh.positions.size();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    if (i0 >= vertexCount || i1 >= vertexCount || i2 >= vertexCount) continue;
    // Unnormalized: its length is twice the triangle's area, which is the area weighting.
    const vec3 faceNormal = faceNormalOf(mesh.positions[i0].xyz(), mesh.positions[i1].xyz(), mesh.positions[i2].xyz());
    // A triangle with a NaN/inf corner would poison the normals of its finite neighbours too
    // (lpref lets it: there they become (0, 0, 1)). The pipeline drops such triangles, so they
    // get no say in the shading of the others.
    if (!isFinite(faceNormal)) continue;
    for (const std::uint32_t corner : {i0, i1, i2}) {
      vec3& sum = sums[sharedNormalKey[corner]];
      sum = vec3(sum.x + faceNormal.x, sum.y + faceNormal.y, sum.z + faceNormal.z);
    }
  }
  mesh.normals.resize(vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v) mesh.normals[v] = unitOrDefault(sums[sharedNormalKey[v]]);
}

void computeSmoothNormals(Mesh& mesh) {
  std::vector<std::uint32_t> ownKey(mesh.positions.size());
  for (std::size_t v = 0; v < ownKey.size(); ++v) ownKey[v] = static_cast<std::uint32_t>(v);
  computeSmoothNormals(mesh, ownKey);
}

void normalizeNormals(Mesh& mesh) {
  for (vec3& n : mesh.normals) n = unitOrDefault(n);
}

}  // namespace softgpu
