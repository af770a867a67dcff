// Whole frames of real meshes through MeshRenderer, with the frontend and backend time of
// each frame reported as counters: where a frame's time goes.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/builtin_models.hpp"
#include "softgpu/scene/obj_loader.hpp"
#include "softgpu/texture.hpp"

namespace {

using namespace softgpu;

Mesh benchMesh(const std::string& name) {
  if (name == "teapot") return makeTeapot();
  if (name == "spot") return loadObj(std::filesystem::path(SOFTGPU_TEST_DATA) / "spot.obj");
  return loadObj(std::filesystem::path(SOFTGPU_MODELS_DIR) / (name + ".obj"));
}

/// A 1024x1024 RGBA8 texture with mips (a procedural pattern: the bench reads no image files).
std::shared_ptr<const Texture> benchTexture() {
  auto t = std::make_shared<Texture>(TextureDesc{.format = Format::RGBA8_UNORM, .width = 1024, .height = 1024, .levels = 0});
  std::vector<std::uint8_t> texels(1024 * 1024 * 4);
  for (int y = 0; y < 1024; ++y)
    for (int x = 0; x < 1024; ++x) {
      std::uint8_t* p = &texels[(y * 1024 + x) * 4];
      p[0] = static_cast<std::uint8_t>(((x / 32 + y / 32) & 1) ? 220 : 40);
      p[1] = static_cast<std::uint8_t>(x / 4);
      p[2] = static_cast<std::uint8_t>(y / 4);
      p[3] = 255;
    }
  t->upload(0, 0, std::as_bytes(std::span(texels)));
  t->generateMipmaps();
  return t;
}

void frame(benchmark::State& state, const std::string& model, int width, int height, ShadingMode shading) {
  const Mesh mesh = benchMesh(model);
  Device device(DeviceOptions{.threads = static_cast<int>(state.range(0))});
  MeshRenderSettings s;
  if (shading == ShadingMode::Texture) s.texture = benchTexture();  // trilinear, repeat (the default sampler)
  s.width = width;
  s.height = height;
  s.shading = shading;
  s.camera = frameBounds(computeBounds(mesh));
  MeshRenderer renderer(device, mesh, s);
  renderer.renderFrame();
  double frontend = 0.0, backend = 0.0;
  for (auto _ : state) {
    renderer.renderFrame();
    frontend += renderer.stageTimings().frontendMs;
    backend += renderer.stageTimings().backendMs;
  }
  state.counters["frontend_ms"] = benchmark::Counter(frontend / state.iterations());
  state.counters["backend_ms"] = benchmark::Counter(backend / state.iterations());
  state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
}

BENCHMARK_CAPTURE(frame, teapot_phong_720p, std::string("teapot"), 1280, 720, ShadingMode::Phong)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, spot_phong_1080p, std::string("spot"), 1920, 1080, ShadingMode::Phong)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, spot_texture_1080p, std::string("spot"), 1920, 1080, ShadingMode::Texture)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
