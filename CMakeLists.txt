cmake_minimum_required(VERSION 3.25)
project(softgpu VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTGPU_BUILD_TESTS "Build the tests" ON)
option(SOFTGPU_BUILD_BENCH "Build the benchmarks" ON)
option(SOFTGPU_PORTABLE "Build for x86-64-v3 instead of the machine it runs on" OFF)
set(SOFTGPU_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")

include(GNUInstallDirs)
include(cmake/SoftgpuOptions.cmake)
include(cmake/SimdToolchainCheck.cmake)
softgpu_check_simd_toolchain(${SOFTGPU_MARCH})

find_package(Threads REQUIRED)
find_package(tinyobjloader REQUIRED)
# Debian's libtinygltf-dev builds tinygltf as a shared library (with its JSON parser inside).
find_package(TinyGLTF REQUIRED)
# Debian's libstb-dev ships the stb implementations compiled as libstb, with headers in stb/.
find_library(SOFTGPU_STB_LIBRARY stb REQUIRED)
add_library(stb UNKNOWN IMPORTED)
set_target_properties(stb PROPERTIES IMPORTED_LOCATION "${SOFTGPU_STB_LIBRARY}")
# Image files: OpenEXR (the format's reference library) reads and writes EXR, libpng writes PNG,
# libjpeg-turbo reads JPEG.
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)

# --- the library ------------------------------------------------------------------------
file(GLOB_RECURSE SOFTGPU_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(softgpu ${SOFTGPU_SOURCES})
add_library(softgpu::softgpu ALIAS softgpu)
target_include_directories(softgpu
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(softgpu PUBLIC cxx_std_20)
target_link_libraries(softgpu PUBLIC Threads::Threads PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF stb
                                             OpenEXR::OpenEXR PNG::PNG JPEG::JPEG)
softgpu_apply_options(softgpu)

# --- the command-line program -----------------------------------------------------------
find_package(CLI11 REQUIRED)
file(GLOB SOFTGPU_CLI_SOURCES CONFIGURE_DEPENDS apps/softgpu/*.cpp)
add_executable(softgpu_cli ${SOFTGPU_CLI_SOURCES})
set_target_properties(softgpu_cli PROPERTIES OUTPUT_NAME softgpu)
target_link_libraries(softgpu_cli PRIVATE softgpu CLI11::CLI11 stb)
softgpu_apply_options(softgpu_cli)

# --- install and package config (find_package(softgpu) for users) ----------------------
install(TARGETS softgpu EXPORT softgpuTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS softgpu_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/softgpu DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT softgpuTargets NAMESPACE softgpu:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgpu)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/softgpuConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softgpuConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgpu)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softgpuConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softgpuConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/softgpuConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgpu)

if(SOFTGPU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTGPU_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
