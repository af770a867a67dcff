// Image-based lighting (render/environment.hpp): the white furnace through the pipeline, a
// rough metal's directional albedo against a numerical integral, the BRDF table against a
// direct integral, the built-in sky, thread-count independence and the errors of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "softgpu/io/image_file.hpp"
#include "softgpu/render/environment.hpp"
#include "support/pbr_sphere.hpp"

namespace softgpu {
namespace {

constexpr double kPi = std::numbers::pi;

/// Small enough to build in milliseconds; the accuracy arguments below do not depend on size.
render::EnvironmentOptions smallOptions() {
  render::EnvironmentOptions o;
  o.specularSize = 32;
  o.specularLevels = 4;
  o.specularSamples = 32;
  o.lutSize = 32;
  o.lutSamples = 1024;
  o.threads = 2;
  return o;
}

/// The directional albedo of the specular lobe, integral of D nu (N.L) (1 - w) and of ... w over
/// the hemisphere of L (w = (1 - V.H)^5), by the midpoint rule on a (theta, phi) grid, in
/// double: the split sum's A and B, computed without importance sampling.
dvec2 directIntegral(double nDotV, double roughness, int steps = 600) {
  const double alpha = roughness * roughness, a2 = alpha * alpha;
  const dvec3 v(std::sqrt(1.0 - nDotV * nDotV), 0.0, nDotV);
  double a = 0.0, b = 0.0;
  const double dTheta = 0.5 * kPi / steps, dPhi = kPi / steps;  // phi in [0, pi], doubled by symmetry
  for (int i = 0; i < steps; ++i) {
    const double theta = (i + 0.5) * dTheta;
    for (int j = 0; j < steps; ++j) {
      const double phi = (j + 0.5) * dPhi;
      const dvec3 l(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const dvec3 h = normalize(l + v);
      const double nl = l.z, nh = h.z, vh = dot(v, h);
      const double d = a2 / (kPi * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
      const double vis = 0.5 / (nDotV * std::sqrt(a2 + (1.0 - a2) * nl * nl) + nl * std::sqrt(a2 + (1.0 - a2) * nDotV * nDotV));
      const double f = d * vis * nl * std::sin(theta) * dTheta * dPhi * 2.0;
      const double w = std::pow(1.0 - vh, 5.0);
      a += f * (1.0 - w);
      b += f * w;
    }
  }
  return {a, b};
}

// The white furnace: a white (base 1), rough, non-metallic sphere inside a uniform white
// environment must come out exactly white. Every part is exact up to float rounding here: the
// prefiltered texels of a constant are (sum of w) / (sum of w) = 1; filtering equal texels gives
// them back; the SH of a constant is its L0 term (the texels' exact solid angles sum to 4 pi, the
// other bands cancel by the cube's symmetry) so E / pi = 1; and the diffuse weight 1 - (f0 A + B)
// complements the specular weight f0 A + B whatever the table holds. So the bound is float
// rounding through a few dozen operations: 1e-4 (a failure of any part is orders larger, e.g. a
// missing cosine convolution gives 1/pi, a wrong SH normalization 4 pi, a diffuse term not
// weighted by 1 - F gives 1 + f0 A + B, several percent).
TEST(WhiteFurnace, WhiteRoughDielectricUnderUniformWhiteIsWhiteEverywhere) {
  const render::Environment env = render::Environment::uniform(vec3(1.0f), smallOptions());
  for (float roughness : {1.0f, 0.6f}) {
    ptest::SphereView view;
    view.size = 48;
    view.slices = 48;
    view.stacks = 24;
    render::PbrShader shader;
    shader.material.baseColorFactor = vec4(1.0f);
    shader.material.metallicFactor = 0.0f;
    shader.material.roughnessFactor = roughness;
    shader.ibl = env.lighting();
    shader.toneMapping = ptest::linearOutput();
    const ptest::Frame frame = ptest::renderPbrSphere(view, shader);
    int covered = 0;
    double worst = 0.0;
    for (int y = 0; y < view.size; ++y)
      for (int x = 0; x < view.size; ++x) {
        const vec4 c = frame.at(x, y);
        if (c.w == 0.0f) continue;  // background
        ++covered;
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(c[k] - 1.0));
      }
    EXPECT_GT(covered, 1000);
    EXPECT_LT(worst, 1e-4) << "roughness " << roughness;
  }
}

// A rough metal (base 1) in the same furnace reflects the specular lobe's directional albedo
// A + B at its n.v, less than 1 (single scattering loses energy at alpha = 1). Compared with the
// direct integral at each pixel's exact-sphere n.v. The bound: the table's Hammersley estimate
// (1024 points, error below 5e-3 for n.v >= 0.3, see BrdfLut below), its bilinear
// interpolation between 32 x 32 texel centers (A + B is smooth: second differences below 2e-3),
// and the tessellated normal (n.v moves by < 1e-3, |d(A+B)/d(n.v)| < 1): 8e-3 in all.
TEST(WhiteFurnace, RoughMetalReflectsTheDirectionalAlbedoOfTheLobe) {
  const render::Environment env = render::Environment::uniform(vec3(1.0f), smallOptions());
  ptest::SphereView view;
  view.size = 48;
  render::PbrShader shader;
  shader.material.baseColorFactor = vec4(1.0f);
  shader.material.metallicFactor = 1.0f;
  shader.material.roughnessFactor = 0.8f;
  shader.ibl = env.lighting();
  shader.toneMapping = ptest::linearOutput();
  const ptest::Frame frame = ptest::renderPbrSphere(view, shader);
  int checked = 0;
  for (int y = 3; y < view.size; y += 6)
    for (int x = 3; x < view.size; x += 6) {
      const auto hit = ptest::sphereHit(view, x, y);
      if (!hit) continue;
      const double nv = dot(normalize(*hit), normalize(view.eye - *hit));
      if (nv < 0.4) continue;
      const dvec2 ab = directIntegral(nv, 0.8, 200);
      EXPECT_NEAR(frame.at(x, y).x, ab.x + ab.y, 8e-3) << "pixel " << x << "," << y << " n.v " << nv;
      ++checked;
    }
  EXPECT_GT(checked, 20);
}

// Table entries against the direct integral. Hammersley points stratify the GGX lobe, so 1024
// of them estimate A and B to within 5e-3 for n.v >= 0.3 (measured against 65536-point
// estimates; towards grazing views more samples fall below the horizon and the error grows,
// about 1e-2 at n.v = 0.14, see docs/pbr.md); the midpoint rule with 600^2 cells is good to
// 1e-4 at these roughnesses (the lobe spans dozens of cells). Bound 5e-3.
TEST(BrdfLut, EntriesMatchADirectNumericalIntegral) {
  const int size = 32;
  const Texture lut = render::makeBrdfLut(size, 1024);
  for (const auto& [i, j] : {std::pair{10, 10}, std::pair{16, 16}, std::pair{28, 12}, std::pair{10, 30}, std::pair{30, 28}}) {
    const double nDotV = (i + 0.5) / size, roughness = (j + 0.5) / size;
    const dvec2 want = directIntegral(nDotV, roughness);
    const vec4 got = lut.readTexel(0, 0, i, j);
    EXPECT_NEAR(got.x, want.x, 5e-3) << "A at n.v " << nDotV << " roughness " << roughness;
    EXPECT_NEAR(got.y, want.y, 5e-3) << "B at n.v " << nDotV << " roughness " << roughness;
    EXPECT_LE(got.x + got.y, 1.0f + 1e-3f);  // no lobe reflects more than it receives
  }
}

TEST(Environment, DefaultSkyIsFinitePositiveAndLitFromAbove) {
  const render::Environment env = render::Environment::defaultSky(smallOptions());
  const Texture& cube = env.specularCube();
  EXPECT_EQ(cube.type(), TextureType::Cube);
  EXPECT_EQ(cube.levels(), smallOptions().specularLevels);
  for (int level = 0; level < cube.levels(); ++level)
    for (int face = 0; face < 6; ++face)
      for (int y = 0; y < cube.height(level); ++y)
        for (int x = 0; x < cube.width(level); ++x) {
          const vec4 t = cube.readTexel(level, face, x, y);
          ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z));
          ASSERT_GT(std::min({t.x, t.y, t.z}), 0.0f) << "level " << level << " face " << face;
        }
  const render::ImageBasedLighting ibl = env.lighting();
  const vec3 up = render::diffuseIrradiance(ibl, vec3(0.0f, 1.0f, 0.0f));
  const vec3 down = render::diffuseIrradiance(ibl, vec3(0.0f, -1.0f, 0.0f));
  EXPECT_GT(up.y, 0.5f);  // a white surface facing up is about as bright as white
  EXPECT_LT(up.y, 3.0f);
  EXPECT_GT(up.z, up.x);  // the sky is blue
  EXPECT_LT(down.y, 0.6f * up.y);
  // The sun side is brighter than the opposite one.
  const vec3 sunward = render::diffuseIrradiance(ibl, normalize(vec3(0.45f, 0.6f, 0.65f)));
  const vec3 away = render::diffuseIrradiance(ibl, normalize(vec3(-0.45f, 0.6f, -0.65f)));
  EXPECT_GT(sunward.y, 1.1f * away.y);
}

TEST(Environment, ResultDoesNotDependOnTheThreadCount) {
  render::EnvironmentOptions one = smallOptions(), three = smallOptions();
  one.threads = 1;
  three.threads = 3;
  const render::Environment a = render::Environment::defaultSky(one), b = render::Environment::defaultSky(three);
  for (int level = 0; level < a.specularCube().levels(); ++level)
    for (int face = 0; face < 6; ++face) EXPECT_EQ(a.specularCube().readback(level, face), b.specularCube().readback(level, face));
  for (int i = 0; i < 9; ++i) EXPECT_EQ(a.irradianceSh()[i], b.irradianceSh()[i]);
}

TEST(Environment, EquirectangularImageMapsItsCenterToMinusZAndItsTopToPlusY) {
  // A 64 x 32 image: red in the middle quarter of columns (around -z), green in the top rows.
  Image image(Format::RGBA32_FLOAT, 64, 32);
  image.clear({0.0f, 0.0f, 0.1f, 1.0f});
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      vec4 c{0.0f, 0.0f, 0.1f, 1.0f};
      if (x >= 24 && x < 40 && y >= 8 && y < 24) c = {1.0f, 0.0f, 0.0f, 1.0f};
      if (y < 4) c = {0.0f, 1.0f, 0.0f, 1.0f};
      encodeColor(image.format(), c, image.texel(x, y));
    }
  const render::Environment env = render::Environment::fromEquirectangular(image, smallOptions());
  const render::ImageBasedLighting ibl = env.lighting();
  const vec3 front = render::environmentRadiance(ibl, vec3(0.0f, 0.0f, -1.0f), 0.0f);
  const vec3 back = render::environmentRadiance(ibl, vec3(0.0f, 0.0f, 1.0f), 0.0f);
  const vec3 top = render::environmentRadiance(ibl, vec3(0.0f, 1.0f, 0.0f), 0.0f);
  EXPECT_NEAR(front.x, 1.0f, 1e-3f);
  EXPECT_NEAR(back.x, 0.0f, 1e-3f);
  EXPECT_NEAR(top.y, 1.0f, 1e-3f);
  // A rotation in toEnvironment turns the lookups: +x in shading space reads the environment's -z.
  const mat3 yaw({0.0f, 0.0f, -1.0f}, {0.0f, 1.0f, 0.0f}, {1.0f, 0.0f, 0.0f});  // +x -> -z
  const vec3 turned = render::environmentRadiance(env.lighting(1.0f, yaw), vec3(1.0f, 0.0f, 0.0f), 0.0f);
  EXPECT_NEAR(turned.x, 1.0f, 1e-3f);
}

TEST(Environment, BadFilesAndOptionsGiveClearErrors) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "softgpu_env_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path missing = dir / "missing.hdr";
  try {
    (void)render::Environment::fromFile(missing, smallOptions());
    FAIL() << "no error for a missing file";
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("missing.hdr"), std::string::npos);
  }
  const std::filesystem::path garbage = dir / "garbage.hdr";
  {
    std::ofstream out(garbage, std::ios::binary);
    out << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\x02\x02";  // header, then cut short
  }
  EXPECT_THROW((void)render::Environment::fromFile(garbage, smallOptions()), IoError);
  const std::filesystem::path text = dir / "text.exr";
  {
    std::ofstream out(text, std::ios::binary);
    out << "this is not an image";
  }
  EXPECT_THROW((void)render::Environment::fromFile(text, smallOptions()), IoError);
  std::filesystem::remove_all(dir);

  render::EnvironmentOptions bad = smallOptions();
  bad.specularSize = 48;  // not a power of two
  EXPECT_THROW((void)render::Environment::defaultSky(bad), ApiError);
  bad = smallOptions();
  bad.specularLevels = 7;  // 32 has 6 levels
  EXPECT_THROW((void)render::Environment::defaultSky(bad), ApiError);
  EXPECT_THROW((void)render::Environment::uniform(vec3(-1.0f), smallOptions()), ApiError);
}

}  // namespace
}  // namespace softgpu
