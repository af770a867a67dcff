// Differential tests of softgpu's rasterization against Mesa's llvmpipe (the oracle in
// llvmpipe_reference.hpp): the same clip-space triangles go to both, rendered as triangle
// ids, and the images are compared pixel by pixel. On a failure an error-mask PNG is written
// to the test's temporary directory and its path printed.
//
// Tolerance policy, fixed here and not to be loosened per case:
// - Generated 2D scenes (vertices on the 1/256 px grid, clip positions exact): both
//   renderers snap to the same points and apply the same top-left rule, so EVERY pixel must
//   agree, with and without the depth test (the depth scenes are flat layers at distinct
//   depths, so the visible triangle is never a matter of rounding).
// - Real meshes, projected once on the CPU: vertices are arbitrary floats, and the two
//   renderers derive window positions and depth planes with different float operations.
//   Observed (spot, 640x480: 2 of 36,668 covered pixels): at a silhouette fold, two adjacent
//   triangles overlap by a sliver and the pixel center lies in both after the 1/256 px snap;
//   the depth plane through the snapped vertices puts one in front (softgpu's pick), the
//   unsnapped positions the other (llvmpipe's pick, so its plane apparently comes from the
//   unsnapped float positions). Vertices within an ulp of a 1/512 px snap tie can also snap
//   apart. Such pixels are isolated: at least 99.9% of the pixels that either image covers
//   must agree.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "oracle/llvmpipe_reference.hpp"
#include "oracle/random_triangles.hpp"
#include "softgpu/device.hpp"
#include "softgpu/math.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/builtin_models.hpp"
#include "softgpu/scene/mesh.hpp"
#include "softgpu/scene/obj_loader.hpp"

#ifndef SOFTGPU_TEST_DATA  // set by tests/CMakeLists.txt; this serves direct compiles from the root
#define SOFTGPU_TEST_DATA "tests/data"
#endif

namespace softgpu::oracle {
namespace {

LlvmpipeReference& oracle() {
  static LlvmpipeReference instance;  // one llvmpipe context for the whole binary
  return instance;
}

Device& device() {
  static Device instance;  // default thread count: images must not depend on it anyway
  return instance;
}

// softgpu's image of the scene: id shading of clip-space positions, no culling.
std::vector<std::uint32_t> renderWithSoftgpu(const std::vector<std::array<float, 4>>& clipPositions,
                                             const std::vector<std::uint32_t>& indices, int width, int height,
                                             bool depthTest) {
  Mesh mesh;
  mesh.positions.reserve(clipPositions.size());
  for (const auto& p : clipPositions) mesh.positions.push_back(vec4(p[0], p[1], p[2], p[3]));
  mesh.normals.assign(clipPositions.size(), vec3(0.0f, 0.0f, 1.0f));  // unused by id shading
  mesh.indices = indices;
  MeshRenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.shading = ShadingMode::Id;
  settings.cull = CullMode::None;
  settings.depthTest = depthTest;
  settings.clipSpace = true;
  MeshRenderer renderer(device(), mesh, settings);
  renderer.renderFrame();
  const std::vector<std::uint8_t> rgba = renderer.color().readRGBA8();
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < ids.size(); ++i)  // id = R << 16 | G << 8 | B, as the oracle's
    ids[i] = std::uint32_t{rgba[4 * i]} << 16 | std::uint32_t{rgba[4 * i + 1]} << 8 | rgba[4 * i + 2];
  return ids;
}

struct IdComparison {
  std::size_t differing = 0;
  std::size_t coveredByEither = 0;
  std::string firstFew;  // "(x,y): softgpu A, llvmpipe B;" for the first differing pixels

  double agreement() const {
    return coveredByEither == 0 ? 1.0 : 1.0 - static_cast<double>(differing) / static_cast<double>(coveredByEither);
  }
};

IdComparison compareIds(const std::vector<std::uint32_t>& softgpu, const std::vector<std::uint32_t>& llvmpipe,
                        int width) {
  IdComparison c;
  for (std::size_t i = 0; i < softgpu.size(); ++i) {
    c.coveredByEither += softgpu[i] != 0 || llvmpipe[i] != 0;
    if (softgpu[i] == llvmpipe[i]) continue;
    if (++c.differing <= 8)
      c.firstFew += " (" + std::to_string(i % width) + "," + std::to_string(i / width) + "): softgpu " +
                    std::to_string(softgpu[i]) + ", llvmpipe " + std::to_string(llvmpipe[i]) + ";";
  }
  return c;
}

// The error mask: black = background in both, gray = same triangle, red = only softgpu
// covers, green = only llvmpipe covers, yellow = both cover with different triangles.
std::string writeErrorMask(const std::string& label, const std::vector<std::uint32_t>& softgpu,
                           const std::vector<std::uint32_t>& llvmpipe, int width, int height) {
  std::vector<std::uint8_t> rgb(softgpu.size() * 3, 0);
  for (std::size_t i = 0; i < softgpu.size(); ++i) {
    const bool s = softgpu[i] != 0, l = llvmpipe[i] != 0;
    std::uint8_t* px = &rgb[3 * i];
    if (softgpu[i] == llvmpipe[i]) {
      if (s) px[0] = px[1] = px[2] = 80;
    } else {
      px[0] = s ? 255 : 0;
      px[1] = l ? 255 : 0;
    }
  }
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(test->test_suite_name()) + "." + test->name() + "." + label;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
  const std::string path = (std::filesystem::path(::testing::TempDir()) / (name + ".errors.png")).string();
  if (!stbi_write_png(path.c_str(), width, height, 3, rgb.data(), width * 3)) return "(could not write " + path + ")";
  return path;
}

// Fails (with a mask) unless at least `minAgreement` of the pixels covered by either agree.
void expectIdsAgree(const std::string& label, const std::vector<std::uint32_t>& softgpu,
                    const std::vector<std::uint32_t>& llvmpipe, int width, int height, double minAgreement) {
  ASSERT_EQ(softgpu.size(), llvmpipe.size());
  const IdComparison c = compareIds(softgpu, llvmpipe, width);
  const bool ok = minAgreement >= 1.0 ? c.differing == 0 : c.agreement() >= minAgreement;
  if (ok) return;
  const std::string mask = writeErrorMask(label, softgpu, llvmpipe, width, height);
  std::cout << "error mask for " << label << ": " << mask << "\n";
  ADD_FAILURE() << label << ": " << c.differing << " of " << c.coveredByEither
                << " covered pixels differ (agreement " << c.agreement() << ", required " << minAgreement
                << ");" << c.firstFew << "\n  error mask (red: only softgpu, green: only llvmpipe, yellow: "
                << "different triangles): " << mask;
}

// --- (a), (b): generated scenes on the 1/256 px grid, exact agreement --------------------

struct Size {
  int width, height, margin;
};

class GeneratedScenes : public ::testing::TestWithParam<Size> {};

TEST_P(GeneratedScenes, EveryPixelAgreesWithoutDepthTest) {
  const Size size = GetParam();
  for (const NamedScene& c : sceneCatalog(size.width, size.height, 31337)) {
    SCOPED_TRACE(c.name);
    const TriangleScene& s = c.scene;
    // Exact agreement needs llvmpipe to draw every triangle unclipped.
    ASSERT_EQ(LlvmpipeReference::trianglesClippedByCanvas(s.clipPositions, s.indices, size.width, size.height,
                                                          size.margin),
              0u);
    IdRenderOptions options;
    options.depthTest = false;
    options.margin = size.margin;
    const auto expected = oracle().renderTriangleIds(s.clipPositions, s.indices, size.width, size.height, options);
    const auto actual = renderWithSoftgpu(s.clipPositions, s.indices, size.width, size.height, false);
    expectIdsAgree(c.name, actual, expected, size.width, size.height, 1.0);
  }
}

TEST_P(GeneratedScenes, EveryPixelAgreesWithDepthTestAtRandomDepths) {
  const Size size = GetParam();
  for (const NamedScene& c : sceneCatalog(size.width, size.height, 4242)) {
    SCOPED_TRACE(c.name);
    const TriangleScene s = withFlatRandomDepths(c.scene, 7);
    ASSERT_EQ(LlvmpipeReference::trianglesClippedByCanvas(s.clipPositions, s.indices, size.width, size.height,
                                                          size.margin),
              0u);
    IdRenderOptions options;
    options.depthTest = true;
    options.margin = size.margin;
    const auto expected = oracle().renderTriangleIds(s.clipPositions, s.indices, size.width, size.height, options);
    const auto actual = renderWithSoftgpu(s.clipPositions, s.indices, size.width, size.height, true);
    expectIdsAgree(c.name + "_depth", actual, expected, size.width, size.height, 1.0);
  }
}

// The margin holds the generators' range (W/4 beyond the viewport). 256x256 in a 512x512
// canvas keeps every llvmpipe coordinate exact; 512x256 (canvas 768x512) scales x by 2/3,
// which rounds, but by far less than it takes to move a grid vertex to another snap point.
INSTANTIATE_TEST_SUITE_P(Sizes, GeneratedScenes,
                         ::testing::Values(Size{256, 256, 128}, Size{512, 256, 128}),
                         [](const auto& info) {
                           return std::to_string(info.param.width) + "x" + std::to_string(info.param.height);
                         });

// --- (c): real meshes, projected once on the CPU ------------------------------------------

// The camera of `softgpu render` and lpref's --auto-camera: bounding box center c, r = half
// its diagonal, eye = c + (0, 0, 2.5 r) looking down -z with up +y, fov 45 degrees, near
// 0.1 r, far 10 r. As the view has no rotation, view * p = p - eye. The projection is the
// right-handed perspective with clip z in [0, w] (Vulkan/D3D): z = 0 at near, z = w at far.
mat4 framingViewProjection(const Mesh& mesh, float aspect) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  vec3 lo(kInf), hi(-kInf);
  for (const vec4& p : mesh.positions) {
    lo = vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
    hi = vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
  }
  const vec3 center = (lo + hi) * 0.5f;
  const float r = 0.5f * length(hi - lo);
  const vec3 eye = center + vec3(0.0f, 0.0f, 2.5f * r);
  const float n = 0.1f * r, f = 10.0f * r;
  const float g = 1.0f / std::tan(0.5f * 45.0f * 3.14159265358979f / 180.0f);
  const mat4 view = mat4FromRows(1.0f, 0.0f, 0.0f, -eye.x,  //
                                 0.0f, 1.0f, 0.0f, -eye.y,  //
                                 0.0f, 0.0f, 1.0f, -eye.z,  //
                                 0.0f, 0.0f, 0.0f, 1.0f);
  const mat4 projection = mat4FromRows(g / aspect, 0.0f, 0.0f, 0.0f,      //
                                       0.0f, g, 0.0f, 0.0f,               //
                                       0.0f, 0.0f, f / (n - f), n * f / (n - f),  //
                                       0.0f, 0.0f, -1.0f, 0.0f);
  return projection * view;
}

void expectMeshAgrees(const std::string& label, const Mesh& model, int width, int height) {
  ASSERT_GT(model.triangleCount(), 0u);
  const mat4 viewProjection = framingViewProjection(model, static_cast<float>(width) / static_cast<float>(height));
  // Projected ONCE, in float; both renderers then get the very same clip positions.
  std::vector<std::array<float, 4>> clip;
  clip.reserve(model.positions.size());
  for (const vec4& p : model.positions) {
    const vec4 c = viewProjection * p;
    clip.push_back({c.x, c.y, c.z, c.w});
  }
  // A framed model normally fits the viewport; if a part leaves it, a margin keeps llvmpipe
  // from clipping (and re-snapping) those triangles, as softgpu's guard band does.
  const int margin = LlvmpipeReference::trianglesClippedByCanvas(clip, model.indices, width, height, 0) == 0 ? 0 : 128;
  IdRenderOptions options;
  options.depthTest = true;
  options.margin = margin;
  const auto expected = oracle().renderTriangleIds(clip, model.indices, width, height, options);
  const auto actual = renderWithSoftgpu(clip, model.indices, width, height, true);
  const IdComparison c = compareIds(actual, expected, width);
  ::testing::Test::RecordProperty(label + "_differing_pixels", static_cast<int>(c.differing));
  ::testing::Test::RecordProperty(label + "_covered_pixels", static_cast<int>(c.coveredByEither));
  ASSERT_GT(c.coveredByEither, static_cast<std::size_t>(width) * height / 20) << "the model is barely in view";
  expectIdsAgree(label, actual, expected, width, height, 0.999);
}

TEST(MeshesAgainstLlvmpipe, Teapot) { expectMeshAgrees("teapot", makeTeapot(), 640, 480); }

TEST(MeshesAgainstLlvmpipe, Spot) {
  const std::filesystem::path path = std::filesystem::path(SOFTGPU_TEST_DATA) / "spot.obj";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing (tests/data/spot.obj)";
  expectMeshAgrees("spot", loadObj(path), 640, 480);
}

}  // namespace
}  // namespace softgpu::oracle
