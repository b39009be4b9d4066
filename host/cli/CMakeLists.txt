# The `grainlab` command-line program: one file per sub-command group.
file(GLOB GRAINLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(grainlab ${GRAINLAB_CLI_SOURCES})
target_link_libraries(grainlab PRIVATE grainlab::host grainlab::search grainlab::ddsolver grainlab::app_dd
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
grainlab_target_defaults(grainlab)
install(TARGETS grainlab EXPORT grainlabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
