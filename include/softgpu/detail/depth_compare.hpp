// The depth comparison of Vulkan 28.8 ("Depth Comparison"): fragment depth against the
// stored value.
#pragma once

#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

inline bool compareDepth(CompareOp op, float fragment, float stored) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return fragment < stored;
    case CompareOp::Equal: return fragment == stored;
    case CompareOp::LessOrEqual: return fragment <= stored;
    case CompareOp::Greater: return fragment > stored;
    case CompareOp::NotEqual: return fragment != stored;
    case CompareOp::GreaterOrEqual: return fragment >= stored;
    case CompareOp::Always: return true;
  }
  return false;
}

}  // namespace softgpu::detail
