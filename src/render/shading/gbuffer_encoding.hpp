// How the deferred path packs a surface into its G-buffer and unpacks it again
// (layout in include/softgpu/render/deferred.hpp): octahedral normals with 16-bit
// coordinates split over two RGBA8 channels, and view-space position from window depth.
// Generic over the lane type F; no branches on lane values.
#pragma once

#include "softgpu/math.hpp"

namespace softgpu::render {

/// Octahedral encoding of a unit vector (Meyer et al., "On Floating-Point Normal Vectors",
/// 2010): project onto |x| + |y| + |z| = 1 and fold the lower half (z < 0) over the upper;
/// the result lies in [-1, 1]^2.
template <class F> vec2T<F> octahedralEncode(const vec3T<F>& n) {
  const F inv = F(1.0f) / (abs(n.x) + abs(n.y) + abs(n.z));
  const F px = n.x * inv, py = n.y * inv;
  const F signX = select(px >= F(0.0f), F(1.0f), F(-1.0f));
  const F signY = select(py >= F(0.0f), F(1.0f), F(-1.0f));
  const Mask<F> lower = n.z < F(0.0f);
  return {select(lower, (F(1.0f) - abs(py)) * signX, px), select(lower, (F(1.0f) - abs(px)) * signY, py)};
}

/// The unit vector of an octahedral encoding.
template <class F> vec3T<F> octahedralDecode(const vec2T<F>& e) {
  vec3T<F> n{e.x, e.y, F(1.0f) - abs(e.x) - abs(e.y)};
  const F fold = max(-n.z, F(0.0f));
  n.x = n.x + select(n.x >= F(0.0f), -fold, fold);
  n.y = n.y + select(n.y >= F(0.0f), -fold, fold);
  return normalize(n);
}

/// A value in [0, 1] as a 16-bit UNORM q = round(v * 65535), returned as the two RGBA8
/// channel values (high byte / 255, low byte / 255) that UNORM encoding stores exactly.
template <class F> vec2T<F> packUnorm16(const F& v) {
  const F q = floor(saturate(v) * F(65535.0f) + F(0.5f));
  const F high = floor(q * F(1.0f / 256.0f));
  return {high * F(1.0f / 255.0f), (q - high * F(256.0f)) * F(1.0f / 255.0f)};
}

/// The inverse of packUnorm16 on the decoded channel values (byte / 255).
template <class F> F unpackUnorm16(const F& high, const F& low) {
  const F h = floor(high * F(255.0f) + F(0.5f)), l = floor(low * F(255.0f) + F(0.5f));
  return (h * F(256.0f) + l) * F(1.0f / 65535.0f);
}

/// A unit normal as the four RGBA8 channel values of the G-buffer's normal target.
template <class F> vec4T<F> encodeNormal(const vec3T<F>& n) {
  const vec2T<F> e = octahedralEncode(n);
  const vec2T<F> x = packUnorm16(e.x * F(0.5f) + F(0.5f)), y = packUnorm16(e.y * F(0.5f) + F(0.5f));
  return {x.x, x.y, y.x, y.y};
}

template <class F> vec3T<F> decodeNormal(const vec4T<F>& texel) {
  const F ex = unpackUnorm16(texel.x, texel.y) * F(2.0f) - F(1.0f);
  const F ey = unpackUnorm16(texel.z, texel.w) * F(2.0f) - F(1.0f);
  return octahedralDecode(vec2T<F>{ex, ey});
}

/// The view-space position of the pixel at window (x, y) (pixel centers at + 0.5, y down)
/// with window depth `depth` (viewport depth range [0, 1], clip z in [0, w]), through the
/// inverse projection: NDC (2x/W - 1, 1 - 2y/H, depth) back to view space.
template <class F>
vec3T<F> viewPositionFromDepth(const mat4& inverseProjection, const vec2& viewportSize, const F& x, const F& y,
                               const F& depth) {
  const F ndcX = x * F(2.0f / viewportSize.x) - F(1.0f);
  const F ndcY = F(1.0f) - y * F(2.0f / viewportSize.y);
  const vec4T<F> p = mat4T<F>(inverseProjection) * vec4T<F>{ndcX, ndcY, depth, F(1.0f)};
  return p.xyz() * (F(1.0f) / p.w);
}

}  // namespace softgpu::render
