// Unit quaternions for rotations: composing, interpolating (slerp) and converting to and from
// rotation matrices. Scene code and animation use them; the pipeline only sees the matrices
// they turn into (toMat4). q = (x, y, z, w) = (sin(a/2) axis, cos(a/2)).
#pragma once

#include <cmath>
#include <type_traits>

#include "softgpu/math/mat.hpp"

namespace softgpu {

template <class F> struct quatT {
  F x{}, y{}, z{}, w{F(1)};  // default: the identity rotation, like mat4T's default

  constexpr quatT() = default;
  constexpr quatT(F x_, F y_, F z_, F w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr quatT(const vec3T<F>& v, F w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
  constexpr vec3T<F> xyz() const { return {x, y, z}; }

  /// The rotation that does nothing: (0, 0, 0, 1).
  static constexpr quatT identity() { return {F(0), F(0), F(0), F(1)}; }

  /// Rotation by `angle` radians about `axis` (normalized here; a zero axis gives NaNs),
  /// the same rotation as rotate(angle, axis) in transform.hpp.
  static quatT fromAxisAngle(F angle, const vec3T<F>& axis) {
    const F half = angle * F(0.5);
    return {normalize(axis) * F(std::sin(half)), F(std::cos(half))};
  }

  /// The unit quaternion of a rotation matrix (orthonormal, determinant +1), by Shepperd's
  /// method: solve for the largest of |w|, |x|, |y|, |z| first so that the division that
  /// gives the others is never by a small number (S. W. Shepperd, "Quaternion from rotation
  /// matrix", J. Guidance and Control 1(3), 1978). Slightly non-orthonormal input is tolerated:
  /// the result is normalized.
  static quatT fromMat3(const mat3T<F>& m) requires std::is_floating_point_v<F>;
};

using quat = quatT<float>;
using dquat = quatT<double>;

template <class F> constexpr quatT<F> operator+(const quatT<F>& a, const quatT<F>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
template <class F> constexpr quatT<F> operator-(const quatT<F>& a, const quatT<F>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
template <class F> constexpr quatT<F> operator-(const quatT<F>& q) { return {-q.x, -q.y, -q.z, -q.w}; }
template <class F> constexpr quatT<F> operator*(const quatT<F>& q, const F& s) {
  return {q.x * s, q.y * s, q.z * s, q.w * s};
}
template <class F> constexpr quatT<F> operator*(const F& s, const quatT<F>& q) { return q * s; }

/// Hamilton product. As with matrices, a * b rotates by b first, then by a.
template <class F> constexpr quatT<F> operator*(const quatT<F>& a, const quatT<F>& b) {
  const vec3T<F> u = a.xyz(), v = b.xyz();
  return {v * a.w + u * b.w + cross(u, v), a.w * b.w - dot(u, v)};
}

template <class F> constexpr F dot(const quatT<F>& a, const quatT<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

/// (-x, -y, -z, w): the inverse rotation of a unit quaternion.
template <class F> constexpr quatT<F> conjugate(const quatT<F>& q) { return {-q.x, -q.y, -q.z, q.w}; }

/// The multiplicative inverse, conjugate / |q|^2, valid for any non-zero q.
template <class F> constexpr quatT<F> inverse(const quatT<F>& q) { return conjugate(q) * (F(1) / dot(q, q)); }

template <class F> quatT<F> normalize(const quatT<F>& q) { return q * (F(1) / sqrt(dot(q, q))); }

/// Rotates v by the unit quaternion q, i.e. the vector part of q (v, 0) q*, expanded as
/// v + w t + u x t with t = 2 u x v (two cross products instead of two full products).
template <class F> constexpr vec3T<F> rotate(const quatT<F>& q, const vec3T<F>& v) {
  const vec3T<F> u = q.xyz();
  const vec3T<F> t = cross(u, v) * F(2);
  return v + t * q.w + cross(u, t);
}

/// The rotation matrix of a unit quaternion.
template <class F> constexpr mat3T<F> toMat3(const quatT<F>& q) {
  const F xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const F xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const F wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const F one = F(1), two = F(2);
  return mat3FromRows(one - two * (yy + zz), two * (xy - wz), two * (xz + wy),
                      two * (xy + wz), one - two * (xx + zz), two * (yz - wx),
                      two * (xz - wy), two * (yz + wx), one - two * (xx + yy));
}

template <class F> constexpr mat4T<F> toMat4(const quatT<F>& q) { return mat4T<F>(toMat3(q)); }

template <class F>
quatT<F> quatT<F>::fromMat3(const mat3T<F>& m) requires std::is_floating_point_v<F> {
  const F trace = m(0, 0) + m(1, 1) + m(2, 2);
  quatT<F> q;
  if (trace >= m(0, 0) && trace >= m(1, 1) && trace >= m(2, 2)) {
    q.w = F(0.5) * std::sqrt(F(1) + trace);
    const F s = F(0.25) / q.w;
    q.x = (m(2, 1) - m(1, 2)) * s;
    q.y = (m(0, 2) - m(2, 0)) * s;
    q.z = (m(1, 0) - m(0, 1)) * s;
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    q.x = F(0.5) * std::sqrt(F(1) + m(0, 0) - m(1, 1) - m(2, 2));
    const F s = F(0.25) / q.x;
    q.w = (m(2, 1) - m(1, 2)) * s;
    q.y = (m(0, 1) + m(1, 0)) * s;
    q.z = (m(0, 2) + m(2, 0)) * s;
  } else if (m(1, 1) >= m(2, 2)) {
    q.y = F(0.5) * std::sqrt(F(1) - m(0, 0) + m(1, 1) - m(2, 2));
    const F s = F(0.25) / q.y;
    q.w = (m(0, 2) - m(2, 0)) * s;
    q.x = (m(0, 1) + m(1, 0)) * s;
    q.z = (m(1, 2) + m(2, 1)) * s;
  } else {
    q.z = F(0.5) * std::sqrt(F(1) - m(0, 0) - m(1, 1) + m(2, 2));
    const F s = F(0.25) / q.z;
    q.w = (m(1, 0) - m(0, 1)) * s;
    q.x = (m(0, 2) + m(2, 0)) * s;
    q.y = (m(1, 2) + m(2, 1)) * s;
  }
  return normalize(q);
}

/// Spherical linear interpolation between unit quaternions at constant angular speed:
/// t = 0 gives a, t = 1 gives b (or -b, the same rotation). Takes the shorter way round by
/// flipping b when dot(a, b) < 0. When a and b are nearly parallel, sin(theta) is too small to
/// divide by and normalized lerp is used instead: below theta = acos(1 - 1e-6) ~ 1.4e-3 the
/// two differ by less than 5e-11 radians.
template <class F> quatT<F> slerp(const quatT<F>& a, quatT<F> b, F t) requires std::is_floating_point_v<F> {
  F cosTheta = dot(a, b);
  if (cosTheta < F(0)) {
    b = -b;
    cosTheta = -cosTheta;
  }
  if (cosTheta > F(1) - F(1e-6)) return normalize(a + (b - a) * t);
  const F theta = std::acos(cosTheta);
  const F invSin = F(1) / std::sin(theta);
  return a * (std::sin((F(1) - t) * theta) * invSin) + b * (std::sin(t * theta) * invSin);
}

}  // namespace softgpu
