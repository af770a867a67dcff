// Column-major matrices mat3T/mat4T (GLSL layout: m[c] is column c, p' = M * p).
#pragma once

#include "softgpu/math/vec.hpp"

namespace softgpu {

template <class F> struct mat3T {
  vec3T<F> col[3];
  constexpr mat3T() : col{{F(1), F(0), F(0)}, {F(0), F(1), F(0)}, {F(0), F(0), F(1)}} {}
  constexpr mat3T(const vec3T<F>& c0, const vec3T<F>& c1, const vec3T<F>& c2) : col{c0, c1, c2} {}
  template <class G> requires(!std::is_same_v<F, G>)
  constexpr explicit mat3T(const mat3T<G>& o)
      : col{vec3T<F>(o.col[0]), vec3T<F>(o.col[1]), vec3T<F>(o.col[2])} {}
  vec3T<F>& operator[](int c) { return col[c]; }
  const vec3T<F>& operator[](int c) const { return col[c]; }
  /// Element at row r, column c.
  F& operator()(int r, int c) { return col[c][r]; }
  const F& operator()(int r, int c) const { return col[c][r]; }
};

template <class F> struct mat4T {
  vec4T<F> col[4];
  constexpr mat4T()
      : col{{F(1), F(0), F(0), F(0)}, {F(0), F(1), F(0), F(0)}, {F(0), F(0), F(1), F(0)}, {F(0), F(0), F(0), F(1)}} {}
  constexpr mat4T(const vec4T<F>& c0, const vec4T<F>& c1, const vec4T<F>& c2, const vec4T<F>& c3)
      : col{c0, c1, c2, c3} {}
  template <class G> requires(!std::is_same_v<F, G>)
  constexpr explicit mat4T(const mat4T<G>& o)
      : col{vec4T<F>(o.col[0]), vec4T<F>(o.col[1]), vec4T<F>(o.col[2]), vec4T<F>(o.col[3])} {}
  /// The upper-left 3x3 block embedded with a unit w (a linear map as a 4x4 transform).
  constexpr explicit mat4T(const mat3T<F>& m)
      : col{{m.col[0], F(0)}, {m.col[1], F(0)}, {m.col[2], F(0)}, {F(0), F(0), F(0), F(1)}} {}
  vec4T<F>& operator[](int c) { return col[c]; }
  const vec4T<F>& operator[](int c) const { return col[c]; }
  F& operator()(int r, int c) { return col[c][r]; }
  const F& operator()(int r, int c) const { return col[c][r]; }
};

using mat3 = mat3T<float>;
using mat4 = mat4T<float>;
using dmat3 = mat3T<double>;
using dmat4 = mat4T<double>;

/// Builds a matrix from its rows as written on paper (row-major list, stored column-major).
template <class F>
constexpr mat4T<F> mat4FromRows(F a00, F a01, F a02, F a03, F a10, F a11, F a12, F a13, F a20, F a21,
                                F a22, F a23, F a30, F a31, F a32, F a33) {
  return {{a00, a10, a20, a30}, {a01, a11, a21, a31}, {a02, a12, a22, a32}, {a03, a13, a23, a33}};
}
template <class F>
constexpr mat3T<F> mat3FromRows(F a00, F a01, F a02, F a10, F a11, F a12, F a20, F a21, F a22) {
  return {{a00, a10, a20}, {a01, a11, a21}, {a02, a12, a22}};
}

template <class F> constexpr vec3T<F> operator*(const mat3T<F>& m, const vec3T<F>& v) {
  return m.col[0] * v.x + m.col[1] * v.y + m.col[2] * v.z;
}
template <class F> constexpr vec4T<F> operator*(const mat4T<F>& m, const vec4T<F>& v) {
  return m.col[0] * v.x + m.col[1] * v.y + m.col[2] * v.z + m.col[3] * v.w;
}
template <class F> constexpr mat3T<F> operator*(const mat3T<F>& a, const mat3T<F>& b) {
  return {a * b.col[0], a * b.col[1], a * b.col[2]};
}
template <class F> constexpr mat4T<F> operator*(const mat4T<F>& a, const mat4T<F>& b) {
  return {a * b.col[0], a * b.col[1], a * b.col[2], a * b.col[3]};
}
template <class F> constexpr bool operator==(const mat4T<F>& a, const mat4T<F>& b) {
  return a.col[0] == b.col[0] && a.col[1] == b.col[1] && a.col[2] == b.col[2] && a.col[3] == b.col[3];
}
template <class F> constexpr bool operator==(const mat3T<F>& a, const mat3T<F>& b) {
  return a.col[0] == b.col[0] && a.col[1] == b.col[1] && a.col[2] == b.col[2];
}

template <class F> constexpr mat3T<F> transpose(const mat3T<F>& m) {
  return mat3FromRows(m(0, 0), m(1, 0), m(2, 0), m(0, 1), m(1, 1), m(2, 1), m(0, 2), m(1, 2), m(2, 2));
}
template <class F> constexpr mat4T<F> transpose(const mat4T<F>& m) {
  return {{m(0, 0), m(0, 1), m(0, 2), m(0, 3)},
          {m(1, 0), m(1, 1), m(1, 2), m(1, 3)},
          {m(2, 0), m(2, 1), m(2, 2), m(2, 3)},
          {m(3, 0), m(3, 1), m(3, 2), m(3, 3)}};
}

/// The upper-left 3x3 block: the linear part of an affine transform.
template <class F> constexpr mat3T<F> linearPart(const mat4T<F>& m) {
  return {m.col[0].xyz(), m.col[1].xyz(), m.col[2].xyz()};
}

template <class F> constexpr F determinant(const mat3T<F>& m) {
  return dot(m.col[0], cross(m.col[1], m.col[2]));
}

/// Inverse by the adjugate (cofactors over the determinant). A singular matrix gives
/// non-finite entries; callers that must know test determinant() first.
template <class F> constexpr mat3T<F> inverse(const mat3T<F>& m) {
  const vec3T<F> r0 = cross(m.col[1], m.col[2]);
  const vec3T<F> r1 = cross(m.col[2], m.col[0]);
  const vec3T<F> r2 = cross(m.col[0], m.col[1]);
  const F invDet = F(1) / dot(m.col[0], r0);
  return mat3FromRows(r0.x * invDet, r0.y * invDet, r0.z * invDet, r1.x * invDet, r1.y * invDet,
                      r1.z * invDet, r2.x * invDet, r2.y * invDet, r2.z * invDet);
}

namespace detail {
/// The 2x2 minors of rows 0-1 (s) and rows 2-3 (c) of a 4x4 matrix: the Laplace expansion
/// that both determinant() and inverse() are built from.
template <class F> struct Minors2x2 {
  F s0, s1, s2, s3, s4, s5, c0, c1, c2, c3, c4, c5;
  constexpr explicit Minors2x2(const mat4T<F>& m)
      : s0(m(0, 0) * m(1, 1) - m(1, 0) * m(0, 1)), s1(m(0, 0) * m(1, 2) - m(1, 0) * m(0, 2)),
        s2(m(0, 0) * m(1, 3) - m(1, 0) * m(0, 3)), s3(m(0, 1) * m(1, 2) - m(1, 1) * m(0, 2)),
        s4(m(0, 1) * m(1, 3) - m(1, 1) * m(0, 3)), s5(m(0, 2) * m(1, 3) - m(1, 2) * m(0, 3)),
        c0(m(2, 0) * m(3, 1) - m(3, 0) * m(2, 1)), c1(m(2, 0) * m(3, 2) - m(3, 0) * m(2, 2)),
        c2(m(2, 0) * m(3, 3) - m(3, 0) * m(2, 3)), c3(m(2, 1) * m(3, 2) - m(3, 1) * m(2, 2)),
        c4(m(2, 1) * m(3, 3) - m(3, 1) * m(2, 3)), c5(m(2, 2) * m(3, 3) - m(3, 2) * m(2, 3)) {}
  constexpr F determinant() const { return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0; }
};
}  // namespace detail

template <class F> constexpr F determinant(const mat4T<F>& m) { return detail::Minors2x2<F>(m).determinant(); }

/// General 4x4 inverse by 2x2 sub-determinants (the same expansion as determinant()).
template <class F> constexpr mat4T<F> inverse(const mat4T<F>& m) {
  const detail::Minors2x2<F> k(m);
  const F s0 = k.s0, s1 = k.s1, s2 = k.s2, s3 = k.s3, s4 = k.s4, s5 = k.s5;
  const F c0 = k.c0, c1 = k.c1, c2 = k.c2, c3 = k.c3, c4 = k.c4, c5 = k.c5;
  const F invDet = F(1) / k.determinant();
  mat4T<F> r;
  r(0, 0) = (m(1, 1) * c5 - m(1, 2) * c4 + m(1, 3) * c3) * invDet;
  r(0, 1) = (-m(0, 1) * c5 + m(0, 2) * c4 - m(0, 3) * c3) * invDet;
  r(0, 2) = (m(3, 1) * s5 - m(3, 2) * s4 + m(3, 3) * s3) * invDet;
  r(0, 3) = (-m(2, 1) * s5 + m(2, 2) * s4 - m(2, 3) * s3) * invDet;
  r(1, 0) = (-m(1, 0) * c5 + m(1, 2) * c2 - m(1, 3) * c1) * invDet;
  r(1, 1) = (m(0, 0) * c5 - m(0, 2) * c2 + m(0, 3) * c1) * invDet;
  r(1, 2) = (-m(3, 0) * s5 + m(3, 2) * s2 - m(3, 3) * s1) * invDet;
  r(1, 3) = (m(2, 0) * s5 - m(2, 2) * s2 + m(2, 3) * s1) * invDet;
  r(2, 0) = (m(1, 0) * c4 - m(1, 1) * c2 + m(1, 3) * c0) * invDet;
  r(2, 1) = (-m(0, 0) * c4 + m(0, 1) * c2 - m(0, 3) * c0) * invDet;
  r(2, 2) = (m(3, 0) * s4 - m(3, 1) * s2 + m(3, 3) * s0) * invDet;
  r(2, 3) = (-m(2, 0) * s4 + m(2, 1) * s2 - m(2, 3) * s0) * invDet;
  r(3, 0) = (-m(1, 0) * c3 + m(1, 1) * c1 - m(1, 2) * c0) * invDet;
  r(3, 1) = (m(0, 0) * c3 - m(0, 1) * c1 + m(0, 2) * c0) * invDet;
  r(3, 2) = (-m(3, 0) * s3 + m(3, 1) * s1 - m(3, 2) * s0) * invDet;
  r(3, 3) = (m(2, 0) * s3 - m(2, 1) * s1 + m(2, 2) * s0) * invDet;
  return r;
}

/// The matrix that transforms normals: inverse transpose of the linear part.
template <class F> constexpr mat3T<F> normalMatrix(const mat4T<F>& m) {
  return transpose(inverse(linearPart(m)));
}

}  // namespace softgpu
