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
struct ViewportTransform {
  float scaleX, offsetX, scaleY, offsetY;  ///< window = ndc * scale + offset (scaleY < 0: y down)
  float depthScale, depthOffset;
  float minDepth, maxDepth;
  /// Pixels that may receive fragments: viewport ∩ scissor ∩ target, half-open.
  std::int32_t x0, y0, x1, y1;
};

ViewportTransform makeViewportTransform(const PipelineState& state, int targetWidth, int targetHeight);

/// A vertex after clipping: clip position and its varyings.
struct SetupVertex {
  vec4 position;
  const float* varyings;
};

enum class SetupResult { Rasterize, Culled };

/// `flatSource` holds the provoking vertex's varyings (used for Flat components).
SetupResult setupTriangle(const SetupVertex (&v)[3], const float* flatSource, const DrawContext& draw,
                          const ViewportTransform& vp, CullMode cull, FrontFace frontFace, std::uint32_t primitiveId,
                          float* attributeStorage, RasterPrimitive& out);

SetupResult setupLine(const SetupVertex (&v)[2], const float* flatSource, const DrawContext& draw,
                      const ViewportTransform& vp, std::uint32_t primitiveId, float* attributeStorage,
                      RasterPrimitive& out);

SetupResult setupPoint(const SetupVertex& v, const DrawContext& draw, const ViewportTransform& vp, float pointSize,
                       std::uint32_t primitiveId, float* attributeStorage, RasterPrimitive& out);

}  // namespace softgpu::detail
