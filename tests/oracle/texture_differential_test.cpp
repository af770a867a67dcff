// Textured meshes against llvmpipe: a receding floor (minified, anisotropic far away) and a
// magnified frontal quad, both with texture coordinates beyond [0, 1], drawn through
// MeshRenderer's texture mode with each of the CLI's --filter and --wrap samplers, and
// through llvmpipe with the GL state lpref uses for the same names. The images are compared
// by the mean absolute difference per channel (0..255) over the pixels either covers.
//
// Tolerances, per filter, and why they are not 0:
// - nearest / linear: the same texels and weights; llvmpipe's fixed-point bilinear weights
//   (8 bits) and the 1-ulp differences of interpolated uv give a few texel-edge pixels. 1.0.
// - trilinear: also the mip chains (glGenerateMipmap rounds its box filter differently) and
//   llvmpipe's LOD (per quad, like ours, but its own log2 precision). 2.0.
// - aniso16: llvmpipe's anisotropic filter is its own (an elliptical-weighted footprint with
//   more blur than our N-probe one), so only the big picture must agree. 8.0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "llvmpipe_reference.hpp"
#include "llvmpipe_texture_reference.hpp"
#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"

namespace softgpu::oracle {
namespace {

constexpr int kSize = 128;  // image
constexpr int kTex = 64;    // texture

/// A smooth-and-sharp test pattern: 8x8 checks modulated by gradients, all channels differ.
TextureImage pattern() {
  TextureImage t{kTex, kTex, std::vector<std::uint8_t>(kTex * kTex * 4)};
  for (int y = 0; y < kTex; ++y)
    for (int x = 0; x < kTex; ++x) {
      const bool check = ((x / 8) + (y / 8)) & 1;
      std::uint8_t* p = &t.rgba[(y * kTex + x) * 4];
      p[0] = static_cast<std::uint8_t>(check ? 230 : 20);
      p[1] = static_cast<std::uint8_t>(x * 4);
      p[2] = static_cast<std::uint8_t>(255 - y * 4);
      p[3] = 255;
    }
  return t;
}

struct Scene {
  std::vector<TexturedVertex> vertices;
  std::vector<std::uint32_t> indices;
};

// Clip positions of a camera at the origin looking down -z (Vulkan depth 0..w, near 0.5,
// far 40, 1 rad field of view).
std::array<float, 4> project(double x, double y, double z) {
  const double f = 1.0 / std::tan(0.5), n = 0.5, fa = 40.0;
  return {float(f * x), float(f * y), float(fa / (n - fa) * z + n * fa / (n - fa)), float(-z)};
}

Scene floorScene() {
  Scene s;
  const double corners[4][3] = {{-3, -1, -1}, {3, -1, -1}, {3, -1, -25}, {-3, -1, -25}};
  const float uv[4][2] = {{-0.5f, -0.5f}, {2.5f, -0.5f}, {2.5f, 6.0f}, {-0.5f, 6.0f}};
  for (int i = 0; i < 4; ++i) s.vertices.push_back({project(corners[i][0], corners[i][1], corners[i][2]), {uv[i][0], uv[i][1]}});
  s.indices = {0, 1, 2, 0, 2, 3};
  return s;
}

Scene frontalQuad() {  // 64 texels over ~110 pixels: magnified, and uv beyond the edges
  Scene s;
  const float p[4][2] = {{-0.85f, -0.8f}, {0.9f, -0.85f}, {0.8f, 0.9f}, {-0.9f, 0.8f}};
  const float uv[4][2] = {{-0.3f, -0.2f}, {1.2f, -0.2f}, {1.2f, 1.3f}, {-0.3f, 1.3f}};
  for (int i = 0; i < 4; ++i) s.vertices.push_back({{p[i][0], p[i][1], 0.5f, 1.0f}, {uv[i][0], uv[i][1]}});
  s.indices = {0, 1, 2, 0, 2, 3};
  return s;
}

Device& device() {
  static Device instance;
  return instance;
}

std::vector<std::uint8_t> renderWithSoftgpu(const Scene& scene, const TextureImage& image, GlFilter filter, GlWrap wrap) {
  Mesh mesh;
  for (const TexturedVertex& v : scene.vertices) {
    mesh.positions.push_back(vec4(v.clipPosition[0], v.clipPosition[1], v.clipPosition[2], v.clipPosition[3]));
    mesh.normals.push_back(vec3(0.0f, 0.0f, 1.0f));
    mesh.texcoords.push_back(vec2(v.uv[0], v.uv[1]));
  }
  mesh.indices = scene.indices;
  auto texture = std::make_shared<Texture>(
      TextureDesc{.format = Format::RGBA8_UNORM, .width = image.width, .height = image.height, .levels = 0});
  texture->upload(0, 0, std::as_bytes(std::span(image.rgba)));
  texture->generateMipmaps();
  const AddressMode mode = wrap == GlWrap::Repeat  ? AddressMode::Repeat
                           : wrap == GlWrap::Clamp ? AddressMode::ClampToEdge
                                                   : AddressMode::MirroredRepeat;
  MeshRenderSettings settings;
  settings.width = settings.height = kSize;
  settings.shading = ShadingMode::Texture;
  settings.depthTest = false;
  settings.clipSpace = true;
  settings.texture = texture;
  settings.sampler = SamplerState::preset(filter == GlFilter::Nearest ? Filter::Nearest : Filter::Linear,
                                          filter == GlFilter::Trilinear || filter == GlFilter::Aniso16,
                                          filter == GlFilter::Aniso16 ? 16.0f : 1.0f, mode);
  MeshRenderer renderer(device(), mesh, settings);
  renderer.renderFrame();
  return renderer.color().readRGBA8();
}

double meanAbsoluteDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int* covered) {
  double sum = 0;
  int n = 0;
  for (std::size_t p = 0; p < a.size(); p += 4) {
    // Background is alpha 0 in the oracle and black in softgpu's RGB: count pixels either drew.
    const bool drawnA = a[p] | a[p + 1] | a[p + 2], drawnB = b[p + 3] != 0;
    if (!drawnA && !drawnB) continue;
    for (int c = 0; c < 3; ++c) sum += std::abs(int(a[p + c]) - int(b[p + c]));
    n += 3;
  }
  *covered = n / 3;
  return n ? sum / n : 0.0;
}

struct Case {
  const char* name;
  GlFilter filter;
  GlWrap wrap;
  double tolerance;
};

class TexturedAgainstLlvmpipe : public ::testing::TestWithParam<Case> {};

TEST_P(TexturedAgainstLlvmpipe, MeanAbsoluteDifferenceIsSmall) {
  const Case& c = GetParam();
  LlvmpipeTextureReference reference;
  const TextureImage image = pattern();
  for (const auto& [label, scene] : {std::pair{"floor", floorScene()}, std::pair{"quad", frontalQuad()}}) {
    std::vector<std::uint8_t> theirs;
    try {
      theirs = reference.render(scene.vertices, scene.indices, kSize, kSize, image, c.filter, c.wrap);
    } catch (const OracleUnavailable& e) {
      GTEST_SKIP() << e.what();
    }
    const std::vector<std::uint8_t> ours = renderWithSoftgpu(scene, image, c.filter, c.wrap);
    int covered = 0;
    const double mad = meanAbsoluteDifference(ours, theirs, &covered);
    RecordProperty(std::string(label) + "_mean_abs_diff", std::to_string(mad));
    std::printf("%s %s: mean |softgpu - llvmpipe| = %.3f over %d pixels\n", c.name, label, mad, covered);
    EXPECT_GT(covered, kSize * kSize / 5) << label;
    EXPECT_LT(mad, c.tolerance) << label;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Samplers, TexturedAgainstLlvmpipe,
    ::testing::Values(Case{"nearest_repeat", GlFilter::Nearest, GlWrap::Repeat, 1.0},
                      Case{"linear_clamp", GlFilter::Linear, GlWrap::Clamp, 1.0},
                      Case{"linear_mirror", GlFilter::Linear, GlWrap::Mirror, 1.0},
                      Case{"trilinear_repeat", GlFilter::Trilinear, GlWrap::Repeat, 2.0},
                      Case{"trilinear_mirror", GlFilter::Trilinear, GlWrap::Mirror, 2.0},
                      Case{"aniso16_repeat", GlFilter::Aniso16, GlWrap::Repeat, 8.0}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace softgpu::oracle
