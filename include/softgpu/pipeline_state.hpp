// The fixed-function state baked into a pipeline object: input layout, topology,
// rasterization, depth and color output. Names and semantics follow Vulkan.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "softgpu/color_blend_state.hpp"
#include "softgpu/math/clip_depth_range.hpp"
#include "softgpu/multisample.hpp"

namespace softgpu {

enum class Topology : std::uint8_t { PointList, LineList, LineStrip, TriangleList, TriangleStrip, TriangleFan };
enum class CullMode : std::uint8_t { None, Front, Back };
enum class FrontFace : std::uint8_t { CounterClockwise, Clockwise };
/// The eight comparison functions (Vulkan 26.8 "Depth Comparison Operation" order).
enum class CompareOp : std::uint8_t { Never, Less, Equal, LessOrEqual, Greater, NotEqual, GreaterOrEqual, Always };
enum class IndexType : std::uint8_t { U16, U32 };
/// How a triangle is rasterized after clipping and culling (Vulkan "Polygon Mode"):
/// filled, as lines along its edges (wireframe) or as points at its vertices.
enum class PolygonMode : std::uint8_t { Fill, Line, Point };

enum class VertexFormat : std::uint8_t {
  Float1, Float2, Float3, Float4,
  U8x4_Norm,     ///< four unsigned bytes mapped to [0, 1]
  I16x2_Norm, I16x3_Norm, I16x4_Norm,  ///< signed 16-bit mapped to [-1, 1] (max(-1, v / 32767))
  U32,           ///< one unsigned 32-bit integer, read with VertexInput::u32()
};
std::uint32_t vertexFormatSize(VertexFormat f);

enum class InputRate : std::uint8_t { Vertex, Instance };

struct VertexBinding {
  std::uint32_t binding = 0;
  std::uint32_t stride = 0;
  InputRate rate = InputRate::Vertex;
};

struct VertexAttribute {
  std::uint32_t location = 0;
  std::uint32_t binding = 0;
  VertexFormat format = VertexFormat::Float3;
  std::uint32_t offset = 0;
};

inline constexpr int kMaxVertexAttributes = 16;
inline constexpr int kMaxVertexBindings = 16;
inline constexpr int kMaxColorAttachments = 8;
/// Viewports (and scissors) a pipeline may declare; a vertex shader selects one per primitive.
inline constexpr int kMaxViewports = 16;
/// Limits of PipelineState::lineWidth and pointSize, in pixels (Vulkan's lineWidthRange and
/// pointSizeRange).
inline constexpr float kMaxLineWidth = 64.0f;
inline constexpr float kMaxPointSize = 256.0f;

struct VertexLayout {
  std::vector<VertexBinding> bindings;
  std::vector<VertexAttribute> attributes;
};

/// Window-space viewport (Vulkan 25.9 "Controlling the Viewport"): x, y of the top-left
/// corner, size, and the depth range z is mapped to.
struct Viewport {
  float x = 0.0f, y = 0.0f, width = 0.0f, height = 0.0f;
  float minDepth = 0.0f, maxDepth = 1.0f;
};

struct Rect {
  std::int32_t x = 0, y = 0;
  std::int32_t width = 0, height = 0;
};

struct DepthState {
  bool testEnable = false;
  bool writeEnable = false;
  CompareOp compareOp = CompareOp::Less;
};

/// What the stencil test does to the stored value (Vulkan "Stencil Test", VkStencilOp).
enum class StencilOp : std::uint8_t {
  Keep, Zero, Replace, IncrementAndClamp, DecrementAndClamp, Invert, IncrementAndWrap, DecrementAndWrap
};

/// One face's stencil state (VkStencilOpState). The test compares (reference & compareMask)
/// `compareOp` (stored & compareMask), the reference on the left; the op chosen by the
/// outcome updates the bits of writeMask. Stencil is 8 bits: higher bits are ignored.
struct StencilOpState {
  StencilOp failOp = StencilOp::Keep;       ///< the stencil test failed
  StencilOp passOp = StencilOp::Keep;       ///< both tests passed
  StencilOp depthFailOp = StencilOp::Keep;  ///< the stencil test passed, the depth test failed
  CompareOp compareOp = CompareOp::Always;
  std::uint32_t compareMask = 0xff;
  std::uint32_t writeMask = 0xff;
  std::uint32_t reference = 0;
};

/// The stencil test (Vulkan "Stencil Test"): front faces use `front`; back-facing triangles `back`;
/// lines and points count as front-facing. Without a stencil aspect in the depth attachment
/// the test passes and nothing is written.
struct StencilState {
  bool testEnable = false;
  StencilOpState front, back;
  /// VK_DYNAMIC_STATE_STENCIL_REFERENCE: the references come from
  /// CommandBuffer::setStencilReference instead of front.reference and back.reference.
  bool dynamicReference = false;
};

/// The depth bounds test (Vulkan "Depth Bounds Test"): fragments whose *stored* depth lies outside
/// [minDepthBounds, maxDepthBounds] are discarded (before the stencil test, no updates).
struct DepthBoundsState {
  bool testEnable = false;
  float minDepthBounds = 0.0f, maxDepthBounds = 1.0f;
};

/// Depth bias of triangles (Vulkan "Depth Bias"): o = m * slopeFactor +
/// r * constantFactor, with m the triangle's maximum depth slope and r the depth format's
/// minimum resolvable difference, then clamped by `clamp` (0 or NaN: no clamp; > 0: at
/// most clamp; < 0: at least clamp). Lines and points are not biased.
struct DepthBiasState {
  bool enable = false;
  float constantFactor = 0.0f;
  float clamp = 0.0f;
  float slopeFactor = 0.0f;
};

/// Per-channel color write mask bits.
enum ColorComponent : std::uint8_t { R = 1, G = 2, B = 4, A = 8, RGBA = 15 };

struct PipelineState {
  VertexLayout vertexLayout;
  Topology topology = Topology::TriangleList;
  CullMode cullMode = CullMode::None;
  FrontFace frontFace = FrontFace::CounterClockwise;
  ClipDepthRange clipDepthRange = ClipDepthRange::ZeroToOne;
  /// The viewport; when unset, the whole render area with depth range [0, 1].
  std::optional<Viewport> viewport;
  /// The scissor rectangle; when unset, the whole render area.
  std::optional<Rect> scissor;
  /// Multiple viewports (Vulkan "Multiple viewports"): when non-empty (1 to
  /// kMaxViewports), a primitive uses viewports[i] with i the ViewportIndex its provoking
  /// vertex wrote (see VertexBuiltins; out of range selects 0), and `viewport` must be unset.
  std::vector<Viewport> viewports;
  /// Scissors paired with `viewports` (same count); when empty, `scissor` applies to all.
  std::vector<Rect> scissors;
  /// Side of the square drawn for each point, in pixels, in (0, kMaxPointSize].
  float pointSize = 1.0f;
  /// Width of lines in pixels, in (0, kMaxLineWidth]. 1 uses the one-fragment-per-column
  /// line rule; other widths draw Vulkan's non-strict wide lines (parallelograms).
  float lineWidth = 1.0f;
  PolygonMode polygonMode = PolygonMode::Fill;
  /// Indexed strips and fans restart at the index 0xFFFF (U16) or 0xFFFFFFFF (U32)
  /// (Vulkan 21.1 primitiveRestartEnable). List topologies must leave it false.
  bool primitiveRestartEnable = false;
  DepthState depth;
  DepthBoundsState depthBounds;
  StencilState stencil;
  DepthBiasState depthBias;
  /// Vulkan depthClampEnable: primitives are not clipped against near and far; fragment
  /// depth is clamped to the viewport's [minDepth, maxDepth] instead.
  bool depthClampEnable = false;
  MultisampleState multisample;
  std::array<std::uint8_t, kMaxColorAttachments> colorWriteMask{RGBA, RGBA, RGBA, RGBA, RGBA, RGBA, RGBA, RGBA};
  /// Blending and logic ops (include/softgpu/color_blend_state.hpp).
  ColorBlendState colorBlend;
};

}  // namespace softgpu
