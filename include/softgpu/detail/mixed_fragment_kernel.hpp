// The fragment kernel for batches of several primitives' pixels (MixedQuadBatch): each lane
// takes its own primitive's planes, blended into vectors of coefficients once per batch, and
// the batch then runs the 1-sample kernel's steps. Small triangles' pixels share quads (two
// triangles of a mesh's cell meet inside one), so one call shades what would be several.
#pragma once

#include <array>

#include "softgpu/detail/fragment_kernel.hpp"

namespace softgpu::detail {

/// ScreenPlane and ScreenGradient with a coefficient per lane.
struct LanePlane {
  Lanes a, b, c;
};
struct LaneGradient {
  Lanes a, b;
};
template <int kFloats> struct LaneVaryingPlanes {
  std::array<Lanes, 3 * kFloats> attributes;
  LaneGradient perspB1, perspB2;
};
struct LaneLinearPlanes {
  LaneGradient linearB1, linearB2;
};

/// The planes of a mixed batch's primitives per lane, with the members of a RasterPrimitive
/// that the kernel's steps read, so that they evaluate them with the same arithmetic.
template <class S> struct MixedPlanes {
  static constexpr int kFloats = varyingFloatCount<S>();
  static constexpr RecordLayout kLayout = recordLayoutOf<S>();

  const DrawContext* draw;
  std::uint8_t viewport;
  bool frontFacing;
  std::uint32_t primitiveId;
  Lanes refX, refY;
  LanePlane invW, depth;
  LaneVaryingPlanes<kFloats> varyings;
  LaneLinearPlanes linear;

  explicit MixedPlanes(const MixedQuadBatch& batch) {
    const RasterPrimitive& first = *batch.primitives[0];
    draw = first.draw;
    viewport = first.viewport;
    frontFacing = first.frontFacing;
    primitiveId = first.primitiveId;
    forEachCoefficient(first, [](Lanes& lanes, float value) { lanes = Lanes(value); });
    for (int p = 1; p < batch.primitiveCount; ++p) {
      const LaneMask owned = laneMaskFromBits(batch.lanesOf[p]);
      forEachCoefficient(*batch.primitives[p], [&owned](Lanes& lanes, float value) { stdx::where(owned, lanes) = value; });
    }
  }

  const LaneVaryingPlanes<kFloats>& varyingPlanes() const { return varyings; }
  const LaneLinearPlanes& linearPlanes() const { return linear; }

 private:
  /// Calls f(lanes, coefficient) for each of the primitive's coefficients that S's kernel reads.
  template <class F> void forEachCoefficient(const RasterPrimitive& p, F&& f) {
    const auto plane = [&f](LanePlane& lanes, const ScreenPlane& q) {
      f(lanes.a, q.a);
      f(lanes.b, q.b);
      f(lanes.c, q.c);
    };
    const auto gradient = [&f](LaneGradient& lanes, const ScreenGradient& g) {
      f(lanes.a, g.a);
      f(lanes.b, g.b);
    };
    f(refX, p.refX);
    f(refY, p.refY);
    plane(invW, p.invW);
    plane(depth, p.depth);
    if constexpr (kFloats > 0) {
      const VaryingPlanes& v = p.varyingPlanes();
      for (int k = 0; k < 3 * kFloats; ++k) f(varyings.attributes[k], v.attributes[k]);
      gradient(varyings.perspB1, v.perspB1);
      gradient(varyings.perspB2, v.perspB2);
    }
    if constexpr (kLayout.linear) {
      gradient(linear.linearB1, p.linearPlanes().linearB1);
      gradient(linear.linearB2, p.linearPlanes().linearB2);
    }
  }
};

template <class S>
SOFTGPU_FLATTEN std::uint64_t shadeMixedQuadBatch(const MixedQuadBatch& batch, const AttachmentSet& attachments,
                                                  FragmentCounters& counters) {
  static_assert(shaderIndependentLanes<S>(), "only shaders with independent lanes shade several primitives at once");
  return shadeQuads<S, false>(MixedPlanes<S>(batch), batch.quads, attachments, counters);
}

}  // namespace softgpu::detail
