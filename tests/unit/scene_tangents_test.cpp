// generateTangents against analytic tangent frames: planes with affine uv maps (either
// handedness, any topology) and a uv sphere, whose tangent is the direction of increasing
// longitude and whose bitangent that of increasing latitude.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "softgpu/scene/tangents.hpp"

namespace softgpu::scene {
namespace {

struct Grid {
  std::vector<vec3> positions, normals;
  std::vector<vec2> uvs;
  std::vector<std::uint32_t> indices;
};

// An n x n grid of the unit square in z = 0, uv = A * (x, y) + b.
Grid plane(int n, float a00, float a01, float a10, float a11) {
  Grid g;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float x = float(i) / n, y = float(j) / n;
      g.positions.push_back({x, y, 0});
      g.normals.push_back({0, 0, 1});
      g.uvs.push_back({a00 * x + a01 * y + 0.25f, a10 * x + a11 * y - 0.5f});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t v = j * (n + 1) + i;
      g.indices.insert(g.indices.end(), {v, v + 1, v + n + 1, v + 1, v + n + 2, v + n + 1});
    }
  }
  return g;
}

void expectNear(const vec3& a, const vec3& b, float tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

struct PlaneCase {
  float a00, a01, a10, a11;
};

class TangentsOnAPlane : public testing::TestWithParam<PlaneCase> {};

TEST_P(TangentsOnAPlane, AreTheNormalizedUvDerivatives) {
  const PlaneCase c = GetParam();
  const Grid g = plane(4, c.a00, c.a01, c.a10, c.a11);
  // (x, y) = A^-1 (uv - b): dP/du is A^-1's first column, dP/dv its second.
  const float det = c.a00 * c.a11 - c.a01 * c.a10;
  const vec3 dPdu = normalize(vec3(c.a11 / det, -c.a10 / det, 0));
  const vec3 dPdv = normalize(vec3(-c.a01 / det, c.a00 / det, 0));
  const float handedness = dot(cross(vec3(0, 0, 1), dPdu), dPdv) < 0 ? -1.0f : 1.0f;
  const std::vector<vec4> t = generateTangents(Topology::TriangleList, g.positions, g.normals, g.uvs, g.indices);
  ASSERT_EQ(t.size(), g.positions.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    SCOPED_TRACE(i);
    expectNear(t[i].xyz(), dPdu, 1e-5f);
    EXPECT_EQ(t[i].w, handedness);
    // The glTF bitangent cross(n, t) * w points along dP/dv where the map is orthogonal.
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, TangentsOnAPlane,
                         testing::Values(PlaneCase{1, 0, 0, 1},      // identity
                                         PlaneCase{1, 0, 0, -1},     // v flipped: left-handed
                                         PlaneCase{0, 2, -3, 0},     // rotated and scaled
                                         PlaneCase{2, 1, 0.5f, 3},   // sheared
                                         PlaneCase{-1, 0.3f, 0.2f, 1}));  // u mirrored

TEST(Tangents, StripFanAndNonIndexedListAgreeWithTheIndexedList) {
  // The square (0,0) (1,0) (0,1) (1,1) with uv = position.
  const std::vector<vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<vec3> n(4, vec3(0, 0, 1));
  const std::vector<vec2> uv = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  for (const Topology topology : {Topology::TriangleStrip, Topology::TriangleList}) {
    const std::vector<std::uint32_t> none;
    const std::vector<vec4> t = topology == Topology::TriangleStrip
                                    ? generateTangents(topology, p, n, uv, none)
                                    : generateTangents(topology, p, n, uv, std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2});
    for (const vec4& v : t) EXPECT_EQ(v, vec4(1, 0, 0, 1));
  }
  const std::vector<vec3> fanP = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<vec2> fanUv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const vec4& v : generateTangents(Topology::TriangleFan, fanP, n, fanUv, {})) EXPECT_EQ(v, vec4(1, 0, 0, 1));
}

TEST(Tangents, DegenerateUvsFallBackToAPerpendicular) {
  const std::vector<vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const vec3 normal = normalize(vec3(1, 2, 3));
  const std::vector<vec3> n(3, normal);
  const std::vector<vec2> uv(3, vec2(0.5f));
  for (const vec4& t : generateTangents(Topology::TriangleList, p, n, uv, {})) {
    EXPECT_NEAR(length(t.xyz()), 1.0f, 1e-6f);
    EXPECT_NEAR(dot(t.xyz(), normal), 0.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);
  }
}

TEST(Tangents, UvSphereFollowsLongitudeWithLatitudeAsBitangent) {
  constexpr int kLon = 48, kLat = 24;
  constexpr float kPi = std::numbers::pi_v<float>;
  std::vector<vec3> p, n;
  std::vector<vec2> uv;
  std::vector<std::uint32_t> idx;
  // u = phi / 2pi (longitude), v = theta / pi (from the +z pole); the seam column is duplicated.
  const auto point = [](float theta, float phi) {
    return vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int j = 0; j <= kLat; ++j) {
    for (int i = 0; i <= kLon; ++i) {
      const float theta = kPi * j / kLat, phi = 2 * kPi * i / kLon;
      p.push_back(point(theta, phi));
      n.push_back(point(theta, phi));
      uv.push_back({float(i) / kLon, float(j) / kLat});
    }
  }
  for (int j = 0; j < kLat; ++j) {
    for (int i = 0; i < kLon; ++i) {
      const std::uint32_t a = j * (kLon + 1) + i, b = a + 1, c = a + kLon + 1, d = c + 1;
      idx.insert(idx.end(), {a, c, b, b, c, d});
    }
  }
  const std::vector<vec4> t = generateTangents(Topology::TriangleList, p, n, uv, idx);
  for (int j = 2; j <= kLat - 2; ++j) {  // away from the poles, where longitude has no direction
    for (int i = 0; i <= kLon; ++i) {
      const float theta = kPi * j / kLat, phi = 2 * kPi * i / kLon;
      const vec3 dPdphi = normalize(vec3(-std::sin(phi), std::cos(phi), 0));
      const vec3 dPdtheta = vec3(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), -std::sin(theta));
      const float w = dot(cross(n[j * (kLon + 1) + i], dPdphi), dPdtheta) < 0 ? -1.0f : 1.0f;
      const vec4 got = t[j * (kLon + 1) + i];
      SCOPED_TRACE(testing::Message() << "lat " << j << " lon " << i);
      // Inside, the discrete frame is the analytic one up to the grid's discretization, O(h^2);
      // the seam's duplicated vertices see triangles on one side only, a chord h / 2 off.
      const bool seam = i == 0 || i == kLon;
      expectNear(got.xyz(), dPdphi, seam ? std::sin(kPi / kLon) * 1.1f : 2e-3f);
      EXPECT_EQ(got.w, w);
    }
  }
}

}  // namespace
}  // namespace softgpu::scene
