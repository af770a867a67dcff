// Shadow maps: the light-space depth passes of directional, spot and point lights, rendered
// by the pipeline as depth-only draws with a slope-scaled depth bias and copied into D32_FLOAT
// textures that shaders sample through comparison samplers (render/shadow_sampling.hpp).
//
//   ShadowMapRenderer shadows(device);
//   ShadowMap sun(DirectionalShadowLight{direction, sceneBounds}, {.resolution = 2048});
//   shadows.record(commands, sun, casters);     // before the pass that samples it
//   shader.shadow = sun.shadow2D();             // uniforms for shadowVisibility()
//
// A directional light gets an orthographic view fitted around given world bounds, a spot
// light a perspective of its cone, a point light six 90 degree perspectives, one per cube
// face in Vulkan's order (+X, -X, +Y, -Y, +Z, -Z), each storing the window depth of its
// nearest caster. Depth is standard (clear 1, Less), not reverse-Z: the maps are small and
// bounded, and LessOrEqual comparison reads "lit".
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "softgpu/buffer.hpp"
#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/render/shadow_sampling.hpp"
#include "softgpu/scene/mesh.hpp"
#include "softgpu/texture.hpp"

namespace softgpu {

class CommandBuffer;
class Device;

/// One draw of shadow-casting geometry, as a flattened draw list holds it: the draw's own
/// vertex buffer (only the position attribute is read), its index buffer and its world
/// matrix. Positions are final object-space positions (skinning and morphing done already).
/// Every triangle casts, whichever way it faces (no culling: open meshes cast too).
struct ShadowCaster {
  const Buffer* vertices = nullptr;
  std::uint32_t stride = 12;          ///< bytes from one vertex to the next
  std::uint32_t positionOffset = 0;   ///< bytes from a vertex's start to its position
  VertexFormat positionFormat = VertexFormat::Float3;  ///< Float3 or Float4
  const Buffer* indices = nullptr;    ///< null: a non-indexed draw
  IndexType indexType = IndexType::U32;
  std::uint32_t count = 0;            ///< indices, or vertices when non-indexed
  std::uint32_t first = 0;            ///< first index, or first vertex
  std::int32_t vertexOffset = 0;      ///< added to each index
  Topology topology = Topology::TriangleList;  ///< triangle lists, strips and fans
  mat4 world;
};

enum class ShadowLightType : std::uint8_t { Directional, Spot, Point };

struct ShadowMapSettings {
  /// Texels per side (per face for a point light), 1 to Texture::kMaxDimension.
  int resolution = 1024;
  /// The depth pass's DepthBiasState (Vulkan "Depth Bias"): constant in units of the D32
  /// format's resolvable difference at the triangle's depth, slope times the triangle's
  /// window depth slope per texel. A 2x2 compare reaches sqrt(2) texels from the receiver,
  /// so slopeBias >= 1.5 keeps planes free of acne; pcfRadius r reaches sqrt(2) (r + 1).
  float constantBias = 8.0f;
  float slopeBias = 1.5f;
  float biasClamp = 0.0f;  ///< 0: no clamp (DepthBiasState::clamp)
  /// The receiver's offset along its normal in texels (Shadow2DUniforms::normalOffset).
  float normalOffset = 1.0f;
  /// 0 to kMaxShadowPcfRadius: the width of the PCF kernel shadowVisibility() applies.
  int pcfRadius = 0;
};

/// A directional light shining along `direction` (need not be unit) over the world box
/// `bounds`, which should hold every caster and receiver: the orthographic view is fitted
/// around it (with a margin of a few texels for the filter).
struct DirectionalShadowLight {
  vec3 direction{0.0f, -1.0f, 0.0f};
  Bounds bounds;
};

/// A spot light at `position` shining along `direction` with the cone half-angle
/// outerConeAngle (radians, in (0, 1.5], as glTF's outerConeAngle); depth from zNear to zFar
/// (fitShadowDepthRange gives a range around world bounds).
struct SpotShadowLight {
  vec3 position{0.0f};
  vec3 direction{0.0f, -1.0f, 0.0f};
  float outerConeAngle = 0.7853982f;
  float zNear = 0.05f;
  float zFar = 100.0f;
};

/// A point light at `position`; depth from zNear to zFar along each face's axis.
struct PointShadowLight {
  vec3 position{0.0f};
  float zNear = 0.05f;
  float zFar = 100.0f;
};

struct ShadowDepthRange {
  float zNear = 0.0f, zFar = 0.0f;
};
/// A depth range for a spot or point light at `position` that holds the world box `bounds`:
/// far just past the farthest corner, near at the box's distance (at least far / 1000).
ShadowDepthRange fitShadowDepthRange(const vec3& position, const Bounds& bounds);

/// A light's shadow map: the depth texture, the depth target it is rendered into, and the
/// light-space matrices. Validates everything (ApiError: resolution outside 1 to
/// Texture::kMaxDimension, non-finite or negative biases, pcfRadius outside 0 to
/// kMaxShadowPcfRadius, a zero or non-finite direction, bad cone angles or depth ranges).
/// The texture keeps its address when the ShadowMap is moved, so uniforms taken from it stay
/// valid while the ShadowMap lives.
class ShadowMap {
 public:
  ShadowMap(const DirectionalShadowLight& light, const ShadowMapSettings& settings = {});
  ShadowMap(const SpotShadowLight& light, const ShadowMapSettings& settings = {});
  ShadowMap(const PointShadowLight& light, const ShadowMapSettings& settings = {});
  ShadowMap(ShadowMap&&) noexcept;
  ShadowMap& operator=(ShadowMap&&) noexcept;
  ~ShadowMap();

  /// Moves the light (recomputes the matrices; the texture is stale until rendered again).
  /// A light of another type than the map's throws ApiError.
  void setLight(const DirectionalShadowLight& light);
  void setLight(const SpotShadowLight& light);
  void setLight(const PointShadowLight& light);

  ShadowLightType type() const;
  const ShadowMapSettings& settings() const;
  /// 1, or 6 for a point light.
  int faceCount() const;
  /// World -> clip space of the depth pass of `face` (0 unless a point light).
  const mat4& viewProjection(int face = 0) const;
  /// Directional and spot: world -> homogeneous (s, t, depth) texture coordinates (the
  /// viewProjection followed by NDC -> [0, 1] with t down). Identity for a point light.
  const mat4& worldToShadow() const;
  /// The depth texture: Tex2D, or Cube for a point light; D32_FLOAT, one level.
  const Texture& texture() const;
  /// The shader uniforms for shadowVisibility(): shadow2D() for directional and spot lights,
  /// shadowCube() for point lights (the other type throws ApiError).
  Shadow2DUniforms shadow2D() const;
  ShadowCubeUniforms shadowCube() const;

 private:
  friend class ShadowMapRenderer;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Records the depth passes of shadow maps on the public pipeline API. It owns the depth-only
/// pipelines (one per vertex stride, position format and topology met so far), so it must
/// outlive the submissions it records into.
class ShadowMapRenderer {
 public:
  explicit ShadowMapRenderer(Device& device);
  ~ShadowMapRenderer();
  ShadowMapRenderer(const ShadowMapRenderer&) = delete;
  ShadowMapRenderer& operator=(const ShadowMapRenderer&) = delete;

  /// Records, for each face of `map`, a depth-only pass drawing every caster and a copy of
  /// the depth into the map's texture (CommandBuffer::copyImageToTexture), outside any render
  /// pass. Passes recorded after it in `commands` sample the new map. ApiError for a caster
  /// without vertices, a position format other than Float3/Float4, a stride smaller than the
  /// position, or a non-triangle topology.
  void record(CommandBuffer& commands, ShadowMap& map, std::span<const ShadowCaster> casters);
  /// record() into the renderer's own command buffer, submitted and waited for.
  void render(ShadowMap& map, std::span<const ShadowCaster> casters);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softgpu
