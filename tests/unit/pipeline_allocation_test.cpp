// Steady-state frames allocate nothing from the heap: frame memory comes from arenas and
// containers that keep their capacity (DESIGN.md, "Performance model"). Counted by replacing
// the global operator new for this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "softgpu/command_buffer.hpp"
#include "softgpu/device.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/render/motion_blur.hpp"
#include "softgpu/scene/builtin_models.hpp"

namespace {
std::atomic<long> gAllocations{0};

// Every replaceable form of new is replaced, the nothrow ones too (std::stable_sort's temporary
// buffer uses them): a form left to the runtime would be freed here by a mismatched free().
// g++ 12, inlining these into gtest's `new TestClass` in the sanitizer builds, sees free() on
// memory from operator new and warns; both are this file's, taking the C allocator's memory.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* countedAllocate(std::size_t size, std::size_t align) noexcept {
  ++gAllocations;
  if (align <= alignof(std::max_align_t)) return std::malloc(size ? size : 1);
  return std::aligned_alloc(align, (size + align - 1) / align * align);
}
void* countedAllocateOrThrow(std::size_t size, std::size_t align) {
  if (void* p = countedAllocate(size, align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return countedAllocateOrThrow(size, 0); }
void* operator new[](std::size_t size) { return countedAllocateOrThrow(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return countedAllocateOrThrow(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return countedAllocateOrThrow(size, std::size_t(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return countedAllocate(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return countedAllocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAllocate(size, std::size_t(a));
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAllocate(size, std::size_t(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace softgpu {
namespace {

long allocationsDuring(MeshRenderer& renderer, int frames) {
  const long before = gAllocations.load();
  for (int i = 0; i < frames; ++i) renderer.renderFrame();
  return gAllocations.load() - before;
}

TEST(PipelineAllocation, SteadyStateFramesDoNotAllocate) {
  for (const int threads : {1, 2}) {
    for (const ShadingMode mode : {ShadingMode::Phong, ShadingMode::Id, ShadingMode::Gouraud, ShadingMode::Texture}) {
      for (const int samples : {1, 4}) {  // 4: multisampled rendering and its resolve
        Device device(DeviceOptions{.threads = threads});
        const Mesh mesh = makeTeapot(8);
        MeshRenderSettings settings;
        if (mode == ShadingMode::Texture) {  // trilinear sampling of a mipmapped texture
          auto texture = std::make_shared<Texture>(TextureDesc{.width = 64, .height = 64, .levels = 0});
          texture->generateMipmaps();
          settings.texture = texture;
        }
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

TEST(PipelineAllocation, LitRendererAndMotionBlurFramesDoNotAllocate) {
  const Mesh mesh = makeUvSphere(16, 8);
  std::vector<LitVertex> vertices;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) vertices.push_back({mesh.positions[i], mesh.normals[i], {}});
  const Buffer vb = Buffer::fromVector(vertices), ib = Buffer::fromVector(mesh.indices);
  const std::vector<LitDraw> draws = {{&vb, &ib, static_cast<std::uint32_t>(mesh.indices.size()), translate(vec3{0.0f, 0.0f, -3.0f}), {}}};
  std::vector<PointLight> lights;
  for (int i = 0; i < 8; ++i) lights.push_back({vec3{-1.0f + 0.3f * i, 0.5f, -2.0f}, vec3{1.0f}, 1.5f});
  LitCamera camera;
  camera.projection = perspective(1.0f, 1.6f, 0.5f, 20.0f, ClipDepthRange::ZeroToOne);
  for (const RenderPath path : {RenderPath::Forward, RenderPath::Deferred}) {
    Device device(DeviceOptions{.threads = 2});
    LitRenderSettings settings;
    settings.width = 160;
    settings.height = 100;
    settings.path = path;
    LitRenderer renderer(device, settings);
    MotionBlur blur(160, 100, {5, 0.1});
    const auto frame = [&] {
      blur.render(0.0, [&](double t) -> const Image& {
        camera.view = translate(vec3{float(t), 0.0f, 0.0f});
        renderer.render(camera, draws, lights);
        return renderer.color();
      });
    };
    for (int i = 0; i < 3; ++i) frame();  // warm-up
    const long before = gAllocations.load();
    for (int i = 0; i < 3; ++i) frame();
    EXPECT_EQ(gAllocations.load() - before, 0) << "path " << int(path);
  }
}

TEST(PipelineAllocation, PolygonModesDoNotAllocate) {
  for (const PolygonMode mode : {PolygonMode::Line, PolygonMode::Point}) {
    Device device(DeviceOptions{.threads = 2});
    const Mesh mesh = makeTeapot(8);
    MeshRenderSettings settings;
    settings.width = 320;
    settings.height = 200;
    settings.polygonMode = mode;
    settings.lineWidth = 2.5f;
    settings.pointSize = 3.0f;
    settings.camera = frameBounds(computeBounds(mesh));
    MeshRenderer renderer(device, mesh, settings);
    allocationsDuring(renderer, 3);
    EXPECT_EQ(allocationsDuring(renderer, 5), 0) << (mode == PolygonMode::Line ? "line" : "point");
  }
}

/// Writes the instance index as the viewport index.
struct ViewportPerInstance {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip, VertexBuiltins& builtins) const {
    clip = in.attribute(0);
    builtins.viewportIndex = in.instanceIndex;
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(1.0f), F(1.0f), F(1.0f)};
  }
};

TEST(PipelineAllocation, RestartIndirectAndViewportsDoNotAllocate) {
  Device device(DeviceOptions{.threads = 2});
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(vec4), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, 0}};
  state.topology = Topology::TriangleStrip;
  state.primitiveRestartEnable = true;
  state.viewports = {{0, 0, 64, 64, 0, 1}, {64, 0, 64, 64, 0, 1}};
  const auto pipeline = device.createPipeline<ViewportPerInstance>(state);
  std::vector<vec4> vertices;
  std::vector<std::uint32_t> indices;
  for (int i = 0; i < 6000; ++i) {
    vertices.push_back({-1.0f + 2.0f * float(i / 2) / 3000.0f, (i % 2) ? 0.5f : -0.5f, 0.5f, 1.0f});
    indices.push_back(i % 700 == 699 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(i));
  }
  const Buffer vb = Buffer::fromVector(vertices), ib = Buffer::fromVector(indices);
  const DrawIndexedIndirectCommand params{static_cast<std::uint32_t>(indices.size()), 2, 0, 0, 0};
  const Buffer indirect = Buffer::fromSpan(std::span(&params, 1));
  Image color(Format::RGBA8_UNORM, 128, 64);
  CommandBuffer commands;
  const auto frames = [&](int n) {
    const long before = gAllocations.load();
    for (int i = 0; i < n; ++i) {
      commands.reset();
      commands.beginRendering(RenderTarget::of(&color));
      commands.bindPipeline(pipeline);
      commands.bindVertexBuffer(0, vb);
      commands.bindIndexBuffer(ib, IndexType::U32);
      commands.drawIndexedIndirect(indirect, 0);
      commands.endRendering();
      device.queue().submit(commands).wait();
    }
    return gAllocations.load() - before;
  };
  frames(3);
  EXPECT_EQ(frames(5), 0);
}

}  // namespace
}  // namespace softgpu
