# grainlab::app_lab: the lab's application layer (`grainlab run`): recipe parsing, the
# wall-bounded and periodic recipe runners, run folders and their records and outputs
# (time series, manifest, snapshots, plots, summary). The libraries below it hold no
# recipe or run-folder code.
file(GLOB GRAINLAB_APP_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(grainlab_app_lab STATIC ${GRAINLAB_APP_LAB_SOURCES})
add_library(grainlab::app_lab ALIAS grainlab_app_lab)
set_target_properties(grainlab_app_lab PROPERTIES EXPORT_NAME app_lab POSITION_INDEPENDENT_CODE ON)
target_link_libraries(grainlab_app_lab PUBLIC grainlab::lab PRIVATE nlohmann_json::nlohmann_json)
# toml11 is header-only and found in the system include path (not exported).
grainlab_target_defaults(grainlab_app_lab)
install(TARGETS grainlab_app_lab EXPORT grainlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
