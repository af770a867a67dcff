// Color blend state of a pipeline (Vulkan "Blending" and "Logical Operations"): per color
// attachment, whether and how the fragment's color combines with the stored one, a logic
// op for all attachments, and the blend constant. Names and order follow Vulkan.
#pragma once

#include <array>
#include <cstdint>

#include "softgpu/math/vec.hpp"

namespace softgpu {

/// Blend factors (VkBlendFactor order). s = source (the fragment's color), s1 = its second
/// source (dual-source blending), d = destination (stored), c = the blend constant.
enum class BlendFactor : std::uint8_t {
  Zero,
  One,
  SrcColor,
  OneMinusSrcColor,
  DstColor,
  OneMinusDstColor,
  SrcAlpha,
  OneMinusSrcAlpha,
  DstAlpha,
  OneMinusDstAlpha,
  ConstantColor,
  OneMinusConstantColor,
  ConstantAlpha,
  OneMinusConstantAlpha,
  SrcAlphaSaturate,  ///< RGB: min(s.a, 1 - d.a); alpha: 1
  Src1Color,
  OneMinusSrc1Color,
  Src1Alpha,
  OneMinusSrc1Alpha,
};

/// Blend operations (VkBlendOp order). Min and Max ignore the factors.
enum class BlendOp : std::uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

/// The 16 logic ops (VkLogicOp order), s = source bits, d = destination bits.
enum class LogicOp : std::uint8_t {
  Clear,         ///< 0
  And,           ///< s & d
  AndReverse,    ///< s & ~d
  Copy,          ///< s
  AndInverted,   ///< ~s & d
  NoOp,          ///< d
  Xor,           ///< s ^ d
  Or,            ///< s | d
  Nor,           ///< ~(s | d)
  Equivalent,    ///< ~(s ^ d)
  Invert,        ///< ~d
  OrReverse,     ///< s | ~d
  CopyInverted,  ///< ~s
  OrInverted,    ///< ~s | d
  Nand,          ///< ~(s & d)
  Set,           ///< all ones
};

/// How one color attachment blends (VkPipelineColorBlendAttachmentState; the write mask is
/// PipelineState::colorWriteMask). result.rgb = op(s.rgb * srcColor, d.rgb * dstColor),
/// result.a = op(s.a * srcAlpha, d.a * dstAlpha). Ignored for UINT attachments.
struct ColorBlendAttachment {
  bool blendEnable = false;
  BlendFactor srcColorBlendFactor = BlendFactor::One;
  BlendFactor dstColorBlendFactor = BlendFactor::Zero;
  BlendOp colorBlendOp = BlendOp::Add;
  BlendFactor srcAlphaBlendFactor = BlendFactor::One;
  BlendFactor dstAlphaBlendFactor = BlendFactor::Zero;
  BlendOp alphaBlendOp = BlendOp::Add;

  /// Straight-alpha "over": src_alpha, one_minus_src_alpha for color and alpha (GL's
  /// glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA)).
  static ColorBlendAttachment alpha() {
    return {true, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendOp::Add,
            BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendOp::Add};
  }
  /// one, one for color and alpha.
  static ColorBlendAttachment additive() {
    return {true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One, BlendFactor::One, BlendOp::Add};
  }
};

struct ColorBlendState {
  /// When on, the logic op replaces blending for every attachment: UNORM and UINT
  /// attachments get it, float and sRGB attachments take the color unchanged (Vulkan).
  bool logicOpEnable = false;
  LogicOp logicOp = LogicOp::Copy;
  std::array<ColorBlendAttachment, 8> attachments{};
  /// The constant of the Constant* factors (clamped to [0, 1] for UNORM and sRGB attachments).
  vec4 blendConstants{0.0f, 0.0f, 0.0f, 0.0f};
};

}  // namespace softgpu
