// Checks the color blend state of a pipeline at creation (Vulkan's valid usage of
// VkPipelineColorBlendStateCreateInfo): enum values, and dual-source factors only where a
// second source exists.
#include <cmath>
#include <string>

#include "softgpu/detail/blend_equation.hpp"
#include "softgpu/error.hpp"
#include "softgpu/pipeline.hpp"

namespace softgpu {

void PipelineBase::validateColorBlend(const PipelineState& s, int colorOutputs, bool dualSourceBlend) {
  const auto fail = [](const std::string& what) { throw ApiError("createPipeline: " + what); };
  const ColorBlendState& blend = s.colorBlend;
  if (blend.logicOpEnable && static_cast<int>(blend.logicOp) > static_cast<int>(LogicOp::Set))
    fail("colorBlend.logicOp " + std::to_string(static_cast<int>(blend.logicOp)) + " is not a LogicOp");
  for (int ch = 0; ch < 4; ++ch)
    if (!std::isfinite(blend.blendConstants[ch])) fail("colorBlend.blendConstants must be finite");
  bool usesSecondSource = false;
  for (int a = 0; a < kMaxColorAttachments; ++a) {
    const ColorBlendAttachment& att = blend.attachments[a];
    if (!att.blendEnable) continue;
    const std::string where = "colorBlend.attachments[" + std::to_string(a) + "].";
    const auto checkFactor = [&](BlendFactor f, const char* field) {
      if (static_cast<int>(f) > static_cast<int>(BlendFactor::OneMinusSrc1Alpha))
        fail(where + field + " " + std::to_string(static_cast<int>(f)) + " is not a BlendFactor");
      if (!detail::readsSecondSource(f)) return;
      if (a != 0)
        fail(where + field + " uses the second source, which only attachment 0 has (dual-source blending)");
      if (!dualSourceBlend)
        fail(where + field +
             " uses the second source, but the shader does not declare dualSourceBlend (FragmentOutput::color1)");
      usesSecondSource = true;
    };
    const auto checkOp = [&](BlendOp op, const char* field) {
      if (static_cast<int>(op) > static_cast<int>(BlendOp::Max))
        fail(where + field + " " + std::to_string(static_cast<int>(op)) + " is not a BlendOp");
    };
    checkFactor(att.srcColorBlendFactor, "srcColorBlendFactor");
    checkFactor(att.dstColorBlendFactor, "dstColorBlendFactor");
    checkFactor(att.srcAlphaBlendFactor, "srcAlphaBlendFactor");
    checkFactor(att.dstAlphaBlendFactor, "dstAlphaBlendFactor");
    checkOp(att.colorBlendOp, "colorBlendOp");
    checkOp(att.alphaBlendOp, "alphaBlendOp");
  }
  // Vulkan's maxFragmentDualSrcAttachments is 1: with a second source in use the shader
  // writes one attachment only.
  if (usesSecondSource && colorOutputs > 1)
    fail("dual-source blending allows one color output, the shader has " + std::to_string(colorOutputs));
}

}  // namespace softgpu
