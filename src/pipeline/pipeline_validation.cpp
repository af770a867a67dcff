// Checks a PipelineState when a pipeline is created, so that errors name the bad field at
// creation rather than surfacing as wrong pixels in a draw.
#include <cmath>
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

void PipelineBase::validate(const PipelineState& s) {
  const auto fail = [](const std::string& what) { throw ApiError("createPipeline: " + what); };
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
  if (s.viewport) {
    const Viewport& v = *s.viewport;
    if (!(v.width > 0.0f) || !(v.height > 0.0f) || !std::isfinite(v.x) || !std::isfinite(v.y) ||
        !std::isfinite(v.width) || !std::isfinite(v.height))
      fail("the viewport must have a finite position and a positive size");
    if (!(v.minDepth >= 0.0f && v.minDepth <= 1.0f && v.maxDepth >= 0.0f && v.maxDepth <= 1.0f))
      fail("viewport minDepth and maxDepth must lie in [0, 1]");
  }
  if (s.scissor && (s.scissor->width < 0 || s.scissor->height < 0)) fail("the scissor has a negative size");
  if (!(s.pointSize > 0.0f) || !std::isfinite(s.pointSize)) fail("pointSize must be positive and finite");
  const MultisampleState& ms = s.multisample;
  if (!isValidSampleCount(ms.rasterizationSamples))
    fail("multisample.rasterizationSamples is " + std::to_string(ms.rasterizationSamples) + ", not 1, 2, 4, 8 or 16");
  if (!(ms.minSampleShading >= 0.0f && ms.minSampleShading <= 1.0f))
    fail("multisample.minSampleShading must lie in [0, 1]");
}

}  // namespace softgpu
