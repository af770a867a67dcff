// SceneRenderer: per-primitive buffers uploaded once, pipelines made per (shading mode,
// pipeline key) on first use, and per frame flatten -> morph -> record -> submit
// (include/softgpu/render/scene_renderer.hpp).
#include "softgpu/render/scene_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "name_table.hpp"
#include "scene_pbr_pipeline.hpp"
#include "scene_pipeline.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/render/shadow_map.hpp"

namespace softgpu {

namespace {
constexpr NameTable<DepthMode, 2> kDepthModeNames{{
    {"reverse", DepthMode::Reverse},
    {"standard", DepthMode::Standard},
}};
}  // namespace

std::optional<DepthMode> parseDepthMode(std::string_view name) { return valueNamed(kDepthModeNames, name); }

std::string_view depthModeName(DepthMode mode) { return nameOf(kDepthModeNames, mode); }

namespace render {

namespace {

using scene::AlphaMode;

bool geometryMode(ShadingMode m) { return m == ShadingMode::Normal || m == ShadingMode::Id || m == ShadingMode::Depth; }

std::unique_ptr<ScenePipeline> makeScenePipeline(ShadingMode mode, bool mask, Device& device, const PipelineState& state) {
  switch (mode) {
    case ShadingMode::Phong:
    case ShadingMode::Flat: return makePhongPipeline(mask, device, state);
    case ShadingMode::Gouraud: return makeGouraudPipeline(mask, device, state);
    case ShadingMode::Unlit: return makeUnlitPipeline(mask, device, state);
    case ShadingMode::Texture: return makeTexturePipeline(mask, device, state);
    case ShadingMode::Normal: return makeNormalPipeline(device, state);
    case ShadingMode::Id:
    case ShadingMode::Depth: return makeIdPipeline(device, state);
  }
  throw ApiError("SceneRenderer: unknown shading mode");
}

void checkCount(std::size_t count, std::size_t vertices, const char* what, int mesh, std::size_t prim) {
  if (count != 0 && count != vertices)
    throw ApiError("SceneRenderer: mesh " + std::to_string(mesh) + " primitive " + std::to_string(prim) + " has " +
                   std::to_string(count) + " " + what + " for " + std::to_string(vertices) + " vertices");
}

/// A primitive's vertices on the CPU (interleaved) and indices (generated 0..n-1 when the
/// primitive has none, so every draw is indexed).
void buildPrimitiveVertices(const scene::Primitive& p, int mesh, std::size_t prim, bool faceNormals,
                            std::vector<SceneVertex>& vertices, std::vector<std::uint32_t>& indices) {
  const std::size_t n = p.positions.size();
  checkCount(p.normals.size(), n, "normals", mesh, prim);
  checkCount(p.tangents.size(), n, "tangents", mesh, prim);
  checkCount(p.texcoords[0].size(), n, "TEXCOORD_0 values", mesh, prim);
  checkCount(p.texcoords[1].size(), n, "TEXCOORD_1 values", mesh, prim);
  checkCount(p.colors.size(), n, "colors", mesh, prim);
  checkCount(p.joints.size(), n, "joint sets", mesh, prim);
  checkCount(p.weights.size(), n, "weight sets", mesh, prim);
  for (const scene::MorphTarget& t : p.targets) {
    checkCount(t.positions.size(), n, "morph position deltas", mesh, prim);
    checkCount(t.normals.size(), n, "morph normal deltas", mesh, prim);
    checkCount(t.tangents.size(), n, "morph tangent deltas", mesh, prim);
  }
  for (std::uint32_t i : p.indices)
    if (i >= n)
      throw ApiError("SceneRenderer: mesh " + std::to_string(mesh) + " primitive " + std::to_string(prim) + " index " +
                     std::to_string(i) + " is out of range (" + std::to_string(n) + " vertices)");
  vertices.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    SceneVertex& v = vertices[i];
    v.position = p.positions[i];
    v.normal = p.normals.empty() ? vec3{0.0f, 0.0f, 1.0f} : p.normals[i];
    if (!p.texcoords[0].empty()) v.uv0 = p.texcoords[0][i];
    if (!p.texcoords[1].empty()) v.uv1 = p.texcoords[1][i];
    if (!p.colors.empty()) v.color = p.colors[i];
    if (!p.joints.empty()) {
      const auto& j = p.joints[i];
      v.joints = {float(j[0]), float(j[1]), float(j[2]), float(j[3])};
    }
    if (!p.weights.empty()) v.weights = p.weights[i];
    if (!p.tangents.empty()) v.tangent = p.tangents[i];
  }
  if (p.indices.empty()) {
    indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) indices[i] = static_cast<std::uint32_t>(i);
  } else {
    indices = p.indices;
  }
  if (!faceNormals || p.topology != Topology::TriangleList || !p.targets.empty()) return;
  // Flat: three vertices per triangle with its face normal.
  std::vector<SceneVertex> flat;
  flat.reserve(indices.size() / 3 * 3);
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const SceneVertex &a = vertices[indices[t]], &b = vertices[indices[t + 1]], &c = vertices[indices[t + 2]];
    vec3 normal = cross(b.position - a.position, c.position - a.position);
    normal = length(normal) > 0.0f ? normalize(normal) : vec3{0.0f, 0.0f, 1.0f};
    for (const SceneVertex* v : {&a, &b, &c}) {
      flat.push_back(*v);
      flat.back().normal = normal;
    }
  }
  vertices = std::move(flat);
  indices.resize(vertices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
}

struct PrimitiveBuffers {
  Buffer vertices, indices;
  std::uint32_t indexCount = 0;
  std::vector<SceneVertex> rest;  ///< the unmorphed vertices, kept for morphed primitives only
};

/// What a draw needs that does not change per frame: its material's uniforms.
struct MaterialUniforms {
  vec4 baseColor{1.0f};
  SampledTexture texture;
  mat3 uvTransform;
  int uvSet = 0;
  float alphaCutoff = 0.5f;
};

/// The depth preview of the depth mode: covered pixels from 255 (nearest) down to 55
/// (farthest covered depth), background 0, in either depth direction.
void writeDepthPreview(const Image& depth, float clearDepth, bool nearIsLarge, Image& color) {
  const std::vector<float> d = depth.readFloats();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (float v : d)
    if (v != clearDepth) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  for (int y = 0; y < depth.height(); ++y)
    for (int x = 0; x < depth.width(); ++x) {
      const float v = d[static_cast<std::size_t>(y) * depth.width() + x];
      float g = 0.0f;
      if (v != clearDepth) {
        float t = hi > lo ? (v - lo) / (hi - lo) : 0.0f;  // 0 at the smallest depth
        if (nearIsLarge) t = 1.0f - t;
        g = (255.0f - 200.0f * t) / 255.0f;
      }
      encodeColor(color.format(), {g, g, g, 1.0f}, color.texel(x, y));
    }
}

}  // namespace

SceneViewCamera sceneViewCamera(const scene::Scene& scene, const FlatCamera& camera) {
  if (camera.camera < 0 || camera.camera >= static_cast<int>(scene.cameras.size()))
    throw ApiError("sceneViewCamera: camera index " + std::to_string(camera.camera) + " out of range");
  return {inverse(camera.world), scene.cameras[static_cast<std::size_t>(camera.camera)]};
}

SceneViewCamera lookAtViewCamera(const Camera& c) {
  SceneViewCamera v;
  v.view = lookAt(c.eye, c.target, c.up);
  v.lens.type = scene::SceneCamera::Type::Perspective;
  v.lens.yfov = c.fovYDegrees * std::numbers::pi_v<float> / 180.0f;
  v.lens.znear = c.zNear;
  v.lens.zfar = c.zFar;
  return v;
}

mat4 projectionMatrix(const scene::SceneCamera& lens, float imageAspect, DepthMode depthMode) {
  const bool reverse = depthMode == DepthMode::Reverse;
  if (lens.type == scene::SceneCamera::Type::Orthographic) {
    // glTF's orthographic camera: half extents xmag, ymag; finite near and far.
    const float n = lens.znear, f = lens.zfar > lens.znear ? lens.zfar : lens.znear + 1.0f;
    return reverse ? orthographic(-lens.xmag, lens.xmag, -lens.ymag, lens.ymag, f, n)
                   : orthographic(-lens.xmag, lens.xmag, -lens.ymag, lens.ymag, n, f);
  }
  const float aspect = lens.aspectRatio > 0.0f ? lens.aspectRatio : imageAspect;
  if (lens.zfar <= 0.0f)
    return reverse ? perspectiveReverseZInfinite(lens.yfov, aspect, lens.znear)
                   : perspectiveInfinite(lens.yfov, aspect, lens.znear);
  return reverse ? perspectiveReverseZ(lens.yfov, aspect, lens.znear, lens.zfar)
                 : perspective(lens.yfov, aspect, lens.znear, lens.zfar);
}

namespace {
/// The world box of every draw of a flattened frame (empty: +inf to -inf).
Bounds drawBounds(const FlatScene& flat) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Bounds b{vec3(kInf), vec3(-kInf)};
  for (const auto* list : {&flat.opaque, &flat.transparent})
    for (const DrawItem& d : *list) {
      b.min = min(b.min, d.boundsMin);
      b.max = max(b.max, d.boundsMax);
    }
  return b;
}
}  // namespace

Bounds sceneBounds(const scene::Scene& scene, std::span<const scene::Node> pose) {
  FlatScene flat;
  SceneFlattener(scene).flatten(FlattenView{mat4{}, mat4{}, false}, flat, pose);
  return drawBounds(flat);
}

struct SceneRenderer::Impl {
  Device& device;
  const scene::Scene& scene;
  SceneRenderSettings settings;
  SceneFlattener flattener;
  std::vector<std::vector<PrimitiveBuffers>> buffers;  ///< per mesh, per primitive
  std::vector<MaterialUniforms> materials;             ///< per material, then the default one last
  /// Vertex buffers of morphed draws, one per (node, primitive): instances differ.
  std::map<std::pair<int, int>, Buffer> morphBuffers;
  std::vector<SceneVertex> morphScratch;
  std::map<PipelineKey, std::unique_ptr<ScenePipeline>> pipelines;  ///< of the one shading mode
  /// The PBR mode's pipelines and per-material uniforms (the default material last).
  std::map<PipelineKey, std::unique_ptr<ScenePbrPipeline>> pbrPipelines;
  std::vector<PbrMaterialUniforms> pbrMaterials;
  FlatScene flat;
  Image color, depth, multisampleColor, multisampleDepth;
  CommandBuffer commands;
  PipelineStatistics stats;
  StageTimings timings;
  // Shadows: the unculled draws that cast, and one map per light type met so far.
  ShadowMapRenderer shadowRenderer;
  FlatScene casterFlat;
  std::vector<ShadowCaster> casters;
  std::optional<ShadowMap> directionalMap, spotMap, pointMap;
  Shadow2DUniforms shadow2D;
  ShadowCubeUniforms shadowCube;

  Impl(Device& d, const scene::Scene& s, const SceneRenderSettings& st)
      : device(d), scene(s), settings(st), flattener(s), color(Format::RGBA8_UNORM, st.width, st.height),
        depth(depthFormat(), st.width, st.height), shadowRenderer(d) {
    st.fog.validate();
    // Validates the shadow settings up front (ApiError naming the bad one).
    if (st.shadows != SceneRenderSettings::Shadows::Off) ShadowMap(DirectionalShadowLight{{0, -1, 0}, {vec3(0.0f), vec3(1.0f)}}, shadowSettings());
    if (st.samples != 1 && st.samples != 2 && st.samples != 4 && st.samples != 8 && st.samples != 16)
      throw ApiError("SceneRenderer: samples must be 1, 2, 4, 8 or 16, not " + std::to_string(st.samples));
    if (st.samples > 1) {
      multisampleColor = Image(Format::RGBA8_UNORM, st.width, st.height, st.samples);
      multisampleDepth = Image(depthFormat(), st.width, st.height, st.samples);
    }
    const ScenePbrSettings& pbr = st.pbr;
    if (pbr.enabled) {
      if (!(std::isfinite(pbr.exposure) && pbr.exposure > 0.0f))
        throw ApiError("SceneRenderer: pbr.exposure must be finite and > 0, not " + std::to_string(pbr.exposure));
      if (!(std::isfinite(pbr.environmentIntensity) && pbr.environmentIntensity >= 0.0f))
        throw ApiError("SceneRenderer: pbr.environmentIntensity must be finite and >= 0, not " +
                       std::to_string(pbr.environmentIntensity));
      if (static_cast<unsigned>(pbr.toneMap) > static_cast<unsigned>(ToneMapOperator::KhronosPbrNeutral))
        throw ApiError("SceneRenderer: pbr.toneMap is not a ToneMapOperator");
    }
    upload();
    for (const scene::PbrMaterial& m : s.materials) materials.push_back(materialUniforms(m));
    materials.push_back(materialUniforms(scene::PbrMaterial{}));
    if (pbr.enabled) {
      for (const scene::PbrMaterial& m : s.materials) pbrMaterials.push_back(PbrMaterialUniforms::fromScene(m, s));
      pbrMaterials.push_back(PbrMaterialUniforms::fromScene(scene::PbrMaterial{}, s));
    }
  }

  ShadowMapSettings shadowSettings() const {
    ShadowMapSettings m;
    m.resolution = settings.shadowResolution;
    m.pcfRadius = settings.shadowPcfRadius;
    return m;
  }

  /// The scene light the lit modes use (the first in the walk), null without one.
  const scene::Light* sceneLight(const FlatLight*& flatLight) const {
    flatLight = nullptr;
    for (const FlatLight& l : flat.lights)
      if (l.light >= 0 && l.light < static_cast<int>(scene.lights.size())) {
        flatLight = &l;
        return &scene.lights[static_cast<std::size_t>(l.light)];
      }
    return nullptr;
  }

  /// Lights the uniforms with the scene light (view space) and records its shadow pass.
  void prepareLight(const SceneViewCamera& camera, std::span<const scene::Node> pose, SceneUniforms& u) {
    const FlatLight* fl = nullptr;
    const scene::Light* light = sceneLight(fl);
    const mat3 viewLinear = linearPart(camera.view);
    vec3 worldDirection;  // where a directional light shines, world space
    if (light) {
      if (light->type == scene::Light::Type::Directional) {
        u.lightDir = normalize(-(viewLinear * fl->direction));
      } else {
        u.positionalLight = true;
        u.lightPosition = (camera.view * vec4(fl->position, 1.0f)).xyz();
        if (light->type == scene::Light::Type::Spot) {
          u.spotDirection = normalize(viewLinear * fl->direction);
          u.spotCosOuter = std::cos(light->outerConeAngle);
          u.spotCosInner = std::cos(light->innerConeAngle);
        }
      }
      worldDirection = fl->direction;
    } else {
      worldDirection = -(linearPart(inverse(camera.view)) * u.lightDir);
    }
    using Shadows = SceneRenderSettings::Shadows;
    const bool lit = settings.shading == ShadingMode::Phong || settings.shading == ShadingMode::Flat;
    const bool shadows = settings.shadows == Shadows::On || (settings.shadows == Shadows::Auto && light);
    if (lit && shadows) recordShadow(light, fl, worldDirection, camera, pose, u.shadow2D, u.shadowCube);
  }

  /// The PBR mode's shadow: of the scene's first light (lights[0] of the PBR uniforms, as
  /// both walk flat.lights in order), when shadows are on or automatic; a scene without
  /// punctual lights has nothing to shadow (image-based light is not shadowed).
  void preparePbrShadow(const SceneViewCamera& camera, std::span<const scene::Node> pose, ScenePbrUniforms& u) {
    const FlatLight* fl = nullptr;
    const scene::Light* light = sceneLight(fl);
    if (!light || settings.shadows == SceneRenderSettings::Shadows::Off) return;
    recordShadow(light, fl, fl->direction, camera, pose, u.shadow2D, u.shadowCube);
    if (u.shadow2D || u.shadowCube) u.shadowedLight = 0;
  }

  /// Records the shadow pass of `light` (null: the default directional light shining along
  /// worldDirection) over every opaque caster and points `shadow2D` or `shadowCube` at the
  /// map's uniforms; both stay null when nothing casts.
  void recordShadow(const scene::Light* light, const FlatLight* fl, const vec3& worldDirection,
                    const SceneViewCamera& camera, std::span<const scene::Node> pose,
                    const Shadow2DUniforms*& outShadow2D, const ShadowCubeUniforms*& outShadowCube) {
    // Casters: every opaque or masked triangle draw, culled or not (off-screen objects cast).
    flattener.flatten({camera.view, mat4{}, false}, casterFlat, pose);
    casters.clear();
    const Bounds bounds = drawBounds(casterFlat);
    for (const auto* list : {&casterFlat.opaque, &casterFlat.transparent})
      for (const DrawItem& d : *list) {
        const Topology t = d.key.topology;
        if (list == &casterFlat.transparent || d.key.skinned ||
            (t != Topology::TriangleList && t != Topology::TriangleStrip && t != Topology::TriangleFan))
          continue;  // blended draws do not cast; skinned ones would cast their rest pose
        const PrimitiveBuffers& b = buffers[static_cast<std::size_t>(d.mesh)][static_cast<std::size_t>(d.primitive)];
        ShadowCaster c;
        c.vertices = d.key.morphed ? &morphedVertices(d, casterFlat) : &b.vertices;
        c.stride = sizeof(SceneVertex);
        c.positionOffset = offsetof(SceneVertex, position);
        c.indices = &b.indices;
        c.count = b.indexCount;
        c.topology = t;
        c.world = d.world;
        casters.push_back(c);
      }
    if (!(bounds.min.x <= bounds.max.x)) return;
    ShadowMap* map = nullptr;
    const auto use = [&](std::optional<ShadowMap>& slot, const auto& shadowLight) {
      if (slot) slot->setLight(shadowLight);
      else slot.emplace(shadowLight, shadowSettings());
      map = &*slot;
    };
    if (!light || light->type == scene::Light::Type::Directional) {
      use(directionalMap, DirectionalShadowLight{worldDirection, bounds});
    } else if (light->type == scene::Light::Type::Spot) {
      const ShadowDepthRange r = fitShadowDepthRange(fl->position, bounds);
      use(spotMap, SpotShadowLight{fl->position, fl->direction, std::clamp(light->outerConeAngle, 1e-3f, 1.5f),
                                   r.zNear, r.zFar});
    } else {
      const ShadowDepthRange r = fitShadowDepthRange(fl->position, bounds);
      use(pointMap, PointShadowLight{fl->position, r.zNear, r.zFar});
    }
    shadowRenderer.record(commands, *map, casters);
    if (map->type() == ShadowLightType::Point) {
      shadowCube = map->shadowCube();
      outShadowCube = &shadowCube;
    } else {
      shadow2D = map->shadow2D();
      outShadow2D = &shadow2D;
    }
  }

  Format depthFormat() const {
    return settings.depthMode == DepthMode::Reverse ? Format::D32_FLOAT : Format::D24_UNORM_S8_UINT;
  }
  float clearDepth() const { return settings.depthMode == DepthMode::Reverse ? 0.0f : 1.0f; }

  void upload() {
    buffers.resize(scene.meshes.size());
    std::vector<SceneVertex> vertices;
    std::vector<std::uint32_t> indices;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
      const auto& prims = scene.meshes[m].primitives;
      buffers[m].resize(prims.size());
      for (std::size_t p = 0; p < prims.size(); ++p) {
        buildPrimitiveVertices(prims[p], static_cast<int>(m), p,
                               !settings.pbr.enabled && settings.shading == ShadingMode::Flat, vertices,
                               indices);
        PrimitiveBuffers& b = buffers[m][p];
        b.vertices = Buffer::fromVector(vertices);
        b.indices = Buffer::fromVector(indices);
        b.indexCount = static_cast<std::uint32_t>(indices.size());
        if (!prims[p].targets.empty()) b.rest = vertices;
      }
    }
  }

  MaterialUniforms materialUniforms(const scene::PbrMaterial& m) const {
    MaterialUniforms u;
    u.baseColor = m.baseColorFactor;
    u.alphaCutoff = m.alphaCutoff;
    const scene::TextureRef& ref = m.baseColorTexture;
    if (ref.valid()) {
      if (ref.texture >= static_cast<int>(scene.textures.size()))
        throw ApiError("SceneRenderer: material " + m.name + " names texture " + std::to_string(ref.texture) +
                       ", out of range");
      const scene::SceneTexture& t = scene.textures[static_cast<std::size_t>(ref.texture)];
      if (t.image) u.texture = SampledTexture(*t.image, Sampler(t.sampler));
      u.uvSet = ref.transform.texCoord >= 0 ? ref.transform.texCoord : ref.texCoord;
      u.uvTransform = textureTransformMatrix(ref.transform);
    }
    return u;
  }

  bool geometry() const { return !settings.pbr.enabled && geometryMode(settings.shading); }

  /// The pipeline of a key in the current shading mode, made on first use.
  const ScenePipeline& pipelineFor(const PipelineKey& key) {
    auto& slot = pipelines[key];
    if (slot) return *slot;
    const bool mask = key.alphaMode == AlphaMode::Mask && !geometry();
    slot = makeScenePipeline(settings.shading, mask, device, pipelineState(key));
    return *slot;
  }

  const ScenePbrPipeline& pbrPipelineFor(const PipelineKey& key) {
    auto& slot = pbrPipelines[key];
    if (slot) return *slot;
    slot = key.alphaMode == AlphaMode::Mask ? makePbrMaskedPipeline(device, pipelineState(key))
                                            : makePbrPipeline(device, pipelineState(key));
    return *slot;
  }

  PipelineState pipelineState(const PipelineKey& key) const {
    const bool geometry = this->geometry();
    PipelineState state;
    state.vertexLayout.bindings = {{0, sizeof(SceneVertex), InputRate::Vertex}};
    state.vertexLayout.attributes = {{0, 0, VertexFormat::Float3, offsetof(SceneVertex, position)},
                                     {1, 0, VertexFormat::Float3, offsetof(SceneVertex, normal)},
                                     {2, 0, VertexFormat::Float2, offsetof(SceneVertex, uv0)},
                                     {3, 0, VertexFormat::Float2, offsetof(SceneVertex, uv1)},
                                     {4, 0, VertexFormat::Float4, offsetof(SceneVertex, color)},
                                     {5, 0, VertexFormat::Float4, offsetof(SceneVertex, joints)},
                                     {6, 0, VertexFormat::Float4, offsetof(SceneVertex, weights)},
                                     {7, 0, VertexFormat::Float4, offsetof(SceneVertex, tangent)}};
    state.topology = key.topology;
    // glTF: single-sided materials cull back faces; a mirroring world matrix flips winding.
    state.cullMode = key.doubleSided ? CullMode::None : CullMode::Back;
    state.frontFace = key.mirrored ? FrontFace::Clockwise : FrontFace::CounterClockwise;
    const bool blend = key.alphaMode == AlphaMode::Blend && !geometry;
    // Blended draws test depth against the opaque ones but do not write it, so layers behind
    // one another all show (they are sorted back to front).
    state.depth = {true, !blend, settings.depthMode == DepthMode::Reverse ? CompareOp::Greater : CompareOp::Less};
    if (blend) state.colorBlend.attachments[0] = ColorBlendAttachment::alpha();
    state.multisample.rasterizationSamples = settings.samples;
    return state;
  }

  /// The uniforms every PBR draw of a frame shares: lights (the first kMaxLights of the
  /// walk), environment, tone mapping, camera.
  ScenePbrUniforms pbrFrameUniforms(const SceneViewCamera& camera, const mat4& viewProjection) const {
    const ScenePbrSettings& p = settings.pbr;
    ScenePbrUniforms u;
    u.viewProjection = viewProjection;
    u.cameraPosition = (inverse(camera.view) * vec4(0.0f, 0.0f, 0.0f, 1.0f)).xyz();
    for (const FlatLight& l : flat.lights)
      if (l.light >= 0 && l.light < static_cast<int>(scene.lights.size()))
        u.lights.add(PunctualLight::fromScene(scene.lights[static_cast<std::size_t>(l.light)], l.world));
    if (p.environment) u.ibl = p.environment->lighting(p.environmentIntensity);
    u.toneMapping.op = p.toneMap;
    u.toneMapping.exposure = p.exposure;
    u.toneMapping.encodeSrgb = true;  // color() is UNORM holding display values
    u.fog = settings.fog;
    u.view = camera.view;
    return u;
  }

  void recordPbrDraws(ScenePbrUniforms u) {
    const ScenePbrPipeline* bound = nullptr;
    for (const auto* list : {&flat.opaque, &flat.transparent})
      for (const DrawItem& d : *list) {
        const ScenePbrPipeline& pipeline = pbrPipelineFor(d.key);
        if (&pipeline != bound) {
          pipeline.bind(commands);
          bound = &pipeline;
        }
        u.material =
            pbrMaterials[d.material >= 0 ? static_cast<std::size_t>(d.material) : pbrMaterials.size() - 1];
        u.world = d.world;
        u.normalToWorld = normalMatrix(d.world);
        u.joints = d.key.skinned && d.jointCount > 0 ? flat.jointMatrices.data() + d.firstJoint : nullptr;
        u.jointCount = d.jointCount;
        pipeline.setUniforms(commands, u);
        drawPrimitive(d);
      }
  }

  /// Binds a draw's vertices (morphed when it is) and indices and records the draw.
  void drawPrimitive(const DrawItem& d) {
    const PrimitiveBuffers& b = buffers[static_cast<std::size_t>(d.mesh)][static_cast<std::size_t>(d.primitive)];
    commands.bindVertexBuffer(0, d.key.morphed ? morphedVertices(d) : b.vertices);
    commands.bindIndexBuffer(b.indices, IndexType::U32);
    commands.drawIndexed(b.indexCount);
  }

  /// Blends the morph targets of a draw on the CPU into its own vertex buffer
  /// (glTF 3.7.2.2: position = base + sum of weight * delta, likewise normals and tangents).
  const Buffer& morphedVertices(const DrawItem& d) { return morphedVertices(d, flat); }
  const Buffer& morphedVertices(const DrawItem& d, const FlatScene& source) {
    const scene::Primitive& prim = scene.meshes[static_cast<std::size_t>(d.mesh)].primitives[static_cast<std::size_t>(d.primitive)];
    const PrimitiveBuffers& b = buffers[static_cast<std::size_t>(d.mesh)][static_cast<std::size_t>(d.primitive)];
    morphScratch = b.rest;
    for (std::uint32_t t = 0; t < d.weightCount; ++t) {
      const float w = source.morphWeights[d.firstWeight + t];
      if (w == 0.0f) continue;
      const scene::MorphTarget& target = prim.targets[t];
      for (std::size_t i = 0; i < target.positions.size(); ++i) morphScratch[i].position += target.positions[i] * w;
      for (std::size_t i = 0; i < target.normals.size(); ++i) morphScratch[i].normal += target.normals[i] * w;
      for (std::size_t i = 0; i < target.tangents.size(); ++i) {
        const vec3 t3 = morphScratch[i].tangent.xyz() + target.tangents[i] * w;
        morphScratch[i].tangent = {t3, morphScratch[i].tangent.w};
      }
    }
    Buffer& out = morphBuffers[{d.node, d.primitive}];
    if (out.size() != morphScratch.size() * sizeof(SceneVertex)) out = Buffer(morphScratch.size() * sizeof(SceneVertex));
    out.write(0, std::as_bytes(std::span(morphScratch)));
    return out;
  }

  /// The uniforms the Blinn-Phong family's draws of a frame share: camera, light and fog.
  /// Records the light's shadow map, so it runs before the main pass begins.
  SceneUniforms frameUniforms(const SceneViewCamera& camera, const mat4& viewProjection,
                              std::span<const scene::Node> pose) {
    SceneUniforms u;
    u.view = camera.view;
    u.viewProjection = viewProjection;
    u.lightDir = normalize(settings.lightDir);
    u.fog = settings.fog;
    if (!geometry()) prepareLight(camera, pose, u);
    return u;
  }

  void recordDraws(const SceneViewCamera& camera, SceneUniforms u) {
    const mat3 viewLinear = linearPart(camera.view);
    const ScenePipeline* bound = nullptr;
    const PipelineKey* boundKey = nullptr;
    for (const auto* list : {&flat.opaque, &flat.transparent})
      for (const DrawItem& d : *list) {
        const ScenePipeline& pipeline = pipelineFor(d.key);
        if (&pipeline != bound || !boundKey || *boundKey != d.key) {
          pipeline.bind(commands);
          bound = &pipeline;
          boundKey = &d.key;
        }
        const MaterialUniforms& m = materials[d.material >= 0 ? static_cast<std::size_t>(d.material) : materials.size() - 1];
        u.world = d.world;
        u.normalToWorld = normalMatrix(d.world);
        u.normalToView = viewLinear * u.normalToWorld;
        u.joints = d.key.skinned && d.jointCount > 0 ? flat.jointMatrices.data() + d.firstJoint : nullptr;
        u.jointCount = d.jointCount;
        u.baseColor = m.baseColor;
        u.baseColorTexture = m.texture;
        u.uvTransform = m.uvTransform;
        u.uvSet = m.uvSet;
        u.alphaCutoff = m.alphaCutoff;
        u.idBase = d.firstTriangleId;
        pipeline.setUniforms(commands, u);
        drawPrimitive(d);
      }
  }

  void render(const SceneViewCamera& camera, std::span<const scene::Node> pose) {
    const mat4 projection =
        projectionMatrix(camera.lens, static_cast<float>(settings.width) / static_cast<float>(settings.height),
                         settings.depthMode);
    const mat4 viewProjection = projection * camera.view;
    flattener.flatten({camera.view, viewProjection, settings.frustumCulling}, flat, pose);

    const bool geometry = this->geometry();
    ClearValues clear;
    clear.color[0] = vec4{geometry ? vec3{0.0f} : settings.background, 1.0f};
    clear.depth = clearDepth();
    commands.reset();
    // Shadow passes, when the frame has them, go ahead of the main pass.
    ScenePbrUniforms pbrUniforms;
    if (settings.pbr.enabled) {
      pbrUniforms = pbrFrameUniforms(camera, viewProjection);
      preparePbrShadow(camera, pose, pbrUniforms);
    }
    const SceneUniforms u = settings.pbr.enabled ? SceneUniforms{} : frameUniforms(camera, viewProjection, pose);
    const bool multisampled = settings.samples > 1;
    const bool keepDepth = settings.keepDepth || (!settings.pbr.enabled && settings.shading == ShadingMode::Depth);
    StoreOps store;
    store.depth = keepDepth ? StoreOp::Store : StoreOp::DontCare;
    commands.beginRendering(multisampled ? RenderTarget::of(&multisampleColor, &multisampleDepth)
                                         : RenderTarget::of(&color, &depth),
                            clear, store);
    if (settings.pbr.enabled) recordPbrDraws(pbrUniforms);
    else recordDraws(camera, u);
    commands.endRendering();
    if (multisampled) {
      commands.resolveImage(multisampleColor, color, ResolveMode::Average);
      if (keepDepth) commands.resolveImage(multisampleDepth, depth, ResolveMode::Average);
    }
    const Fence fence = device.queue().submit(commands);
    fence.wait();
    stats = {};
    for (const PipelineStatistics& s : fence.drawStatistics()) stats += s;
    timings = fence.stageTimings();
    if (!settings.pbr.enabled && settings.shading == ShadingMode::Depth)
      writeDepthPreview(depth, clearDepth(), settings.depthMode == DepthMode::Reverse, color);
  }
};

SceneRenderer::SceneRenderer(Device& device, const scene::Scene& scene, const SceneRenderSettings& settings)
    : impl_(std::make_unique<Impl>(device, scene, settings)) {}
SceneRenderer::~SceneRenderer() = default;
void SceneRenderer::renderFrame(const SceneViewCamera& camera, std::span<const scene::Node> pose) {
  impl_->render(camera, pose);
}
const Image& SceneRenderer::color() const { return impl_->color; }
const Image& SceneRenderer::depth() const { return impl_->depth; }
const PipelineStatistics& SceneRenderer::statistics() const { return impl_->stats; }
const StageTimings& SceneRenderer::stageTimings() const { return impl_->timings; }
const FlatScene& SceneRenderer::flatScene() const { return impl_->flat; }
const SceneStatistics& SceneRenderer::sceneStatistics() const { return impl_->flat.statistics; }

}  // namespace render
}  // namespace softgpu
