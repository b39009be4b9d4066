# A separate CMake project that uses an installed grainlab through find_package.
cmake_minimum_required(VERSION 3.16)
project(grainlab_consumer LANGUAGES C CXX)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(grainlab REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE grainlab::host grainlab::search)
