// Deterministic generators of 2D triangle scenes for the differential tests: triangles are
// made in window pixels (y down, pixel centers at +0.5) with every vertex on softgpu's
// 1/256 px snap grid, then converted to clip space. Each scene stresses one part of
// rasterization: fill rule on shared edges, sub-pixel precision, long edges, the border.
//
// Exactness: clip x = 2x/W - 1 and y = 1 - 2y/H are computed in double and rounded to float;
// for power-of-two W and H (up to 4096) and vertices within the generators' range that is
// exact, so the clip positions name exactly the intended grid points. Other sizes round,
// by much less than the 1/512 px it would take to move a grid vertex to another snap point.
//
// Determinism: a given seed gives the same scene with any standard library. std::mt19937's
// output is fixed by the standard; the std::uniform_*_distribution mappings are not, so the
// mapping to ranges is our own, and no libm function (exp, sin, ...) is used, only + - * /
// and sqrt, which IEEE 754 rounds correctly everywhere.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace softgpu::oracle {

/// Indexed triangles in clip space: 3 indices per triangle, triangle index = position.
struct TriangleScene {
  std::vector<std::array<float, 4>> clipPositions;
  std::vector<std::uint32_t> indices;

  std::size_t triangleCount() const { return indices.size() / 3; }
};

/// An axis-aligned rectangle in window pixels (y down): [x0, x1) x [y0, y1).
struct PixelRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// The window-pixel point (x, y) (y down) at window depth `depth`, as a clip position with w = 1.
std::array<float, 4> windowToClip(double x, double y, double depth, int width, int height);

// Every generator keeps its vertices within [-W/4, 5W/4] x [-H/4, 5H/4], so a margin of
// max(W, H) / 4 holds the whole scene. Vertices have window depth 0.5 (z = 0.5, w = 1).

/// `count` triangles of random size (1 px up to half the image), position and winding; the
/// larger ones often cross the viewport border.
TriangleScene randomTriangles(int width, int height, int count, std::uint32_t seed);

/// A proper triangulation of `rect` (its corners must lie on the 1/256 grid): a grid of
/// columns x rows cells (each at least 8 px), inner vertices jittered by up to 0.15 cell and
/// some moved onto pixel centers (15%) or pixel corners (10%), each cell split along a random
/// diagonal. Every pixel whose center lies strictly inside rect is covered exactly once.
TriangleScene jitteredGridMesh(int width, int height, const PixelRect& rect, int columns, int rows,
                               std::uint32_t seed);

/// `fanCount` closed fans: `spokes` (at least 6) triangles around a center (half of the
/// centers on a pixel center), rim vertices at jittered angles and random radii.
TriangleScene fans(int width, int height, int fanCount, int spokes, std::uint32_t seed);

/// `count` sub-pixel triangles inside 2x2 px boxes, half of their vertices within 4/256 px
/// of a pixel center: most cover no pixel, some exactly one.
TriangleScene tinyTriangles(int width, int height, int count, std::uint32_t seed);

/// `count` long slivers: two vertices W/8 to W/2 apart and the third within 2 px of the
/// line between them.
TriangleScene slivers(int width, int height, int count, std::uint32_t seed);

/// `count` small triangles (within 8 px of a random pixel) whose vertices lie exactly on
/// pixel centers, or with `halfPixelLattice` on the 1/2 px lattice (centers, corners and edge
/// midpoints): edges through rows and columns of pixel centers test the fill rule.
TriangleScene pixelCenterTriangles(int width, int height, int count, std::uint32_t seed,
                                   bool halfPixelLattice = false);

/// The same scene with each vertex multiplied by its own random power of two w in
/// [1/4, 4]: the projected positions stay exact, the perspective divide is exercised.
TriangleScene withRandomW(const TriangleScene& scene, std::uint32_t seed);

/// De-indexed copy in which every triangle is flat at its own window depth, the depths a
/// random permutation of (k + 1) / (n + 1), so any depth-tested image is unambiguous
/// (z = depth * w, keeping each vertex's w).
TriangleScene withFlatRandomDepths(const TriangleScene& scene, std::uint32_t seed);

struct NamedScene {
  std::string name;
  TriangleScene scene;
};

/// One scene of each kind above for a W x H viewport (the grid reaching W/8 and H/8 beyond
/// every border), then each again through withRandomW (named "<kind>_w"): the set the
/// oracle's self-test and the differential tests both run.
std::vector<NamedScene> sceneCatalog(int width, int height, std::uint32_t seed);

}  // namespace softgpu::oracle
