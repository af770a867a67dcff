// Shadow maps through the public API (render/shadow_map.hpp, render/shadow_sampling.hpp):
// square occluders over receiver planes under directional, spot and point lights (every cube
// face), checked against the closed-form shadow regions found by projecting receiver points
// through the light onto the occluders' planes; PCF values across an edge; shadow acne at
// grazing light angles with and without bias; and the errors of bad settings.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "softgpu/render/shadow_map.hpp"
#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

/// A planar quad as caster geometry (Float3 positions, U32 indices, identity world matrix).
struct Quad {
  std::array<vec3, 4> corners;
  Buffer vertices, indices;

  explicit Quad(const std::array<vec3, 4>& c) : corners(c) {
    vertices = Buffer::fromSpan(std::span<const vec3>(corners));
    const std::vector<std::uint32_t> index = {0, 1, 2, 0, 2, 3};
    indices = Buffer::fromVector(index);
  }
  ShadowCaster caster() const {
    ShadowCaster c;
    c.vertices = &vertices;
    c.indices = &indices;
    c.count = 6;
    return c;
  }
};

/// An axis-aligned rectangle in the plane `axis = level` (axis 0 = x, 1 = y, 2 = z), spanning
/// [lo, hi] in the other two axes (in increasing axis order).
struct Rect3 {
  int axis;
  float level;
  vec2 lo, hi;

  std::array<vec3, 4> corners() const {
    const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
    const auto at = [&](float u, float v) {
      vec3 p;
      p[axis] = level;
      p[a] = u;
      p[b] = v;
      return p;
    };
    return {at(lo.x, lo.y), at(hi.x, lo.y), at(hi.x, hi.y), at(lo.x, hi.y)};
  }
  /// The in-plane coordinates of a point (the two other axes, increasing order).
  vec2 inPlane(const vec3& p) const {
    const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
    return {p[a], p[b]};
  }
  /// Signed distance of an in-plane point to the rectangle's boundary, > 0 inside.
  float inside(const vec2& q) const { return std::min({q.x - lo.x, hi.x - q.x, q.y - lo.y, hi.y - q.y}); }
};

/// Where a ray from `from` along `dir` meets the rectangle's plane (nullopt if it does not,
/// going forward).
std::optional<vec3> hitPlane(const Rect3& r, const vec3& from, const vec3& dir) {
  if (std::fabs(dir[r.axis]) < 1e-9f) return std::nullopt;
  const float t = (r.level - from[r.axis]) / dir[r.axis];
  if (!(t > 0.0f)) return std::nullopt;
  return from + dir * t;
}

enum class Expect { Lit, Shadowed, Unsure };

/// The bilinear weights of a 2x2 compare sum to 1 only up to float rounding.
constexpr float kWeightRounding = 1e-5f;

/// The closed-form class of receiver point p: shadowed when the segment to the light passes
/// inside an occluder by more than `margin` (world units at the occluder, scaled to the
/// receiver), lit when it passes outside every occluder by more than that.
/// `toLight` is the direction to the light for a directional light, else nullopt and
/// `lightPosition` is used.
Expect classify(const std::vector<Rect3>& occluders, const vec3& p, std::optional<vec3> toLight, const vec3& lightPosition,
                float marginAtReceiver) {
  bool unsure = false;
  for (const Rect3& o : occluders) {
    const vec3 dir = toLight ? *toLight : lightPosition - p;
    const std::optional<vec3> hit = hitPlane(o, p, dir);
    if (!hit) continue;
    if (!toLight && length(*hit - p) >= length(dir)) continue;  // beyond the light
    // The margin shrinks from the receiver to the occluder by the ratio of distances to the light.
    const float scale = toLight ? 1.0f : length(lightPosition - *hit) / length(lightPosition - p);
    const float d = o.inside(o.inPlane(*hit));
    if (d > marginAtReceiver * scale) return Expect::Shadowed;
    if (d > -marginAtReceiver * scale) unsure = true;
  }
  return unsure ? Expect::Unsure : Expect::Lit;
}

struct Counts {
  int lit = 0, shadowed = 0, wrong = 0;
};

template <class Uniforms>
Counts checkReceiver(const Uniforms& u, const Rect3& receiver, const vec3& normal, const std::vector<Rect3>& occluders,
                     std::optional<vec3> toLight, const vec3& lightPosition, float margin, int steps = 40) {
  Counts c;
  for (int j = 0; j <= steps; ++j)
    for (int i = 0; i <= steps; ++i) {
      const float a = receiver.lo.x + (receiver.hi.x - receiver.lo.x) * (i + 0.5f) / (steps + 1);
      const float b = receiver.lo.y + (receiver.hi.y - receiver.lo.y) * (j + 0.5f) / (steps + 1);
      Rect3 at = receiver;
      at.lo = at.hi = {a, b};
      const vec3 p = at.corners()[0];
      const Expect e = classify(occluders, p, toLight, lightPosition, margin);
      if (e == Expect::Unsure) continue;
      const float v = shadowVisibility(u, p, normal);
      // The lanes give the same value as one float.
      const Lanes lanes = shadowVisibility(u, vec3T<Lanes>(Lanes(p.x), Lanes(p.y), Lanes(p.z)),
                                           vec3T<Lanes>(Lanes(normal.x), Lanes(normal.y), Lanes(normal.z)));
      EXPECT_NEAR(lanes[kLaneCount - 1], v, 1e-6f);
      if (e == Expect::Lit) {
        ++c.lit;
        if (v < 1.0f - kWeightRounding) ++c.wrong;
      } else {
        ++c.shadowed;
        if (v > kWeightRounding) ++c.wrong;
      }
    }
  return c;
}

std::vector<ShadowCaster> castersOf(const std::vector<Quad>& quads) {
  std::vector<ShadowCaster> c;
  for (const Quad& q : quads) c.push_back(q.caster());
  return c;
}

Bounds boundsOf(const std::vector<Rect3>& rects) {
  Bounds b{vec3(1e9f), vec3(-1e9f)};
  for (const Rect3& r : rects)
    for (const vec3& p : r.corners()) {
      b.min = min(b.min, p);
      b.max = max(b.max, p);
    }
  return b;
}

// The ground y = 0 and a square occluder at y = 1 under a slanted sun.
struct DirectionalScene {
  Rect3 ground{1, 0.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}};
  Rect3 occluder{1, 1.0f, {-0.5f, -0.6f}, {0.7f, 0.4f}};
  vec3 direction = normalize(vec3{0.4f, -1.0f, 0.0f});
};

TEST(ShadowMap, DirectionalSquareOccluderMatchesTheClosedFormShadow) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const DirectionalScene s;
  const std::vector<Quad> quads{Quad(s.ground.corners()), Quad(s.occluder.corners())};
  ShadowMap map(DirectionalShadowLight{s.direction, boundsOf({s.ground, s.occluder})}, {.resolution = 512});
  renderer.render(map, castersOf(quads));
  const Shadow2DUniforms u = map.shadow2D();
  const float texel = u.texelWorldPerW;
  EXPECT_GT(texel, 0.0f);
  EXPECT_LT(texel, 0.02f);
  const Counts c = checkReceiver(u, s.ground, {0.0f, 1.0f, 0.0f}, {s.occluder}, -s.direction, {}, 4.0f * texel);
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.shadowed, 20);
  EXPECT_GT(c.lit, 1000);
}

TEST(ShadowMap, DirectionalPcfIsMonotoneAcrossTheShadowEdge) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const DirectionalScene s;
  const std::vector<Quad> quads{Quad(s.ground.corners()), Quad(s.occluder.corners())};
  for (int radius : {0, 1, 2}) {
    ShadowMap map(DirectionalShadowLight{s.direction, boundsOf({s.ground, s.occluder})},
                  {.resolution = 256, .slopeBias = 1.5f * (radius + 1), .pcfRadius = radius});
    renderer.render(map, castersOf(quads));
    const Shadow2DUniforms u = map.shadow2D();
    const float texel = u.texelWorldPerW;
    // The shadow's +x edge lies at the occluder's edge shifted by 1 / tan of the elevation.
    const float edge = s.occluder.hi.x - s.direction.x / s.direction.y;
    const float z = 0.5f * (s.occluder.lo.y + s.occluder.hi.y);
    float previous = -1.0f;
    int between = 0;
    const float reach = static_cast<float>(radius + 4) * texel;
    for (float x = edge - reach; x <= edge + reach; x += texel / 16.0f) {
      const float v = shadowVisibility(u, vec3{x, 0.0f, z}, vec3{0.0f, 1.0f, 0.0f});
      EXPECT_GE(v, previous - 1e-6f) << "radius " << radius << " x " << x;
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
      if (v > 0.01f && v < 0.99f) ++between;
      previous = v;
    }
    EXPECT_LT(shadowVisibility(u, vec3{edge - reach, 0.0f, z}, vec3{0.0f, 1.0f, 0.0f}), kWeightRounding) << radius;
    EXPECT_GT(previous, 1.0f - kWeightRounding) << radius;
    // The transition is a ramp as wide as the kernel (about 2 r + 1 texels), not a step.
    EXPECT_GT(between, 8 * (radius + 1)) << radius;
  }
}

TEST(ShadowMap, SpotSquareOccluderMatchesTheClosedFormShadow) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const Rect3 ground{1, 0.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}};
  const Rect3 occluder{1, 2.0f, {-0.4f, -0.5f}, {0.6f, 0.3f}};
  const vec3 position{0.2f, 4.0f, -0.1f};
  const ShadowDepthRange range = fitShadowDepthRange(position, boundsOf({ground, occluder}));
  const std::vector<Quad> quads{Quad(ground.corners()), Quad(occluder.corners())};
  ShadowMap map(SpotShadowLight{position, {0.0f, -1.0f, 0.0f}, 0.9f, range.zNear, range.zFar}, {.resolution = 512});
  renderer.render(map, castersOf(quads));
  const Shadow2DUniforms u = map.shadow2D();
  const float texelAtGround = u.texelWorldPerW * position.y;
  // Only the cone's footprint on the ground: radius 4 tan(0.9) = 5 covers the receiver window.
  const Rect3 window{1, 0.0f, {-2.0f, -2.0f}, {2.0f, 2.0f}};
  const Counts c = checkReceiver(u, window, {0.0f, 1.0f, 0.0f}, {occluder}, std::nullopt, position, 4.0f * texelAtGround);
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.shadowed, 100);
  EXPECT_GT(c.lit, 500);
}

// A room around a point light with one occluder in front of each wall, floor and ceiling,
// off-center so that a mirrored or swapped cube face would put its shadow elsewhere.
TEST(ShadowMap, PointLightCubeMapShadowsOnEveryFace) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const vec3 light{0.1f, 1.2f, 0.2f};
  struct Wall {
    Rect3 receiver;
    vec3 normal;
    Rect3 occluder;
  };
  const std::vector<Wall> walls = {
      {{0, 3.0f, {0.0f, -3.0f}, {3.0f, 3.0f}}, {-1, 0, 0}, {0, 2.0f, {1.0f, -0.4f}, {1.6f, 0.3f}}},     // +X
      {{0, -3.0f, {0.0f, -3.0f}, {3.0f, 3.0f}}, {1, 0, 0}, {0, -2.0f, {0.6f, 0.5f}, {1.0f, 1.1f}}},     // -X
      {{1, 3.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}}, {0, -1, 0}, {1, 2.2f, {0.3f, -0.5f}, {0.8f, 0.0f}}},    // +Y
      {{1, 0.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}}, {0, 1, 0}, {1, 0.5f, {-0.5f, 0.2f}, {0.1f, 0.6f}}},     // -Y
      {{2, 3.0f, {-3.0f, 0.0f}, {3.0f, 3.0f}}, {0, 0, -1}, {2, 2.0f, {-0.9f, 1.3f}, {-0.2f, 1.9f}}},    // +Z
      {{2, -3.0f, {-3.0f, 0.0f}, {3.0f, 3.0f}}, {0, 0, 1}, {2, -2.0f, {0.3f, 0.9f}, {0.9f, 1.5f}}},     // -Z
  };
  std::vector<Quad> quads;
  std::vector<Rect3> occluders, all;
  for (const Wall& w : walls) {
    quads.emplace_back(w.receiver.corners());
    quads.emplace_back(w.occluder.corners());
    occluders.push_back(w.occluder);
    all.push_back(w.receiver);
  }
  const ShadowDepthRange range = fitShadowDepthRange(light, boundsOf(all));
  ShadowMap map(PointShadowLight{light, range.zNear, range.zFar}, {.resolution = 256});
  ASSERT_EQ(map.faceCount(), 6);
  renderer.render(map, castersOf(quads));
  const ShadowCubeUniforms u = map.shadowCube();
  for (std::size_t f = 0; f < walls.size(); ++f) {
    const Wall& w = walls[f];
    // The receiver window: the occluder's shadow and a border around it, inside the face.
    const float distance = std::fabs(w.receiver.level - light[w.receiver.axis]);
    const float scale = distance / std::fabs(w.occluder.level - light[w.occluder.axis]);
    const vec2 lightInPlane = w.receiver.inPlane(light);
    Rect3 window = w.receiver;
    window.lo = lightInPlane + (w.occluder.lo - lightInPlane) * scale - vec2(0.5f);
    window.hi = lightInPlane + (w.occluder.hi - lightInPlane) * scale + vec2(0.5f);
    window.lo = max(window.lo, w.receiver.lo + vec2(0.05f));  // on the receiver only
    window.hi = min(window.hi, w.receiver.hi - vec2(0.05f));
    const float texelAtReceiver = u.texelSize * distance;
    const Counts c = checkReceiver(u, window, w.normal, occluders, std::nullopt, light, 4.0f * texelAtReceiver, 30);
    EXPECT_EQ(c.wrong, 0) << "face " << f;
    // The smallest shadow covers about 100 of the 30 x 30 samples (99 measured): more than 50 shows it.
    EXPECT_GT(c.shadowed, 50) << "face " << f;
    EXPECT_GT(c.lit, 100) << "face " << f;
  }
}

TEST(ShadowMap, PointLightWideKernelStaysWithinTheClosedForm) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const vec3 light{0.1f, 1.2f, 0.2f};
  const Rect3 floor{1, 0.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}};
  const Rect3 occluder{1, 0.5f, {-0.5f, 0.2f}, {0.1f, 0.6f}};
  const std::vector<Quad> quads{Quad(floor.corners()), Quad(occluder.corners())};
  const ShadowDepthRange range = fitShadowDepthRange(light, boundsOf({floor, occluder}));
  ShadowMap map(PointShadowLight{light, range.zNear, range.zFar}, {.resolution = 256, .slopeBias = 3.0f, .pcfRadius = 1});
  renderer.render(map, castersOf(quads));
  const ShadowCubeUniforms u = map.shadowCube();
  const Rect3 window{1, 0.0f, {-1.5f, -0.5f}, {0.5f, 1.5f}};
  const Counts c = checkReceiver(u, window, {0, 1, 0}, {occluder}, std::nullopt, light, 5.0f * u.texelSize * light.y);
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.shadowed, 50);
  EXPECT_GT(c.lit, 200);
}

// --- shadow acne ------------------------------------------------------------------------------

/// The fraction of receiver points of a lit plane (no occluder) that come out shadowed.
template <class Uniforms> float acneFraction(const Uniforms& u, const Rect3& plane, const vec3& normal) {
  int shadowed = 0, total = 0;
  const int steps = 60;
  for (int j = 0; j <= steps; ++j)
    for (int i = 0; i <= steps; ++i) {
      Rect3 at = plane;
      at.lo = at.hi = {plane.lo.x + (plane.hi.x - plane.lo.x) * (i + 0.37f) / (steps + 1),
                       plane.lo.y + (plane.hi.y - plane.lo.y) * (j + 0.61f) / (steps + 1)};
      ++total;
      if (shadowVisibility(u, at.corners()[0], normal) < 1.0f - kWeightRounding) ++shadowed;
    }
  return static_cast<float>(shadowed) / static_cast<float>(total);
}

struct BiasCase {
  const char* name;
  ShadowMapSettings settings;
  bool acneFree;
};

std::vector<BiasCase> biasCases() {
  return {
      {"defaults", {.resolution = 256}, true},
      {"slope-scaled depth bias alone", {.resolution = 256, .normalOffset = 0.0f}, true},
      {"wide kernel", {.resolution = 256, .slopeBias = 3.0f, .normalOffset = 0.0f, .pcfRadius = 1}, true},
      {"no bias", {.resolution = 256, .constantBias = 0.0f, .slopeBias = 0.0f, .normalOffset = 0.0f}, false},
  };
}

TEST(ShadowMap, NoAcneAtGrazingAnglesWithBiasAndAcneWithout) {
  Device device({.threads = 2});
  ShadowMapRenderer renderer(device);
  const Rect3 ground{1, 0.0f, {-3.0f, -3.0f}, {3.0f, 3.0f}};
  const Quad quad(ground.corners());
  const std::vector<ShadowCaster> casters{quad.caster()};
  const vec3 up{0.0f, 1.0f, 0.0f};
  for (const BiasCase& b : biasCases()) {
    // Directional, 80 degrees from the normal.
    const float angle = 80.0f * 3.14159265f / 180.0f;
    ShadowMap sun(DirectionalShadowLight{{std::sin(angle), -std::cos(angle), 0.3f}, boundsOf({ground})}, b.settings);
    renderer.render(sun, casters);
    const float sunAcne = acneFraction(sun.shadow2D(), {1, 0.0f, {-2.5f, -2.5f}, {2.5f, 2.5f}}, up);
    // Spot, low over the ground and aimed at it: 70 to 85 degrees from the normal.
    const vec3 spotPosition{-2.8f, 0.4f, 0.1f};
    const ShadowDepthRange spotRange = fitShadowDepthRange(spotPosition, boundsOf({ground}));
    ShadowMap spot(SpotShadowLight{spotPosition, {1.0f, -0.12f, 0.05f}, 0.5f, spotRange.zNear, spotRange.zFar},
                   b.settings);
    renderer.render(spot, casters);
    const float spotAcne = acneFraction(spot.shadow2D(), {1, 0.0f, {-1.0f, -0.4f}, {2.5f, 0.6f}}, up);
    // Point, 0.3 above the ground: receivers 1 to 2.5 away are at 73 to 83 degrees.
    const vec3 pointPosition{0.1f, 0.3f, -0.2f};
    const ShadowDepthRange pointRange = fitShadowDepthRange(pointPosition, boundsOf({ground}));
    ShadowMap point(PointShadowLight{pointPosition, pointRange.zNear, pointRange.zFar}, b.settings);
    renderer.render(point, casters);
    const float pointAcne = acneFraction(point.shadowCube(), {1, 0.0f, {1.1f, -0.5f}, {2.6f, 0.5f}}, up);
    if (b.acneFree) {
      EXPECT_EQ(sunAcne, 0.0f) << b.name;
      EXPECT_EQ(spotAcne, 0.0f) << b.name;
      EXPECT_EQ(pointAcne, 0.0f) << b.name;
    } else {
      EXPECT_GT(sunAcne, 0.2f) << b.name;
      EXPECT_GT(spotAcne, 0.2f) << b.name;
      EXPECT_GT(pointAcne, 0.2f) << b.name;
    }
  }
}

// --- matrices and errors ----------------------------------------------------------------------

TEST(ShadowMap, WorldToShadowMapsTheFittedBoundsIntoTheUnitCube) {
  const Bounds b{{-2.0f, -1.0f, -3.0f}, {4.0f, 2.0f, 1.0f}};
  const ShadowMap map(DirectionalShadowLight{{0.3f, -1.0f, 0.5f}, b}, {.resolution = 64});
  for (int i = 0; i < 8; ++i) {
    const vec3 p{(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
    const vec4 s = map.worldToShadow() * vec4(p, 1.0f);
    EXPECT_FLOAT_EQ(s.w, 1.0f);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(s[k], 0.0f) << i << " " << k;
      EXPECT_LT(s[k], 1.0f) << i << " " << k;
    }
  }
  // The light's direction is the depth axis: moving along it only changes depth.
  const vec3 d = normalize(vec3{0.3f, -1.0f, 0.5f});
  const vec4 a = map.worldToShadow() * vec4(b.center(), 1.0f);
  const vec4 c = map.worldToShadow() * vec4(b.center() + d * 0.5f, 1.0f);
  EXPECT_NEAR(a.x, c.x, 1e-6f);
  EXPECT_NEAR(a.y, c.y, 1e-6f);
  EXPECT_GT(c.z, a.z);
}

TEST(ShadowMap, PointLightFacesProjectTheirAxisToTheFaceCenter) {
  const vec3 light{1.0f, 2.0f, 3.0f};
  const ShadowMap map(PointShadowLight{light, 0.1f, 10.0f}, {.resolution = 64});
  const std::array<vec3, 6> axes = {vec3{1, 0, 0}, vec3{-1, 0, 0}, vec3{0, 1, 0},
                                    vec3{0, -1, 0}, vec3{0, 0, 1}, vec3{0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const vec4 c = map.viewProjection(f) * vec4(light + axes[f] * 5.0f, 1.0f);
    EXPECT_NEAR(c.x / c.w, 0.0f, 1e-6f) << f;
    EXPECT_NEAR(c.y / c.w, 0.0f, 1e-6f) << f;
    const float depth = c.z / c.w;
    EXPECT_NEAR(depth, 10.0f / 9.9f * (1.0f - 0.1f / 5.0f), 1e-6f) << f;
    const ShadowCubeUniforms u = map.shadowCube();
    EXPECT_NEAR(u.depthScale - u.depthOffset / 5.0f, depth, 1e-6f) << f;
  }
}

TEST(ShadowMap, BadSettingsThrowApiError) {
  const Bounds b{{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}};
  const DirectionalShadowLight sun{{0.0f, -1.0f, 0.0f}, b};
  const float nan = std::nanf("");
  EXPECT_THROW(ShadowMap(sun, {.resolution = 0}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.resolution = -5}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.resolution = Texture::kMaxDimension + 1}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.constantBias = nan}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.slopeBias = nan}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.slopeBias = INFINITY}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.normalOffset = -1.0f}), ApiError);
  EXPECT_THROW(ShadowMap(sun, {.pcfRadius = kMaxShadowPcfRadius + 1}), ApiError);
  EXPECT_THROW(ShadowMap(DirectionalShadowLight{{0.0f, 0.0f, 0.0f}, b}), ApiError);
  EXPECT_THROW(ShadowMap(DirectionalShadowLight{{nan, -1.0f, 0.0f}, b}), ApiError);
  EXPECT_THROW(ShadowMap(DirectionalShadowLight{{0.0f, -1.0f, 0.0f}, {{1, 1, 1}, {0, 0, 0}}}), ApiError);
  EXPECT_THROW(ShadowMap(SpotShadowLight{{0, 0, 0}, {0, -1, 0}, 0.0f, 0.1f, 10.0f}), ApiError);
  EXPECT_THROW(ShadowMap(SpotShadowLight{{0, 0, 0}, {0, -1, 0}, 1.6f, 0.1f, 10.0f}), ApiError);
  EXPECT_THROW(ShadowMap(SpotShadowLight{{0, 0, 0}, {0, -1, 0}, 0.5f, 0.0f, 10.0f}), ApiError);
  EXPECT_THROW(ShadowMap(PointShadowLight{{0, 0, 0}, 1.0f, 1.0f}), ApiError);
  EXPECT_THROW(ShadowMap(PointShadowLight{{nan, 0, 0}, 0.1f, 1.0f}), ApiError);
  // The wrong kind of uniforms or light for a map.
  ShadowMap map(sun);
  EXPECT_THROW(map.shadowCube(), ApiError);
  EXPECT_THROW(map.setLight(PointShadowLight{}), ApiError);
  EXPECT_THROW(map.viewProjection(1), ApiError);
  ShadowMap point(PointShadowLight{});
  EXPECT_THROW(point.shadow2D(), ApiError);
  // Bad casters.
  Device device({.threads = 1});
  ShadowMapRenderer renderer(device);
  CommandBuffer commands;
  ShadowCaster noVertices;
  noVertices.count = 3;
  EXPECT_THROW(renderer.record(commands, map, std::span(&noVertices, 1)), ApiError);
  const Buffer vertices(std::size_t(36));
  ShadowCaster lines;
  lines.vertices = &vertices;
  lines.count = 2;
  lines.topology = Topology::LineList;
  EXPECT_THROW(renderer.record(commands, map, std::span(&lines, 1)), ApiError);
  ShadowCaster shortStride;
  shortStride.vertices = &vertices;
  shortStride.stride = 8;
  EXPECT_THROW(renderer.record(commands, map, std::span(&shortStride, 1)), ApiError);
  ShadowCaster twoFloats = shortStride;
  twoFloats.stride = 12;
  twoFloats.positionFormat = VertexFormat::Float2;
  EXPECT_THROW(renderer.record(commands, map, std::span(&twoFloats, 1)), ApiError);
}

}  // namespace
}  // namespace softgpu
