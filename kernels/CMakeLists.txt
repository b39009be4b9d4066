# grainlab::kernels: header-only device code (Kokkos).
add_library(grainlab_kernels INTERFACE)
add_library(grainlab::kernels ALIAS grainlab_kernels)
set_target_properties(grainlab_kernels PROPERTIES EXPORT_NAME kernels)
target_include_directories(grainlab_kernels INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/grainlab>)
target_link_libraries(grainlab_kernels INTERFACE Kokkos::kokkos)
target_compile_features(grainlab_kernels INTERFACE cxx_std_17)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainlab/kernels
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS grainlab_kernels EXPORT grainlabTargets)
