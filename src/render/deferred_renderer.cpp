// LitRenderer: the forward and deferred paths of include/softgpu/render/deferred.hpp on the
// public pipeline API. The deferred frame is two submissions: the geometry pass into the
// G-buffer, then the tiled lighting pass, whose shader reads the G-buffer images directly.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "shading/deferred_shaders.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/render/deferred.hpp"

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

/// Tile rectangles: no vertex input, no culling, no depth, added to the accumulation target
/// (which holds the ambient term).
PipelineState lightState() {
  PipelineState state;
  state.topology = Topology::TriangleList;
  state.cullMode = CullMode::None;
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
  virtual void recordLights(CommandBuffer& commands, const LightPassUniforms& u, const render::LightTile* tiles,
                            const std::uint32_t* lightIndices, int tileSize) const = 0;
};

template <class Model> class ModelPipelines final : public PathPipelines {
 public:
  ModelPipelines(Device& device, const LitRenderSettings& s)
      : geometry_(device.createPipeline<render::GeometryPassShader<Model>>(surfaceState(s.cull, s.reverseZ))),
        forward_(device.createPipeline<render::ForwardShader<Model>>(surfaceState(s.cull, s.reverseZ))),
        lights_(device.createPipeline<render::TiledLightShader<Model>>(lightState())) {}

  void recordGeometry(CommandBuffer& commands, const SurfaceUniforms& u) const override {
    commands.bindPipeline(geometry_);
    commands.setUniforms(render::GeometryPassShader<Model>{u});
  }
  void recordForward(CommandBuffer& commands, const SurfaceUniforms& u, const ViewPointLight* lights,
                     std::uint32_t count) const override {
    commands.bindPipeline(forward_);
    commands.setUniforms(render::ForwardShader<Model>{u, lights, count});
  }
  void recordLights(CommandBuffer& commands, const LightPassUniforms& u, const render::LightTile* tiles,
                    const std::uint32_t* lightIndices, int tileSize) const override {
    commands.bindPipeline(lights_);
    commands.setUniforms(render::TiledLightShader<Model>{u, tiles, lightIndices, tileSize});
  }

 private:
  Pipeline<render::GeometryPassShader<Model>> geometry_;
  Pipeline<render::ForwardShader<Model>> forward_;
  Pipeline<render::TiledLightShader<Model>> lights_;
};

std::unique_ptr<PathPipelines> makePipelines(Device& device, const LitRenderSettings& s) {
  switch (s.model) {
    case LightingModel::BlinnPhong: return std::make_unique<ModelPipelines<render::BlinnPhongLighting>>(device, s);
  }
  throw ApiError("LitRenderer: unknown lighting model " + std::to_string(static_cast<int>(s.model)));
}

}  // namespace

struct LitRenderer::Impl {
  Device& device;
  LitRenderSettings settings;
  GBuffer gbuffer;
  Image color;
  std::unique_ptr<PathPipelines> pipelines;
  std::vector<ViewPointLight> viewLights;
  /// Light binning of the deferred path: per tile of kTileSize pixels, the lights whose
  /// screen rectangle touches it (a counting sort into lightIndices), and the tiles with any.
  static constexpr int kTileSize = 16;
  int tilesX = 0, tilesY = 0;
  std::vector<std::uint32_t> tileCounts, tileOffsets, lightIndices;
  std::vector<render::LightTile> litTiles;
  struct TileRange {
    int x0, y0, x1, y1;  ///< tiles [x0, x1) x [y0, y1)
  };
  std::vector<TileRange> lightTiles;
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
    pipelines = makePipelines(device, s);
    tilesX = (s.width + kTileSize - 1) / kTileSize;
    tilesY = (s.height + kTileSize - 1) / kTileSize;
    tileCounts.resize(static_cast<std::size_t>(tilesX) * tilesY);
    tileOffsets.resize(tileCounts.size());
  }

  /// The tiles a light's screen rectangle touches (empty when it is wholly off screen).
  TileRange tilesOf(const ViewPointLight& l, const mat4& projection) const {
    const render::LightRect r = render::lightRect(l, projection, settings.reverseZ);
    if (!(r.x1 >= r.x0 && r.y1 >= r.y0)) return {0, 0, 0, 0};
    const float w = float(settings.width), h = float(settings.height);
    // NDC to pixels (y down), widened to whole pixels.
    const int px0 = std::max(0, int(std::floor((r.x0 + 1.0f) * 0.5f * w)));
    const int px1 = std::min(settings.width, int(std::ceil((r.x1 + 1.0f) * 0.5f * w)));
    const int py0 = std::max(0, int(std::floor((1.0f - r.y1) * 0.5f * h)));
    const int py1 = std::min(settings.height, int(std::ceil((1.0f - r.y0) * 0.5f * h)));
    if (px1 <= px0 || py1 <= py0) return {0, 0, 0, 0};
    return {px0 / kTileSize, py0 / kTileSize, (px1 - 1) / kTileSize + 1, (py1 - 1) / kTileSize + 1};
  }

  /// Bins the view-space lights to tiles; fills lightIndices and litTiles.
  void binLights(const mat4& projection) {
    std::fill(tileCounts.begin(), tileCounts.end(), 0u);
    lightTiles.resize(viewLights.size());
    for (std::size_t i = 0; i < viewLights.size(); ++i) {
      const TileRange t = lightTiles[i] = tilesOf(viewLights[i], projection);
      for (int ty = t.y0; ty < t.y1; ++ty)
        for (int tx = t.x0; tx < t.x1; ++tx) ++tileCounts[static_cast<std::size_t>(ty) * tilesX + tx];
    }
    std::uint32_t total = 0;
    litTiles.clear();
    for (int ty = 0; ty < tilesY; ++ty)
      for (int tx = 0; tx < tilesX; ++tx) {
        const std::size_t k = static_cast<std::size_t>(ty) * tilesX + tx;
        tileOffsets[k] = total;
        if (tileCounts[k] > 0) litTiles.push_back({tx * kTileSize, ty * kTileSize, total, tileCounts[k]});
        total += tileCounts[k];
      }
    lightIndices.resize(total);
    for (std::size_t i = 0; i < viewLights.size(); ++i) {
      const TileRange& t = lightTiles[i];
      for (int ty = t.y0; ty < t.y1; ++ty)
        for (int tx = t.x0; tx < t.x1; ++tx)
          lightIndices[tileOffsets[static_cast<std::size_t>(ty) * tilesX + tx]++] = static_cast<std::uint32_t>(i);
    }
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

    binLights(camera.projection);
    if (litTiles.empty()) return;
    LightPassUniforms u;
    u.projection = camera.projection;
    u.inverseProjection = mat4(inverse(dmat4(camera.projection)));
    u.viewportSize = {float(settings.width), float(settings.height)};
    u.reverseZ = settings.reverseZ;
    u.lights = viewLights.data();
    u.albedo = &gbuffer.albedo;
    u.normal = &gbuffer.normal;
    u.material = &gbuffer.material;
    u.depth = &gbuffer.depth;
    commands.reset();
    commands.beginRendering(RenderTarget::of(&color));
    pipelines->recordLights(commands, u, litTiles.data(), lightIndices.data(), kTileSize);
    commands.draw(6 * static_cast<std::uint32_t>(litTiles.size()));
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
