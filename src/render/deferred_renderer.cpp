// LitRenderer: the forward and deferred paths of include/softgpu/render/deferred.hpp on the
// public pipeline API. The deferred frame is two submissions: the geometry pass into the
// G-buffer, then (after uploading the G-buffer images as textures) the lighting pass.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "shading/deferred_shaders.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/render/deferred.hpp"
#include "softgpu/texture.hpp"

namespace softgpu {

namespace {

using render::LightPassUniforms;
using render::SurfaceUniforms;
using render::ViewPointLight;

PipelineState surfaceState(CullMode cull, bool reverseZ) {
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(LitVertex), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, offsetof(LitVertex, position)},
                                   {1, 0, VertexFormat::Float3, offsetof(LitVertex, normal)},
                                   {2, 0, VertexFormat::Float2, offsetof(LitVertex, uv)}};
  state.topology = Topology::TriangleList;
  state.cullMode = cull;
  state.depth = {true, true, reverseZ ? CompareOp::Greater : CompareOp::Less};
  return state;
}

/// Light rectangles: no vertex input, no culling, additive, depth-tested (not written)
/// against the G-buffer depth at the sphere's nearest depth.
PipelineState lightState(bool reverseZ) {
  PipelineState state;
  state.topology = Topology::TriangleList;
  state.cullMode = CullMode::None;
  state.depth = {true, false, reverseZ ? CompareOp::GreaterOrEqual : CompareOp::LessOrEqual};
  state.colorBlend.attachments[0] = ColorBlendAttachment::additive();
  return state;
}

/// The pipelines of one lighting model; the renderer holds the one its settings name.
class PathPipelines {
 public:
  virtual ~PathPipelines() = default;
  virtual void recordGeometry(CommandBuffer& commands, const SurfaceUniforms& u) const = 0;
  virtual void recordForward(CommandBuffer& commands, const SurfaceUniforms& u, const ViewPointLight* lights,
                             std::uint32_t count) const = 0;
  virtual void recordLights(CommandBuffer& commands, const LightPassUniforms& u) const = 0;
};

template <class Model> class ModelPipelines final : public PathPipelines {
 public:
  ModelPipelines(Device& device, const LitRenderSettings& s)
      : geometry_(device.createPipeline<render::GeometryPassShader<Model>>(surfaceState(s.cull, s.reverseZ))),
        forward_(device.createPipeline<render::ForwardShader<Model>>(surfaceState(s.cull, s.reverseZ))),
        lights_(device.createPipeline<render::LightVolumeShader<Model>>(lightState(s.reverseZ))) {}

  void recordGeometry(CommandBuffer& commands, const SurfaceUniforms& u) const override {
    commands.bindPipeline(geometry_);
    commands.setUniforms(render::GeometryPassShader<Model>{u});
  }
  void recordForward(CommandBuffer& commands, const SurfaceUniforms& u, const ViewPointLight* lights,
                     std::uint32_t count) const override {
    commands.bindPipeline(forward_);
    commands.setUniforms(render::ForwardShader<Model>{u, lights, count});
  }
  void recordLights(CommandBuffer& commands, const LightPassUniforms& u) const override {
    commands.bindPipeline(lights_);
    commands.setUniforms(render::LightVolumeShader<Model>{u});
  }

 private:
  Pipeline<render::GeometryPassShader<Model>> geometry_;
  Pipeline<render::ForwardShader<Model>> forward_;
  Pipeline<render::LightVolumeShader<Model>> lights_;
};

std::unique_ptr<PathPipelines> makePipelines(Device& device, const LitRenderSettings& s) {
  switch (s.model) {
    case LightingModel::BlinnPhong: return std::make_unique<ModelPipelines<render::BlinnPhongLighting>>(device, s);
  }
  throw ApiError("LitRenderer: unknown lighting model " + std::to_string(static_cast<int>(s.model)));
}

/// A texture the lighting pass reads a G-buffer image through: linear rows, so an upload
/// is one memcpy per row.
Texture gbufferTexture(Format format, int width, int height) {
  TextureDesc d;
  d.format = format;
  d.width = width;
  d.height = height;
  d.layout = TextureLayout::Linear;
  return Texture(d);
}

}  // namespace

struct LitRenderer::Impl {
  Device& device;
  LitRenderSettings settings;
  GBuffer gbuffer;
  Image color;
  Texture albedoTexture, normalTexture, materialTexture, depthTexture;
  std::unique_ptr<PathPipelines> pipelines;
  std::vector<ViewPointLight> viewLights;
  CommandBuffer commands;
  std::uint64_t fragments = 0;

  Impl(Device& d, const LitRenderSettings& s) : device(d), settings(s) {
    if (s.path != RenderPath::Forward && s.path != RenderPath::Deferred)
      throw ApiError("LitRenderer: unknown render path " + std::to_string(static_cast<int>(s.path)));
    color = Image(Format::RGBA32_FLOAT, s.width, s.height);
    gbuffer.albedo = Image(Format::RGBA8_UNORM, s.width, s.height);
    gbuffer.normal = Image(Format::RGBA8_UNORM, s.width, s.height);
    gbuffer.material = Image(Format::RGBA8_UNORM, s.width, s.height);
    gbuffer.depth = Image(Format::D32_FLOAT, s.width, s.height);
    if (s.path == RenderPath::Deferred) {
      albedoTexture = gbufferTexture(Format::RGBA8_UNORM, s.width, s.height);
      normalTexture = gbufferTexture(Format::RGBA8_UNORM, s.width, s.height);
      materialTexture = gbufferTexture(Format::RGBA8_UNORM, s.width, s.height);
      depthTexture = gbufferTexture(Format::D32_FLOAT, s.width, s.height);
    }
    pipelines = makePipelines(device, s);
  }

  float clearDepth() const { return settings.reverseZ ? 0.0f : 1.0f; }

  static void validate(std::span<const LitDraw> draws, std::span<const PointLight> lights) {
    for (std::size_t i = 0; i < draws.size(); ++i) {
      const LitDraw& d = draws[i];
      if (d.vertices == nullptr || d.indices == nullptr)
        throw ApiError("LitRenderer: draw " + std::to_string(i) + " has no vertex or index buffer");
      if (d.indexCount % 3 != 0 || std::size_t(d.indexCount) * 4 > d.indices->size())
        throw ApiError("LitRenderer: draw " + std::to_string(i) + " index count " + std::to_string(d.indexCount) +
                       " is not a multiple of 3 or exceeds its index buffer");
    }
    for (std::size_t i = 0; i < lights.size(); ++i)
      if (!(std::isfinite(lights[i].range) && lights[i].range > 0.0f))
        throw ApiError("LitRenderer: light " + std::to_string(i) + " range " + std::to_string(lights[i].range) +
                       " is not finite and positive");
  }

  void recordDraws(const LitCamera& camera, std::span<const LitDraw> draws, bool forward) {
    for (const LitDraw& d : draws) {
      SurfaceUniforms u;
      const mat4 modelView = camera.view * d.model;
      u.modelView = modelView;
      u.modelViewProjection = camera.projection * modelView;
      u.normalMatrix = normalMatrix(modelView);
      u.material = d.material;
      u.ambient = settings.ambient;
      if (forward) pipelines->recordForward(commands, u, viewLights.data(), static_cast<std::uint32_t>(viewLights.size()));
      else pipelines->recordGeometry(commands, u);
      commands.bindVertexBuffer(0, *d.vertices);
      commands.bindIndexBuffer(*d.indices, IndexType::U32);
      commands.drawIndexed(d.indexCount);
    }
  }

  std::uint64_t submit() {
    const Fence fence = device.queue().submit(commands);
    fence.wait();
    std::uint64_t n = 0;
    for (const PipelineStatistics& s : fence.drawStatistics()) n += s.fragmentsShaded;
    return n;
  }

  void render(const LitCamera& camera, std::span<const LitDraw> draws, std::span<const PointLight> lights) {
    validate(draws, lights);
    viewLights.resize(lights.size());
    for (std::size_t i = 0; i < lights.size(); ++i)
      viewLights[i] = {(camera.view * vec4{lights[i].position, 1.0f}).xyz(), lights[i].color, lights[i].range};

    ClearValues clear;
    clear.depth = clearDepth();
    commands.reset();
    if (settings.path == RenderPath::Forward) {
      clear.color[0] = settings.background;
      commands.beginRendering(RenderTarget::of(&color, &gbuffer.depth), clear);
      recordDraws(camera, draws, true);
      commands.endRendering();
      fragments = submit();
      return;
    }

    RenderTarget target;
    target.color = {&gbuffer.albedo, &gbuffer.normal, &gbuffer.material, &color};
    target.colorCount = 4;
    target.depth = &gbuffer.depth;
    clear.color[0] = vec4{0.0f};
    clear.color[1] = vec4{0.0f};
    clear.color[2] = vec4{0.0f};
    clear.color[3] = settings.background;
    commands.beginRendering(target, clear);
    recordDraws(camera, draws, false);
    commands.endRendering();
    fragments = submit();

    if (lights.empty()) return;
    albedoTexture.upload(0, 0, gbuffer.albedo);
    normalTexture.upload(0, 0, gbuffer.normal);
    materialTexture.upload(0, 0, gbuffer.material);
    depthTexture.upload(0, 0, gbuffer.depth);
    const Sampler sampler{SamplerState{}};
    LightPassUniforms u;
    u.projection = camera.projection;
    u.inverseProjection = mat4(inverse(dmat4(camera.projection)));
    u.viewportSize = {float(settings.width), float(settings.height)};
    u.reverseZ = settings.reverseZ;
    u.lights = viewLights.data();
    u.albedo = SampledTexture(albedoTexture, sampler);
    u.normal = SampledTexture(normalTexture, sampler);
    u.material = SampledTexture(materialTexture, sampler);
    u.depth = SampledTexture(depthTexture, sampler);
    commands.reset();
    commands.beginRendering(RenderTarget::of(&color, &gbuffer.depth));
    pipelines->recordLights(commands, u);
    commands.draw(6, static_cast<std::uint32_t>(viewLights.size()));
    commands.endRendering();
    fragments += submit();
  }
};

LitRenderer::LitRenderer(Device& device, const LitRenderSettings& settings)
    : impl_(std::make_unique<Impl>(device, settings)) {}
LitRenderer::~LitRenderer() = default;
void LitRenderer::render(const LitCamera& camera, std::span<const LitDraw> draws, std::span<const PointLight> lights) {
  impl_->render(camera, draws, lights);
}
const Image& LitRenderer::color() const { return impl_->color; }
const Image& LitRenderer::depth() const { return impl_->gbuffer.depth; }
const GBuffer& LitRenderer::gbuffer() const { return impl_->gbuffer; }
const LitRenderSettings& LitRenderer::settings() const { return impl_->settings; }
std::uint64_t LitRenderer::fragmentsShaded() const { return impl_->fragments; }

}  // namespace softgpu
