# The target ISA: the machine the build runs on, or x86-64-v3 (AVX2) for a portable build.
if(SOFTGPU_PORTABLE)
  set(SOFTGPU_MARCH -march=x86-64-v3)
else()
  set(SOFTGPU_MARCH -march=native)
endif()

# Compiler flags shared by every softgpu target: warnings, the target ISA and sanitizers.
function(softgpu_apply_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-psabi)
  target_compile_options(${target} PUBLIC ${SOFTGPU_MARCH})
  if(SOFTGPU_SANITIZE)
    # Bounds-checked standard containers too (e.g. a shader writing a color it did not declare).
    target_compile_options(${target} PUBLIC -fsanitize=${SOFTGPU_SANITIZE} -fno-omit-frame-pointer)
    # SOFTGPU_NO_FLATTEN: see include/softgpu/detail/kernel_inlining.hpp (compile time).
    target_compile_definitions(${target} PUBLIC _GLIBCXX_ASSERTIONS SOFTGPU_NO_FLATTEN)
    # -O1 (after the build type's -O2, so it wins): instrumented kernels compile in about 55%
    # of the time (a scene pipeline file: 364 s against 645 s on the loaded CI-like machine).
    target_compile_options(${target} PUBLIC -O1)
    target_link_options(${target} PUBLIC -fsanitize=${SOFTGPU_SANITIZE})
  endif()
endfunction()
