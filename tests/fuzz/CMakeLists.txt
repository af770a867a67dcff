# libFuzzer targets for the file loaders, one per loader family, built by scripts/fuzz.sh with
# clang 14 and -fsanitize=fuzzer,address,undefined. A project of its own (cmake -S tests/fuzz):
# it compiles just the loader sources, and compiles stb_image and tinyobjloader from their
# headers with the same instrumentation, so that coverage guides the fuzzer inside them too.
# OpenEXR and libjpeg-turbo are the system libraries, uninstrumented: crashes in them are
# caught, coverage is ours.
cmake_minimum_required(VERSION 3.25)
project(softgpu_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang (scripts/fuzz.sh uses clang++-14)")
endif()

get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. REALPATH)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
# tinygltf is Debian's shared library, uninstrumented like OpenEXR (its JSON parser is inside).
find_package(TinyGLTF REQUIRED)

set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The same binary from any checkout: source paths (in __FILE__ and the sanitizers' source
# locations) relative to the checkout, so that where the data lies, and so the fuzzing of
# scripts/fuzz.sh, does not depend on where the checkout is.
add_compile_options(-ffile-prefix-map=${ROOT}/=)
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${ROOT}/src/io/*.cpp)
file(GLOB GLTF_SOURCES CONFIGURE_DEPENDS ${ROOT}/src/scene/gltf/*.cpp)
add_library(fuzz_loaders STATIC
  ${IO_SOURCES}
  ${ROOT}/src/resources/format.cpp
  ${ROOT}/src/resources/image.cpp
  ${ROOT}/src/resources/huge_page_allocator.cpp
  ${ROOT}/src/scene/mesh.cpp
  ${ROOT}/src/scene/obj_loader.cpp
  ${ROOT}/src/scene/mtl_loader.cpp
  ${ROOT}/src/scene/gltf_loader.cpp
  ${GLTF_SOURCES}
  ${ROOT}/src/scene/tangents.cpp
  ${ROOT}/src/scene/animation.cpp
  ${ROOT}/src/resources/texture.cpp
  ${ROOT}/src/resources/mip_generation.cpp
  third_party_implementations.cpp)
# An undefined behaviour of stb_image that is not ours to fix and touches no memory, so every
# other check stays on: memcpy(NULL, src, 0) for an empty PNG chunk.
set_source_files_properties(third_party_implementations.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-sanitize=nonnull-attribute")
target_include_directories(fuzz_loaders PUBLIC ${ROOT}/include ${ROOT}/src)
target_compile_options(fuzz_loaders PUBLIC ${SANITIZERS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(fuzz_loaders PUBLIC ${SANITIZERS})
target_link_libraries(fuzz_loaders PUBLIC OpenEXR::OpenEXR PNG::PNG JPEG::JPEG TinyGLTF::TinyGLTF)

foreach(target fuzz_stb_image fuzz_exr fuzz_obj_mtl fuzz_gltf)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE fuzz_loaders)
endforeach()

# Writes the seed corpora (one small valid file of each kind) into a directory per target.
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE fuzz_loaders)
