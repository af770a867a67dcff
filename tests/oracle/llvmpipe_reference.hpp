// The llvmpipe oracle of softgpu's differential tests: renders triangles given in softgpu's
// clip space through Mesa's llvmpipe (OSMesa) and returns the image in softgpu's conventions
// (row 0 = top, top-left fill rule, clip z in [0, w]), so the two can be compared pixel by
// pixel. It stands in for "what a user's GPU driver would draw" at the rasterizer's output:
// which triangle covers which pixel center, with or without a depth test.
//
// How llvmpipe is made to follow softgpu's conventions (see the .cpp for the details):
// - Fill rule: llvmpipe owns the LEFT and BOTTOM edges of a y-down image. Mirroring the
//   scene vertically (clip y -> -y) and reading GL's bottom-up rows as top-down turns that
//   into softgpu's top-left rule without moving any vertex off its 1/256 px grid position.
// - Guard band: llvmpipe clips triangles to its viewport and re-snaps the new vertices, so a
//   triangle that crosses the viewport would differ at a few pixels. With a margin the scene
//   is drawn into a larger canvas, clip x and y scaled so every vertex keeps its window
//   position inside the canvas, and the canvas is cropped back to the viewport.
// - Depth: glClipControl(GL_ZERO_TO_ONE) makes GL clip to 0 <= z <= w and use z/w as the
//   window depth, as softgpu does by default, with no arithmetic on z at all.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgpu/math/clip_depth_range.hpp"

namespace softgpu::oracle {

/// A vertex position in clip space, (x, y, z, w), in softgpu's conventions (NDC +y is up).
using ClipPosition = std::array<float, 4>;

/// Thrown when no OSMesa/llvmpipe context can be created: the oracle cannot run here.
class OracleUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdRenderOptions {
  /// GL_LESS against a depth buffer cleared to 1. Off: triangles are drawn in index order and
  /// a later one overwrites an earlier one.
  bool depthTest = true;
  /// Pixels of extra canvas on each side of the viewport (cropped away). Must exceed how far
  /// any triangle reaches beyond the viewport, else llvmpipe clips it (see
  /// trianglesClippedByCanvas). Window positions stay exact when width + 2 * margin and
  /// height + 2 * margin are powers of two along with width and height (e.g. 256 and 128).
  int margin = 0;
  /// Mirror the scene so llvmpipe's bottom-left rule becomes softgpu's top-left rule. Off
  /// gives llvmpipe's own GL rule (still returned with row 0 = top).
  bool mirrorForTopLeftRule = true;
  /// The clip-space depth range the positions use: softgpu's default [0, w] or GL's [-w, w].
  ClipDepthRange clipDepth = ClipDepthRange::ZeroToOne;
};

/// As IdRenderOptions, without the depth test: counting needs every covering triangle.
struct CoverageRenderOptions {
  int margin = 0;
  bool mirrorForTopLeftRule = true;
  ClipDepthRange clipDepth = ClipDepthRange::ZeroToOne;
};

/// Blending of renderBlendedTriangles, with glBlendEquation(GL_FUNC_ADD): Alpha is
/// glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA), Additive glBlendFunc(GL_ONE, GL_ONE)
/// (what lpref's --blend alpha|additive set).
enum class BlendPreset { Alpha, Additive };

struct BlendRenderOptions {
  BlendPreset blend = BlendPreset::Alpha;
  std::array<float, 4> clearColor{0.0f, 0.0f, 0.0f, 0.0f};
  int margin = 0;
  bool mirrorForTopLeftRule = true;
  ClipDepthRange clipDepth = ClipDepthRange::ZeroToOne;
};

/// One OSMesa core-profile context, created on first use and reused by every call. Not
/// thread-safe: use an instance from one thread (an OSMesa context is current per thread).
class LlvmpipeReference {
 public:
  LlvmpipeReference();
  ~LlvmpipeReference();
  LlvmpipeReference(const LlvmpipeReference&) = delete;
  LlvmpipeReference& operator=(const LlvmpipeReference&) = delete;

  /// Draws the triangles (3 indices each) with a no-culling, no-blending, single-sample
  /// pipeline and returns one id per pixel, row 0 = top: triangle index + 1 of the triangle
  /// that wrote the pixel, 0 where none did. At most 2^24 - 1 triangles (ids are 24-bit RGB,
  /// as softgpu's id shading writes them). Throws std::invalid_argument for bad arguments,
  /// OracleUnavailable without OSMesa and std::runtime_error on a GL error.
  std::vector<std::uint32_t> renderTriangleIds(const std::vector<ClipPosition>& clipPositions,
                                               const std::vector<std::uint32_t>& indices, int width,
                                               int height, const IdRenderOptions& options = {});

  /// Per pixel, row 0 = top, the number of triangles whose coverage includes the pixel
  /// (additive blending of 1/255 into RGBA8, so it saturates at 255): the fill-rule view.
  std::vector<std::uint8_t> renderTriangleCoverageCounts(const std::vector<ClipPosition>& clipPositions,
                                                         const std::vector<std::uint32_t>& indices, int width,
                                                         int height, const CoverageRenderOptions& options = {});

  /// Draws the triangles in index order, each fragment colored with its triangle's color
  /// (flat; give a triangle's three vertices the same color), blended into an RGBA8 target cleared to
  /// options.clearColor, no depth test; returns RGBA8, 4 bytes per pixel, row 0 = top.
  std::vector<std::uint8_t> renderBlendedTriangles(const std::vector<ClipPosition>& clipPositions,
                                                   const std::vector<std::array<float, 4>>& vertexColors,
                                                   const std::vector<std::uint32_t>& indices, int width, int height,
                                                   const BlendRenderOptions& options = {});

  /// Multisampled coverage (no blending, no depth): the triangles drawn white into an RGBA8
  /// canvas with `samples` samples (multisample renderbuffer, GL_MULTISAMPLE on) and
  /// resolved by glBlitFramebuffer; per pixel, row 0 = top, how many of its samples some
  /// triangle covers (resolved value * samples / 255, rounded). With the mirror, llvmpipe's
  /// GL sample positions (y up in the pixel) land where the same numbers lie y-down, i.e. at
  /// the Vulkan standard locations. Throws OracleUnavailable when the context cannot give
  /// exactly `samples` samples (llvmpipe offers 4).
  std::vector<std::uint8_t> renderTriangleSampleCoverage(const std::vector<ClipPosition>& clipPositions,
                                                         const std::vector<std::uint32_t>& indices, int width,
                                                         int height, int samples,
                                                         const CoverageRenderOptions& options = {});

  /// GL_RENDERER of the context (creates it), e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer();

  /// How many triangles have a vertex outside the canvas's view volume in x or y (or w <= 0),
  /// i.e. will be clipped by llvmpipe and may then differ at edge pixels from an unclipped
  /// rasterization. Tests that demand exact agreement assert this is 0.
  static std::size_t trianglesClippedByCanvas(const std::vector<ClipPosition>& clipPositions,
                                              const std::vector<std::uint32_t>& indices, int width, int height,
                                              int margin);

 private:
  struct Context;
  struct DrawRequest;
  Context& context();
  std::vector<std::uint8_t> drawRgba(const DrawRequest& request);

  std::unique_ptr<Context> context_;
};

}  // namespace softgpu::oracle
