// The simple built-in shapes: cube, UV sphere and plane, generated with face-accurate normals
// and texture coordinates, counter-clockwise seen from outside (cross(b - a, c - a) points
// along the normal). Scene layer, like the OBJ loader they stand in for.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "softgpu/error.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace softgpu {

namespace {

// Limits keep a typo from asking for billions of triangles (and an out-of-memory crash).
constexpr int kMaxSphereSegments = 4096;
constexpr int kMaxPlaneSubdivisions = 4096;

void requireInRange(const char* what, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw ApiError(std::string(what) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                   std::to_string(value));
}

}  // namespace

Mesh makeCube() {
  // Each face: its outward normal and two in-plane axes (right, up) with right x up = normal,
  // so that corners listed (-r-u, +r-u, +r+u, -r+u) run counter-clockwise seen from outside and
  // the texture reads unmirrored there.
  struct Face {
    vec3 normal, right, up;
  };
  static constexpr Face kFaces[6] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  static constexpr float kCornerSigns[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  Mesh mesh;
  for (const Face& face : kFaces) {
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
    for (const auto& [sr, su] : kCornerSigns) {
      const vec3 p = (face.normal + face.right * sr + face.up * su) * 0.5f;
      mesh.positions.emplace_back(p, 1.0f);
      mesh.normals.push_back(face.normal);
      mesh.texcoords.emplace_back((sr + 1.0f) * 0.5f, (su + 1.0f) * 0.5f);
    }
    mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
  }
  return mesh;
}

Mesh makeUvSphere(int slices, int stacks) {
  requireInRange("makeUvSphere: slices", slices, 3, kMaxSphereSegments);
  requireInRange("makeUvSphere: stacks", stacks, 2, kMaxSphereSegments);
  // Rows from the north pole (+y, row 0) to the south pole, columns around y; the first and
  // last column coincide in position but not in u, which the texture seam needs.
  // Longitude phi turns from -x through +z, so u grows to the right seen from outside.
  Mesh mesh;
  const std::size_t vertexCount = static_cast<std::size_t>(stacks + 1) * (slices + 1);
  mesh.positions.reserve(vertexCount);
  mesh.normals.reserve(vertexCount);
  mesh.texcoords.reserve(vertexCount);
  for (int row = 0; row <= stacks; ++row) {
    const double theta = std::numbers::pi * row / stacks;
    const bool pole = row == 0 || row == stacks;
    for (int column = 0; column <= slices; ++column) {
      // At a pole every column is the same point; its u is the middle of the slice below or
      // above, so each pole triangle samples the texture at its own longitude.
      // (The pole vertex of the last column is used by no triangle; its u is kept in range.)
      const double uColumn = pole ? std::min(column + 0.5, double(slices)) : column;
      // The last column repeats the first exactly (not via sin(2 pi) != 0), so the seam is shared.
      const double phi = 2.0 * std::numbers::pi * (column % slices) / slices;
      // Exact poles: sin(pi) is not 0 in floating point.
      const double ringRadius = pole ? 0.0 : std::sin(theta);
      const double y = row == 0 ? 1.0 : (row == stacks ? -1.0 : std::cos(theta));
      const vec3 p(static_cast<float>(-std::cos(phi) * ringRadius), static_cast<float>(y),
                   static_cast<float>(std::sin(phi) * ringRadius));
      mesh.positions.emplace_back(p, 1.0f);
      mesh.normals.push_back(normalize(p));
      mesh.texcoords.emplace_back(static_cast<float>(uColumn / slices), static_cast<float>(1.0 - double(row) / stacks));
    }
  }
  auto vertex = [&](int row, int column) { return static_cast<std::uint32_t>(row * (slices + 1) + column); };
  mesh.indices.reserve(static_cast<std::size_t>(slices) * (stacks - 1) * 6);
  for (int row = 0; row < stacks; ++row)
    for (int column = 0; column < slices; ++column) {
      const std::uint32_t a = vertex(row, column), b = vertex(row + 1, column), c = vertex(row + 1, column + 1),
                          d = vertex(row, column + 1);
      // a is above b, d east of a; a -> b -> d (down, then up east) is counter-clockwise seen
      // from outside. A quad touching a pole is a triangle: its half with two pole corners has
      // no area, so the band below the north pole gets only (a, b, c), with a the pole vertex
      // of this slice, and the band above the south pole only (a, b, d).
      if (row == 0) {
        mesh.indices.insert(mesh.indices.end(), {a, b, c});
      } else if (row == stacks - 1) {
        mesh.indices.insert(mesh.indices.end(), {a, b, d});
      } else {
        mesh.indices.insert(mesh.indices.end(), {a, b, d, d, b, c});
      }
    }
  return mesh;
}

Mesh makePlane(int subdivisions) {
  requireInRange("makePlane: subdivisions", subdivisions, 1, kMaxPlaneSubdivisions);
  // u along +x and v along -z: seen from above with -z up the screen, the texture is upright.
  Mesh mesh;
  const int n = subdivisions;
  for (int row = 0; row <= n; ++row)        // along +z
    for (int column = 0; column <= n; ++column) {  // along +x
      const float s = static_cast<float>(column) / n, t = static_cast<float>(row) / n;
      mesh.positions.emplace_back(s - 0.5f, 0.0f, t - 0.5f, 1.0f);
      mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
      mesh.texcoords.emplace_back(s, 1.0f - t);
    }
  auto vertex = [&](int row, int column) { return static_cast<std::uint32_t>(row * (n + 1) + column); };
  mesh.indices.reserve(static_cast<std::size_t>(n) * n * 6);
  for (int row = 0; row < n; ++row)
    for (int column = 0; column < n; ++column) {
      const std::uint32_t a = vertex(row, column), b = vertex(row + 1, column), c = vertex(row + 1, column + 1),
                          d = vertex(row, column + 1);
      // +z then +x is counter-clockwise seen from +y.
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  return mesh;
}

}  // namespace softgpu
