// Which clip-space depth range a projection produces and the pipeline clips to.
#pragma once

#include <cstdint>

namespace softgpu {

/// Vulkan/D3D's 0 <= z <= w (the default) or GL's -w <= z <= w.
enum class ClipDepthRange : std::uint8_t { ZeroToOne, MinusOneToOne };

}  // namespace softgpu
