# grainlab::search: closest-point indices over material data (FAISS, Kokkos brute force).
# Depends on FAISS, Kokkos and grainlab::common (its errors are grainlab::Error).
file(GLOB GRAINLAB_SEARCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(grainlab_search ${GRAINLAB_SEARCH_SOURCES})
add_library(grainlab::search ALIAS grainlab_search)
set_target_properties(grainlab_search PROPERTIES EXPORT_NAME search POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)
target_include_directories(grainlab_search PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/grainlab>)
target_link_libraries(grainlab_search PUBLIC grainlab::kernels grainlab::common faiss PRIVATE OpenMP::OpenMP_CXX)
grainlab_target_defaults(grainlab_search)
install(TARGETS grainlab_search EXPORT grainlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainlab/search
        FILES_MATCHING PATTERN "*.hpp")
