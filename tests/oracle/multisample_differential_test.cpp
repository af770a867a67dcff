// Differential test of softgpu's 4x multisampled coverage against Mesa's llvmpipe: the same
// clip-space triangles drawn white into a 4-sample target by both (softgpu: `MeshRenderer`
// with samples = 4 and its resolve; llvmpipe: a multisample renderbuffer resolved by
// glBlitFramebuffer, see LlvmpipeReference::renderTriangleSampleCoverage), compared as the
// number of covered samples per pixel. Skipped when the context cannot give 4 samples.
//
// Tolerance policy: the scenes are generated on the 1/256 px grid with exact clip positions,
// llvmpipe's 4x positions are the Vulkan standard ones in softgpu's mirrored frame, and both
// apply the top-left rule per sample, so EVERY pixel must agree.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "oracle/llvmpipe_reference.hpp"
#include "oracle/random_triangles.hpp"
#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/mesh.hpp"

namespace softgpu::oracle {
namespace {

constexpr int kSamples = 4;

std::vector<std::uint8_t> softgpuSampleCoverage(const TriangleScene& scene, int width, int height) {
  static Device device;
  Mesh mesh;
  for (const auto& p : scene.clipPositions) mesh.positions.push_back(vec4(p[0], p[1], p[2], p[3]));
  mesh.normals.assign(scene.clipPositions.size(), vec3(0.0f, 0.0f, 1.0f));
  mesh.indices = scene.indices;
  MeshRenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.shading = ShadingMode::Unlit;  // white on black: the resolve gives 255 k / 4
  settings.color = vec3(1.0f);
  settings.background = vec3(0.0f);
  settings.cull = CullMode::None;
  settings.depthTest = false;
  settings.clipSpace = true;
  settings.samples = kSamples;
  MeshRenderer renderer(device, mesh, settings);
  renderer.renderFrame();
  const std::vector<std::uint8_t> rgba = renderer.color().readRGBA8();
  std::vector<std::uint8_t> counts(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < counts.size(); ++i)
    counts[i] = static_cast<std::uint8_t>(std::lround(rgba[4 * i] * kSamples / 255.0));
  return counts;
}

TEST(MultisampleDifferential, FourSampleCoverageMatchesLlvmpipe) {
  constexpr int kW = 128, kH = 128, kMargin = 64;  // canvas 256 x 256: exact window positions
  LlvmpipeReference llvmpipe;
  const struct {
    const char* name;
    TriangleScene scene;
  } scenes[] = {{"random", randomTriangles(kW, kH, 40, 11)},
                {"tiny", tinyTriangles(kW, kH, 300, 12)},
                {"slivers", slivers(kW, kH, 60, 13)},
                {"fans", fans(kW, kH, 6, 9, 14)}};
  for (const auto& [name, scene] : scenes) {
    std::vector<std::uint8_t> want;
    try {
      want = llvmpipe.renderTriangleSampleCoverage(scene.clipPositions, scene.indices, kW, kH, kSamples,
                                                   CoverageRenderOptions{.margin = kMargin});
    } catch (const OracleUnavailable& e) {
      GTEST_SKIP() << e.what();
    }
    ASSERT_EQ(LlvmpipeReference::trianglesClippedByCanvas(scene.clipPositions, scene.indices, kW, kH, kMargin), 0u);
    const std::vector<std::uint8_t> got = softgpuSampleCoverage(scene, kW, kH);
    int differing = 0, partial = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * kW + x;
        partial += want[i] > 0 && want[i] < kSamples;
        if (got[i] != want[i] && ++differing <= 5)
          ADD_FAILURE() << name << ": pixel (" << x << "," << y << ") softgpu " << int(got[i]) << " llvmpipe "
                        << int(want[i]) << " samples";
      }
    EXPECT_EQ(differing, 0) << name;
    EXPECT_GT(partial, 0) << name << ": the scene has no partially covered pixel";
  }
}

}  // namespace
}  // namespace softgpu::oracle
