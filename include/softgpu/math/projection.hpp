// View and projection matrices (world -> view -> clip space) and the viewport matrix
// (NDC -> window space). The vertex shader writes proj * view * model * p as its clip
// position; the pipeline clips, divides by w and applies the viewport.
//
// Conventions: the camera looks down -z of view space with +y up. Clip depth is z in [0, w]
// (ClipDepthRange::ZeroToOne, Vulkan/D3D, the default) or [-w, w] (MinusOneToOne, GL, whose
// matrices here are exactly glFrustum's, glOrtho's and gluPerspective's). Window space is y
// down with the origin at the top-left corner, so the viewport flips y.
// Preconditions (unchecked, non-finite entries otherwise): zNear > 0 for perspective, zFar !=
// zNear, l != r, b != t, aspect != 0, 0 < fovy < pi.
#pragma once

#include <cmath>

#include "softgpu/math/clip_depth_range.hpp"
#include "softgpu/math/mat.hpp"

namespace softgpu {

/// The view matrix of a camera at `eye` looking at `target`, with `up` (not parallel to the
/// view direction) giving the upward direction: maps eye to the origin, the view direction
/// to -z and up into the y-z half plane with y > 0. As gluLookAt.
template <class F> mat4T<F> lookAt(const vec3T<F>& eye, const vec3T<F>& target, const vec3T<F>& up) {
  const vec3T<F> forward = normalize(target - eye);
  const vec3T<F> side = normalize(cross(forward, up));
  const vec3T<F> trueUp = cross(side, forward);
  return mat4FromRows<F>(side.x, side.y, side.z, -dot(side, eye),
                         trueUp.x, trueUp.y, trueUp.z, -dot(trueUp, eye),
                         -forward.x, -forward.y, -forward.z, dot(forward, eye),
                         F(0), F(0), F(0), F(1));
}

namespace detail {
/// The depth row (z_clip = scale * z + offset, with w_clip = -z) that maps z = -n to the near
/// end of `range` and z = -f to 1: solve scale * -n + offset = {0 or -n}, scale * -f + offset = f.
template <class F> struct PerspectiveDepth {
  F scale, offset;
  static constexpr PerspectiveDepth of(F n, F f, ClipDepthRange range) {
    if (range == ClipDepthRange::MinusOneToOne) return {-(f + n) / (f - n), F(-2) * f * n / (f - n)};
    return {-f / (f - n), -f * n / (f - n)};
  }
};

/// A symmetric perspective matrix with the given depth row: focal length 1 / tan(fovy / 2).
template <class F> mat4T<F> symmetricPerspective(F fovy, F aspect, PerspectiveDepth<F> depth) {
  const F focal = F(1) / std::tan(fovy * F(0.5));
  return mat4FromRows<F>(focal / aspect, F(0), F(0), F(0),
                         F(0), focal, F(0), F(0),
                         F(0), F(0), depth.scale, depth.offset,
                         F(0), F(0), F(-1), F(0));
}
}  // namespace detail

/// The general perspective frustum with the near-plane rectangle [l, r] x [b, t] at distance
/// n and the far plane at distance f. For MinusOneToOne this is exactly the glFrustum matrix;
/// ZeroToOne keeps its x, y and w rows and maps depth so that z = -n -> 0 and z = -f -> 1.
template <class F>
constexpr mat4T<F> frustum(F l, F r, F b, F t, F n, F f, ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  const auto depth = detail::PerspectiveDepth<F>::of(n, f, range);
  return mat4FromRows<F>(F(2) * n / (r - l), F(0), (r + l) / (r - l), F(0),
                         F(0), F(2) * n / (t - b), (t + b) / (t - b), F(0),
                         F(0), F(0), depth.scale, depth.offset,
                         F(0), F(0), F(-1), F(0));
}

/// Symmetric perspective: vertical field of view `fovy` (radians), aspect = width / height.
/// Near (z = -zNear) maps to depth 0 (ZeroToOne) or -1 (MinusOneToOne, then the
/// gluPerspective matrix), far (z = -zFar) to 1. Equals frustum(-r, r, -t, t, zNear, zFar)
/// with t = zNear tan(fovy / 2), r = t aspect.
template <class F>
mat4T<F> perspective(F fovy, F aspect, F zNear, F zFar, ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  return detail::symmetricPerspective(fovy, aspect, detail::PerspectiveDepth<F>::of(zNear, zFar, range));
}

/// perspective() in the limit zFar -> infinity: depth tends to 1 as distance grows and no far
/// plane clips anything.
template <class F>
mat4T<F> perspectiveInfinite(F fovy, F aspect, F zNear, ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  const F offset = range == ClipDepthRange::MinusOneToOne ? F(-2) * zNear : -zNear;
  return detail::symmetricPerspective(fovy, aspect, detail::PerspectiveDepth<F>{F(-1), offset});
}

/// Reverse-Z perspective, always in the ZeroToOne range: near maps to depth 1 and far to 0.
/// With a 32-bit float depth buffer and a Greater depth test this spreads precision evenly
/// over distance: float's dense values near 0 offset the 1/z crowding of far depths.
template <class F> mat4T<F> perspectiveReverseZ(F fovy, F aspect, F zNear, F zFar) {
  const detail::PerspectiveDepth<F> depth{zNear / (zFar - zNear), zFar * zNear / (zFar - zNear)};
  return detail::symmetricPerspective(fovy, aspect, depth);
}

/// Reverse-Z with the far plane at infinity: depth = zNear / distance, 1 at near, 0 at
/// infinity. The recommended projection for large scenes.
template <class F> mat4T<F> perspectiveReverseZInfinite(F fovy, F aspect, F zNear) {
  return detail::symmetricPerspective(fovy, aspect, detail::PerspectiveDepth<F>{F(0), zNear});
}

/// Parallel projection of the box [l, r] x [b, t] x [-n, -f] (n, f are distances in front of
/// the camera and may be negative). For MinusOneToOne this is exactly the glOrtho matrix;
/// ZeroToOne maps z = -n -> 0 and z = -f -> 1.
template <class F>
constexpr mat4T<F> orthographic(F l, F r, F b, F t, F n, F f, ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  const bool gl = range == ClipDepthRange::MinusOneToOne;
  const F depthScale = gl ? F(-2) / (f - n) : F(-1) / (f - n);
  const F depthOffset = gl ? -(f + n) / (f - n) : -n / (f - n);
  return mat4FromRows<F>(F(2) / (r - l), F(0), F(0), -(r + l) / (r - l),
                         F(0), F(2) / (t - b), F(0), -(t + b) / (t - b),
                         F(0), F(0), depthScale, depthOffset,
                         F(0), F(0), F(0), F(1));
}

/// Maps NDC (after the perspective divide) to window coordinates of the viewport with its
/// top-left corner at (x, y) and size width x height (Vulkan 25.9 "Controlling the Viewport",
/// with y flipped because NDC +y is up and window +y is down):
///   x_w = x + (x_ndc + 1) width / 2,  y_w = y + (1 - y_ndc) height / 2,
///   z_w = minDepth + z01 (maxDepth - minDepth),  z01 = z_ndc or (z_ndc + 1) / 2 for GL range.
/// Its last row is (0, 0, 0, 1), so applying it to clip coordinates and then dividing by w
/// gives the same result.
template <class F>
constexpr mat4T<F> viewportMatrix(F x, F y, F width, F height, F minDepth = F(0), F maxDepth = F(1),
                                  ClipDepthRange range = ClipDepthRange::ZeroToOne) {
  const F halfW = width * F(0.5), halfH = height * F(0.5);
  const F depthSpan = maxDepth - minDepth;
  const bool gl = range == ClipDepthRange::MinusOneToOne;
  const F depthScale = gl ? depthSpan * F(0.5) : depthSpan;
  const F depthOffset = gl ? minDepth + depthSpan * F(0.5) : minDepth;
  return mat4FromRows<F>(halfW, F(0), F(0), x + halfW,
                         F(0), -halfH, F(0), y + halfH,
                         F(0), F(0), depthScale, depthOffset,
                         F(0), F(0), F(0), F(1));
}

}  // namespace softgpu
