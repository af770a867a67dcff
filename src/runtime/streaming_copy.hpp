// Copies with non-temporal (streaming) stores, for data written now and read much later or
// by another core: a regular store to a line that is not in cache first reads the line from
// memory (to own it), so writing N fresh bytes costs 2N of memory traffic and a miss latency
// per line; a streaming store writes whole lines without reading them. Call
// finishStreamingStores() before another thread may read what was streamed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace softgpu::detail {

/// Copies `bytes` from src to dst, with streaming stores when dst and bytes are multiples of
/// 16 (else memcpy).
inline void streamingCopy(void* dst, const void* src, std::size_t bytes) {
#if defined(__SSE2__)
  if (((reinterpret_cast<std::uintptr_t>(dst) | bytes) & 15u) == 0) {
    auto* d = static_cast<__m128i*>(dst);
    const auto* s = static_cast<const __m128i*>(src);
    for (std::size_t i = 0; i < bytes / 16; ++i) _mm_stream_si128(d + i, _mm_loadu_si128(s + i));
    return;
  }
#endif
  std::memcpy(dst, src, bytes);
}

/// Orders the streaming stores before every later store (they are weakly ordered).
inline void finishStreamingStores() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace softgpu::detail
