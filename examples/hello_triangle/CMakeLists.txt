# A program of a user's own, built against an installed softgpu with find_package.
cmake_minimum_required(VERSION 3.25)
project(hello_triangle LANGUAGES CXX)
find_package(softgpu REQUIRED)
add_executable(hello_triangle main.cpp)
target_link_libraries(hello_triangle PRIVATE softgpu::softgpu)
