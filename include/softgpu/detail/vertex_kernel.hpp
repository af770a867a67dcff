// The vertex stage instantiated for a shader type: fetch, then the shader's vertex().
#pragma once

#include <cstring>

#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

/// Vertices ahead of the one being shaded whose output lines are prefetched for writing.
inline constexpr std::size_t kWritePrefetchVertices = 16;

template <class S>
void shadeVertices(const void* shaderObject, const VertexFetch& fetch, const std::uint32_t* vertexIndices,
                   std::size_t count, std::uint32_t instanceIndex, float* out, std::size_t stride) {
  const S& shader = *static_cast<const S*>(shaderObject);
  constexpr int kFloats = varyingFloatCount<S>();
  vec4 attributes[kMaxVertexAttributes];
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t vertexIndex = vertexIndices[i];
    fetchVertex(fetch, vertexIndex, instanceIndex, attributes);
    VertexInput in{attributes, vertexIndex, instanceIndex};
    vec4 clipPosition{0.0f, 0.0f, 0.0f, 1.0f};
    float* dst = out + i * stride;
    // The output was last read by other cores (the previous pass's primitive assembly): ask
    // for its lines ahead of the stores (see FrameArena::prefetchForWrite).
    __builtin_prefetch(dst + kWritePrefetchVertices * stride, 1);
    __builtin_prefetch(dst + (kWritePrefetchVertices + 1) * stride - 1, 1);
    if constexpr (shaderWritesBuiltins<S>()) {
      VertexBuiltins builtins;
      const auto varyings = shader.vertex(in, clipPosition, builtins);
      if constexpr (kFloats > 0) std::memcpy(dst + 4, &varyings, kFloats * sizeof(float));
      // The viewport index follows the varyings, as raw bits (clipping never interpolates it).
      std::memcpy(dst + 4 + kFloats, &builtins.viewportIndex, sizeof(std::uint32_t));
    } else {
      const auto varyings = shader.vertex(in, clipPosition);
      if constexpr (kFloats > 0) std::memcpy(dst + 4, &varyings, kFloats * sizeof(float));
    }
    std::memcpy(dst, &clipPosition, sizeof clipPosition);
  }
}

}  // namespace softgpu::detail
