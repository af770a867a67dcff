// MeshRenderSettings::keepDepth through the public API: off, the frame's color is the same
// byte for byte, and the depth buffer is not written back (StoreOp::DontCare), with one sample
// and with 4x MSAA (whose depth resolve is then skipped too). SceneRenderer's is tested in
// scene_renderer_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace softgpu::render {
namespace {

constexpr int kW = 160, kH = 96;

struct Frame {
  std::vector<std::uint8_t> color;
  std::vector<float> depth;
};

/// Depth values other than `value`.
std::size_t differing(const std::vector<float>& depth, float value) {
  return static_cast<std::size_t>(std::count_if(depth.begin(), depth.end(), [&](float d) { return d != value; }));
}

Frame meshFrame(Device& device, const Mesh& mesh, bool keepDepth, int samples) {
  MeshRenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.samples = samples;
  settings.keepDepth = keepDepth;
  settings.camera = frameBounds(computeBounds(mesh));
  MeshRenderer renderer(device, mesh, settings);
  renderer.renderFrame();
  return {renderer.color().readRGBA8(), renderer.depth().readFloats()};
}

TEST(KeepDepth, MeshRendererWithoutDepthDrawsTheSameColor) {
  const Mesh mesh = makeTeapot(6);
  Device device(DeviceOptions{.threads = 2});
  for (const int samples : {1, 4}) {
    SCOPED_TRACE(samples);
    const Frame kept = meshFrame(device, mesh, true, samples), dropped = meshFrame(device, mesh, false, samples);
    EXPECT_EQ(dropped.color, kept.color);
    EXPECT_GT(differing(kept.depth, 1.0f), 1000u);  // the teapot's depths, below the clear value 1
    // The new renderer's depth image was never written: still the zeros it was made with.
    EXPECT_EQ(differing(dropped.depth, 0.0f), 0u);
  }
}

}  // namespace
}  // namespace softgpu::render
