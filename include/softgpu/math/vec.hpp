// Small vectors vec2T/vec3T/vec4T, generic over the lane type F (see lanes.hpp), so the same
// shader code runs on one fragment (F = float) or a SIMD batch (F = Lanes).
#pragma once

#include "softgpu/math/lanes.hpp"

namespace softgpu {

template <class F> struct vec2T {
  F x{}, y{};
  constexpr vec2T() = default;
  constexpr vec2T(F x_, F y_) : x(x_), y(y_) {}
  constexpr explicit vec2T(F s) : x(s), y(s) {}
  template <class G> requires(!std::is_same_v<F, G>)
  constexpr explicit vec2T(const vec2T<G>& o) : x(F(o.x)), y(F(o.y)) {}
  F& operator[](int i) { return (&x)[i]; }
  const F& operator[](int i) const { return (&x)[i]; }
};

template <class F> struct vec3T {
  F x{}, y{}, z{};
  constexpr vec3T() = default;
  constexpr vec3T(F x_, F y_, F z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit vec3T(F s) : x(s), y(s), z(s) {}
  constexpr vec3T(const vec2T<F>& v, F z_) : x(v.x), y(v.y), z(z_) {}
  template <class G> requires(!std::is_same_v<F, G>)
  constexpr explicit vec3T(const vec3T<G>& o) : x(F(o.x)), y(F(o.y)), z(F(o.z)) {}
  F& operator[](int i) { return (&x)[i]; }
  const F& operator[](int i) const { return (&x)[i]; }
  constexpr vec2T<F> xy() const { return {x, y}; }
};

template <class F> struct vec4T {
  F x{}, y{}, z{}, w{};
  constexpr vec4T() = default;
  constexpr vec4T(F x_, F y_, F z_, F w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr explicit vec4T(F s) : x(s), y(s), z(s), w(s) {}
  constexpr vec4T(const vec3T<F>& v, F w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
  template <class G> requires(!std::is_same_v<F, G>)
  constexpr explicit vec4T(const vec4T<G>& o) : x(F(o.x)), y(F(o.y)), z(F(o.z)), w(F(o.w)) {}
  F& operator[](int i) { return (&x)[i]; }
  const F& operator[](int i) const { return (&x)[i]; }
  constexpr vec2T<F> xy() const { return {x, y}; }
  constexpr vec3T<F> xyz() const { return {x, y, z}; }
};

using vec2 = vec2T<float>;
using vec3 = vec3T<float>;
using vec4 = vec4T<float>;
using dvec2 = vec2T<double>;
using dvec3 = vec3T<double>;
using dvec4 = vec4T<double>;

// Component-wise arithmetic, written once for the three sizes through a per-size "apply".
namespace detail {
template <class F, class Op> constexpr vec2T<F> zip(const vec2T<F>& a, const vec2T<F>& b, Op op) {
  return {op(a.x, b.x), op(a.y, b.y)};
}
template <class F, class Op> constexpr vec3T<F> zip(const vec3T<F>& a, const vec3T<F>& b, Op op) {
  return {op(a.x, b.x), op(a.y, b.y), op(a.z, b.z)};
}
template <class F, class Op> constexpr vec4T<F> zip(const vec4T<F>& a, const vec4T<F>& b, Op op) {
  return {op(a.x, b.x), op(a.y, b.y), op(a.z, b.z), op(a.w, b.w)};
}
template <class F, class Op> constexpr vec2T<F> map(const vec2T<F>& a, Op op) { return {op(a.x), op(a.y)}; }
template <class F, class Op> constexpr vec3T<F> map(const vec3T<F>& a, Op op) {
  return {op(a.x), op(a.y), op(a.z)};
}
template <class F, class Op> constexpr vec4T<F> map(const vec4T<F>& a, Op op) {
  return {op(a.x), op(a.y), op(a.z), op(a.w)};
}
}  // namespace detail

template <class V> struct IsVector : std::false_type {};
template <class F> struct IsVector<vec2T<F>> : std::true_type {};
template <class F> struct IsVector<vec3T<F>> : std::true_type {};
template <class F> struct IsVector<vec4T<F>> : std::true_type {};
/// vec2T, vec3T or vec4T of any lane type.
template <class V> concept Vector = IsVector<V>::value;
template <Vector V> using ScalarOf = std::remove_cvref_t<decltype(V{}.x)>;

template <Vector V> constexpr V operator+(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return p + q; });
}
template <Vector V> constexpr V operator-(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return p - q; });
}
template <Vector V> constexpr V operator*(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return p * q; });
}
template <Vector V> constexpr V operator/(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return p / q; });
}
template <Vector V> constexpr V operator*(const V& a, const ScalarOf<V>& s) {
  return detail::map(a, [&](const auto& p) { return p * s; });
}
template <Vector V> constexpr V operator*(const ScalarOf<V>& s, const V& a) {
  return detail::map(a, [&](const auto& p) { return s * p; });
}
template <Vector V> constexpr V operator/(const V& a, const ScalarOf<V>& s) {
  return detail::map(a, [&](const auto& p) { return p / s; });
}
template <Vector V> constexpr V operator-(const V& a) {
  return detail::map(a, [](const auto& p) { return -p; });
}
template <Vector V> constexpr V& operator+=(V& a, const V& b) { return a = a + b; }
template <Vector V> constexpr V& operator-=(V& a, const V& b) { return a = a - b; }
template <Vector V> constexpr V& operator*=(V& a, const ScalarOf<V>& s) { return a = a * s; }
template <Vector V> V min(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return softgpu::min(p, q); });
}
template <Vector V> V max(const V& a, const V& b) {
  return detail::zip(a, b, [](const auto& p, const auto& q) { return softgpu::max(p, q); });
}
template <Vector V> V abs(const V& a) {
  return detail::map(a, [](const auto& p) { return softgpu::abs(p); });
}
template <Vector V> V saturate(const V& a) {
  return detail::map(a, [](const auto& p) { return softgpu::saturate(p); });
}
template <Vector V> V mix(const V& a, const V& b, const ScalarOf<V>& t) { return a + (b - a) * t; }
template <Vector V> V select(const Mask<ScalarOf<V>>& m, const V& a, const V& b) {
  return detail::zip(a, b, [&](const auto& p, const auto& q) { return softgpu::select(m, p, q); });
}

template <class F> constexpr F dot(const vec2T<F>& a, const vec2T<F>& b) { return a.x * b.x + a.y * b.y; }
template <class F> constexpr F dot(const vec3T<F>& a, const vec3T<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class F> constexpr F dot(const vec4T<F>& a, const vec4T<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
template <class F> constexpr vec3T<F> cross(const vec3T<F>& a, const vec3T<F>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class V> auto length(const V& v) { return sqrt(dot(v, v)); }
/// One division and a multiply per component: cheaper than dividing each component.
template <class V> V normalize(const V& v) { return v * (ScalarOf<V>(1.0f) / length(v)); }
template <class F> vec3T<F> reflect(const vec3T<F>& i, const vec3T<F>& n) { return i - n * (F(2.0f) * dot(n, i)); }

template <class F> constexpr bool operator==(const vec2T<F>& a, const vec2T<F>& b) requires std::is_arithmetic_v<F> {
  return a.x == b.x && a.y == b.y;
}
template <class F> constexpr bool operator==(const vec3T<F>& a, const vec3T<F>& b) requires std::is_arithmetic_v<F> {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
template <class F> constexpr bool operator==(const vec4T<F>& a, const vec4T<F>& b) requires std::is_arithmetic_v<F> {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

}  // namespace softgpu
