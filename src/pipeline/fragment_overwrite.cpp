// Which attachments a pipeline's fragments overwrite whole (see draw_context.hpp): the
// condition under which hidden surface removal may shade only the last visible fragment.
#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

int overwrittenAttachments(const PipelineState& state, int colorOutputs) {
  int count = 0;
  while (count < colorOutputs && count < kMaxColorAttachments && state.colorWriteMask[count] == RGBA) ++count;
  return count;
}

}  // namespace softgpu::detail
