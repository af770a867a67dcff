// The depth comparison of Vulkan 28.8 ("Depth Comparison"): fragment depth against the
// stored value, for one value (F = float) or lanes of them.
#pragma once

#include "softgpu/math/lanes.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

template <class F> [[gnu::always_inline]] inline Mask<F> compareDepth(CompareOp op, const F& fragment, const F& stored) {
  switch (op) {
    case CompareOp::Never: return Mask<F>(false);
    case CompareOp::Less: return fragment < stored;
    case CompareOp::Equal: return fragment == stored;
    case CompareOp::LessOrEqual: return fragment <= stored;
    case CompareOp::Greater: return fragment > stored;
    case CompareOp::NotEqual: return fragment != stored;
    case CompareOp::GreaterOrEqual: return fragment >= stored;
    case CompareOp::Always: return Mask<F>(true);
  }
  return Mask<F>(false);
}

}  // namespace softgpu::detail
