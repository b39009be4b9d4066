# grainlab::app_dd: the `grainlab dd solve` application layer over grainlab::ddsolver:
# recipe parsing (Cauchy and micropolar), the recipe runners and their run-folder outputs
# (ParaView fields, CSV tables, summary JSON, PNG plots).
file(GLOB GRAINLAB_APP_DD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(grainlab_app_dd STATIC ${GRAINLAB_APP_DD_SOURCES})
add_library(grainlab::app_dd ALIAS grainlab_app_dd)
set_target_properties(grainlab_app_dd PROPERTIES EXPORT_NAME app_dd POSITION_INDEPENDENT_CODE ON)
target_link_libraries(grainlab_app_dd PUBLIC grainlab::ddsolver grainlab::viz
                      PRIVATE nlohmann_json::nlohmann_json)
# toml11 is header-only and found in the system include path (not exported).
grainlab_target_defaults(grainlab_app_dd)
install(TARGETS grainlab_app_dd EXPORT grainlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
