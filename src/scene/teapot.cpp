// makeTeapot: tessellates Newell's 32 bicubic Bezier patches (teapot_patches.hpp) into a
// triangle mesh with analytic normals. A built-in model of the scene layer, no file needed.
//
// Orientation, worked out from the data and checked by tests: with u along a patch's rows and
// v along its columns, cross(dP/du, dP/dv) points INTO the teapot on every one of the 32
// patches, so the outward normal is cross(dP/dv, dP/du) and the triangles wind accordingly.
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "softgpu/error.hpp"
#include "softgpu/scene/builtin_models.hpp"
#include "teapot_patches.hpp"

namespace softgpu {

namespace {

constexpr int kMaxTessellation = 256;  // 32 * 2 * 256^2 = 4.2 million triangles

struct BezierBasis {
  double value[4], derivative[4];
  explicit BezierBasis(double t) {
    const double s = 1.0 - t;
    value[0] = s * s * s;
    value[1] = 3.0 * t * s * s;
    value[2] = 3.0 * t * t * s;
    value[3] = t * t * t;
    derivative[0] = -3.0 * s * s;
    derivative[1] = 3.0 * s * s - 6.0 * t * s;
    derivative[2] = 6.0 * t * s - 3.0 * t * t;
    derivative[3] = 3.0 * t * t;
  }
};

struct SurfacePoint {
  dvec3 position, dPdu, dPdv;
};

// Evaluated in double so that two patches meeting along an edge land on (almost always) the
// same float position; welding below takes care of the rest.
SurfacePoint evaluatePatch(const dvec3 (&net)[4][4], double u, double v) {
  const BezierBasis bu(u), bv(v);
  SurfacePoint s{dvec3(0.0), dvec3(0.0), dvec3(0.0)};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      s.position += net[r][c] * (bu.value[r] * bv.value[c]);
      s.dPdu += net[r][c] * (bu.derivative[r] * bv.value[c]);
      s.dPdv += net[r][c] * (bu.value[r] * bv.derivative[c]);
    }
  return s;
}

// The outward unit normal. Where a patch edge collapses to a point (the top of the lid knob,
// the center of the bottom) one partial derivative vanishes and the cross product is zero; the
// normal there is the limit from inside the patch, so take it a little way in.
dvec3 outwardNormal(const dvec3 (&net)[4][4], double u, double v, const SurfacePoint& at) {
  dvec3 n = cross(at.dPdv, at.dPdu);
  if (dot(n, n) < 1e-20) {
    constexpr double kStepInside = 1e-4;
    auto inward = [](double t) { return t < 0.5 ? t + kStepInside : (t > 0.5 ? t - kStepInside : t); };
    const SurfacePoint near = evaluatePatch(net, inward(u), inward(v));
    n = cross(near.dPdv, near.dPdu);
  }
  return n / length(n);
}

// Newell's frame is z up; ours is y up (right-handed, a rotation about x, so windings keep
// their sense). The spout stays on +x and the bottom on y = 0.
dvec3 zUpToYUp(const dvec3& p) { return {p.x, p.z, -p.y}; }

// Gives positions closer than kWeldDistance one float value, so that patch seams are shared
// bit for bit and the rasterizer's watertightness holds across them.
class PositionWelder {
 public:
  vec3 weld(const vec3& p) {
    const Cell home = cellOf(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key({home.x + dx, home.y + dy, home.z + dz}));
          if (it == cells_.end()) continue;
          for (const vec3& q : it->second)
            if (length(q - p) <= kWeldDistance) return q;
        }
    cells_[key(home)].push_back(p);
    return p;
  }

 private:
  static constexpr float kWeldDistance = 1e-5f;  // far below the grid spacing at the finest tessellation
  struct Cell {
    std::int64_t x, y, z;
  };
  static Cell cellOf(const vec3& p) {
    return {static_cast<std::int64_t>(std::floor(p.x / kWeldDistance)),
            static_cast<std::int64_t>(std::floor(p.y / kWeldDistance)),
            static_cast<std::int64_t>(std::floor(p.z / kWeldDistance))};
  }
  static std::uint64_t key(const Cell& c) {
    return static_cast<std::uint64_t>(c.x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(c.y) * 0xC2B2AE3D27D4EB4Full ^
           static_cast<std::uint64_t>(c.z) * 0x165667B19E3779F9ull;
  }
  std::unordered_map<std::uint64_t, std::vector<vec3>> cells_;
};

void appendPatch(int patch, int n, PositionWelder& welder, Mesh& mesh) {
  dvec3 net[4][4];
  for (int k = 0; k < 16; ++k) {
    const teapot::ControlPoint& c = teapot::kControlPoints[teapot::kPatches[patch][k] - 1];
    net[k / 4][k % 4] = dvec3(c.x, c.y, c.z);
  }
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    for (int j = 0; j <= n; ++j) {
      const double v = static_cast<double>(j) / n;
      const SurfacePoint s = evaluatePatch(net, u, v);
      mesh.positions.emplace_back(welder.weld(vec3(zUpToYUp(s.position))), 1.0f);
      mesh.normals.push_back(vec3(zUpToYUp(outwardNormal(net, u, v, s))));
      // Per patch (each holds the whole [0, 1]^2): s = v, t = 1 - u, so on the body patches,
      // whose first row is their top edge, the texture stands upright.
      mesh.texcoords.emplace_back(static_cast<float>(v), static_cast<float>(1.0 - u));
    }
  }
  auto vertex = [&](int i, int j) { return first + static_cast<std::uint32_t>(i * (n + 1) + j); };
  auto addTriangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const vec3 pa = mesh.positions[a].xyz(), pb = mesh.positions[b].xyz(), pc = mesh.positions[c].xyz();
    // Next to a collapsed patch edge one triangle of each quad has two corners on the same
    // point: zero area, no fragments, no use. Welding makes such corners exactly equal.
    if (pa == pb || pb == pc || pc == pa) return;
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      // (i, j) -> (i, j+1) -> (i+1, j+1) turns from +v towards +u: counter-clockwise about
      // cross(dP/dv, dP/du), the outward normal.
      addTriangle(vertex(i, j), vertex(i, j + 1), vertex(i + 1, j + 1));
      addTriangle(vertex(i, j), vertex(i + 1, j + 1), vertex(i + 1, j));
    }
}

}  // namespace

Mesh makeTeapot(int tessellation) {
  if (tessellation < 1 || tessellation > kMaxTessellation)
    throw ApiError("makeTeapot: tessellation must be in [1, " + std::to_string(kMaxTessellation) + "], got " +
                   std::to_string(tessellation));
  const std::size_t gridVertices = static_cast<std::size_t>(tessellation + 1) * (tessellation + 1);
  Mesh mesh;
  mesh.positions.reserve(teapot::kPatchCount * gridVertices);
  mesh.normals.reserve(teapot::kPatchCount * gridVertices);
  mesh.texcoords.reserve(teapot::kPatchCount * gridVertices);
  mesh.indices.reserve(static_cast<std::size_t>(teapot::kPatchCount) * tessellation * tessellation * 6);
  PositionWelder welder;
  for (const teapot::Part& part : teapot::kParts) {
    MeshGroup group{std::string(part.name), static_cast<std::uint32_t>(mesh.triangleCount()), 0};
    for (int patch = part.firstPatch; patch < part.firstPatch + part.patchCount; ++patch)
      appendPatch(patch, tessellation, welder, mesh);
    group.triangleCount = static_cast<std::uint32_t>(mesh.triangleCount()) - group.firstTriangle;
    mesh.groups.push_back(std::move(group));
  }
  return mesh;
}

}  // namespace softgpu
