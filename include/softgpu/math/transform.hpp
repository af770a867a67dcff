// Affine model transforms as 4x4 matrices: translation, scale, rotations (axis-angle, per
// axis, Euler angles), shear and reflection. These build the model and view matrices that the
// vertex shader applies before projection (see projection.hpp). Column vectors: p' = M * p,
// so in A * B the transform B acts first. Angles are in radians.
#pragma once

#include <cmath>

#include "softgpu/math/mat.hpp"

namespace softgpu {

/// Moves points by t and leaves directions (w = 0) alone, as glTranslate.
template <class F> constexpr mat4T<F> translate(const vec3T<F>& t) {
  mat4T<F> m;
  m.col[3] = {t, F(1)};
  return m;
}

/// Scales each axis by s, as glScale.
template <class F> constexpr mat4T<F> scale(const vec3T<F>& s) {
  mat4T<F> m;
  m(0, 0) = s.x;
  m(1, 1) = s.y;
  m(2, 2) = s.z;
  return m;
}

/// Rotation by `angle` about `axis` (normalized here, so it need not be unit; a zero axis
/// gives NaNs), counter-clockwise when the axis points at the viewer. Rodrigues' formula
/// R = cos(a) I + sin(a) [k]x + (1 - cos(a)) k k^T, the same matrix as glRotate.
template <class F> mat4T<F> rotate(F angle, const vec3T<F>& axis) {
  const vec3T<F> k = normalize(axis);
  const F c = std::cos(angle), s = std::sin(angle), t = F(1) - c;
  return mat4FromRows<F>(t * k.x * k.x + c, t * k.x * k.y - s * k.z, t * k.x * k.z + s * k.y, F(0),
                         t * k.x * k.y + s * k.z, t * k.y * k.y + c, t * k.y * k.z - s * k.x, F(0),
                         t * k.x * k.z - s * k.y, t * k.y * k.z + s * k.x, t * k.z * k.z + c, F(0),
                         F(0), F(0), F(0), F(1));
}

/// Rotation about +x: y turns toward z.
template <class F> mat4T<F> rotateX(F angle) {
  const F c = std::cos(angle), s = std::sin(angle);
  return mat4FromRows<F>(1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1);
}

/// Rotation about +y: z turns toward x.
template <class F> mat4T<F> rotateY(F angle) {
  const F c = std::cos(angle), s = std::sin(angle);
  return mat4FromRows<F>(c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1);
}

/// Rotation about +z: x turns toward y.
template <class F> mat4T<F> rotateZ(F angle) {
  const F c = std::cos(angle), s = std::sin(angle);
  return mat4FromRows<F>(c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
}

/// The order in which rotateEuler applies its three axis rotations, first letter first
/// (extrinsic: each rotation is about a fixed world axis). XYZ rotates about X first, then Y,
/// then Z: M = Rz * Ry * Rx. Read right to left, the same order is the intrinsic Z-Y'-X''.
enum class EulerOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

/// Composes rotateX(angles.x), rotateY(angles.y), rotateZ(angles.z) in the given order
/// (see EulerOrder). Each component is always the angle about its own axis.
template <class F> mat4T<F> rotateEuler(const vec3T<F>& angles, EulerOrder order) {
  const mat4T<F> rx = rotateX(angles.x), ry = rotateY(angles.y), rz = rotateZ(angles.z);
  switch (order) {
    case EulerOrder::XYZ: return rz * ry * rx;
    case EulerOrder::XZY: return ry * rz * rx;
    case EulerOrder::YXZ: return rz * rx * ry;
    case EulerOrder::YZX: return rx * rz * ry;
    case EulerOrder::ZXY: return ry * rx * rz;
    case EulerOrder::ZYX: return rx * ry * rz;
  }
  return rz * ry * rx;  // unreachable for valid enumerators; keeps -Wreturn-type quiet
}

/// Shear: each coordinate gains multiples of the other two,
///   x' = x + xy*y + xz*z,  y' = y + yx*x + yz*z,  z' = z + zx*x + zy*y.
template <class F> constexpr mat4T<F> shear(F xy, F xz, F yx, F yz, F zx, F zy) {
  return mat4FromRows<F>(1, xy, xz, 0, yx, 1, yz, 0, zx, zy, 1, 0, 0, 0, 0, 1);
}

/// Mirror image about the plane dot(n, p) = d, for a unit normal n:
/// p' = p - 2 (dot(n, p) - d) n, i.e. the Householder matrix I - 2 n n^T plus 2 d n.
/// The determinant is -1, so it flips triangle winding.
template <class F> constexpr mat4T<F> reflection(const vec3T<F>& n, F d) {
  const F two = F(2);
  return mat4FromRows<F>(F(1) - two * n.x * n.x, -two * n.x * n.y, -two * n.x * n.z, two * d * n.x,
                         -two * n.y * n.x, F(1) - two * n.y * n.y, -two * n.y * n.z, two * d * n.y,
                         -two * n.z * n.x, -two * n.z * n.y, F(1) - two * n.z * n.z, two * d * n.z,
                         F(0), F(0), F(0), F(1));
}

}  // namespace softgpu
