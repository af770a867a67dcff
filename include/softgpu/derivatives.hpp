// Screen-space derivatives of a fragment shader's own values, as GLSL's dFdx, dFdy and
// fwidth. With F = Lanes each group of 4 lanes is one 2x2 quad (lane = 4*quad + 2*dy + dx,
// detail/fragment_batch.hpp) and a derivative is a difference within the quad:
//   fine:   dFdx = v(dx=1, same row) - v(dx=0, same row), dFdy = v(same column, dy=1) - v(dy=0)
//   coarse: one value per quad, from the top-left pixel: v(1,0) - v(0,0) and v(0,1) - v(0,0).
// dFdx / dFdy are the fine ones. Uncovered pixels of a quad are shaded as helper lanes with
// valid coordinates, so derivatives are right at triangle edges too. With F = float (one
// fragment, no neighbours) every derivative is 0.
#pragma once

#include <array>

#include "softgpu/math/lanes.hpp"
#include "softgpu/math/vec.hpp"

namespace softgpu {

namespace detail {
/// out[lane] = v[target(lane)] - v[source(lane)] with the lane maps of a quad derivative.
template <class Target, class Source> Lanes quadDifference(const Lanes& v, Target target, Source source) {
  alignas(64) std::array<float, kLaneCount> a;
  v.copy_to(a.data(), stdx::vector_aligned);
  return Lanes([&](auto i) {
    constexpr int lane = static_cast<int>(decltype(i)::value);
    return a[target(lane)] - a[source(lane)];
  });
}
}  // namespace detail

template <class F> F dFdxFine(const F& v) {
  if constexpr (kIsLanes<F>)
    return detail::quadDifference(
        v, [](int l) { return (l & ~1) | 1; }, [](int l) { return l & ~1; });
  else
    return F(0.0f);
}
template <class F> F dFdyFine(const F& v) {
  if constexpr (kIsLanes<F>)
    return detail::quadDifference(
        v, [](int l) { return (l & ~3) | 2 | (l & 1); }, [](int l) { return (l & ~3) | (l & 1); });
  else
    return F(0.0f);
}
template <class F> F dFdxCoarse(const F& v) {
  if constexpr (kIsLanes<F>)
    return detail::quadDifference(
        v, [](int l) { return (l & ~3) | 1; }, [](int l) { return l & ~3; });
  else
    return F(0.0f);
}
template <class F> F dFdyCoarse(const F& v) {
  if constexpr (kIsLanes<F>)
    return detail::quadDifference(
        v, [](int l) { return (l & ~3) | 2; }, [](int l) { return l & ~3; });
  else
    return F(0.0f);
}
template <class F> F dFdx(const F& v) { return dFdxFine(v); }
template <class F> F dFdy(const F& v) { return dFdyFine(v); }
template <class F> F fwidth(const F& v) { return abs(dFdx(v)) + abs(dFdy(v)); }
template <class F> F fwidthCoarse(const F& v) { return abs(dFdxCoarse(v)) + abs(dFdyCoarse(v)); }

// Vectors: component by component.
template <Vector V> V dFdx(const V& v) { return detail::map(v, [](const auto& c) { return dFdx(c); }); }
template <Vector V> V dFdy(const V& v) { return detail::map(v, [](const auto& c) { return dFdy(c); }); }
template <Vector V> V dFdxCoarse(const V& v) { return detail::map(v, [](const auto& c) { return dFdxCoarse(c); }); }
template <Vector V> V dFdyCoarse(const V& v) { return detail::map(v, [](const auto& c) { return dFdyCoarse(c); }); }
template <Vector V> V fwidth(const V& v) { return detail::map(v, [](const auto& c) { return fwidth(c); }); }

}  // namespace softgpu
