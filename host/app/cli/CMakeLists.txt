# The `grainlab` command-line program: one file per sub-command group.
file(GLOB GRAINLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(grainlab ${GRAINLAB_CLI_SOURCES})
target_link_libraries(grainlab PRIVATE grainlab::app_lab grainlab::host grainlab::search grainlab::ddsolver grainlab::app_dd grainlab::bench_support
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
# build/bin/grainlab, where the scripts and docs find it.
set_target_properties(grainlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
grainlab_target_defaults(grainlab)
install(TARGETS grainlab EXPORT grainlabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
