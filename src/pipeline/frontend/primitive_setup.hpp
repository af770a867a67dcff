// Setup: perspective divide, viewport transform, snapping to 1/256 pixel, culling by the
// sign of the area, and the edge functions and interpolation planes the backend consumes.
#pragma once

#include <cstdint>

#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// 8 fractional bits: vertices snap to 1/256 pixel (round to nearest, ties to even).
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixelScale = 1 << kSubpixelBits;

/// Maps clip space to window space for one draw, and bounds what may be rasterized.
// Aligned to 16 bytes (48 in all): at 40 the tiny triangles' frontend ran 4% slower (23.9
// against 22.9 ms at 2 threads, alternating), with the same code.
struct alignas(16) ViewportTransform {
  float scaleX, offsetX, scaleY, offsetY;  ///< window = ndc * scale + offset (scaleY < 0: y down)
  float depthScale, depthOffset;
  /// Pixels that may receive fragments: viewport ∩ scissor ∩ target, half-open.
  std::int32_t x0, y0, x1, y1;
  std::uint8_t index;  ///< of the viewport, recorded in its primitives
};

/// Viewport `index` of the state: of `viewports`, or the single `viewport`, which by default
/// covers the target with depths [0, 1].
Viewport viewportOf(const PipelineState& state, int index, int targetWidth, int targetHeight);
/// The transform of viewport `viewportIndex` (of PipelineState::viewports, or the single
/// viewport when that is empty) with its scissor.
ViewportTransform makeViewportTransform(const PipelineState& state, int targetWidth, int targetHeight,
                                        int viewportIndex = 0);
/// How many viewports a primitive may select from (at least 1).
int viewportCount(const PipelineState& state);
/// The depth range of viewport `viewportIndex` (DrawContext::depthRanges).
DepthRange viewportDepthRange(const PipelineState& state, int viewportIndex);

/// A vertex after clipping: clip position and its varyings.
struct SetupVertex {
  vec4 position;
  const float* varyings;
};

enum class SetupResult { Rasterize, Culled };

/// Stores a primitive's varying planes in the parts its draw's records have (RecordLayout):
/// none, the perspective planes with the attributes, or those and the linear planes.
inline void storeVaryingPlanes(RasterPrimitive& out, const float* attributes, ScreenGradient perspB1,
                               ScreenGradient perspB2, ScreenGradient linearB1, ScreenGradient linearB2) {
  const RecordLayout layout = out.draw->kernels->record;
  if (!layout.varyings) return;
  out.varyingPlanes() = {attributes, perspB1, perspB2};
  if (layout.linear) out.linearPlanes() = {linearB1, linearB2};
}

/// Attribute storage: value at vertex 0, then the differences to vertices 1 and 2 (v1, v2
/// may be null: zero differences), with flat components taken from the provoking vertex
/// (`flatSource`) and their differences zero.
void writeAttributes(const DrawContext& draw, const float* v0, const float* v1, const float* v2,
                     const float* flatSource, float* out);

/// A vertex in window space: position snapped to 1/256 pixel, depth and 1/w.
struct WindowVertex {
  std::int64_t x, y;  ///< snapped, 1/256 pixel
  float z;            ///< window depth
  float invW;
};

/// Perspective divide and viewport transform of a clip position, before snapping: x and y in
/// 1/256 pixel, for one position (float) or lanes of them (Lanes, the vertex preparation). The
/// multiply-adds are fused as g++ contracted them, spelled out so that both give the same bits.
template <class F> struct WindowPosition {
  F x, y, z, invW;
};
template <class F>
WindowPosition<F> windowPosition(const F& x, const F& y, const F& z, const F& w, const ViewportTransform& vp) {
  const F invW = F(1.0f) / w;
  constexpr float kScale = static_cast<float>(kSubpixelScale);
  return {fma(x * invW, F(vp.scaleX), F(vp.offsetX)) * kScale, fma(y * invW, F(vp.scaleY), F(vp.offsetY)) * kScale,
          fma(z * invW, F(vp.depthScale), F(vp.depthOffset)), invW};
}

/// Perspective divide, viewport transform and snapping of a clip position.
WindowVertex toWindow(const vec4& clip, const ViewportTransform& vp);

/// setupTriangle with the vertices' window positions already computed (by toWindow).
SetupResult setupTriangle(const SetupVertex (&v)[3], const WindowVertex (&w)[3], const float* flatSource,
                          const DrawContext& draw, const ViewportTransform& vp, CullMode cull, FrontFace frontFace,
                          std::uint32_t primitiveId, float* attributeStorage, RasterPrimitive& out);

/// `flatSource` holds the provoking vertex's varyings (used for Flat components).
SetupResult setupTriangle(const SetupVertex (&v)[3], const float* flatSource, const DrawContext& draw,
                          const ViewportTransform& vp, CullMode cull, FrontFace frontFace, std::uint32_t primitiveId,
                          float* attributeStorage, RasterPrimitive& out);

SetupResult setupLine(const SetupVertex (&v)[2], const float* flatSource, const DrawContext& draw,
                      const ViewportTransform& vp, std::uint32_t primitiveId, float* attributeStorage,
                      RasterPrimitive& out);

/// `flatSource`: the provoking vertex's varyings (the point's own for point lists; the
/// triangle's provoking vertex in polygon mode Point).
SetupResult setupPoint(const SetupVertex& v, const float* flatSource, const DrawContext& draw,
                       const ViewportTransform& vp, float pointSize, std::uint32_t primitiveId,
                       float* attributeStorage, RasterPrimitive& out);

/// A line wider or narrower than one pixel as Vulkan's non-strict wide line ("Wide
/// Lines", strictLines false): the parallelogram whose two ends are segments of length
/// `width` along the minor axis, centered on the snapped endpoints (offsets rounded to 1/256
/// px), rasterized as two triangles by the triangle rules. Varyings, depth and 1/w follow
/// the line's parameter as in setupLine. Writes up to two triangles to *out[0], *out[1] (records
/// of the draw's layout) and their shared attributes to attributeStorage; returns how many to
/// bin (0 when nothing is covered).
int setupWideLine(const SetupVertex (&v)[2], const float* flatSource, const DrawContext& draw,
                  const ViewportTransform& vp, float width, std::uint32_t primitiveId, float* attributeStorage,
                  RasterPrimitive* const (&out)[2]);

/// Facing of a polygon (a triangle, or the polygon clipping made of it) from the sign of its
/// area over the snapped window vertices, as setupTriangle decides it for fill mode (Vulkan
/// "Basic Polygon Rasterization"). Culled when the area is zero or `cull` drops it.
enum class PolygonFacing { Front, Back, Culled };
PolygonFacing polygonFacing(const vec4* clipPositions, int count, const ViewportTransform& vp, CullMode cull,
                            FrontFace frontFace);

}  // namespace softgpu::detail
