// The wrapping operation of the Vulkan spec ("Wrapping Operation", table of address modes):
// an integer texel coordinate (held in a float lane, exact below 2^24) mapped into 0..n-1
// for one address mode, and whether ClampToBorder made it a border texel.
#pragma once

#include "softgpu/math/lanes.hpp"
#include "softgpu/sampler.hpp"

namespace softgpu::detail {

/// a mod n in [0, n), for integer-valued a and n >= 1 (a fix-up step absorbs the rounding of a / n).
template <class F> F positiveMod(const F& a, const F& n) {
  F r = a - n * floor(a / n);
  r = select(r < F(0.0f), r + n, r);
  return select(r >= n, r - n, r);
}

/// mirror(a) of the spec: a for a >= 0, else -(1 + a).
template <class F> F mirrorIndex(const F& a) { return select(a >= F(0.0f), a, F(-1.0f) - a); }

/// Wraps texel coordinate i of a level n texels wide; border |= lanes that read the border
/// color. Non-finite coordinates end at texel 0, so an address is always in range.
template <class F> F wrapTexel(const F& i, const F& n, AddressMode mode, Mask<F>& border) {
  const F last = n - F(1.0f);
  F r;
  switch (mode) {
    case AddressMode::Repeat: r = positiveMod(i, n); break;
    case AddressMode::MirroredRepeat: r = last - mirrorIndex(positiveMod(i, n + n) - n); break;
    case AddressMode::ClampToBorder:
      border = border || i < F(0.0f) || i > last;
      r = i;
      break;
    case AddressMode::MirrorClampToEdge: r = mirrorIndex(i); break;
    case AddressMode::ClampToEdge:
    default: r = i; break;
  }
  r = select(r < F(0.0f), F(0.0f), r);  // clamp, written so that NaN is caught below
  r = select(r > last, last, r);
  return select(r >= F(0.0f) && r <= last, r, F(0.0f));
}

}  // namespace softgpu::detail
