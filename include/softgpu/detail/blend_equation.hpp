// The blend equation and the logic ops of Vulkan's "Blending" and "Logical Operations"
// sections, generic over the lane type: F = float for one fragment, Lanes for a batch, and
// the integer type T = std::uint32_t / std::uint8_t or LaneInts for logic ops.
#pragma once

#include "softgpu/color_blend_state.hpp"
#include "softgpu/math/lanes.hpp"
#include "softgpu/math/vec.hpp"

namespace softgpu::detail {

/// The values the blend factors read: source (the fragment's color), second source
/// (dual-source blending), destination (the stored color, decoded) and the blend constant.
template <class F> struct BlendInputs {
  vec4T<F> src, src1, dst;
  vec4 constant;
};

/// Blend factor `f` for channel `ch` (0..2 for R, G, B, 3 for alpha): Vulkan's table of
/// VkBlendFactor, where the alpha factor of a *_COLOR factor is its alpha component.
template <class F> F blendFactor(BlendFactor f, int ch, const BlendInputs<F>& in) {
  const F one(1.0f);
  switch (f) {
    case BlendFactor::Zero: return F(0.0f);
    case BlendFactor::One: return one;
    case BlendFactor::SrcColor: return in.src[ch];
    case BlendFactor::OneMinusSrcColor: return one - in.src[ch];
    case BlendFactor::DstColor: return in.dst[ch];
    case BlendFactor::OneMinusDstColor: return one - in.dst[ch];
    case BlendFactor::SrcAlpha: return in.src.w;
    case BlendFactor::OneMinusSrcAlpha: return one - in.src.w;
    case BlendFactor::DstAlpha: return in.dst.w;
    case BlendFactor::OneMinusDstAlpha: return one - in.dst.w;
    case BlendFactor::ConstantColor: return F(in.constant[ch]);
    case BlendFactor::OneMinusConstantColor: return F(1.0f - in.constant[ch]);
    case BlendFactor::ConstantAlpha: return F(in.constant.w);
    case BlendFactor::OneMinusConstantAlpha: return F(1.0f - in.constant.w);
    case BlendFactor::SrcAlphaSaturate: return ch < 3 ? min(in.src.w, one - in.dst.w) : one;
    case BlendFactor::Src1Color: return in.src1[ch];
    case BlendFactor::OneMinusSrc1Color: return one - in.src1[ch];
    case BlendFactor::Src1Alpha: return in.src1.w;
    case BlendFactor::OneMinusSrc1Alpha: return one - in.src1.w;
  }
  return F(0.0f);
}

/// One channel of the blend operation (VkBlendOp): s and d weighted by their factors, or
/// min / max of the unweighted values.
template <class F> F blendOperation(BlendOp op, const F& s, const F& sf, const F& d, const F& df) {
  switch (op) {
    case BlendOp::Add: return s * sf + d * df;
    case BlendOp::Subtract: return s * sf - d * df;
    case BlendOp::ReverseSubtract: return d * df - s * sf;
    case BlendOp::Min: return min(s, d);
    case BlendOp::Max: return max(s, d);
  }
  return s;
}

/// The blended color of one attachment. The caller clamps inputs for fixed-point formats.
template <class F> vec4T<F> blendColor(const ColorBlendAttachment& a, const BlendInputs<F>& in) {
  vec4T<F> r;
  for (int ch = 0; ch < 4; ++ch) {
    const bool alpha = ch == 3;
    const BlendOp op = alpha ? a.alphaBlendOp : a.colorBlendOp;
    if (op == BlendOp::Min || op == BlendOp::Max) {
      r[ch] = blendOperation(op, in.src[ch], in.src[ch], in.dst[ch], in.dst[ch]);
      continue;
    }
    const F sf = blendFactor(alpha ? a.srcAlphaBlendFactor : a.srcColorBlendFactor, ch, in);
    const F df = blendFactor(alpha ? a.dstAlphaBlendFactor : a.dstColorBlendFactor, ch, in);
    r[ch] = blendOperation(op, in.src[ch], sf, in.dst[ch], df);
  }
  return r;
}

/// A logic op on source and destination bits (VkLogicOp).
template <class T> T logicOperation(LogicOp op, const T& s, const T& d) {
  switch (op) {
    case LogicOp::Clear: return T(0);
    case LogicOp::And: return T(s & d);
    case LogicOp::AndReverse: return T(s & ~d);
    case LogicOp::Copy: return s;
    case LogicOp::AndInverted: return T(~s & d);
    case LogicOp::NoOp: return d;
    case LogicOp::Xor: return T(s ^ d);
    case LogicOp::Or: return T(s | d);
    case LogicOp::Nor: return T(~(s | d));
    case LogicOp::Equivalent: return T(~(s ^ d));
    case LogicOp::Invert: return T(~d);
    case LogicOp::OrReverse: return T(s | ~d);
    case LogicOp::CopyInverted: return T(~s);
    case LogicOp::OrInverted: return T(~s | d);
    case LogicOp::Nand: return T(~(s & d));
    case LogicOp::Set: return T(~T(0));
  }
  return s;
}

/// Whether a blend factor reads the second source.
constexpr bool readsSecondSource(BlendFactor f) {
  return f == BlendFactor::Src1Color || f == BlendFactor::OneMinusSrc1Color || f == BlendFactor::Src1Alpha ||
         f == BlendFactor::OneMinusSrc1Alpha;
}

}  // namespace softgpu::detail
