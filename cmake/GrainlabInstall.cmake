# \brief Install the exported targets and a package config so that another CMake
#        project can find_package(grainlab) and link grainlab::host etc.
include(CMakePackageConfigHelpers)
install(EXPORT grainlabTargets NAMESPACE grainlab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grainlab)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/grainlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/grainlabConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grainlab)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grainlabConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/grainlabConfig.cmake ${PROJECT_BINARY_DIR}/grainlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grainlab)
