// MeshRenderer: a mesh's buffers, one pipeline for the chosen shading mode, and a frame
// recorded on the public API (see include/softgpu/render/mesh_renderer.hpp).
#include "softgpu/render/mesh_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "name_table.hpp"
#include "shading/mesh_shaders.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/math/projection.hpp"

namespace softgpu {

namespace {

constexpr NameTable<ShadingMode, 8> kModeNames{{
    {"phong", ShadingMode::Phong},
    {"gouraud", ShadingMode::Gouraud},
    {"flat", ShadingMode::Flat},
    {"unlit", ShadingMode::Unlit},
    {"normal", ShadingMode::Normal},
    {"depth", ShadingMode::Depth},
    {"id", ShadingMode::Id},
    {"texture", ShadingMode::Texture},
}};

/// The draw of one shading mode: a pipeline for its shader type and the uniforms to set.
class ModeDraw {
 public:
  virtual ~ModeDraw() = default;
  virtual void record(CommandBuffer& commands, const render::MeshUniforms& uniforms) const = 0;
};

template <Shader S> class ShaderDraw final : public ModeDraw {
 public:
  ShaderDraw(Device& device, const PipelineState& state) : pipeline_(device.createPipeline<S>(state)) {}
  void record(CommandBuffer& commands, const render::MeshUniforms& uniforms) const override {
    commands.bindPipeline(pipeline_);
    commands.setUniforms(S{uniforms});
  }

 private:
  Pipeline<S> pipeline_;
};

std::unique_ptr<ModeDraw> makeModeDraw(ShadingMode mode, bool textured, Device& device, const PipelineState& state) {
  switch (mode) {
    case ShadingMode::Phong:
    case ShadingMode::Flat:
      if (textured) return std::make_unique<ShaderDraw<render::TexturedPhongShader>>(device, state);
      return std::make_unique<ShaderDraw<render::PhongShader>>(device, state);
    case ShadingMode::Gouraud:
      if (textured) return std::make_unique<ShaderDraw<render::TexturedGouraudShader>>(device, state);
      return std::make_unique<ShaderDraw<render::GouraudShader>>(device, state);
    case ShadingMode::Texture: return std::make_unique<ShaderDraw<render::TextureShader>>(device, state);
    case ShadingMode::Unlit:
    case ShadingMode::Depth: {
      // Its shader reads only the position: the other attributes need not be fetched.
      PipelineState positionOnly = state;
      std::erase_if(positionOnly.vertexLayout.attributes, [](const VertexAttribute& a) { return a.location != 0; });
      return std::make_unique<ShaderDraw<render::UnlitShader>>(device, positionOnly);
    }
    case ShadingMode::Normal: return std::make_unique<ShaderDraw<render::NormalShader>>(device, state);
    case ShadingMode::Id: return std::make_unique<ShaderDraw<render::IdShader>>(device, state);
  }
  return nullptr;
}

/// Interleaved vertices and triangle indices; flat shading gets three vertices per triangle,
/// each with the triangle's face normal.
void buildVertices(const Mesh& mesh, bool faceNormals, std::vector<render::MeshVertex>& vertices,
                   std::vector<std::uint32_t>& indices) {
  if (!faceNormals) {
    vertices.resize(mesh.positions.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
      vertices[i] = {mesh.positions[i], i < mesh.normals.size() ? mesh.normals[i] : vec3{0.0f, 0.0f, 1.0f},
                     i < mesh.texcoords.size() ? mesh.texcoords[i] : vec2{0.0f}};
    indices = mesh.indices;
    return;
  }
  vertices.resize(mesh.indices.size());
  indices.resize(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const vec4 &a = mesh.positions[mesh.indices[t]], &b = mesh.positions[mesh.indices[t + 1]],
               &c = mesh.positions[mesh.indices[t + 2]];
    vec3 n = cross(b.xyz() - a.xyz(), c.xyz() - a.xyz());
    const float len = length(n);
    n = len > 0.0f ? n / len : vec3{0.0f, 0.0f, 1.0f};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.indices[t + k];
      vertices[t + k] = {mesh.positions[i], n, i < mesh.texcoords.size() ? mesh.texcoords[i] : vec2{0.0f}};
      indices[t + k] = static_cast<std::uint32_t>(t + k);
    }
  }
}

render::MeshUniforms makeUniforms(const MeshRenderSettings& s) {
  render::MeshUniforms u;
  u.color = s.color;
  u.lightDir = normalize(s.lightDir);
  u.opacity = s.opacity;
  if (s.clipSpace) return u;  // identity transforms: positions are clip space already
  // Built in double and used as float, as the llvmpipe reference does.
  const Camera& c = s.camera;
  const dmat4 view = lookAt(dvec3(c.eye), dvec3(c.target), dvec3(c.up));
  const dmat4 proj = perspective<double>(c.fovYDegrees * std::numbers::pi / 180.0, double(s.width) / s.height,
                                         c.zNear, c.zFar, ClipDepthRange::ZeroToOne);
  u.modelView = mat4(view);
  u.modelViewProjection = mat4(proj * view);
  u.normalMatrix = mat3(normalMatrix(view));
  return u;
}

/// The depth preview lpref writes: covered pixels from 255 (nearest) down to 55 (farthest
/// covered depth), background 0.
void writeDepthPreview(const Image& depth, Image& color) {
  const std::vector<float> d = depth.readFloats();
  float lo = 1.0f, hi = 0.0f;
  for (float v : d)
    if (v < 1.0f) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  for (int y = 0; y < depth.height(); ++y)
    for (int x = 0; x < depth.width(); ++x) {
      const float v = d[static_cast<std::size_t>(y) * depth.width() + x];
      const float g = v < 1.0f ? (255.0f - 200.0f * (hi > lo ? (v - lo) / (hi - lo) : 0.0f)) / 255.0f : 0.0f;
      encodeColor(color.format(), {g, g, g, 1.0f}, color.texel(x, y));
    }
}

}  // namespace

std::optional<ShadingMode> parseShadingMode(std::string_view name) { return valueNamed(kModeNames, name); }

std::string_view shadingModeName(ShadingMode mode) { return nameOf(kModeNames, mode); }

Camera frameBounds(const Bounds& bounds) {
  const vec3 c = bounds.center();
  const float r = bounds.radius() > 0.0f ? bounds.radius() : 1.0f;
  Camera cam;
  cam.eye = c + vec3{0.0f, 0.0f, 2.5f * r};
  cam.target = c;
  cam.up = {0.0f, 1.0f, 0.0f};
  cam.fovYDegrees = 45.0f;
  cam.zNear = 0.1f * r;
  cam.zFar = 10.0f * r;
  return cam;
}

namespace {

/// Consecutive triangles with the same material: one draw of the frame.
struct TriangleRun {
  std::uint32_t material = Mesh::kDefaultMaterial;
  std::uint32_t firstTriangle = 0;
  std::uint32_t triangleCount = 0;
};

/// The runs of triangles with the same material in triangle (file) order, so that drawing them
/// one after the other draws what one draw of the whole mesh would. An index out of range (or
/// a triangle past the end of triangleMaterials) counts as no material.
std::vector<TriangleRun> materialRuns(const Mesh& mesh, std::uint32_t triangleCount) {
  std::vector<TriangleRun> runs;
  for (std::uint32_t t = 0; t < triangleCount; ++t) {
    std::uint32_t m = t < mesh.triangleMaterials.size() ? mesh.triangleMaterials[t] : Mesh::kDefaultMaterial;
    if (m >= mesh.materials.size()) m = Mesh::kDefaultMaterial;
    if (runs.empty() || runs.back().material != m) runs.push_back({m, t, 0});
    ++runs.back().triangleCount;
  }
  return runs;
}

/// One draw of a frame: a run of triangles with its material's uniforms and pipeline.
struct MaterialDraw {
  const ModeDraw* draw = nullptr;
  render::MeshUniforms uniforms;
  std::uint32_t firstIndex = 0;
  std::uint32_t indexCount = 0;
};

}  // namespace

struct MeshRenderer::Impl {
  Device& device;
  MeshRenderSettings settings;
  Buffer vertexBuffer, indexBuffer;
  std::unique_ptr<ModeDraw> plainDraw, texturedDraw;
  std::vector<MaterialDraw> draws;  ///< in triangle order; one covering the mesh without materials
  Image color, depth;
  Image multisampleColor, multisampleDepth;  ///< the render target when settings.samples > 1
  CommandBuffer commands;
  PipelineStatistics stats;
  StageTimings timings;

  Impl(Device& d, const Mesh& mesh, const MeshRenderSettings& s)
      : device(d), settings(s), color(Format::RGBA8_UNORM, s.width, s.height), depth(Format::D32_FLOAT, s.width, s.height) {
    if (!(s.opacity >= 0.0f && s.opacity <= 1.0f)) throw ApiError("MeshRenderer: opacity must lie in [0, 1]");
    if (s.materialTextures.size() > mesh.materials.size())
      throw ApiError("MeshRenderer: " + std::to_string(s.materialTextures.size()) + " material textures for " +
                     std::to_string(mesh.materials.size()) + " materials");
    const bool textureMode = s.shading == ShadingMode::Texture;
    const bool usesTextures = textureMode || s.shading == ShadingMode::Phong || s.shading == ShadingMode::Flat ||
                              s.shading == ShadingMode::Gouraud;
    std::vector<render::MeshVertex> vertices;
    std::vector<std::uint32_t> indices;
    buildVertices(mesh, s.shading == ShadingMode::Flat, vertices, indices);
    vertexBuffer = Buffer::fromVector(vertices);
    indexBuffer = Buffer::fromVector(indices);
    const auto triangleCount = static_cast<std::uint32_t>(indices.size() / 3);

    // Materials apply where textures do; every other mode draws the whole mesh in one go.
    const bool materials = s.useMaterials && usesTextures && !mesh.triangleMaterials.empty();
    const std::vector<TriangleRun> runs =
        materials ? materialRuns(mesh, triangleCount) : std::vector<TriangleRun>{{Mesh::kDefaultMaterial, 0, triangleCount}};
    struct Look {
      vec3 color;
      float opacity;
      const Texture* texture;
    };
    std::vector<Look> looks;
    looks.reserve(runs.size());
    bool anyTextured = false, anyPlain = false;
    for (const TriangleRun& run : runs) {
      Look look{s.color, s.opacity, usesTextures ? s.texture.get() : nullptr};
      if (run.material != Mesh::kDefaultMaterial) {
        const Material& m = mesh.materials[run.material];
        look.color = m.diffuse;
        look.opacity = s.opacity * m.opacity;
        if (run.material < s.materialTextures.size() && s.materialTextures[run.material])
          look.texture = s.materialTextures[run.material].get();
      }
      (look.texture ? anyTextured : anyPlain) = true;
      looks.push_back(look);
    }
    if (textureMode && !anyTextured) throw ApiError("MeshRenderer: texture shading needs a texture");
    if (anyTextured && mesh.texcoords.size() != mesh.positions.size())
      throw ApiError("MeshRenderer: the mesh has no texture coordinates (every face corner needs a vt) for its texture");

    PipelineState state;
    state.vertexLayout.bindings = {{0, sizeof(render::MeshVertex), InputRate::Vertex}};
    state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, offsetof(render::MeshVertex, position)},
                                     {1, 0, VertexFormat::Float3, offsetof(render::MeshVertex, normal)},
                                     {2, 0, VertexFormat::Float2, offsetof(render::MeshVertex, uv)}};
    state.topology = Topology::TriangleList;
    state.polygonMode = s.polygonMode;
    state.lineWidth = s.lineWidth;
    state.pointSize = s.pointSize;
    state.cullMode = s.cull;
    state.depth = {s.depthTest, s.depthTest, CompareOp::Less};
    if (s.blend == BlendMode::Alpha) state.colorBlend.attachments[0] = ColorBlendAttachment::alpha();
    if (s.blend == BlendMode::Additive) state.colorBlend.attachments[0] = ColorBlendAttachment::additive();
    state.multisample.rasterizationSamples = s.samples;
    if (s.samples > 1) {
      multisampleColor = Image(Format::RGBA8_UNORM, s.width, s.height, s.samples);
      multisampleDepth = Image(Format::D32_FLOAT, s.width, s.height, s.samples);
    }
    if (anyTextured) texturedDraw = makeModeDraw(s.shading, true, device, state);
    // The texture mode shows a triangle without a texture as if its texture were white.
    if (anyPlain) plainDraw = makeModeDraw(textureMode ? ShadingMode::Unlit : s.shading, false, device, state);

    const render::MeshUniforms base = makeUniforms(s);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      MaterialDraw draw;
      draw.uniforms = base;
      draw.uniforms.color = textureMode ? vec3{1.0f} : looks[i].color;
      draw.uniforms.opacity = looks[i].opacity;
      draw.draw = looks[i].texture ? texturedDraw.get() : plainDraw.get();
      if (looks[i].texture) draw.uniforms.albedo = SampledTexture(*looks[i].texture, Sampler(s.sampler));
      draw.firstIndex = runs[i].firstTriangle * 3;
      draw.indexCount = runs[i].triangleCount * 3;
      draws.push_back(draw);
    }
  }

  void render() {
    const bool idLike = settings.shading == ShadingMode::Id || settings.shading == ShadingMode::Depth;
    const vec3 bg = idLike ? vec3{0.0f} : settings.background;
    ClearValues clear;
    // Blending starts from a background of alpha 0, as lpref's does.
    clear.color[0] = vec4{bg, settings.blend == BlendMode::Off ? 1.0f : 0.0f};
    clear.depth = 1.0f;
    commands.reset();
    const bool multisampled = settings.samples > 1;
    const bool keepDepth = settings.keepDepth || settings.shading == ShadingMode::Depth;
    StoreOps store;
    store.depth = keepDepth ? StoreOp::Store : StoreOp::DontCare;
    commands.beginRendering(multisampled ? RenderTarget::of(&multisampleColor, &multisampleDepth)
                                         : RenderTarget::of(&color, &depth),
                            clear, store);
    for (const MaterialDraw& draw : draws) {
      draw.draw->record(commands, draw.uniforms);
      commands.bindVertexBuffer(0, vertexBuffer);
      commands.bindIndexBuffer(indexBuffer, IndexType::U32);
      commands.drawIndexed(draw.indexCount, 1, draw.firstIndex);
    }
    commands.endRendering();
    if (multisampled) {
      commands.resolveImage(multisampleColor, color, ResolveMode::Average);
      if (keepDepth) commands.resolveImage(multisampleDepth, depth, ResolveMode::Average);
    }
    const Fence fence = device.queue().submit(commands);
    fence.wait();
    stats = {};
    for (const PipelineStatistics& drawStats : fence.drawStatistics()) stats += drawStats;
    timings = fence.stageTimings();
    if (settings.shading == ShadingMode::Depth) writeDepthPreview(depth, color);
  }
};

MeshRenderer::MeshRenderer(Device& device, const Mesh& mesh, const MeshRenderSettings& settings)
    : impl_(std::make_unique<Impl>(device, mesh, settings)) {}
MeshRenderer::~MeshRenderer() = default;
void MeshRenderer::renderFrame() { impl_->render(); }
const Image& MeshRenderer::color() const { return impl_->color; }
const Image& MeshRenderer::depth() const { return impl_->depth; }
const PipelineStatistics& MeshRenderer::statistics() const { return impl_->stats; }
const StageTimings& MeshRenderer::stageTimings() const { return impl_->timings; }

}  // namespace softgpu
