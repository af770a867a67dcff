// Multisample resolve (Vulkan 20.4 "Resolving Multisample Images" and the depth resolve
// modes of VkResolveModeFlagBits): each destination pixel from the source pixel's samples.
// Runs on the executor's pool over bands of rows; each pixel depends only on its own
// samples, so the result is the same for any thread count.
#pragma once

#include "softgpu/command_buffer.hpp"
#include "thread_pool.hpp"

namespace softgpu::detail {

/// The command was validated when recorded (same size and format, source multisampled).
void resolveImage(const command::ResolveImage& resolve, ThreadPool& pool);

}  // namespace softgpu::detail
