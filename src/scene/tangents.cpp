// Tangent generation (scene/tangents.hpp): per-triangle uv derivatives accumulated per vertex.
#include "softgpu/scene/tangents.hpp"

#include <cmath>

#include "triangle_walk.hpp"

namespace softgpu::scene {

namespace {

bool finite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The angle between two edges leaving a corner, 0 for a degenerate one.
float cornerAngle(const vec3& e1, const vec3& e2) {
  const float l = length(e1) * length(e2);
  if (!(l > 0.0f)) return 0.0f;
  return std::acos(std::fmax(-1.0f, std::fmin(1.0f, dot(e1, e2) / l)));
}

// Some unit vector perpendicular to n: cross n with the axis it is least aligned with.
vec3 anyPerpendicular(const vec3& n) {
  const vec3 a = std::fabs(n.x) <= std::fabs(n.y) && std::fabs(n.x) <= std::fabs(n.z) ? vec3(1, 0, 0)
                 : std::fabs(n.y) <= std::fabs(n.z)                                   ? vec3(0, 1, 0)
                                                                                       : vec3(0, 0, 1);
  const vec3 t = cross(n, a);
  const float l = length(t);
  return l > 0.0f && std::isfinite(l) ? t / l : vec3(1, 0, 0);
}

}  // namespace

std::vector<vec4> generateTangents(Topology topology, std::span<const vec3> positions, std::span<const vec3> normals,
                                   std::span<const vec2> uvs, std::span<const std::uint32_t> indices) {
  const std::size_t n = positions.size();
  std::vector<vec3> tangentSum(n, vec3(0.0f)), bitangentSum(n, vec3(0.0f));
  if (normals.size() == n && uvs.size() == n) {
    forEachTriangle(topology, n, indices, [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      if (a >= n || b >= n || c >= n) return;
      const vec3 e1 = positions[b] - positions[a], e2 = positions[c] - positions[a];
      const vec2 d1 = uvs[b] - uvs[a], d2 = uvs[c] - uvs[a];
      // [e1 e2] = [dP/du dP/dv] * [d1 d2]; invert the 2x2 uv matrix.
      const float det = d1.x * d2.y - d2.x * d1.y;
      if (!(std::fabs(det) > 1e-20f) || !std::isfinite(det)) return;
      const float r = 1.0f / det;
      const vec3 t = (e1 * d2.y - e2 * d1.y) * r;
      const vec3 bt = (e2 * d1.x - e1 * d2.x) * r;
      const float tl = length(t), bl = length(bt);
      if (!(tl > 0.0f) || !(bl > 0.0f) || !finite(t) || !finite(bt)) return;
      const vec3 tu = t / tl, bu = bt / bl;
      const std::uint32_t corner[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const vec3& p = positions[corner[k]];
        const float w = cornerAngle(positions[corner[(k + 1) % 3]] - p, positions[corner[(k + 2) % 3]] - p);
        if (!(w > 0.0f)) continue;
        tangentSum[corner[k]] += tu * w;
        bitangentSum[corner[k]] += bu * w;
      }
    });
  }
  std::vector<vec4> tangents(n);
  for (std::size_t i = 0; i < n; ++i) {
    vec3 normal = i < normals.size() ? normals[i] : vec3(0, 0, 1);
    const float nl = length(normal);
    normal = nl > 0.0f && std::isfinite(nl) ? normal / nl : vec3(0, 0, 1);
    // Gram-Schmidt: the part of the summed tangent that lies in the tangent plane.
    vec3 t = tangentSum[i] - normal * dot(normal, tangentSum[i]);
    const float tl = length(t);
    if (!(tl > 1e-12f) || !std::isfinite(tl)) {
      tangents[i] = vec4(anyPerpendicular(normal), 1.0f);
      continue;
    }
    t = t / tl;
    const float handedness = dot(cross(normal, t), bitangentSum[i]) < 0.0f ? -1.0f : 1.0f;
    tangents[i] = vec4(t, handedness);
  }
  return tangents;
}

}  // namespace softgpu::scene
