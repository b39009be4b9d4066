# grainlab::host: everything around the kernels that runs on the host.
file(GLOB_RECURSE GRAINLAB_HOST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/morphology/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/viz/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/fem/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lab/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/homog/*.cpp)
add_library(grainlab_host ${GRAINLAB_HOST_SOURCES})
add_library(grainlab::host ALIAS grainlab_host)
set_target_properties(grainlab_host PROPERTIES EXPORT_NAME host POSITION_INDEPENDENT_CODE ON)
target_link_libraries(grainlab_host PUBLIC grainlab::kernels Eigen3::Eigen grainlab_hdf5
                      PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX ZLIB::ZLIB)
target_compile_definitions(grainlab_host PUBLIC GRAINLAB_VERSION="${PROJECT_VERSION}")
grainlab_target_defaults(grainlab_host)
install(TARGETS grainlab_host grainlab_hdf5 EXPORT grainlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainlab/host
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE)
