find_package(GTest REQUIRED)

# The shared test meshes and glTF samples (not in the repository); tests that need them skip
# when the folder is missing.
set(SOFTGPU_SHARED_MODELS "/work/shared/models" CACHE PATH "Folder of the shared test models (gltf/, *.obj)")
include(GoogleTest)

# Unit and property tests of every stage, through the public API where possible.
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp support/*.cpp)
add_executable(softgpu_tests ${UNIT_TEST_SOURCES})
# stb_image_write makes the image files the loader tests read, libjpeg the JPEG files.
target_link_libraries(softgpu_tests PRIVATE softgpu GTest::gtest_main stb JPEG::JPEG)
target_include_directories(softgpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(softgpu_tests PRIVATE SOFTGPU_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The project's model collection (../shared/models next to the checkout, or next to the
# worktrees' directory) with the glTF samples; the tests that read it skip when it is absent.
set(SOFTGPU_SHARED_MODELS "" CACHE PATH "Directory of the shared models (with gltf/ inside)")
if(NOT SOFTGPU_SHARED_MODELS)
  foreach(candidate ${PROJECT_SOURCE_DIR}/../shared/models ${PROJECT_SOURCE_DIR}/../../shared/models)
    if(EXISTS ${candidate}/gltf)
      get_filename_component(SOFTGPU_SHARED_MODELS ${candidate} ABSOLUTE)
      break()
    endif()
  endforeach()
endif()
target_compile_definitions(softgpu_tests PRIVATE SOFTGPU_SHARED_MODELS="${SOFTGPU_SHARED_MODELS}")
softgpu_apply_options(softgpu_tests)
gtest_discover_tests(softgpu_tests DISCOVERY_TIMEOUT 60)

# The tests that render with several worker threads, alone: what scripts/sanitize.sh runs under
# ThreadSanitizer, so that build compiles five test files rather than all of them. They also
# run in softgpu_tests, hence not registered with CTest and not built by default.
add_executable(softgpu_thread_tests EXCLUDE_FROM_ALL
               unit/pipeline_api_test.cpp unit/pipeline_allocation_test.cpp
               unit/pipeline_hidden_surface_test.cpp unit/pipeline_bin_flush_test.cpp
               unit/runtime_thread_pool_test.cpp support/pipeline_test_util.cpp)
target_link_libraries(softgpu_thread_tests PRIVATE softgpu GTest::gtest_main)
target_include_directories(softgpu_thread_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(softgpu_thread_tests PRIVATE SOFTGPU_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
softgpu_apply_options(softgpu_thread_tests)

# Differential tests against Mesa's llvmpipe through OSMesa: the oracle for coverage and visibility.
file(GLOB ORACLE_TEST_SOURCES CONFIGURE_DEPENDS oracle/*.cpp)
if(ORACLE_TEST_SOURCES)
  find_library(OSMESA_LIBRARY OSMesa REQUIRED)
  add_executable(softgpu_oracle_tests ${ORACLE_TEST_SOURCES})
  target_link_libraries(softgpu_oracle_tests PRIVATE softgpu GTest::gtest_main ${OSMESA_LIBRARY} stb)
  target_include_directories(softgpu_oracle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(softgpu_oracle_tests PRIVATE SOFTGPU_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             SOFTGPU_SHARED_MODELS="${SOFTGPU_SHARED_MODELS}")
  softgpu_apply_options(softgpu_oracle_tests)
  gtest_discover_tests(softgpu_oracle_tests DISCOVERY_TIMEOUT 60)
endif()

# End-to-end tests of the command-line program: they run the built binary.
file(GLOB CLI_TEST_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
if(CLI_TEST_SOURCES)
  add_executable(softgpu_cli_tests ${CLI_TEST_SOURCES})
  # The library's image loader reads back the EXR and 16-bit PNG outputs.
  target_link_libraries(softgpu_cli_tests PRIVATE GTest::gtest_main stb softgpu)
  target_compile_definitions(softgpu_cli_tests PRIVATE SOFTGPU_CLI="$<TARGET_FILE:softgpu_cli>"
                             SOFTGPU_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             SOFTGPU_SHARED_MODELS="${SOFTGPU_SHARED_MODELS}")
  add_dependencies(softgpu_cli_tests softgpu_cli)
  gtest_discover_tests(softgpu_cli_tests DISCOVERY_TIMEOUT 60)
endif()

# A user's program finds the installed library with find_package(softgpu).
add_test(NAME install.find_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_find_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
