// Renders one mesh with one of the built-in shading modes: the renderer behind
// `softgpu render`. It records a command buffer per frame on the public pipeline API.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/scene/mesh.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu {

class Device;

enum class ShadingMode { Phong, Gouraud, Flat, Unlit, Normal, Depth, Id, Texture };

/// How triangles combine with what is drawn before them (lpref's --blend): off writes,
/// alpha is "over" (src_alpha, one_minus_src_alpha), additive is one, one; both add.
enum class BlendMode { Off, Alpha, Additive };

/// Parses "phong", "gouraud", ... ; std::nullopt for an unknown name.
std::optional<ShadingMode> parseShadingMode(std::string_view name);
std::string_view shadingModeName(ShadingMode mode);

struct Camera {
  vec3 eye{0.0f, 0.0f, 1.0f};
  vec3 target{0.0f};
  vec3 up{0.0f, 1.0f, 0.0f};
  float fovYDegrees = 45.0f;
  float zNear = 0.1f;
  float zFar = 100.0f;
};

/// The camera `softgpu render` uses when given none: eye at the bounds' center plus
/// (0, 0, 2.5 r), looking at the center, up +y, fov 45, near 0.1 r, far 10 r (r = half diagonal).
Camera frameBounds(const Bounds& bounds);

struct MeshRenderSettings {
  int width = 1280;
  int height = 720;
  Camera camera;
  ShadingMode shading = ShadingMode::Phong;
  CullMode cull = CullMode::None;
  /// Triangles filled, as wireframe (Line) or as their vertices (Point); see PipelineState.
  PolygonMode polygonMode = PolygonMode::Fill;
  float lineWidth = 1.0f;  ///< wireframe line width in pixels, (0, kMaxLineWidth]
  float pointSize = 1.0f;  ///< point side in pixels, (0, kMaxPointSize]
  bool depthTest = true;
  vec3 color{1.0f};          ///< material color (linear)
  vec3 background{0.0f};     ///< clear color (linear); id mode always clears to 0
  vec3 lightDir{0.3f, 0.4f, 1.0f};  ///< view-space direction towards the light
  /// Positions are clip-space (x, y, z, w) already: no camera transform is applied.
  bool clipSpace = false;
  /// Blending in face order onto the background (cleared with alpha 0 when on), every
  /// shading mode writing alpha = opacity. The depth test stays as set (hidden faces do not
  /// blend). Depth mode's preview comes from the depth buffer, so blending leaves it alone.
  BlendMode blend = BlendMode::Off;
  float opacity = 1.0f;
  /// The base color texture (texel row 0 = t = 0, so OBJ v = 0 is row 0): the texture mode
  /// shows it alone; phong and gouraud multiply the material color by it. The mesh needs
  /// texture coordinates then. Null: no texture (the texture mode then fails unless a
  /// material gives one).
  std::shared_ptr<const Texture> texture;
  /// The materials of the mesh (Mesh::materials, Mesh::triangleMaterials) in the phong, flat,
  /// gouraud and texture modes: a material's triangles take its Kd as their color, its `d` times
  /// `opacity` as their alpha, and its materialTextures entry (or, when that is null, `texture`)
  /// as their texture; triangles without a material take `color` and `texture`. In the texture
  /// mode a triangle without any texture is white. The triangles still draw in file order (one
  /// draw per run of consecutive triangles with the same material). Off: `color` and `texture`
  /// for the whole mesh, as for a mesh without materials.
  bool useMaterials = true;
  /// The diffuse texture (MTL map_Kd) of each mesh material, indexed as Mesh::materials (so at
  /// most that many entries); a null or missing entry is a material without a texture. The
  /// textures must outlive the renderer.
  std::vector<std::shared_ptr<const Texture>> materialTextures;
  /// How the textures are sampled (default: trilinear, repeat).
  SamplerState sampler = SamplerState::preset(Filter::Linear, true, 1.0f, AddressMode::Repeat);
  /// Samples per pixel (1, 2, 4, 8 or 16): above 1 the frame renders multisampled and is
  /// resolved (color and depth averaged) into color() and depth().
  int samples = 1;
  /// Whether depth() holds the frame's depth. Off, the depth buffer serves the depth test
  /// only: it is not written back (StoreOp::DontCare), which saves a frame's worth of memory
  /// traffic, and depth() holds nothing of the frame. The depth shading mode keeps it anyway.
  bool keepDepth = true;
};

/// Holds the GPU-side copy of a mesh and renders frames of it.
class MeshRenderer {
 public:
  /// Throws ApiError when the texture mode has no texture, a texture is given for a mesh
  /// without texture coordinates, or there are more materialTextures than materials.
  MeshRenderer(Device& device, const Mesh& mesh, const MeshRenderSettings& settings);
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  /// Renders one frame and waits for it.
  void renderFrame();

  /// The last frame as RGBA8 UNORM (values written as the shading computes them, as
  /// llvmpipe's reference does; id mode holds the 24-bit id in RGB), row 0 = top.
  const Image& color() const;
  /// Window depth of the last frame, one float per pixel, row 0 = top (1 where nothing was drawn).
  const Image& depth() const;
  /// Statistics of the last frame's draws, summed.
  const PipelineStatistics& statistics() const;
  /// Frontend and backend time of the last frame.
  const StageTimings& stageTimings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softgpu
