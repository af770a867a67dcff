// Steady-state frames allocate nothing from the heap: frame memory comes from arenas and
// containers that keep their capacity (DESIGN.md, "Performance model"). Counted by replacing
// the global operator new for this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "softgpu/device.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace {
std::atomic<long> gAllocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++gAllocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  ++gAllocations;
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace softgpu {
namespace {

long allocationsDuring(MeshRenderer& renderer, int frames) {
  const long before = gAllocations.load();
  for (int i = 0; i < frames; ++i) renderer.renderFrame();
  return gAllocations.load() - before;
}

TEST(PipelineAllocation, SteadyStateFramesDoNotAllocate) {
  for (const int threads : {1, 2}) {
    for (const ShadingMode mode : {ShadingMode::Phong, ShadingMode::Id, ShadingMode::Gouraud}) {
      for (const int samples : {1, 4}) {  // 4: multisampled rendering and its resolve
        Device device(DeviceOptions{.threads = threads});
        const Mesh mesh = makeTeapot(8);
        MeshRenderSettings settings;
        settings.width = 320;
        settings.height = 200;
        settings.shading = mode;
        settings.samples = samples;
        settings.camera = frameBounds(computeBounds(mesh));
        MeshRenderer renderer(device, mesh, settings);
        allocationsDuring(renderer, 3);  // warm-up: arenas, bins and command storage grow here
        EXPECT_EQ(allocationsDuring(renderer, 5), 0)
            << "threads " << threads << ", mode " << shadingModeName(mode) << ", samples " << samples;
      }
    }
  }
}

}  // namespace
}  // namespace softgpu
