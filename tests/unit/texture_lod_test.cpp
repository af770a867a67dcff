// Derivatives and level of detail through the whole pipeline (fragment shaders on 2x2
// quads): dFdx / dFdy fine and coarse of known functions; derivatives at triangle edges
// (helper lanes); the per-pixel LOD of a receding textured floor against the Vulkan
// formula (lambda = log2 max(|d(uv * size)/dx|, |d(uv * size)/dy|) from the quad's coarse
// differences) computed here from the exact plane; anisotropic filtering against a
// supersampled reference.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

// --- derivatives of known functions -----------------------------------------------------

struct DerivativeShader {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const F x = in.fragCoord.x, y = in.fragCoord.y;
    out.color[0] = {dFdx(x * x), dFdy(x * y), dFdxCoarse(x * y), dFdyCoarse(x * y)};
  }
};

std::vector<Vertex> fullScreen(int w, int h) {
  const WindowTriangle t[2] = {{{dvec2{0, 0}, dvec2{double(w), 0}, dvec2{double(w), double(h)}}},
                               {{dvec2{0, 0}, dvec2{double(w), double(h)}, dvec2{0, double(h)}}}};
  return toVertices(t, w, h);
}

TEST(TextureDerivatives, FineAndCoarseDifferencesWithinQuads) {
  const int w = 16, h = 16;
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(w, h), standardState(), DerivativeShader{}, fullScreen(w, h));
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      const double qx = (px & ~1) + 0.5, qy = (py & ~1) + 0.5;  // the quad's top-left center
      const double x = px + 0.5, y = py + 0.5;
      const vec4 v = f.at(px, py);
      EXPECT_NEAR(v.x, (qx + 1) * (qx + 1) - qx * qx, 1e-4) << px << "," << py;  // fine x: own row
      EXPECT_NEAR(v.y, x * (qy + 1) - x * qy, 1e-4) << px << "," << py;          // fine y: own column
      EXPECT_NEAR(v.z, (qx + 1) * qy - qx * qy, 1e-4) << px << "," << py;        // coarse: top row
      EXPECT_NEAR(v.w, qx * (qy + 1) - qx * qy, 1e-4) << px << "," << py;        // coarse: left column
      (void)y;
    }
}

struct VaryingDerivativeShader {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {dFdx(in.varyings.value.x), dFdy(in.varyings.value.y), F(1.0f), F(1.0f)};
  }
};

// Thin triangles cover single pixels of many quads; the uncovered pixels are helper lanes with
// the plane's values, so the derivative of an affine varying is the same everywhere.
TEST(TextureDerivatives, RightAtTriangleEdgesThroughHelperLanes) {
  const int w = 32, h = 32;
  // Vertices on the 1/256 px grid, so snapping keeps the planes the test computes.
  const WindowTriangle tris[] = {{{dvec2{1.25, 1.125}, dvec2{30.75, 2.25}, dvec2{2.125, 3.875}}},
                                 {{dvec2{5.5, 10.0}, dvec2{6.625, 30.5}, dvec2{4.875, 29.0}}}};
  std::vector<Vertex> v = toVertices(tris, w, h);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const dvec2 p = tris[i / 3].v[i % 3];
    v[i].attribute = {float(0.25 * p.x + 0.1 * p.y), float(-0.5 * p.y + 0.3 * p.x), 0.0f, 0.0f};
  }
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(w, h), standardState(), VaryingDerivativeShader{}, v);
  int covered = 0;
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      const vec4 c = f.at(px, py);
      if (c.w == 0.0f) continue;
      ++covered;
      EXPECT_NEAR(c.x, 0.25, 1e-4) << px << "," << py;
      EXPECT_NEAR(c.y, -0.5, 1e-4) << px << "," << py;
    }
  EXPECT_GT(covered, 40);
}

// --- a receding floor --------------------------------------------------------------------

constexpr double kNear = 0.5, kFar = 40.0;
const double kFocal = 1.0 / std::tan(0.5);
dvec4 project(const dvec3& v) {
  return {kFocal * v.x, kFocal * v.y, kFar / (kNear - kFar) * v.z + kNear * kFar / (kNear - kFar), -v.z};
}

/// The floor y = -1, x in [-3, 3], z in [z0, z1]; uv = repeat * ((x + 3) / 6, (z0 - z) / (z0 - z1)).
struct Floor {
  double z0 = -1.0, z1 = -30.0, repeat = 1.0;
  dvec2 uvAt(const dvec3& p) const { return {repeat * (p.x + 3.0) / 6.0, repeat * (z0 - p.z) / (z0 - z1)}; }
  std::optional<dvec2> uvAtPixel(double px, double py, int w, int h) const {
    const double nx = 2.0 * px / w - 1.0, ny = 1.0 - 2.0 * py / h;
    if (ny >= -1e-6) return std::nullopt;
    const double t = -kFocal / ny;
    return uvAt({nx * t / kFocal, -1.0, -t});
  }
  std::vector<Vertex> vertices() const {
    const dvec3 c[4] = {{-3, -1, z0}, {3, -1, z0}, {3, -1, z1}, {-3, -1, z1}};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    std::vector<Vertex> v;
    for (int i : order) {
      const dvec2 uv = uvAt(c[i]);
      v.push_back({vec4(project(c[i])), vec4{float(uv.x), float(uv.y), 0.0f, 0.0f}});
    }
    return v;
  }
  /// The Vulkan LOD of the quad containing pixel (px, py) for a size x size texture, from the
  /// exact uv at the quad's top-left, right and lower pixel centers (coarse differences).
  std::optional<double> lambda(int px, int py, int w, int h, double size, double* anisotropy = nullptr) const {
    const double qx = (px & ~1) + 0.5, qy = (py & ~1) + 0.5;
    const auto a = uvAtPixel(qx, qy, w, h), b = uvAtPixel(qx + 1, qy, w, h), c = uvAtPixel(qx, qy + 1, w, h);
    if (!a || !b || !c) return std::nullopt;
    const double rx = std::hypot((b->x - a->x) * size, (b->y - a->y) * size);
    const double ry = std::hypot((c->x - a->x) * size, (c->y - a->y) * size);
    if (anisotropy) *anisotropy = std::max(rx, ry) / std::min(rx, ry);
    return std::log2(std::max(rx, ry));
  }
};

struct FloorShader {
  template <class F> struct Varyings {
    vec2T<F> uv;
  };
  SampledTexture tex;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute2(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec2T<F> q = textureQueryLod(tex, in.varyings.uv);
    out.color[0] = {texture(tex, in.varyings.uv).x, q.y, q.x, F(1.0f)};
  }
};

/// size x size R32F texture whose every texel of level L holds L.
Texture levelNumberTexture(int size) {
  Texture t({.format = Format::R32_FLOAT, .width = size, .height = size, .levels = 0});
  for (int level = 0; level < t.levels(); ++level) {
    std::vector<float> v(std::size_t(t.width(level)) * t.height(level), float(level));
    t.upload(level, 0, std::as_bytes(std::span(v)));
  }
  return t;
}

TEST(TextureLod, RecedingFloorMatchesTheVulkanLodPerPixel) {
  const int w = 64, h = 64, size = 256;
  const Texture t = levelNumberTexture(size);
  const Floor floor;
  for (MipmapMode mode : {MipmapMode::Linear, MipmapMode::Nearest}) {
    SamplerState st;
    st.mipmapMode = mode;
    const FloorShader shader{SampledTexture(t, Sampler(st))};
    const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(w, h), standardState(), shader, floor.vertices());
    int checked = 0, levelsSeen = 0;
    float lastLevel = -1;
    for (int py = 0; py < h; ++py)
      for (int px = 0; px < w; ++px) {
        const vec4 c = f.at(px, py);
        if (c.w == 0.0f) continue;
        const auto lambda = floor.lambda(px, py, w, h, size);
        if (!lambda) continue;
        // The pipeline interpolates uv in float: a relative error of ~1e-5 in a difference of
        // neighbours, far below 0.01 in log2.
        EXPECT_NEAR(c.y, *lambda, 0.01) << "queried lambda at " << px << "," << py;
        const double dPrime = std::clamp(*lambda, 0.0, double(t.levels() - 1));
        double want = dPrime;
        if (mode == MipmapMode::Nearest) {
          if (std::abs(dPrime - std::floor(dPrime) - 0.5) < 0.02) continue;  // too close to call
          want = dPrime <= 0.5 ? 0.0 : std::ceil(dPrime + 0.5) - 1.0;
        }
        EXPECT_NEAR(c.x, want, 0.01) << "level read at " << px << "," << py;
        EXPECT_NEAR(c.z, want, 0.01) << "queried level at " << px << "," << py;
        if (std::abs(c.x - lastLevel) > 0.5f) ++levelsSeen, lastLevel = c.x;
        ++checked;
      }
    EXPECT_GT(checked, 1000);
    EXPECT_GT(levelsSeen, 4);  // the floor spans several levels
  }
}

// --- anisotropic filtering -------------------------------------------------------------

/// A checkerboard of `checks` x `checks` cells, 1 and 0.
Texture checkerTexture(int size, int checks) {
  Texture t({.format = Format::R32_FLOAT, .width = size, .height = size, .levels = 0});
  std::vector<float> v(std::size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) v[std::size_t(y) * size + x] = float(((x * checks / size) + (y * checks / size)) & 1);
  t.upload(0, 0, std::as_bytes(std::span(v)));
  t.generateMipmaps();
  return t;
}

struct ColorShader {
  template <class F> struct Varyings {
    vec2T<F> uv;
  };
  SampledTexture tex;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute2(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {texture(tex, in.varyings.uv).x, F(0.0f), F(0.0f), F(1.0f)};
  }
};

// The reference: the mean of the texture (as a wrapped, point-sampled checkerboard) over a
// 16 x 16 grid of points in the pixel, through the exact plane: what the pixel sees.
TEST(TextureAnisotropy, CloserToSupersamplingThanTrilinear) {
  const int w = 64, h = 64, size = 128, checks = 16;
  const Texture t = checkerTexture(size, checks);
  Floor floor;
  floor.repeat = 2.0;
  const auto render = [&](bool aniso) {
    SamplerState st = SamplerState::preset(Filter::Linear, true, aniso ? 16.0f : 1.0f, AddressMode::Repeat);
    return drawVertices(sharedDevice(), TargetSpec::sized(w, h), standardState(), ColorShader{SampledTexture(t, Sampler(st))},
                        floor.vertices());
  };
  const Frame tri = render(false), an = render(true);
  double errAniso = 0, errTri = 0;
  int n = 0;
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      if (an.at(px, py).w == 0.0f) continue;
      double anisotropy = 0;
      const auto lambda = floor.lambda(px, py, w, h, size, &anisotropy);
      // Where the footprint is anisotropic (2..16) and still resolvable (above 1 texel per
      // probe the checks are not averaged away by the mip levels alone).
      if (!lambda || anisotropy < 2.0 || anisotropy > 16.0) continue;
      double ref = 0;
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
          const auto uv = floor.uvAtPixel(px + (i + 0.5) / 16, py + (j + 0.5) / 16, w, h);
          if (!uv) continue;
          const double u = uv->x - std::floor(uv->x), v = uv->y - std::floor(uv->y);
          ref += ((int(u * checks) + int(v * checks)) & 1) / 256.0;
        }
      errAniso += std::abs(an.at(px, py).x - ref);
      errTri += std::abs(tri.at(px, py).x - ref);
      ++n;
    }
  ASSERT_GT(n, 300);
  errAniso /= n;
  errTri /= n;
  // Trilinear blurs the receding checks to their mean (0.5) too early; 16x anisotropy keeps
  // them: its mean error must be well below trilinear's and under an absolute bound.
  RecordProperty("mean_error_aniso16", std::to_string(errAniso));
  RecordProperty("mean_error_trilinear", std::to_string(errTri));
  EXPECT_LT(errAniso, 0.6 * errTri) << "aniso " << errAniso << " trilinear " << errTri;
  EXPECT_LT(errAniso, 0.12) << "aniso " << errAniso << " trilinear " << errTri;
}

TEST(TextureAnisotropy, GradientsGiveTheFootprintLod) {
  // textureGrad with dPdx 8 texels long and dPdy 1 texel: isotropic LOD 3; 16x anisotropy
  // uses the minor axis, N = 8 probes: LOD 0. Reported through textureQueryLod-free means:
  // a level-number texture read with the given gradients.
  const Texture t = levelNumberTexture(64);
  SamplerState st;
  const SampledTexture iso(t, Sampler(st));
  st.anisotropyEnable = true;
  st.maxAnisotropy = 16.0f;
  const SampledTexture aniso(t, Sampler(st));
  st.maxAnisotropy = 4.0f;
  const SampledTexture aniso4(t, Sampler(st));
  const vec2 p{0.5f, 0.5f}, dx{8.0f / 64, 0.0f}, dy{0.0f, 1.0f / 64};
  EXPECT_NEAR(textureGrad(iso, p, dx, dy).x, 3.0f, 1e-5f);
  EXPECT_NEAR(textureGrad(aniso, p, dx, dy).x, 0.0f, 1e-5f);
  EXPECT_NEAR(textureGrad(aniso4, p, dx, dy).x, 1.0f, 1e-5f);  // eta = 4: log2(8 / 4)
}

}  // namespace
}  // namespace softgpu::ptest
