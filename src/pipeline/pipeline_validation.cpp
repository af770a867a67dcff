// Checks a PipelineState when a pipeline is created, so that errors name the bad field at
// creation rather than surfacing as wrong pixels in a draw.
#include <cmath>
#include <functional>
#include <utility>
#include <string>

#include "softgpu/error.hpp"
#include "softgpu/pipeline.hpp"

namespace softgpu {

std::uint32_t vertexFormatSize(VertexFormat f) {
  switch (f) {
    case VertexFormat::Float1: return 4;
    case VertexFormat::Float2: return 8;
    case VertexFormat::Float3: return 12;
    case VertexFormat::Float4: return 16;
    case VertexFormat::U8x4_Norm: return 4;
    case VertexFormat::I16x2_Norm: return 4;
    case VertexFormat::I16x3_Norm: return 6;
    case VertexFormat::I16x4_Norm: return 8;
    case VertexFormat::U32: return 4;
  }
  throw ApiError("vertexFormatSize: unknown vertex format");
}

namespace {
bool validCompareOp(CompareOp op) { return static_cast<unsigned>(op) <= static_cast<unsigned>(CompareOp::Always); }
bool validStencilOp(StencilOp op) {
  return static_cast<unsigned>(op) <= static_cast<unsigned>(StencilOp::DecrementAndWrap);
}

/// The depth/stencil and depth-bias fields (Vulkan's valid usage of
/// VkPipelineDepthStencilStateCreateInfo and VkPipelineRasterizationStateCreateInfo).
void validateDepthStencil(const PipelineState& s, const std::function<void(const std::string&)>& fail) {
  if (!validCompareOp(s.depth.compareOp))
    fail("depth.compareOp " + std::to_string(static_cast<unsigned>(s.depth.compareOp)) + " is not a CompareOp");
  for (int f = 0; f < 2; ++f) {
    const StencilOpState& face = f == 0 ? s.stencil.front : s.stencil.back;
    const std::string name = f == 0 ? "stencil.front." : "stencil.back.";
    if (!validCompareOp(face.compareOp))
      fail(name + "compareOp " + std::to_string(static_cast<unsigned>(face.compareOp)) + " is not a CompareOp");
    const std::pair<const char*, StencilOp> ops[] = {
        {"failOp", face.failOp}, {"passOp", face.passOp}, {"depthFailOp", face.depthFailOp}};
    for (const auto& [field, op] : ops)
      if (!validStencilOp(op))
        fail(name + field + " " + std::to_string(static_cast<unsigned>(op)) + " is not a StencilOp");
  }
  const DepthBoundsState& b = s.depthBounds;
  if (!(b.minDepthBounds >= 0.0f && b.minDepthBounds <= 1.0f && b.maxDepthBounds >= 0.0f && b.maxDepthBounds <= 1.0f))
    fail("depthBounds.minDepthBounds and maxDepthBounds must lie in [0, 1]");
  const DepthBiasState& bias = s.depthBias;
  if (!std::isfinite(bias.constantFactor) || !std::isfinite(bias.slopeFactor) || std::isinf(bias.clamp))
    fail("depthBias factors must be finite (clamp may be NaN or 0 for no clamp)");
}
}  // namespace

void PipelineBase::validate(const PipelineState& s) {
  const auto fail = [](const std::string& what) { throw ApiError("createPipeline: " + what); };
  validateDepthStencil(s, fail);
  for (const VertexBinding& b : s.vertexLayout.bindings)
    if (b.binding >= kMaxVertexBindings) fail("vertex binding " + std::to_string(b.binding) + " is out of range");
  for (const VertexAttribute& a : s.vertexLayout.attributes) {
    if (a.location >= kMaxVertexAttributes)
      fail("vertex attribute location " + std::to_string(a.location) + " is out of range");
    bool bound = false;
    for (const VertexBinding& b : s.vertexLayout.bindings) bound = bound || b.binding == a.binding;
    if (!bound)
      fail("vertex attribute " + std::to_string(a.location) + " uses binding " + std::to_string(a.binding) +
           ", which the layout does not declare");
  }
  const auto checkViewport = [&](const Viewport& v, const std::string& name) {
    if (!(v.width > 0.0f) || !(v.height > 0.0f) || !std::isfinite(v.x) || !std::isfinite(v.y) ||
        !std::isfinite(v.width) || !std::isfinite(v.height))
      fail(name + " must have a finite position and a positive size");
    if (!(v.minDepth >= 0.0f && v.minDepth <= 1.0f && v.maxDepth >= 0.0f && v.maxDepth <= 1.0f))
      fail(name + " minDepth and maxDepth must lie in [0, 1]");
  };
  const auto checkScissor = [&](const Rect& r, const std::string& name) {
    if (r.width < 0 || r.height < 0) fail(name + " has a negative size");
  };
  if (s.viewport) checkViewport(*s.viewport, "the viewport");
  if (s.scissor) checkScissor(*s.scissor, "the scissor");
  if (s.viewports.size() > static_cast<std::size_t>(kMaxViewports))
    fail("viewports holds " + std::to_string(s.viewports.size()) + " viewports, at most " +
         std::to_string(kMaxViewports) + " are allowed");
  if (!s.viewports.empty() && s.viewport) fail("set either viewport or viewports, not both");
  if (!s.scissors.empty()) {
    if (s.scissors.size() != s.viewports.size())
      fail("scissors holds " + std::to_string(s.scissors.size()) + " rectangles for " +
           std::to_string(s.viewports.size()) + " viewports; the counts must match");
    if (s.scissor) fail("set either scissor or scissors, not both");
  }
  for (std::size_t i = 0; i < s.viewports.size(); ++i) checkViewport(s.viewports[i], "viewports[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < s.scissors.size(); ++i) checkScissor(s.scissors[i], "scissors[" + std::to_string(i) + "]");
  if (!(s.pointSize > 0.0f && s.pointSize <= kMaxPointSize))
    fail("pointSize " + std::to_string(s.pointSize) + " must lie in (0, " + std::to_string(int(kMaxPointSize)) + "]");
  if (!(s.lineWidth > 0.0f && s.lineWidth <= kMaxLineWidth))
    fail("lineWidth " + std::to_string(s.lineWidth) + " must lie in (0, " + std::to_string(int(kMaxLineWidth)) + "]");
  if (static_cast<unsigned>(s.polygonMode) > static_cast<unsigned>(PolygonMode::Point))
    fail("polygonMode " + std::to_string(static_cast<unsigned>(s.polygonMode)) + " is not a PolygonMode");
  if (static_cast<unsigned>(s.topology) > static_cast<unsigned>(Topology::TriangleFan))
    fail("topology " + std::to_string(static_cast<unsigned>(s.topology)) + " is not a Topology");
  const bool strip = s.topology == Topology::LineStrip || s.topology == Topology::TriangleStrip ||
                     s.topology == Topology::TriangleFan;
  // Vulkan 21.1: without primitiveTopologyListRestart, list topologies cannot restart.
  if (s.primitiveRestartEnable && !strip)
    fail("primitiveRestartEnable needs a strip or fan topology (LineStrip, TriangleStrip, TriangleFan)");
  const MultisampleState& ms = s.multisample;
  if (!isValidSampleCount(ms.rasterizationSamples))
    fail("multisample.rasterizationSamples is " + std::to_string(ms.rasterizationSamples) + ", not 1, 2, 4, 8 or 16");
  if (!(ms.minSampleShading >= 0.0f && ms.minSampleShading <= 1.0f))
    fail("multisample.minSampleShading must lie in [0, 1]");
}

}  // namespace softgpu
