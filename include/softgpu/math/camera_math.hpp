// Moving single points between object and window space, in both directions, and the
// world-space ray through a window point: the counterparts of gluProject and gluUnProject for
// our y-down window (see projection.hpp for the conventions). For picking, debugging and tests;
// the pipeline's own transform path is the vertex shader, clipping and viewport.
// All three compute in at least double precision whatever F is: they are not on hot paths, and
// unprojection inverts matrices whose float conditioning is poor (far/near ratios, reverse-Z).
#pragma once

#include <type_traits>

#include "softgpu/math/projection.hpp"

namespace softgpu {

/// A half-line origin + t * direction, t >= 0; pixelRay gives a unit direction.
template <class F> struct RayT {
  vec3T<F> origin;
  vec3T<F> direction;
  vec3T<F> at(F t) const { return origin + direction * t; }
};
using Ray = RayT<float>;
using dRay = RayT<double>;

namespace detail {
template <class F> using Precise = std::common_type_t<F, double>;

/// Window coordinates of the viewport (x, y, width, height) back to NDC: the inverse of
/// viewportMatrix (minDepth != maxDepth).
template <class D>
vec3T<D> windowToNdc(const vec3T<D>& window, const vec4T<D>& viewport, ClipDepthRange range, D minDepth,
                     D maxDepth) {
  const D x = (window.x - viewport.x) / viewport.z * D(2) - D(1);
  const D y = D(1) - (window.y - viewport.y) / viewport.w * D(2);
  const D z01 = (window.z - minDepth) / (maxDepth - minDepth);
  return {x, y, range == ClipDepthRange::MinusOneToOne ? z01 * D(2) - D(1) : z01};
}

/// Homogeneous point back to 3D. w = 0 (a point at infinity) gives infinities.
template <class D> vec3T<D> dehomogenize(const vec4T<D>& p) { return p.xyz() / p.w; }
}  // namespace detail

/// Window coordinates (x, y down from the top-left, depth in [minDepth, maxDepth]) of the
/// object-space point obj: proj * modelView * obj, divided by w, through viewportMatrix.
/// viewport = (x, y, width, height). Like gluProject, a point in the eye plane (w = 0) gives
/// non-finite values and one behind the eye (w < 0) lands mirrored; clip first if that matters.
template <class F>
vec3T<F> project(const vec3T<F>& obj, const mat4T<F>& modelView, const mat4T<F>& proj, const vec4T<F>& viewport,
                 ClipDepthRange range = ClipDepthRange::ZeroToOne, F minDepth = F(0), F maxDepth = F(1)) {
  using D = detail::Precise<F>;
  const vec4T<D> clip = mat4T<D>(proj) * (mat4T<D>(modelView) * vec4T<D>(vec3T<D>(obj), D(1)));
  const mat4T<D> window = viewportMatrix<D>(viewport.x, viewport.y, viewport.z, viewport.w, minDepth, maxDepth, range);
  return vec3T<F>((window * vec4T<D>(detail::dehomogenize(clip), D(1))).xyz());
}

/// The object-space point that project() maps to `window`: the inverse viewport, then
/// inverse(proj * modelView), then the divide by w. As gluUnProject, for our y-down window.
/// A window depth that unprojects to infinity (e.g. 0 with perspectiveReverseZInfinite) gives
/// non-finite values.
template <class F>
vec3T<F> unproject(const vec3T<F>& window, const mat4T<F>& modelView, const mat4T<F>& proj, const vec4T<F>& viewport,
                   ClipDepthRange range = ClipDepthRange::ZeroToOne, F minDepth = F(0), F maxDepth = F(1)) {
  using D = detail::Precise<F>;
  const vec3T<D> ndc = detail::windowToNdc(vec3T<D>(window), vec4T<D>(viewport), range, D(minDepth), D(maxDepth));
  const mat4T<D> toObject = inverse(mat4T<D>(proj) * mat4T<D>(modelView));
  return vec3T<F>(detail::dehomogenize(toObject * vec4T<D>(ndc, D(1))));
}

/// The world-space ray through window point (px, py) (pass x + 0.5, y + 0.5 for the center
/// of pixel (x, y)): origin on the near plane, unit direction away from the camera. Works for
/// perspective and orthographic projections, GL range, reverse-Z and infinite far planes.
/// Which end of the NDC depth range is the near one is read from proj itself, so reverse-Z
/// needs no flag: it is the end that depth moves toward when stepping toward the camera (+z in
/// view space, since the camera looks down -z).
template <class F>
RayT<F> pixelRay(F px, F py, const mat4T<F>& view, const mat4T<F>& proj, const vec4T<F>& viewport,
                 ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  using D = detail::Precise<F>;
  const mat4T<D> projD(proj);
  const D lo = range == ClipDepthRange::MinusOneToOne ? D(-1) : D(0);
  const vec3T<D> ndcMid = detail::windowToNdc(vec3T<D>(D(px), D(py), D(0.5)), vec4T<D>(viewport), range, D(0), D(1));

  // The middle of the depth range is a finite point for every projection in projection.hpp,
  // even when one end lies at infinity. The sign of d(depth)/d(-z) there, by the quotient rule on
  // (row2 . p) / (row3 . p), says whether depth grows into the scene.
  const vec4T<D> mid(detail::dehomogenize(inverse(projD) * vec4T<D>(ndcMid, D(1))), D(1));
  const vec4T<D> row2(projD(2, 0), projD(2, 1), projD(2, 2), projD(2, 3));
  const vec4T<D> row3(projD(3, 0), projD(3, 1), projD(3, 2), projD(3, 3));
  const bool depthGrowsAway = row3.z * dot(row2, mid) - row2.z * dot(row3, mid) > D(0);
  const D nearDepth = depthGrowsAway ? lo : D(1);

  const mat4T<D> toWorld = inverse(projD * mat4T<D>(view));
  const vec3T<D> nearPoint = detail::dehomogenize(toWorld * vec4T<D>(ndcMid.x, ndcMid.y, nearDepth, D(1)));
  const vec3T<D> midPoint = detail::dehomogenize(toWorld * vec4T<D>(ndcMid, D(1)));
  return {vec3T<F>(nearPoint), vec3T<F>(normalize(midPoint - nearPoint))};
}

}  // namespace softgpu
