// Interpolation of a primitive's varyings at the lanes' window positions, from its planes
// (see RasterPrimitive): perspective-correct, noperspective or flat per float. Shared by the
// 1-sample fragment kernel and the multisample one (which may interpolate at sample positions).
// The planes are a record's (float coefficients) or, for a batch of several primitives, their
// coefficients per lane (MixedPlanes, Lanes coefficients): the same arithmetic either way.
#pragma once

#include <utility>

#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/math/lanes.hpp"
#include "softgpu/shader.hpp"

namespace softgpu::detail {

template <class Plane> Lanes evaluatePlane(const Plane& p, const Lanes& dx, const Lanes& dy) {
  return p.a * dx + p.b * dy + p.c;
}

/// A gradient's value, rounded as the plane with a zero constant was: the + 0 turns a sum of
/// -0 into +0, so results stay bit for bit those of a stored zero.
template <class Gradient> Lanes evaluateGradient(const Gradient& g, const Lanes& dx, const Lanes& dy) {
  return g.a * dx + g.b * dy + 0.0f;
}

/// The parts of a setup record that shader S's kernels read: the varying planes when it has
/// varyings, the linear ones when one of them is noperspective.
template <class S> constexpr RecordLayout recordLayoutOf() {
  constexpr int kFloats = varyingFloatCount<S>();
  bool linear = false;
  for (int k = 0; k < kFloats; ++k) linear |= interpolationOf<S>(k) == Interpolation::NoPerspective;
  return {kFloats > 0, linear};
}

/// Fills `varyings` at positions (refX + dx, refY + dy); invW is the invW plane there.
/// Primitive: RasterPrimitive, or anything with its varyingPlanes() and linearPlanes().
template <class S, class Primitive, class VaryingsF>
void interpolateVaryings(const Primitive& prim, const Lanes& dx, const Lanes& dy, const Lanes& invW,
                         VaryingsF& varyings) {
  constexpr int kFloats = varyingFloatCount<S>();
  if constexpr (kFloats > 0) {
    const auto& planes = prim.varyingPlanes();
    const Lanes w = 1.0f / invW;
    const Lanes b1 = evaluateGradient(planes.perspB1, dx, dy) * w;
    const Lanes b2 = evaluateGradient(planes.perspB2, dx, dy) * w;
    Lanes l1 = b1, l2 = b2;
    if constexpr (recordLayoutOf<S>().linear) {
      const auto& linear = prim.linearPlanes();
      l1 = evaluateGradient(linear.linearB1, dx, dy);
      l2 = evaluateGradient(linear.linearB2, dx, dy);
    }
    static_assert(sizeof(VaryingsF) == kFloats * sizeof(Lanes), "Varyings<F> must hold only F members");
    Lanes* v = reinterpret_cast<Lanes*>(&varyings);
    const auto* a = &planes.attributes[0];  // a copy of the pointer: the stores to v cannot move it
    [&]<int... K>(std::integer_sequence<int, K...>) {
      ((v[K] = interpolationOf<S>(K) == Interpolation::NoPerspective
                   ? a[K] + l1 * a[kFloats + K] + l2 * a[2 * kFloats + K]
                   : a[K] + b1 * a[kFloats + K] + b2 * a[2 * kFloats + K]),
       ...);
    }(std::make_integer_sequence<int, kFloats>{});
  }
}

}  // namespace softgpu::detail
