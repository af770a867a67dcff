# Kernel and stage benchmarks (Google Benchmark). Not tests: run them by hand, e.g.
#   build/test/bench/softgpu_bench --benchmark_filter=Stage
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(softgpu_bench ${BENCH_SOURCES})
target_link_libraries(softgpu_bench PRIVATE softgpu benchmark::benchmark benchmark::benchmark_main)
target_include_directories(softgpu_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(softgpu_bench PRIVATE SOFTGPU_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
                                                 SOFTGPU_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
softgpu_apply_options(softgpu_bench)
