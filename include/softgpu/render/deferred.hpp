// Forward and deferred rendering of lit surfaces under many point lights (issue 6, "Render
// paths"). Both paths draw the same mesh draws with the same lighting function and give the
// same HDR image (within the bound stated in tests/unit/render_deferred_test.cpp); they
// differ in cost:
//
//   Forward:  one pass; every fragment loops over all N lights: cost ~ pixels * overdraw * N.
//   Deferred: a geometry pass writes the G-buffer (multiple render targets, below); the
//             G-buffer images are uploaded as textures (Texture::upload, linear layout: one
//             memcpy per row); then a lighting pass draws one screen rectangle per light
//             (the projected bounds of its sphere of influence, depth-tested against the
//             G-buffer depth), additively blended into the light accumulation target:
//             cost ~ pixels + sum over lights of the pixels their rectangle covers.
//
// G-buffer layout (GBuffer below), 28 bytes per pixel:
//   RT0 RGBA8_UNORM   albedo.rgb (linear), a = 1 (reserved: occlusion)
//   RT1 RGBA8_UNORM   view-space normal, octahedral encoding, each of its two coordinates a
//                     16-bit UNORM split into two bytes: (x high, x low, y high, y low).
//                     16 bits per coordinate keep the normal within ~5e-5 rad, finer than
//                     RG16_FLOAT (11 significant bits near +-1) at the same 4 bytes, and RGBA8
//                     is the format the backend writes and texelFetch reads vectorized.
//   RT2 RGBA8_UNORM   material: r = Blinn-Phong specular strength, g = roughness,
//                     b = metallic, a = 1 (roughness and metallic for a PBR lighting model)
//   RT3 RGBA32_FLOAT  light accumulation: the geometry pass writes the ambient term, the
//                     lighting pass adds each light (float: 1024 additive blends lose nothing)
//   depth D32_FLOAT   position is reconstructed from it and the inverse projection
//
// Lighting is pluggable: LightingModel names the function both paths call per light
// (src/render/shading/point_lighting.hpp); a new model is a new struct there and a case in
// src/render/deferred_renderer.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "softgpu/buffer.hpp"
#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu {

class Device;

/// The interleaved vertex the lit renderers read (as MeshRenderer's): location 0 position
/// (x, y, z, w), 1 normal, 2 texture coordinate; 36 bytes.
struct LitVertex {
  vec4 position;
  vec3 normal;
  vec2 uv;
};

/// The surface parameters of one draw. Values in [0, 1]; the deferred path stores them as
/// 8-bit UNORM (so the forward path matches it exactly for values k / 255).
struct SurfaceMaterial {
  vec3 albedo{0.8f};       ///< linear diffuse color
  float specular = 0.3f;   ///< Blinn-Phong specular strength (exponent 32)
  float roughness = 0.5f;  ///< for PBR models; Blinn-Phong ignores it
  float metallic = 0.0f;   ///< for PBR models; Blinn-Phong ignores it
};

/// One indexed draw (U32 indices, triangle list) of LitVertex vertices.
struct LitDraw {
  const Buffer* vertices = nullptr;
  const Buffer* indices = nullptr;
  std::uint32_t indexCount = 0;
  mat4 model{};  ///< object -> world
  SurfaceMaterial material;
};

/// A point light with a finite range: its contribution falls smoothly to exactly 0 at
/// `range` (attenuation (1 - d^2 / range^2)^2 for d < range), which bounds its screen
/// rectangle in the deferred path. KHR_lights_punctual lights with range 0 (infinite) need a
/// range chosen by the caller, e.g. where intensity / d^2 drops below the display's step.
struct PointLight {
  vec3 position{0.0f};  ///< world space
  vec3 color{1.0f};     ///< linear color times intensity
  float range = 1.0f;   ///< > 0 and finite
};

enum class RenderPath : std::uint8_t { Forward, Deferred };
/// The lighting function of both paths (see point_lighting.hpp).
enum class LightingModel : std::uint8_t { BlinnPhong };

/// The camera of a frame: world -> view (right-handed, looking down -z) and view -> clip
/// (clip z in [0, w]; a reverse-Z projection needs LitRenderSettings::reverseZ).
struct LitCamera {
  mat4 view{};
  mat4 projection{};
};

struct LitRenderSettings {
  int width = 1280;
  int height = 720;
  RenderPath path = RenderPath::Deferred;
  LightingModel model = LightingModel::BlinnPhong;
  vec3 ambient{0.03f};               ///< ambient light: adds albedo * ambient
  vec4 background{0.0f, 0.0f, 0.0f, 1.0f};  ///< clear color of the HDR target (linear)
  /// The projection maps near to depth 1 and far to 0: depth clears to 0 and tests Greater.
  bool reverseZ = false;
  CullMode cull = CullMode::Back;
};

/// The deferred path's render targets after a frame (see the layout above).
struct GBuffer {
  Image albedo;    ///< RGBA8_UNORM
  Image normal;    ///< RGBA8_UNORM, octahedral, 16 bits per coordinate
  Image material;  ///< RGBA8_UNORM: specular, roughness, metallic, 1
  Image depth;     ///< D32_FLOAT
};

/// Renders lit draws under point lights, by the forward or the deferred path. Holds its
/// render targets and pipelines; a frame in the steady state allocates nothing once the
/// light count stays at or below the largest seen.
class LitRenderer {
 public:
  /// Throws ApiError for bad sizes (Image's limits) or enum values.
  LitRenderer(Device& device, const LitRenderSettings& settings);
  ~LitRenderer();
  LitRenderer(const LitRenderer&) = delete;
  LitRenderer& operator=(const LitRenderer&) = delete;

  /// Renders one frame and waits for it. Throws ApiError for a draw without buffers or with
  /// an index count that is not a multiple of 3, and for a light whose range is not finite
  /// and positive (naming the draw or light index).
  void render(const LitCamera& camera, std::span<const LitDraw> draws, std::span<const PointLight> lights);

  /// The HDR image of the last frame: RGBA32_FLOAT, linear, row 0 = top, alpha 1 where
  /// something was drawn and background.w elsewhere.
  const Image& color() const;
  /// Window depth of the last frame (D32_FLOAT); the deferred path's G-buffer depth.
  const Image& depth() const;
  /// The G-buffer of the last deferred frame (its images are allocated in either path).
  const GBuffer& gbuffer() const;
  const LitRenderSettings& settings() const;
  /// Fragments shaded in the last frame's passes (geometry + lighting, or the forward pass).
  std::uint64_t fragmentsShaded() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softgpu
