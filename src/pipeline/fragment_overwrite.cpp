// Which attachments a pipeline's fragments overwrite whole (see draw_context.hpp): the
// condition under which hidden surface removal may shade only the last visible fragment.
#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

int overwrittenAttachments(const PipelineState& state, int colorOutputs) {
  // Blending and logic ops read the stored color (a logic op that copies would not, but is
  // not worth a special case).
  if (state.colorBlend.logicOpEnable) return 0;
  int count = 0;
  while (count < colorOutputs && count < kMaxColorAttachments && state.colorWriteMask[count] == RGBA &&
         !state.colorBlend.attachments[count].blendEnable)
    ++count;
  return count;
}

}  // namespace softgpu::detail
