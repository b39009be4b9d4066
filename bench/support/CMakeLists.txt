# grainlab::bench_support: the benchmark drivers shared by the bench/ programs and the
# `grainlab bench` sub-commands (DEM packings and timing, the prepared periodic cell of the
# batch benchmarks, closest-point search study, the data-driven fixed-point benchmark).
file(GLOB GRAINLAB_BENCH_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(grainlab_bench_support STATIC ${GRAINLAB_BENCH_SUPPORT_SOURCES})
add_library(grainlab::bench_support ALIAS grainlab_bench_support)
target_link_libraries(grainlab_bench_support PUBLIC grainlab::dem grainlab::lab grainlab::search grainlab::ddsolver nlohmann_json::nlohmann_json
                      PRIVATE OpenMP::OpenMP_CXX)
grainlab_target_defaults(grainlab_bench_support)
