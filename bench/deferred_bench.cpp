// Forward against deferred shading under 1 to 1024 point lights (issue 6, "Render paths"):
// an 8x8 grid of spheres on a plane at 1920x1080 through LitRenderer, both paths, every
// light count; docs/performance.md has the crossover. Alternate the runs and take medians:
//   build/bench/softgpu_bench --benchmark_filter=LitPath --benchmark_repetitions=5
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// (one command line).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <numbers>
#include <vector>

#include "softgpu/device.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace {

using namespace softgpu;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr float kLightRange = 3.0f;

struct GpuMesh {
  Buffer vertices, indices;
  std::uint32_t indexCount = 0;
};

GpuMesh upload(const Mesh& mesh) {
  std::vector<LitVertex> v(mesh.positions.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {mesh.positions[i], mesh.normals[i], vec2{0.0f}};
  return {Buffer::fromVector(v), Buffer::fromVector(mesh.indices), static_cast<std::uint32_t>(mesh.indices.size())};
}

/// The plane (30 x 30) and an 8 x 8 grid of spheres of radius 0.7, 3 apart; the camera
/// looks down on it at about 35 degrees so the scene fills the frame.
struct LightsScene {
  GpuMesh plane = upload(makePlane(16)), sphere = upload(makeUvSphere(48, 24));
  std::vector<LitDraw> draws;
  LitCamera camera;

  LightsScene() {
    draws.push_back({&plane.vertices, &plane.indices, plane.indexCount, scale(vec3{30.0f, 1.0f, 30.0f}),
                     {vec3{0.7f}, 0.2f, 0.5f, 0.0f}});
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        draws.push_back({&sphere.vertices, &sphere.indices, sphere.indexCount,
                         translate(vec3{-10.5f + 3.0f * i, 0.7f, -10.5f + 3.0f * j}) * scale(vec3{0.7f}),
                         {vec3{0.3f + 0.08f * i, 0.8f - 0.07f * j, 0.5f}, 0.5f, 0.3f, 0.0f}});
    camera.view = mat4(lookAt(dvec3{0.0, 12.0, 18.0}, dvec3{0.0, 0.0, -1.0}, dvec3{0.0, 1.0, 0.0}));
    camera.projection = mat4(perspective(50.0 * std::numbers::pi / 180.0, double(kWidth) / kHeight, 0.5, 100.0,
                                         ClipDepthRange::ZeroToOne));
  }
};

/// `count` lights of range kLightRange spread over the scene from a fixed-seed generator.
std::vector<PointLight> makeLights(int count) {
  std::uint32_t seed = 12345u;
  const auto next = [&] {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) * (1.0f / 16777216.0f);
  };
  std::vector<PointLight> lights(static_cast<std::size_t>(count));
  for (PointLight& l : lights) {
    l.position = {-13.0f + 26.0f * next(), 0.3f + 2.2f * next(), -13.0f + 26.0f * next()};
    l.color = {0.3f + 0.7f * next(), 0.3f + 0.7f * next(), 0.3f + 0.7f * next()};
    l.range = kLightRange;
  }
  return lights;
}

/// range(0): 0 forward, 1 deferred; range(1): light count.
void LitPath(benchmark::State& state) {
  static const LightsScene scene;
  const std::vector<PointLight> lights = makeLights(static_cast<int>(state.range(1)));
  static Device device;  // one per core, shared by every run
  LitRenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.path = state.range(0) == 0 ? RenderPath::Forward : RenderPath::Deferred;
  LitRenderer renderer(device, s);
  renderer.render(scene.camera, scene.draws, lights);  // warm: first-touch of the targets
  for (auto _ : state) renderer.render(scene.camera, scene.draws, lights);
  state.counters["fragments"] = static_cast<double>(renderer.fragmentsShaded());
  state.SetLabel(state.range(0) == 0 ? "forward" : "deferred");
}

BENCHMARK(LitPath)
    ->ArgNames({"deferred", "lights"})
    ->ArgsProduct({{0, 1}, {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
