cmake_minimum_required(VERSION 3.16)
project(grainlab VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "GPU-accelerated level-set DEM and data-driven mechanics for granular materials")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(FeatureSummary)
include(GNUInstallDirs)

option(GRAINLAB_ENABLE_OPENMP "Build the Kokkos OpenMP backend" ON)
option(GRAINLAB_ENABLE_CUDA "Build the Kokkos CUDA backend (requires nvcc and nvcc_wrapper)" OFF)
option(GRAINLAB_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(GRAINLAB_ENABLE_BENCH "Build the benchmarks in bench/" ON)
option(GRAINLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_feature_info(OpenMP GRAINLAB_ENABLE_OPENMP "Kokkos OpenMP backend")
add_feature_info(CUDA GRAINLAB_ENABLE_CUDA "Kokkos CUDA backend")
add_feature_info(Tests GRAINLAB_ENABLE_TESTS "GoogleTest suite, run on every enabled backend")
add_feature_info(Benchmarks GRAINLAB_ENABLE_BENCH "JSON-printing benchmarks")
add_feature_info(Sanitizers GRAINLAB_SANITIZE "address + undefined sanitizers")

include(GrainlabCompilerFlags)
include(GrainlabDependencies)
include(GrainlabKokkos)

# Libraries bottom to top (docs/README.md "Module graph"), then the application layer.
add_subdirectory(kernels)
add_subdirectory(host)
add_subdirectory(search)
add_subdirectory(ddsolver)
add_subdirectory(host/app/lab)
add_subdirectory(host/app/dd)
add_subdirectory(bench/support)
add_subdirectory(host/app/cli)
if(GRAINLAB_ENABLE_BENCH)
  add_subdirectory(bench)
endif()
if(GRAINLAB_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(GrainlabInstall)

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES PACKAGES_FOUND
                INCLUDE_QUIET_PACKAGES FATAL_ON_MISSING_REQUIRED_PACKAGES)
