// The scene generators: a seeded random source with our own range mapping, a builder that
// keeps vertices as integer 1/256 px coordinates until the one conversion to clip space,
// and one function per kind of scene.
#include "random_triangles.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace softgpu::oracle {

namespace {

// Vertices are kept in units of 1/256 px, softgpu's (and llvmpipe's) snap grid.
constexpr std::int64_t kSub = 256;

// std::mt19937 with mappings written here, so scenes are the same with any standard library.
class SceneRandom {
 public:
  explicit SceneRandom(std::uint32_t seed) : engine_(seed) {}

  /// Uniform in [lo, hi] by multiply-shift of one 32-bit draw (Lemire). The bias is below
  /// range / 2^32, immaterial for test scenes, and there is no rejection loop to keep in sync.
  std::int64_t between(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1;
    if (hi < lo || range > (std::uint64_t{1} << 32)) throw std::logic_error("SceneRandom::between: bad range");
    return lo + static_cast<std::int64_t>((std::uint64_t{engine_()} * range) >> 32);
  }

  /// Uniform in [0, 1) with 32 random bits (exact in double).
  double unit() { return engine_() * 0x1p-32; }

  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937 engine_;
};

struct SubpixelPoint {
  std::int64_t x = 0, y = 0;
};

SubpixelPoint toSubpixels(double x, double y) { return {std::llround(x * kSub), std::llround(y * kSub)}; }

// Collects vertices in 1/256 px and converts them to clip space once, at the end.
class SceneBuilder {
 public:
  SceneBuilder(int width, int height) : width_(width), height_(height) {
    if (width < 1 || height < 1) throw std::invalid_argument("scene generator: width and height must be positive");
  }

  int width() const { return width_; }
  int height() const { return height_; }
  // The generators' vertex range, [-W/4, 5W/4] x [-H/4, 5H/4], in 1/256 px.
  std::int64_t minX() const { return -width_ * kSub / 4; }
  std::int64_t maxX() const { return 5 * width_ * kSub / 4; }
  std::int64_t minY() const { return -height_ * kSub / 4; }
  std::int64_t maxY() const { return 5 * height_ * kSub / 4; }
  SubpixelPoint clampToRange(SubpixelPoint p) const {
    return {std::clamp(p.x, minX(), maxX()), std::clamp(p.y, minY(), maxY())};
  }

  std::uint32_t vertex(SubpixelPoint p) {
    vertices_.push_back(p);
    return static_cast<std::uint32_t>(vertices_.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { indices_.insert(indices_.end(), {a, b, c}); }
  void triangle(SubpixelPoint a, SubpixelPoint b, SubpixelPoint c) { triangle(vertex(a), vertex(b), vertex(c)); }
  const SubpixelPoint& at(std::uint32_t i) const { return vertices_[i]; }

  TriangleScene finish() const {
    TriangleScene scene;
    scene.clipPositions.reserve(vertices_.size());
    for (const SubpixelPoint& p : vertices_)
      scene.clipPositions.push_back(windowToClip(static_cast<double>(p.x) / kSub, static_cast<double>(p.y) / kSub,
                                                 0.5, width_, height_));
    scene.indices = indices_;
    return scene;
  }

 private:
  int width_, height_;
  std::vector<SubpixelPoint> vertices_;
  std::vector<std::uint32_t> indices_;
};

// Twice the signed area in 1/256 px units squared: exact in 64 bits for our coordinate range.
std::int64_t doubleArea(SubpixelPoint a, SubpixelPoint b, SubpixelPoint c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a / b - (a % b != 0 && (a < 0) != (b < 0)); }

// The nearest pixel center ((k + 0.5) px: the center of the pixel holding v) or pixel corner
// (k px) to a coordinate in 1/256 px.
std::int64_t nearestPixelCenter(std::int64_t v) { return floorDiv(v, kSub) * kSub + kSub / 2; }
std::int64_t nearestPixelCorner(std::int64_t v) { return floorDiv(v + kSub / 2, kSub) * kSub; }

bool onSubpixelGrid(double v) { return v * kSub == std::round(v * kSub); }

// A unit direction for "angle" p in [0, 8): walk the boundary of the square [-1, 1]^2, two
// units per side (side 0 is x = 1, then y = 1, x = -1, y = -1), and normalize. Monotonic in
// p like (cos, sin) of an angle, but made of + - * / sqrt only: the same on every libm.
std::array<double, 2> directionOnSquare(double p) {
  const int side = std::clamp(static_cast<int>(p / 2), 0, 3);
  const double t = p - 2 * side - 1;  // in [-1, 1)
  const std::array<double, 2> d = side == 0   ? std::array{1.0, t}
                                  : side == 1 ? std::array{-t, 1.0}
                                  : side == 2 ? std::array{-1.0, -t}
                                              : std::array{t, -1.0};
  const double length = std::sqrt(d[0] * d[0] + d[1] * d[1]);
  return {d[0] / length, d[1] / length};
}

void requirePositive(int value, const char* what) {
  if (value < 1) throw std::invalid_argument(std::string("scene generator: ") + what + " must be positive");
}

}  // namespace

std::array<float, 4> windowToClip(double x, double y, double depth, int width, int height) {
  // softgpu's viewport: window x = (ndc x + 1) W/2, window y = (1 - ndc y) H/2 (NDC +y up).
  return {static_cast<float>(2.0 * x / width - 1.0), static_cast<float>(1.0 - 2.0 * y / height),
          static_cast<float>(depth), 1.0f};
}

TriangleScene randomTriangles(int width, int height, int count, std::uint32_t seed) {
  requirePositive(count, "count");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  const std::int64_t largest = std::max(width, height) * kSub / 2;
  for (int t = 0; t < count; ++t) {
    // Sizes spread over every octave from 1 px to `largest`, so small and huge both occur.
    std::int64_t size = kSub;
    while (size < largest && rng.chance(0.6)) size *= 2;
    size = std::min(largest, size + rng.between(0, size));
    const SubpixelPoint center{rng.between(0, width * kSub - 1), rng.between(0, height * kSub - 1)};
    SubpixelPoint v[3];
    for (SubpixelPoint& p : v)
      p = b.clampToRange({center.x + rng.between(-size, size), center.y + rng.between(-size, size)});
    b.triangle(v[0], v[1], v[2]);
  }
  return b.finish();
}

TriangleScene jitteredGridMesh(int width, int height, const PixelRect& rect, int columns, int rows,
                               std::uint32_t seed) {
  requirePositive(columns, "columns");
  requirePositive(rows, "rows");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  if (!onSubpixelGrid(rect.x0) || !onSubpixelGrid(rect.y0) || !onSubpixelGrid(rect.x1) || !onSubpixelGrid(rect.y1))
    throw std::invalid_argument("jitteredGridMesh: the rectangle's corners must lie on the 1/256 px grid");
  const SubpixelPoint lo = toSubpixels(rect.x0, rect.y0), hi = toSubpixels(rect.x1, rect.y1);
  const std::int64_t cellW = (hi.x - lo.x) / columns, cellH = (hi.y - lo.y) / rows;
  if (cellW < 8 * kSub || cellH < 8 * kSub)
    throw std::invalid_argument("jitteredGridMesh: cells must be at least 8 px wide and high");
  // 0.15 cell of jitter plus at most 0.5 px of snapping keeps every quad convex (each corner
  // moves by less than 0.22 cell), so either diagonal gives two properly oriented triangles.
  const std::int64_t jitterX = cellW * 15 / 100, jitterY = cellH * 15 / 100;

  std::vector<std::uint32_t> node((columns + 1) * (rows + 1));
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i) {
      // Nodes on the border move only along it, so the union stays exactly the rectangle.
      const bool freeX = i > 0 && i < columns, freeY = j > 0 && j < rows;
      SubpixelPoint p{lo.x + (hi.x - lo.x) * i / columns, lo.y + (hi.y - lo.y) * j / rows};
      if (freeX) p.x += rng.between(-jitterX, jitterX);
      if (freeY) p.y += rng.between(-jitterY, jitterY);
      const double snap = rng.unit();
      if (snap < 0.15) {
        if (freeX) p.x = nearestPixelCenter(p.x);
        if (freeY) p.y = nearestPixelCenter(p.y);
      } else if (snap < 0.25) {
        if (freeX) p.x = nearestPixelCorner(p.x);
        if (freeY) p.y = nearestPixelCorner(p.y);
      }
      node[j * (columns + 1) + i] = b.vertex(p);
    }
  }
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const std::uint32_t a = node[j * (columns + 1) + i], c = node[j * (columns + 1) + i + 1];
      const std::uint32_t d = node[(j + 1) * (columns + 1) + i + 1], e = node[(j + 1) * (columns + 1) + i];
      const bool otherDiagonal = rng.chance(0.5);
      const std::uint32_t tris[2][3] = {{a, c, otherDiagonal ? e : d}, {otherDiagonal ? c : a, d, e}};
      for (const auto& t : tris) {
        if (doubleArea(b.at(t[0]), b.at(t[1]), b.at(t[2])) <= 0)
          throw std::logic_error("jitteredGridMesh: a cell folded over (generator bug)");
        b.triangle(t[0], t[1], t[2]);
      }
    }
  }
  return b.finish();
}

TriangleScene fans(int width, int height, int fanCount, int spokes, std::uint32_t seed) {
  requirePositive(fanCount, "fanCount");
  if (spokes < 6) throw std::invalid_argument("fans: at least 6 spokes, so no gap between spokes reaches 180 degrees");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  for (int f = 0; f < fanCount; ++f) {
    SubpixelPoint c{rng.between(0, width * kSub - 1), rng.between(0, height * kSub - 1)};
    if (rng.chance(0.5)) c = {nearestPixelCenter(c.x), nearestPixelCenter(c.y)};
    // The largest radius that stays inside the generators' range (at least a quarter image).
    const std::int64_t room = std::min({c.x - b.minX(), b.maxX() - c.x, c.y - b.minY(), b.maxY() - c.y});
    const std::uint32_t center = b.vertex(c);
    std::vector<std::uint32_t> rim;
    for (int s = 0; s < spokes; ++s) {
      // Angles jittered within the middle half of their slot: neighbours stay at least half
      // a slot apart, far more than the 1/512 px rounding could reorder.
      const double p = (s + 0.25 + 0.5 * rng.unit()) * 8.0 / spokes;
      const auto dir = directionOnSquare(p);
      const double radius = static_cast<double>(room) * (0.3 + 0.7 * rng.unit());
      rim.push_back(b.vertex({c.x + std::llround(dir[0] * radius), c.y + std::llround(dir[1] * radius)}));
    }
    for (int s = 0; s < spokes; ++s) b.triangle(center, rim[s], rim[(s + 1) % spokes]);
  }
  return b.finish();
}

TriangleScene tinyTriangles(int width, int height, int count, std::uint32_t seed) {
  requirePositive(count, "count");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  for (int t = 0; t < count; ++t) {
    const std::int64_t px = rng.between(0, width - 1) * kSub, py = rng.between(0, height - 1) * kSub;
    SubpixelPoint v[3];
    for (SubpixelPoint& p : v) {
      if (rng.chance(0.5))  // near the pixel center, where the snap and the fill rule decide
        p = {px + kSub / 2 + rng.between(-4, 4), py + kSub / 2 + rng.between(-4, 4)};
      else
        p = {px + rng.between(-kSub / 2, 3 * kSub / 2), py + rng.between(-kSub / 2, 3 * kSub / 2)};
    }
    b.triangle(v[0], v[1], v[2]);
  }
  return b.finish();
}

TriangleScene slivers(int width, int height, int count, std::uint32_t seed) {
  requirePositive(count, "count");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  const std::int64_t minLength = width * kSub / 8, maxLength = width * kSub / 2;
  for (int t = 0; t < count; ++t) {
    const SubpixelPoint a{rng.between(b.minX(), b.maxX()), rng.between(b.minY(), b.maxY())};
    SubpixelPoint e;
    double dx = 0, dy = 0, length = 0;
    do {  // a random vector of the wanted length, by rejection (deterministic: same draws)
      dx = static_cast<double>(rng.between(-maxLength, maxLength));
      dy = static_cast<double>(rng.between(-maxLength, maxLength));
      length = std::sqrt(dx * dx + dy * dy);
      e = b.clampToRange({a.x + static_cast<std::int64_t>(dx), a.y + static_cast<std::int64_t>(dy)});
    } while (length < minLength || length > maxLength);
    dx = static_cast<double>(e.x - a.x);
    dy = static_cast<double>(e.y - a.y);
    length = std::max(1.0, std::sqrt(dx * dx + dy * dy));
    const double along = rng.unit(), offset = static_cast<double>(rng.between(-2 * kSub, 2 * kSub));
    const SubpixelPoint c{a.x + std::llround(dx * along - dy / length * offset),
                          a.y + std::llround(dy * along + dx / length * offset)};
    b.triangle(a, e, b.clampToRange(c));
  }
  return b.finish();
}

TriangleScene pixelCenterTriangles(int width, int height, int count, std::uint32_t seed, bool halfPixelLattice) {
  requirePositive(count, "count");
  SceneBuilder b(width, height);
  SceneRandom rng(seed);
  for (int t = 0; t < count; ++t) {
    const std::int64_t px = rng.between(0, width - 1), py = rng.between(0, height - 1);
    SubpixelPoint v[3];
    for (SubpixelPoint& p : v) {
      if (halfPixelLattice)
        p = {px * kSub + rng.between(-16, 16) * kSub / 2, py * kSub + rng.between(-16, 16) * kSub / 2};
      else
        p = {(px + rng.between(-8, 8)) * kSub + kSub / 2, (py + rng.between(-8, 8)) * kSub + kSub / 2};
    }
    b.triangle(v[0], v[1], v[2]);
  }
  return b.finish();
}

TriangleScene withRandomW(const TriangleScene& scene, std::uint32_t seed) {
  SceneRandom rng(seed);
  TriangleScene out = scene;
  for (auto& p : out.clipPositions) {
    const float w = std::ldexp(1.0f, static_cast<int>(rng.between(-2, 2)));  // exact scaling
    for (float& component : p) component *= w;
  }
  return out;
}

TriangleScene withFlatRandomDepths(const TriangleScene& scene, std::uint32_t seed) {
  SceneRandom rng(seed);
  const std::size_t n = scene.triangleCount();
  std::vector<std::size_t> rank(n);
  for (std::size_t i = 0; i < n; ++i) rank[i] = i;
  for (std::size_t i = n; i > 1; --i)  // Fisher-Yates with our own mapping
    std::swap(rank[i - 1], rank[static_cast<std::size_t>(rng.between(0, static_cast<std::int64_t>(i) - 1))]);
  TriangleScene out;
  out.clipPositions.reserve(3 * n);
  out.indices.reserve(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const float depth = static_cast<float>(static_cast<double>(rank[t] + 1) / static_cast<double>(n + 1));
    for (int k = 0; k < 3; ++k) {
      std::array<float, 4> p = scene.clipPositions[scene.indices[3 * t + k]];
      p[2] = depth * p[3];
      out.indices.push_back(static_cast<std::uint32_t>(out.clipPositions.size()));
      out.clipPositions.push_back(p);
    }
  }
  return out;
}

std::vector<NamedScene> sceneCatalog(int width, int height, std::uint32_t seed) {
  const PixelRect overhang{-width / 8.0, -height / 8.0, width * 9 / 8.0, height * 9 / 8.0};
  std::vector<NamedScene> scenes = {
      {"random", randomTriangles(width, height, 400, seed)},
      {"grid", jitteredGridMesh(width, height, overhang, 24, 20, seed)},
      {"fans", fans(width, height, 6, 40, seed)},
      {"tiny", tinyTriangles(width, height, 3000, seed)},
      {"slivers", slivers(width, height, 300, seed)},
      {"centers", pixelCenterTriangles(width, height, 1500, seed)},
      {"halfpix", pixelCenterTriangles(width, height, 1500, seed, true)},
  };
  const std::size_t kinds = scenes.size();
  for (std::size_t i = 0; i < kinds; ++i)
    scenes.push_back({scenes[i].name + "_w", withRandomW(scenes[i].scene, seed + 1)});
  return scenes;
}

}  // namespace softgpu::oracle
