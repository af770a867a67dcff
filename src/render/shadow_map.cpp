// Shadow maps (include/softgpu/render/shadow_map.hpp): light-space matrices fitted to each
// light type, the depth texture, and the depth-only passes recorded on the public API.
#include "softgpu/render/shadow_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "shading/shadow_depth_shader.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"

namespace softgpu {

namespace {

[[noreturn]] void fail(const std::string& what) { throw ApiError("ShadowMap: " + what); }

bool finite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void validateSettings(const ShadowMapSettings& s) {
  if (s.resolution < 1 || s.resolution > Texture::kMaxDimension)
    fail("resolution " + std::to_string(s.resolution) + " is outside 1.." + std::to_string(Texture::kMaxDimension));
  const auto checkBias = [](float v, const char* name) {
    if (!std::isfinite(v) || v < 0.0f) fail(std::string(name) + " must be finite and >= 0, got " + std::to_string(v));
  };
  checkBias(s.constantBias, "constantBias");
  checkBias(s.slopeBias, "slopeBias");
  checkBias(s.biasClamp, "biasClamp");
  checkBias(s.normalOffset, "normalOffset");
  if (s.pcfRadius < 0 || s.pcfRadius > kMaxShadowPcfRadius)
    fail("pcfRadius " + std::to_string(s.pcfRadius) + " is outside 0.." + std::to_string(kMaxShadowPcfRadius));
}

vec3 unitDirection(const vec3& d, const char* what) {
  const float len = length(d);
  if (!finite(d) || !(len > 0.0f) || !std::isfinite(len)) fail(std::string(what) + " must be finite and non-zero");
  return d / len;
}

void validateBounds(const Bounds& b) {
  if (!finite(b.min) || !finite(b.max) || b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z)
    fail("the directional light's bounds must be finite with min <= max");
}

void validateDepthRange(float zNear, float zFar) {
  if (!std::isfinite(zNear) || !std::isfinite(zFar) || !(zNear > 0.0f) || !(zFar > zNear))
    fail("the depth range needs 0 < zNear < zFar (finite), got " + std::to_string(zNear) + ", " + std::to_string(zFar));
}

/// An up vector for a light view along `forward`: the world axis least aligned with it, so
/// the view is well defined and its texel axes follow world axes where they can.
vec3 upFor(const vec3& forward) {
  const float ax = std::fabs(forward.x), ay = std::fabs(forward.y), az = std::fabs(forward.z);
  if (ax <= ay && ax <= az) return {1.0f, 0.0f, 0.0f};
  if (ay <= az) return {0.0f, 1.0f, 0.0f};
  return {0.0f, 0.0f, 1.0f};
}

/// NDC -> texture space: s = (x + 1) / 2, t = (1 - y) / 2 (window y is down, texel row 0 is
/// the image's top), depth = z (the ZeroToOne range with the viewport's [0, 1]).
const mat4 kNdcToTexture = mat4FromRows(0.5f, 0.0f, 0.0f, 0.5f,
                                        0.0f, -0.5f, 0.0f, 0.5f,
                                        0.0f, 0.0f, 1.0f, 0.0f,
                                        0.0f, 0.0f, 0.0f, 1.0f);

std::array<vec3, 8> corners(const Bounds& b) {
  std::array<vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    c[i] = {(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
  return c;
}

}  // namespace

ShadowDepthRange fitShadowDepthRange(const vec3& position, const Bounds& bounds) {
  if (!finite(position)) fail("fitShadowDepthRange: the position must be finite");
  validateBounds(bounds);
  float farthest = 0.0f;
  for (const vec3& c : corners(bounds)) farthest = std::max(farthest, length(c - position));
  const vec3 nearest = max(bounds.min, min(position, bounds.max));  // the box point closest to the light
  const float zFar = std::max(farthest * 1.01f, 1e-3f);
  const float zNear = std::max(length(nearest - position) * 0.99f, zFar * 1e-3f);
  return {zNear, zFar};
}

struct ShadowMap::Impl {
  ShadowLightType type;
  ShadowMapSettings settings;
  std::unique_ptr<Texture> texture;
  Sampler sampler;
  Image depth;
  std::array<mat4, 6> viewProjection{};
  mat4 worldToShadow;
  float texelWorldPerW = 0.0f;
  vec3 lightPosition{0.0f};
  float depthScale = 1.0f, depthOffset = 0.0f;

  Impl(ShadowLightType t, const ShadowMapSettings& s) : type(t), settings(s) {
    validateSettings(s);
    const bool cube = t == ShadowLightType::Point;
    texture = std::make_unique<Texture>(TextureDesc{.type = cube ? TextureType::Cube : TextureType::Tex2D,
                                                    .format = Format::D32_FLOAT,
                                                    .width = s.resolution,
                                                    .height = s.resolution,
                                                    .layers = cube ? 6 : 1,
                                                    .levels = 1});
    SamplerState st;
    st.magFilter = st.minFilter = Filter::Linear;
    st.mipmapMode = MipmapMode::Nearest;
    st.maxLod = 0.0f;
    st.compareEnable = true;
    st.compareOp = CompareOp::LessOrEqual;  // lit where reference <= stored depth
    // Outside the map nothing was drawn: a border of depth 1 reads as lit. Cube faces clamp.
    const AddressMode address = cube ? AddressMode::ClampToEdge : AddressMode::ClampToBorder;
    st.addressModeU = st.addressModeV = st.addressModeW = address;
    st.borderColor = BorderColor::FloatOpaqueWhite;
    sampler = Sampler(st);
    depth = Image(Format::D32_FLOAT, s.resolution, s.resolution);
  }

  void setDirectional(const DirectionalShadowLight& light) {
    const vec3 forward = unitDirection(light.direction, "the directional light's direction");
    validateBounds(light.bounds);
    const vec3 center = light.bounds.center();
    const float radius = std::max(light.bounds.radius(), 1e-3f);
    const mat4 view = lookAt(center - forward * (2.0f * radius), center, upFor(forward));
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max()};
    float hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (const vec3& c : corners(light.bounds)) {
      const vec4 v = view * vec4(c, 1.0f);
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    }
    // Square texels over the larger side, with a margin for the filter and normal offset
    // so that receivers on the bounds' edge still find their taps inside the map.
    const float side = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-3f * radius});
    const float margin = side * static_cast<float>(settings.pcfRadius + 2 + std::ceil(settings.normalOffset)) /
                         static_cast<float>(settings.resolution);
    const float cx = 0.5f * (lo[0] + hi[0]), cy = 0.5f * (lo[1] + hi[1]);
    const float half = 0.5f * side + margin;
    const float depthMargin = 0.01f * std::max(hi[2] - lo[2], 1e-3f * radius);
    const mat4 proj = orthographic(cx - half, cx + half, cy - half, cy + half, -hi[2] - depthMargin, -lo[2] + depthMargin);
    viewProjection[0] = proj * view;
    worldToShadow = kNdcToTexture * viewProjection[0];
    texelWorldPerW = 2.0f * half / static_cast<float>(settings.resolution);
  }

  void setSpot(const SpotShadowLight& light) {
    if (!finite(light.position)) fail("the spot light's position must be finite");
    const vec3 forward = unitDirection(light.direction, "the spot light's direction");
    if (!(light.outerConeAngle > 0.0f && light.outerConeAngle <= 1.5f))
      fail("the spot light's outerConeAngle must lie in (0, 1.5] radians, got " + std::to_string(light.outerConeAngle));
    validateDepthRange(light.zNear, light.zFar);
    const float fovy = 2.0f * light.outerConeAngle;
    const mat4 view = lookAt(light.position, light.position + forward, upFor(forward));
    viewProjection[0] = perspective(fovy, 1.0f, light.zNear, light.zFar) * view;
    worldToShadow = kNdcToTexture * viewProjection[0];
    texelWorldPerW = 2.0f * std::tan(0.5f * fovy) / static_cast<float>(settings.resolution);
    lightPosition = light.position;
  }

  void setPoint(const PointShadowLight& light) {
    if (!finite(light.position)) fail("the point light's position must be finite");
    validateDepthRange(light.zNear, light.zFar);
    lightPosition = light.position;
    depthScale = light.zFar / (light.zFar - light.zNear);
    depthOffset = light.zFar * light.zNear / (light.zFar - light.zNear);
    // Vulkan "Cube Map Face Selection": face f shows the directions whose major axis it is,
    // at s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2. A pass renders NDC x = 2s - 1 and,
    // with window y down, NDC y = 1 - 2t = -tc / |ma|, and w = |ma|. Rows: sc, tc, |ma|.
    struct FaceAxes {
      vec3 sc, tc, ma;
    };
    constexpr FaceAxes kFaces[6] = {
        {{0, 0, -1}, {0, -1, 0}, {1, 0, 0}},  {{0, 0, 1}, {0, -1, 0}, {-1, 0, 0}},
        {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},
        {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}},   {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
    };
    const mat4 toLight = translate(-light.position);
    for (int f = 0; f < 6; ++f) {
      const FaceAxes& a = kFaces[f];
      const mat4 face = mat4FromRows(a.sc.x, a.sc.y, a.sc.z, 0.0f,
                                     -a.tc.x, -a.tc.y, -a.tc.z, 0.0f,
                                     depthScale * a.ma.x, depthScale * a.ma.y, depthScale * a.ma.z, -depthOffset,
                                     a.ma.x, a.ma.y, a.ma.z, 0.0f);
      viewProjection[f] = face * toLight;
    }
    worldToShadow = mat4();
  }
};

ShadowMap::ShadowMap(const DirectionalShadowLight& light, const ShadowMapSettings& settings)
    : impl_(std::make_unique<Impl>(ShadowLightType::Directional, settings)) {
  impl_->setDirectional(light);
}
ShadowMap::ShadowMap(const SpotShadowLight& light, const ShadowMapSettings& settings)
    : impl_(std::make_unique<Impl>(ShadowLightType::Spot, settings)) {
  impl_->setSpot(light);
}
ShadowMap::ShadowMap(const PointShadowLight& light, const ShadowMapSettings& settings)
    : impl_(std::make_unique<Impl>(ShadowLightType::Point, settings)) {
  impl_->setPoint(light);
}
ShadowMap::ShadowMap(ShadowMap&&) noexcept = default;
ShadowMap& ShadowMap::operator=(ShadowMap&&) noexcept = default;
ShadowMap::~ShadowMap() = default;

void ShadowMap::setLight(const DirectionalShadowLight& light) {
  if (impl_->type != ShadowLightType::Directional) fail("setLight: a directional light for another light type's map");
  impl_->setDirectional(light);
}
void ShadowMap::setLight(const SpotShadowLight& light) {
  if (impl_->type != ShadowLightType::Spot) fail("setLight: a spot light for another light type's map");
  impl_->setSpot(light);
}
void ShadowMap::setLight(const PointShadowLight& light) {
  if (impl_->type != ShadowLightType::Point) fail("setLight: a point light for another light type's map");
  impl_->setPoint(light);
}

ShadowLightType ShadowMap::type() const { return impl_->type; }
const ShadowMapSettings& ShadowMap::settings() const { return impl_->settings; }
int ShadowMap::faceCount() const { return impl_->type == ShadowLightType::Point ? 6 : 1; }
const mat4& ShadowMap::viewProjection(int face) const {
  if (face < 0 || face >= faceCount())
    fail("viewProjection: face " + std::to_string(face) + " of a map with " + std::to_string(faceCount()));
  return impl_->viewProjection[face];
}
const mat4& ShadowMap::worldToShadow() const { return impl_->worldToShadow; }
const Texture& ShadowMap::texture() const { return *impl_->texture; }

Shadow2DUniforms ShadowMap::shadow2D() const {
  if (impl_->type == ShadowLightType::Point) fail("shadow2D: a point light's map is a cube (use shadowCube)");
  Shadow2DUniforms u;
  u.map = SampledTexture(*impl_->texture, impl_->sampler);
  u.worldToShadow = impl_->worldToShadow;
  u.texelSize = 1.0f / static_cast<float>(impl_->settings.resolution);
  u.texelWorldPerW = impl_->texelWorldPerW;
  u.normalOffset = impl_->settings.normalOffset;
  u.pcfRadius = impl_->settings.pcfRadius;
  return u;
}

ShadowCubeUniforms ShadowMap::shadowCube() const {
  if (impl_->type != ShadowLightType::Point) fail("shadowCube: only a point light's map is a cube (use shadow2D)");
  ShadowCubeUniforms u;
  u.map = SampledTexture(*impl_->texture, impl_->sampler);
  u.lightPosition = impl_->lightPosition;
  u.depthScale = impl_->depthScale;
  u.depthOffset = impl_->depthOffset;
  u.texelSize = 2.0f / static_cast<float>(impl_->settings.resolution);
  u.normalOffset = impl_->settings.normalOffset;
  u.pcfRadius = impl_->settings.pcfRadius;
  return u;
}

// --- the depth passes ------------------------------------------------------------------------

namespace {

/// What a depth pipeline bakes: the vertex layout, topology and the map's bias state.
struct DepthPipelineKey {
  std::uint32_t stride;
  VertexFormat format;
  Topology topology;
  bool depthClamp;
  DepthBiasState bias;

  bool operator==(const DepthPipelineKey& o) const {
    return stride == o.stride && format == o.format && topology == o.topology && depthClamp == o.depthClamp &&
           bias.constantFactor == o.bias.constantFactor && bias.slopeFactor == o.bias.slopeFactor &&
           bias.clamp == o.bias.clamp;
  }
};

void validateCaster(const ShadowCaster& c, std::size_t index) {
  const auto bad = [&](const std::string& what) {
    throw ApiError("ShadowMapRenderer: caster " + std::to_string(index) + " " + what);
  };
  if (c.vertices == nullptr) bad("has no vertex buffer");
  if (c.positionFormat != VertexFormat::Float3 && c.positionFormat != VertexFormat::Float4)
    bad("has a position format other than Float3 or Float4");
  if (c.stride < vertexFormatSize(c.positionFormat)) bad("has a stride smaller than its position");
  if (c.positionOffset > c.vertices->size()) bad("has a position offset past the end of its vertex buffer");
  if (c.topology != Topology::TriangleList && c.topology != Topology::TriangleStrip &&
      c.topology != Topology::TriangleFan)
    bad("is not a triangle list, strip or fan");
  if (c.indexType != IndexType::U16 && c.indexType != IndexType::U32) bad("has an unknown index type");
}

}  // namespace

struct ShadowMapRenderer::Impl {
  Device& device;
  std::vector<std::pair<DepthPipelineKey, std::unique_ptr<Pipeline<render::ShadowDepthShader>>>> pipelines;
  CommandBuffer commands;

  explicit Impl(Device& d) : device(d) {}

  const Pipeline<render::ShadowDepthShader>& pipelineFor(const DepthPipelineKey& key) {
    for (const auto& [k, p] : pipelines)
      if (k == key) return *p;
    PipelineState state;
    state.vertexLayout.bindings = {{0, key.stride, InputRate::Vertex}};
    state.vertexLayout.attributes = {{0, 0, key.format, 0}};
    state.topology = key.topology;
    state.cullMode = CullMode::None;
    state.depth = {true, true, CompareOp::Less};
    state.depthBias = key.bias;
    // Orthographic maps: casters between the light and the fitted box are clamped onto the
    // near plane rather than clipped away, so they still cast ("pancaking").
    state.depthClampEnable = key.depthClamp;
    pipelines.emplace_back(key, std::make_unique<Pipeline<render::ShadowDepthShader>>(
                                    device.createPipeline<render::ShadowDepthShader>(state)));
    return *pipelines.back().second;
  }
};

ShadowMapRenderer::ShadowMapRenderer(Device& device) : impl_(std::make_unique<Impl>(device)) {}
ShadowMapRenderer::~ShadowMapRenderer() = default;

void ShadowMapRenderer::record(CommandBuffer& commands, ShadowMap& map, std::span<const ShadowCaster> casters) {
  for (std::size_t i = 0; i < casters.size(); ++i) validateCaster(casters[i], i);
  ShadowMap::Impl& m = *map.impl_;
  const ShadowMapSettings& s = m.settings;
  const DepthBiasState bias{true, s.constantBias, s.biasClamp, s.slopeBias};
  const bool depthClamp = m.type == ShadowLightType::Directional;
  ClearValues clear;
  clear.depth = 1.0f;
  for (int face = 0; face < map.faceCount(); ++face) {
    commands.beginRendering(RenderTarget::of(nullptr, &m.depth), clear);
    const PipelineBase* bound = nullptr;
    for (const ShadowCaster& c : casters) {
      if (c.count == 0) continue;
      const PipelineBase& pipeline = impl_->pipelineFor({c.stride, c.positionFormat, c.topology, depthClamp, bias});
      if (&pipeline != bound) {
        commands.bindPipeline(pipeline);
        bound = &pipeline;
      }
      commands.setUniforms(render::ShadowDepthShader{m.viewProjection[face] * c.world});
      commands.bindVertexBuffer(0, *c.vertices, c.positionOffset);
      if (c.indices) {
        commands.bindIndexBuffer(*c.indices, c.indexType);
        commands.drawIndexed(c.count, 1, c.first, c.vertexOffset);
      } else {
        commands.draw(c.count, 1, c.first);
      }
    }
    commands.endRendering();
    commands.copyImageToTexture(m.depth, *m.texture, 0, face);
  }
}

void ShadowMapRenderer::render(ShadowMap& map, std::span<const ShadowCaster> casters) {
  impl_->commands.reset();
  record(impl_->commands, map, casters);
  impl_->device.queue().submit(impl_->commands).wait();
}

}  // namespace softgpu
