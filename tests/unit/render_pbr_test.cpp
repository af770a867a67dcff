// The metallic-roughness BRDF and punctual lights of render/pbr.hpp, drawn through the
// pipeline with render::PbrShader (a tessellated sphere under one light, no image-based
// light), against the closed form of the glTF 2.0 specification (Appendix B) evaluated here in
// double from each pixel's ray and the exact sphere; and the light attenuation rules of
// KHR_lights_punctual and the normal-map helper against their formulas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/pbr_sphere.hpp"

namespace softgpu {
namespace {

using ptest::SphereView;

constexpr double kPi = std::numbers::pi;

struct Material {
  dvec3 base;
  double metallic, roughness;
};

/// The specification's BRDF written out from Appendix B: MicrofacetBRDF = G D / (4 |N.L| |N.V|)
/// with the height-correlated Smith G, GGX D (alpha = roughness^2), Schlick F, and the
/// c_diff / f0 mix of section 3.9.2. Returns f * max(N.L, 0) * E for radiance E.
dvec3 referenceShade(const Material& m, const dvec3& n, const dvec3& v, const dvec3& l, const dvec3& e) {
  const double nl = dot(n, l);
  if (nl <= 0.0) return dvec3(0.0);
  const dvec3 h = normalize(l + v);
  const double nv = std::abs(dot(n, v)), nh = dot(n, h), vh = std::abs(dot(v, h)), hl = dot(h, l);
  const double a = m.roughness * m.roughness, a2 = a * a;
  const double d = nh > 0.0 ? a2 / (kPi * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0)) : 0.0;
  const double g = (hl > 0.0 && dot(h, v) > 0.0)
                       ? 2.0 * nl * nv / (nv * std::sqrt(a2 + (1.0 - a2) * nl * nl) + nl * std::sqrt(a2 + (1.0 - a2) * nv * nv))
                       : 0.0;
  const double specular = g * d / (4.0 * nl * nv);
  const double w = std::pow(1.0 - vh, 5.0);
  dvec3 out;
  for (int c = 0; c < 3; ++c) {
    const double cDiff = m.base[c] * (1.0 - m.metallic);
    const double f0 = 0.04 * (1.0 - m.metallic) + m.base[c] * m.metallic;
    const double f = f0 + (1.0 - f0) * w;
    out[c] = ((1.0 - f) * cDiff / kPi + f * specular) * nl * e[c];
  }
  return out;
}

/// Appendix B's literal form mix(dielectric_brdf, metal_brdf, metallic), the same inputs.
dvec3 referenceShadeLiteralMix(const Material& m, const dvec3& n, const dvec3& v, const dvec3& l, const dvec3& e) {
  const double nl = dot(n, l);
  if (nl <= 0.0) return dvec3(0.0);
  Material dielectric = m, metal = m;
  dielectric.metallic = 0.0;
  metal.metallic = 1.0;
  const dvec3 a = referenceShade(dielectric, n, v, l, e), b = referenceShade(metal, n, v, l, e);
  return a * (1.0 - m.metallic) + b * m.metallic;
}

/// Unit vector at angle `angle` from `n`, towards azimuth `k` of `count` around it.
dvec3 tilt(const dvec3& n, double angle, int k, int count) {
  const dvec3 helper = std::abs(n.y) < 0.9 ? dvec3(0.0, 1.0, 0.0) : dvec3(1.0, 0.0, 0.0);
  const dvec3 t = normalize(cross(helper, n)), b = cross(n, t);
  const double phi = 2.0 * kPi * k / count;
  return normalize(n * std::cos(angle) + (t * std::cos(phi) + b * std::sin(phi)) * std::sin(angle));
}

class PbrSphereTest : public ::testing::TestWithParam<Material> {};

// The tessellated sphere's interpolated normal at a pixel is normalize(p') for the ray's hit p'
// on the flat triangle (the vertex normals are the vertex positions, interpolated with the hit's
// barycentrics), and p' lies on the pixel's ray at most the sagitta s = 1 - cos(delta) inside the
// exact hit p (delta = the larger of the slice and stack angles), so at most s / cos(i) from it
// along the ray (i the incidence angle). Seen from the center the two normals then differ by at
// most s tan(i) <= s / (n.v)^2; the view vector (eye 2 units away) moves by less. So the rendered value must lie within the range of the
// closed form over normals and view vectors tilted by that angle, widened by float rounding
// (1e-4 relative, 1e-6 absolute: the BRDF is evaluated in float in the shader).
TEST_P(PbrSphereTest, DirectionalLightMatchesClosedFormAtEveryCheckedPixel) {
  const Material m = GetParam();
  SphereView view;
  render::PbrShader shader;
  shader.material.baseColorFactor = vec4(vec3(m.base), 1.0f);
  shader.material.metallicFactor = static_cast<float>(m.metallic);
  shader.material.roughnessFactor = static_cast<float>(m.roughness);
  const dvec3 toLight = normalize(dvec3(0.7, 0.5, 0.3));
  const dvec3 lightRadiance(3.0, 2.7, 2.4);
  shader.lights.add(render::PunctualLight::directional(-vec3(toLight), vec3(lightRadiance)));
  shader.toneMapping = ptest::linearOutput();
  const ptest::Frame frame = ptest::renderPbrSphere(view, shader);

  const double delta = std::max(2.0 * kPi / view.slices, kPi / view.stacks);
  const double sagitta = 1.0 - std::cos(delta);
  int checked = 0, lit = 0;
  for (int py = 2; py < view.size; py += 3)
    for (int px = 2; px < view.size; px += 3) {
      const auto hit = ptest::sphereHit(view, px, py);
      if (!hit) continue;
      const dvec3 n = normalize(*hit), v = normalize(view.eye - *hit);
      const double nv = dot(n, v);
      if (nv < 0.5) continue;  // near the silhouette the bound grows; the middle is enough
      const double tiltAngle = sagitta / (nv * nv) + 1e-6;
      dvec3 lo(1e30), hi(-1e30);
      for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 4; ++j) {
          const dvec3 nt = i == 0 ? n : tilt(n, tiltAngle, i, 8);
          const dvec3 vt = j == 0 ? v : tilt(v, tiltAngle, j, 4);
          const dvec3 r = referenceShade(m, nt, vt, toLight, lightRadiance);
          for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], r[c]);
            hi[c] = std::max(hi[c], r[c]);
          }
        }
      const vec4 got = frame.at(px, py);
      for (int c = 0; c < 3; ++c) {
        const double slack = 1e-4 * hi[c] + 1e-6;
        EXPECT_GE(got[c], lo[c] - slack) << "pixel " << px << "," << py << " channel " << c;
        EXPECT_LE(got[c], hi[c] + slack) << "pixel " << px << "," << py << " channel " << c;
      }
      EXPECT_EQ(got.w, 1.0f);
      ++checked;
      if (dot(n, toLight) > 0.0) ++lit;
    }
  EXPECT_GT(checked, 100);
  EXPECT_GT(lit, 30);
  EXPECT_GT(checked - lit, 10);  // unlit pixels too: exactly the black they must be
}

INSTANTIATE_TEST_SUITE_P(RoughnessAndMetallic, PbrSphereTest,
                         ::testing::Values(Material{{0.8, 0.3, 0.2}, 0.0, 0.3}, Material{{0.8, 0.3, 0.2}, 0.0, 0.6},
                                           Material{{0.9, 0.9, 0.9}, 0.0, 1.0}, Material{{0.95, 0.64, 0.54}, 1.0, 0.35},
                                           Material{{0.56, 0.57, 0.58}, 1.0, 0.8},
                                           Material{{0.2, 0.6, 0.9}, 0.5, 0.5}));

TEST(PbrBrdf, CdiffF0FormEqualsTheLiteralMixForPureDielectricsAndMetals) {
  // The reference itself: for metallic 0 and 1 the section 3.9.2 form is Appendix B's mix.
  const dvec3 n(0.0, 0.0, 1.0), v = normalize(dvec3(0.3, 0.1, 1.0)), l = normalize(dvec3(-0.4, 0.2, 0.8));
  for (double metallic : {0.0, 1.0})
    for (double roughness : {0.2, 0.5, 0.9}) {
      const Material m{{0.7, 0.4, 0.1}, metallic, roughness};
      const dvec3 a = referenceShade(m, n, v, l, dvec3(1.0)), b = referenceShadeLiteralMix(m, n, v, l, dvec3(1.0));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-12 * std::abs(a[c]) + 1e-15);
    }
}

TEST(PbrBrdf, FloatAndLanesGiveTheSameValues) {
  render::PbrSurface<float> s;
  s.normal = normalize(vec3(0.1f, 0.2f, 1.0f));
  s.view = normalize(vec3(0.4f, -0.1f, 1.0f));
  s.baseColor = {0.5f, 0.6f, 0.7f};
  s.metallic = 0.3f;
  s.roughness = 0.45f;
  const vec3 l = normalize(vec3(-0.3f, 0.5f, 0.9f));
  const vec3 scalar = render::evaluateBrdf(s, l);
  render::PbrSurface<Lanes> lanes;
  lanes.normal = vec3T<Lanes>(s.normal);
  lanes.view = vec3T<Lanes>(s.view);
  lanes.baseColor = vec3T<Lanes>(s.baseColor);
  lanes.metallic = Lanes(s.metallic);
  lanes.roughness = Lanes(s.roughness);
  const vec3T<Lanes> wide = render::evaluateBrdf(lanes, vec3T<Lanes>(l));
  for (int i = 0; i < kLaneCount; ++i) {
    EXPECT_NEAR(wide.x[i], scalar.x, 1e-6f * scalar.x);  // FMA contraction may differ
    EXPECT_NEAR(wide.y[i], scalar.y, 1e-6f * scalar.y);
    EXPECT_NEAR(wide.z[i], scalar.z, 1e-6f * scalar.z);
  }
}

TEST(PunctualLights, PointLightFallsOffWithInverseSquareAndTheRangeWindow) {
  const vec3 position(1.0f, 2.0f, 3.0f);
  const render::PunctualLight infinite = render::PunctualLight::point(position, vec3(10.0f, 20.0f, 30.0f));
  const render::PunctualLight ranged = render::PunctualLight::point(position, vec3(10.0f), 5.0f);
  for (double d : {0.5, 1.0, 2.0, 4.0, 4.99, 5.0, 7.0}) {
    const vec3 p = position - vec3(0.0f, 0.0f, static_cast<float>(d));
    const auto a = render::lightIncidence(infinite, p);
    EXPECT_NEAR(a.radiance.y, 20.0 / (d * d), 1e-5 * 20.0 / (d * d));
    EXPECT_NEAR(a.direction.z, 1.0f, 1e-6f);
    const auto b = render::lightIncidence(ranged, p);
    // KHR_lights_punctual's recommended window: clamp(1 - (d / range)^4, 0, 1) / d^2.
    const double window = std::clamp(1.0 - std::pow(d / 5.0, 4.0), 0.0, 1.0);
    EXPECT_NEAR(b.radiance.x, 10.0 * window / (d * d), 1e-5 * 10.0 / (d * d) + 1e-6);
  }
}

TEST(PunctualLights, SpotConeAttenuationFollowsTheExtension) {
  const double inner = 0.3, outer = 0.6;
  const render::PunctualLight spot = render::PunctualLight::spot(vec3(0.0f), vec3(0.0f, 0.0f, -1.0f), vec3(1.0f),
                                                                  static_cast<float>(inner), static_cast<float>(outer));
  for (double angle : {0.0, 0.2, 0.3, 0.35, 0.45, 0.55, 0.6, 0.8}) {
    const vec3 p(static_cast<float>(std::sin(angle)), 0.0f, static_cast<float>(-std::cos(angle)));  // distance 1
    const auto in = render::lightIncidence(spot, p);
    const double scale = 1.0 / std::max(std::cos(inner) - std::cos(outer), 0.001);
    const double t = std::clamp(std::cos(angle) * scale - std::cos(outer) * scale, 0.0, 1.0);
    EXPECT_NEAR(in.radiance.x, t * t, 2e-5) << "angle " << angle;
  }
}

TEST(PunctualLights, FromSceneUsesTheNodesMinusZAndPosition) {
  scene::Light light;
  light.type = scene::Light::Type::Spot;
  light.color = {1.0f, 0.5f, 0.25f};
  light.intensity = 4.0f;
  // A node turned 90 degrees about +y (so -z becomes -x) and moved to (5, 6, 7).
  const mat4 world = mat4FromRows(0.0f, 0.0f, 1.0f, 5.0f, 0.0f, 1.0f, 0.0f, 6.0f, -1.0f, 0.0f, 0.0f, 7.0f, 0.0f, 0.0f,
                                  0.0f, 1.0f);
  const render::PunctualLight l = render::PunctualLight::fromScene(light, world);
  EXPECT_EQ(l.type, scene::Light::Type::Spot);
  EXPECT_EQ(l.position, vec3(5.0f, 6.0f, 7.0f));
  EXPECT_NEAR(l.direction.x, -1.0f, 1e-6f);
  EXPECT_NEAR(l.direction.z, 0.0f, 1e-6f);
  EXPECT_EQ(l.radiance, vec3(4.0f, 2.0f, 1.0f));
}

TEST(NormalMapping, FlatTexelKeepsTheNormalAndTiltsFollowTheFrame) {
  const vec3 n(0.0f, 0.0f, 1.0f);
  const vec4 t(1.0f, 0.0f, 0.2f, 1.0f);  // not orthogonal: Gram-Schmidt removes the n part
  const vec3 flat = render::perturbNormal(n, t, vec3(0.5f, 0.5f, 1.0f), 1.0f);
  EXPECT_NEAR(flat.z, 1.0f, 1e-6f);
  // Texel (1, 0.5, 0.5) -> tangent-space (1, 0, 0): the tangent itself.
  const vec3 alongT = render::perturbNormal(n, t, vec3(1.0f, 0.5f, 0.5f), 1.0f);
  EXPECT_NEAR(alongT.x, 1.0f, 1e-6f);
  // +y texel goes along cross(n, t) * w: +y for w = +1, -y for w = -1.
  const vec3 up = render::perturbNormal(n, t, vec3(0.5f, 1.0f, 0.5f), 1.0f);
  EXPECT_NEAR(up.y, 1.0f, 1e-6f);
  const vec3 down = render::perturbNormal(n, vec4(t.xyz(), -1.0f), vec3(0.5f, 1.0f, 0.5f), 1.0f);
  EXPECT_NEAR(down.y, -1.0f, 1e-6f);
  // normalScale scales x and y: (2 * 0.75 - 1) * 2 = 1 against z = 1 -> 45 degrees.
  const vec3 scaled = render::perturbNormal(n, t, vec3(0.75f, 0.5f, 1.0f), 2.0f);
  EXPECT_NEAR(scaled.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(scaled.z, std::sqrt(0.5f), 1e-6f);
  // No tangent: the normal as it is.
  const vec3 none = render::perturbNormal(n, vec4(0.0f), vec3(1.0f, 0.5f, 0.5f), 1.0f);
  EXPECT_NEAR(none.z, 1.0f, 1e-6f);
}

TEST(Occlusion, StrengthMixesTheTexelTowardsOne) {
  EXPECT_FLOAT_EQ(render::occlusionFromTexel(0.25f, 1.0f), 0.25f);
  EXPECT_FLOAT_EQ(render::occlusionFromTexel(0.25f, 0.5f), 0.625f);
  EXPECT_FLOAT_EQ(render::occlusionFromTexel(0.25f, 0.0f), 1.0f);
}

TEST(PbrShader, EmissiveAloneShowsThroughTheToneMapping) {
  SphereView view;
  view.size = 32;
  render::PbrShader shader;
  shader.material.baseColorFactor = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  shader.material.emissive = {0.25f, 0.5f, 2.0f};
  shader.toneMapping = ptest::linearOutput();
  shader.toneMapping.clampToUnit = true;
  const ptest::Frame frame = ptest::renderPbrSphere(view, shader);
  const vec4 c = frame.at(16, 16);
  EXPECT_FLOAT_EQ(c.x, 0.25f);
  EXPECT_FLOAT_EQ(c.y, 0.5f);
  EXPECT_FLOAT_EQ(c.z, 1.0f);  // clamped
  EXPECT_EQ(frame.at(0, 0), vec4(0.0f));  // background
}

}  // namespace
}  // namespace softgpu
