// The glTF id mode against llvmpipe: DamagedHelmet.gltf rendered by SceneRenderer with
// --shading id (triangles numbered in the depth-first walk of the default scene) against
// damaged-helmet.obj (the same mesh with its node transform applied, triangles in the same
// order) drawn by llvmpipe exactly as `lpref mesh --obj ... --shading id` draws it: lookAtRH
// and perspectiveRH_NO built in double, used as float, clip z in [-w, w], depth test less.
// The camera is lpref's auto camera for the OBJ (../shared/models/README.md), given to both.
//
// Tolerance: the two sides transform slightly different floats (the glTF's positions times
// the node's rotation matrix in float, the OBJ's positions rotated in double and printed),
// so a vertex may snap to a neighbouring 1/256 px grid point, and the depth buffers differ
// (reverse-Z D32F here, D24 there). Both can only move pixels whose center lies next to an
// edge between two triangles (or the silhouette), so every differing pixel must touch a
// pixel of another id in one of the images, and they must be few: at most 0.1% of the
// covered pixels (measured at 640x480: 3 of 48162 covered pixels differ, all at edges).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <numbers>

#include "oracle/llvmpipe_reference.hpp"
#include "softgpu/device.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/render/scene_renderer.hpp"
#include "softgpu/scene/obj_loader.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace softgpu::oracle {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 640, kHeight = 480;

// lpref's auto camera for damaged-helmet.obj, as ../shared/models/README.md prints it.
const Camera kHelmetCamera{{-0.00248157978f, 1.05202198e-05f, 3.92437985f},
                           {-0.00248157978f, 1.05202198e-05f, -0.187155008f},
                           {0.0f, 1.0f, 0.0f},
                           45.0f,
                           0.164461394f,
                           16.4461394f};

std::uint32_t idAt(const Image& image, int x, int y) {
  const std::byte* p = image.texel(x, y);
  return std::to_integer<std::uint32_t>(p[0]) << 16 | std::to_integer<std::uint32_t>(p[1]) << 8 |
         std::to_integer<std::uint32_t>(p[2]);
}

/// Whether pixel (x, y) of `ids` has a 4-neighbour with another id.
bool nextToAnEdge(const std::vector<std::uint32_t>& ids, int x, int y) {
  const std::uint32_t id = ids[static_cast<std::size_t>(y) * kWidth + x];
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int nx = x + dx[k], ny = y + dy[k];
    if (nx < 0 || ny < 0 || nx >= kWidth || ny >= kHeight) continue;
    if (ids[static_cast<std::size_t>(ny) * kWidth + nx] != id) return true;
  }
  return false;
}

TEST(SceneIdAgainstLlvmpipe, DamagedHelmetGltfMatchesTheObjInLlvmpipe) {
  const fs::path models = SOFTGPU_SHARED_MODELS;
  const fs::path gltf = models / "gltf/DamagedHelmet/DamagedHelmet.gltf", obj = models / "damaged-helmet.obj";
  if (!fs::exists(gltf) || !fs::exists(obj)) GTEST_SKIP() << "no shared models at " << models;

  // softgpu: the scene renderer's id mode on the glTF.
  const scene::Scene helmet = scene::loadGltf(gltf);
  Device device;
  render::SceneRenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.shading = ShadingMode::Id;
  render::SceneRenderer renderer(device, helmet, settings);
  renderer.renderFrame(render::lookAtViewCamera(kHelmetCamera));
  std::vector<std::uint32_t> actual(static_cast<std::size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) actual[static_cast<std::size_t>(y) * kWidth + x] = idAt(renderer.color(), x, y);

  // llvmpipe: the OBJ through lpref's transforms.
  const Mesh mesh = loadObj(obj);
  ASSERT_EQ(mesh.triangleCount(), renderer.sceneStatistics().triangles) << "the two files should hold the same triangles";
  const Camera& c = kHelmetCamera;
  const dmat4 view = lookAt(dvec3(c.eye), dvec3(c.target), dvec3(c.up));
  const dmat4 proj = perspective<double>(c.fovYDegrees * std::numbers::pi / 180.0, double(kWidth) / kHeight, c.zNear,
                                         c.zFar, ClipDepthRange::MinusOneToOne);
  const mat4 modelView(view), projection(proj);
  std::vector<ClipPosition> clip;
  for (const vec4& p : mesh.positions) {
    const vec4 q = projection * (modelView * vec4{p.xyz(), 1.0f});
    clip.push_back({q.x, q.y, q.z, q.w});
  }
  LlvmpipeReference llvmpipe;
  IdRenderOptions options;
  options.clipDepth = ClipDepthRange::MinusOneToOne;
  options.margin = LlvmpipeReference::trianglesClippedByCanvas(clip, mesh.indices, kWidth, kHeight, 0) == 0 ? 0 : 128;
  std::vector<std::uint32_t> expected;
  try {
    expected = llvmpipe.renderTriangleIds(clip, mesh.indices, kWidth, kHeight, options);
  } catch (const OracleUnavailable& e) {
    GTEST_SKIP() << e.what();
  }

  std::size_t covered = 0, differing = 0, awayFromEdges = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kWidth + x;
      covered += actual[i] != 0 || expected[i] != 0;
      if (actual[i] == expected[i]) continue;
      ++differing;
      if (!nextToAnEdge(actual, x, y) && !nextToAnEdge(expected, x, y)) {
        if (++awayFromEdges <= 5)
          ADD_FAILURE() << "pixel (" << x << "," << y << ") away from any edge: softgpu " << actual[i] << ", llvmpipe "
                        << expected[i];
      }
    }
  RecordProperty("covered_pixels", static_cast<int>(covered));
  RecordProperty("differing_pixels", static_cast<int>(differing));
  std::cout << "helmet id: " << differing << " of " << covered << " covered pixels differ\n";
  ASSERT_GT(covered, static_cast<std::size_t>(kWidth) * kHeight / 10) << "the helmet is barely in view";
  EXPECT_EQ(awayFromEdges, 0u);
  EXPECT_LE(differing, covered / 1000) << differing << " of " << covered << " covered pixels differ";
}

}  // namespace
}  // namespace softgpu::oracle
