// Gathers the quad windows of consecutive small triangles of a draw into batches of several
// primitives' pixels (MixedQuadBatch), for shaders that declare independentLanes: where two
// triangles meet inside a quad, their pixels fill one quad of one batch, and a kernel call
// shades what one call per triangle did. A pixel that a later primitive covers again ends the
// batch first, so every pixel still sees its primitives in submission order.
#pragma once

#include <bit>
#include <cstdint>

#include "quad_emitter.hpp"
#include "rasterizers.hpp"
#include "visibility_buffer.hpp"

namespace softgpu::detail {

class MixedQuadEmitter {
 public:
  /// The owner flushes the last batch (before the tile's memory is written back).
  MixedQuadEmitter(const AttachmentSet& attachments, TileState& tile) : attachments_(attachments), tile_(tile) {}
  MixedQuadEmitter(const MixedQuadEmitter&) = delete;
  MixedQuadEmitter& operator=(const MixedQuadEmitter&) = delete;

  /// Whether the primitive of the draw (selected, as `draw`) may be shaded in a mixed batch
  /// now: a triangle whose quad window setup found (in batches where most triangles fit one:
  /// where triangles are larger, few would share a batch, and trying costs more than it
  /// saves), of a draw with a mixed kernel on a 1-sample target, not deferred to the
  /// visibility buffer, and shading it need not resolve deferred primitives first.
  bool accepts(const RasterPrimitive& primitive, const DrawInTile& draw) const {
    return primitive.windowLanes != 0 && draw.mixedKernel != nullptr &&  // window lanes: a triangle
           !(draw.mayDefer && VisibilityBuffer::largeEnough(primitive)) && (draw.overwrites || tile_.visibility.empty());
  }

  /// Adds the primitive's quad window (setUpQuadWindowInTile) to the batch of `draw`, whose
  /// fragments `counters` counts; a batch of another draw or facing is shaded first.
  void emit(const RasterPrimitive& primitive, const QuadWindow& window, const DrawInTile& draw,
            FragmentCounters& counters) {
    if (batch_.primitiveCount > 0) {
      const RasterPrimitive& first = *batch_.primitives[0];
      if (first.draw != primitive.draw || first.frontFacing != primitive.frontFacing ||
          first.viewport != primitive.viewport)
        flush();
    }
    kernel_ = draw.kernel;
    mixedKernel_ = draw.mixedKernel;
    counters_ = &counters;
    QuadBatch& quads = batch_.quads;
    int slot = -1;  // the primitive's index in the batch, once one of its quads is in
    for (std::uint32_t lanes = window.lanes; lanes != 0;) {
      const int q = std::countr_zero(lanes) >> 2;
      const std::int32_t qx = window.x + (q & 1) * 2, qy = window.y + (q >> 1) * 2;
      const auto coverage = static_cast<std::uint8_t>((lanes >> (4 * q)) & 15u);
      lanes &= ~(15u << (4 * q));
      int s = findQuad(qx, qy);
      if (s >= 0 && (quads.coverage[s] & coverage) != 0) {
        flush();  // a pixel covered again: the earlier primitives' fragments go first
        s = -1;
        slot = -1;
      }
      if (s < 0) {
        if (quads.count == kQuadsPerBatch) {
          flush();
          slot = -1;
        }
        s = quads.count++;
        quads.x[s] = qx;
        quads.y[s] = qy;
        quads.coverage[s] = 0;
      }
      if (slot < 0) {
        slot = batch_.primitiveCount++;
        batch_.primitives[slot] = &primitive;
        batch_.lanesOf[slot] = 0;
      }
      quads.coverage[s] |= coverage;
      batch_.lanesOf[slot] |= std::uint32_t{coverage} << (4 * s);
      if (draw.writesDepth) tile_.hiZ.invalidate(qx, qy);
    }
  }

  /// Shades the batch gathered so far: with the 1-sample kernel when it holds one primitive
  /// (which then needs no planes per lane).
  void flush() {
    if (batch_.quads.count == 0) return;
    const std::uint64_t written = batch_.primitiveCount == 1
                                      ? kernel_(*batch_.primitives[0], batch_.quads, attachments_, *counters_)
                                      : mixedKernel_(batch_, attachments_, *counters_);
    if (!tile_.visibility.empty()) tile_.visibility.release(batch_.quads, written);
    batch_.quads.count = 0;
    batch_.primitiveCount = 0;
  }

 private:
  /// The batch's quad at (x, y), or -1.
  int findQuad(std::int32_t x, std::int32_t y) const {
    for (int s = 0; s < batch_.quads.count; ++s)
      if (batch_.quads.x[s] == x && batch_.quads.y[s] == y) return s;
    return -1;
  }

  const AttachmentSet& attachments_;
  TileState& tile_;
  FragmentKernel kernel_ = nullptr;
  MixedFragmentKernel mixedKernel_ = nullptr;
  FragmentCounters* counters_ = nullptr;
  MixedQuadBatch batch_;
};

}  // namespace softgpu::detail
