// SOFTGPU_FLATTEN marks the per-shader kernels [[gnu::flatten]]: their whole call tree (the
// shader, the lane math of std::experimental::simd, texture sampling) is inlined into them;
// without it g++ leaves some of it as calls passing whole vectors. Sanitizer builds define
// SOFTGPU_NO_FLATTEN: instrumented, a flattened kernel takes minutes to compile, and the
// sanitizers check the same code inlined or not.
#pragma once

#if defined(SOFTGPU_NO_FLATTEN)
#define SOFTGPU_FLATTEN
#else
#define SOFTGPU_FLATTEN [[gnu::flatten]]
#endif
