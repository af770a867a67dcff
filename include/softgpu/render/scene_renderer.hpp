// Renders a scene::Scene (a glTF scene) with the forward path: each frame the scene is
// flattened (render/scene_flattening.hpp) into grouped opaque draws and sorted blended
// draws, morph targets are blended on the CPU, and the draws are recorded on the public
// pipeline API with skinning in the vertex shader. The shading modes are MeshRenderer's
// (render/mesh_renderer.hpp); depth is reverse-Z with a 32-bit float buffer by default.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "softgpu/image.hpp"
#include "softgpu/render/environment.hpp"
#include "softgpu/render/fog.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/render/scene_flattening.hpp"
#include "softgpu/render/tone_mapping.hpp"
#include "softgpu/scene/scene.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu {

class Device;

/// How depth is stored and compared. Reverse: D32_FLOAT, near maps to 1 and far to 0
/// (perspectiveReverseZ), compare Greater, clear 0: float's dense values near 0 balance the
/// 1/z crowding of far depths, so precision is even over distance. Standard: D24 UNORM (the
/// D24_UNORM_S8_UINT format), near 0 and far 1 (perspective), compare Less, clear 1.
enum class DepthMode { Reverse, Standard };

/// "reverse", "standard"; std::nullopt for another name.
std::optional<DepthMode> parseDepthMode(std::string_view name);
std::string_view depthModeName(DepthMode mode);

namespace render {

/// What a scene frame looks through: the view matrix (world -> view, camera down -z) and the
/// lens of a glTF camera (aspectRatio 0 = the image's, zfar 0 = infinite).
struct SceneViewCamera {
  mat4 view;
  scene::SceneCamera lens;
};

/// The scene camera of a flattened camera node: view = inverse(node world).
SceneViewCamera sceneViewCamera(const scene::Scene& scene, const FlatCamera& camera);
/// A look-at camera (MeshRenderer's, fov in degrees) as a perspective scene camera.
SceneViewCamera lookAtViewCamera(const Camera& camera);
/// The projection of a lens for an image of aspect width / height, clip z in [0, w], in the
/// depth mode's direction (an infinite far plane for zfar 0).
mat4 projectionMatrix(const scene::SceneCamera& lens, float imageAspect, DepthMode depthMode);

/// The world-space box of the default scene at rest (every primitive, no culling); min > max
/// when the scene draws nothing.
Bounds sceneBounds(const scene::Scene& scene, std::span<const scene::Node> pose = {});

/// The glTF metallic-roughness shading (the PBR mode; docs/scene_rendering.md): every map of
/// the material (base color x vertex color, metallic-roughness, normal with tangents,
/// occlusion, emissive x KHR_materials_emissive_strength), KHR_texture_transform and uv sets,
/// alpha modes and double-sided materials, lit by the scene's KHR_lights_punctual lights (the
/// first PunctualLightList::kMaxLights of the walk) plus image-based light, then tone mapped
/// and sRGB encoded in the shader (color() stays RGBA8 UNORM, holding display values).
struct ScenePbrSettings {
  bool enabled = false;  ///< true: every draw shades with PBR and SceneRenderSettings::shading is ignored
  /// The image-based light (Environment::defaultSky(), Environment::fromFile(...)); it must
  /// outlive the renderer and may be shared by many. Null: no image-based light.
  const Environment* environment = nullptr;
  float environmentIntensity = 1.0f;  ///< finite, >= 0
  ToneMapOperator toneMap = ToneMapOperator::KhronosPbrNeutral;
  float exposure = 1.0f;  ///< linear multiplier before the tone curve: finite, > 0
};

struct SceneRenderSettings {
  int width = 1280;
  int height = 720;
  /// Phong and gouraud light the base color (factor x vertex color x texture) with one white
  /// light; unlit shows the base color; texture the base color texture alone; normal the
  /// world-space normal; id the triangle ids of the depth-first walk (see FlatScene's
  /// DrawItem::firstTriangleId); depth a gray preview (nearest 255 down to 55). Normal, id and
  /// depth show geometry: they ignore alpha modes (no masking, no blending). Flat shades
  /// triangle lists with face normals, other topologies as phong.
  ShadingMode shading = ShadingMode::Phong;
  DepthMode depthMode = DepthMode::Reverse;
  int samples = 1;  ///< 1, 2, 4, 8 or 16: above 1 rendered multisampled and resolved
  /// Whether depth() holds the frame's depth. Off, the depth buffer serves the depth test
  /// only: it is not written back (StoreOp::DontCare), which saves a frame's worth of memory
  /// traffic, and depth() holds nothing of the frame. The depth shading mode keeps it anyway.
  bool keepDepth = true;
  vec3 background{0.0f};              ///< clear color; id and depth modes clear to 0
  vec3 lightDir{0.3f, 0.4f, 1.0f};    ///< view-space direction towards the light
  bool frustumCulling = true;
  ScenePbrSettings pbr;  ///< pbr.enabled selects the PBR mode
  /// Shadows and fog (docs/scene_rendering.md "Scene lights, shadows and fog"). Phong and
  /// flat light with the scene's first KHR_lights_punctual light when it has one (white, its
  /// color and intensity ignored; gouraud too), else with lightDir. Shadows: a shadow map of
  /// that light each frame (directional: fitted to the scene's bounds; spot: its cone; point:
  /// a cube), sampled by phong, flat and pbr; without a scene light the lightDir light gets a
  /// directional shadow in phong and flat (pbr then has no punctual light to shadow). Auto:
  /// on when the scene has a light.
  enum class Shadows { Auto, On, Off } shadows = Shadows::Auto;
  int shadowResolution = 2048;  ///< texels per side (per cube face), 1 to Texture::kMaxDimension
  int shadowPcfRadius = 1;      ///< 0 to kMaxShadowPcfRadius
  /// Fog in the lit modes (phong, flat, gouraud, pbr), over the view-space distance; pbr
  /// mixes it into the linear radiance before tone mapping.
  FogSettings fog;
};

/// Holds the GPU-side copy of a scene (vertex and index buffers per primitive, uploaded once)
/// and renders frames of it. The scene must outlive the renderer.
class SceneRenderer {
 public:
  /// Throws ApiError for bad settings or a primitive with inconsistent attribute counts.
  SceneRenderer(Device& device, const scene::Scene& scene, const SceneRenderSettings& settings);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders one frame and waits for it. `pose` replaces the scene's nodes (an animated
  /// pose from the same hierarchy), empty = the scene's own transforms and weights.
  void renderFrame(const SceneViewCamera& camera, std::span<const scene::Node> pose = {});

  /// The last frame as RGBA8 UNORM (values as the shading computes them; id mode holds the
  /// 24-bit id in RGB), row 0 = top.
  const Image& color() const;
  /// The last frame's window depth, one float per pixel (reverse-Z: 1 near, 0 nothing drawn).
  const Image& depth() const;
  /// Pipeline statistics summed over the last frame's draws.
  const PipelineStatistics& statistics() const;
  const StageTimings& stageTimings() const;
  /// The last frame's flattened lists (what was drawn, in draw order) and their statistics.
  const FlatScene& flatScene() const;
  const SceneStatistics& sceneStatistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
}  // namespace softgpu
