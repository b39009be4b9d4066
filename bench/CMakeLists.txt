# Benchmarks: each bench_<name>.cpp is a program that prints JSON figures, always
# with its baseline measured in the same run. The drivers they share with the
# `grainlab bench` sub-commands are the library grainlab::bench_support (bench/support).
file(GLOB GRAINLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${GRAINLAB_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE grainlab::bench_support grainlab::host grainlab::search
                        grainlab::ddsolver nlohmann_json::nlohmann_json benchmark::benchmark)
  grainlab_target_defaults(${name})
endforeach()
