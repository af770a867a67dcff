# Refuses toolchains that miscompile the SIMD lanes. Clang 14 with libstdc++ 12's
# <experimental/simd> gets masked assignment wrong for AVX-512 masks (where(m, r) = a leaves r
# unchanged in lanes where m holds): every select in the pipeline breaks, and a build renders
# black. The check compiles and runs that operation with the project's target flags, so a
# fixed compiler or library passes it.
include(CheckCXXSourceRuns)

function(softgpu_check_simd_toolchain march)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    return()  # g++ 12 is the compiler the project is built and tested with
  endif()
  set(CMAKE_REQUIRED_FLAGS "-std=c++20 ${march}")
  check_cxx_source_runs([=[
    #include <experimental/simd>
    namespace stdx = std::experimental;
    using Lanes = stdx::native_simd<float>;
    [[gnu::noinline]] Lanes masked(Lanes c) {
      Lanes r = c * 2.0f + 1.0f;
      stdx::where(c <= Lanes(0.5f), r) = c;
      return r;
    }
    int main() { return masked(Lanes(0.0f))[0] == 0.0f ? 0 : 1; }
  ]=] SOFTGPU_SIMD_MASKED_ASSIGNMENT_WORKS)
  if(NOT SOFTGPU_SIMD_MASKED_ASSIGNMENT_WORKS)
    message(FATAL_ERROR "${CMAKE_CXX_COMPILER} (${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}) with ${march} "
                        "miscompiles std::experimental::simd's masked assignment (where(mask, v) = x), which every "
                        "SIMD select of the pipeline uses: images would come out wrong. Build with g++ "
                        "(-DCMAKE_CXX_COMPILER=g++), or with -DSOFTGPU_PORTABLE=ON (x86-64-v3, whose masks work).")
  endif()
endfunction()
