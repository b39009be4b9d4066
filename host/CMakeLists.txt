# Host libraries, one target per module (docs/README.md "Module graph"). Each module links
# only the modules it includes; grainlab::host is the umbrella of all of them.
#
#  grainlab_add_host_module(NAME FOLDER... [PUBLIC deps...] [PRIVATE deps...])
#    static library grainlab_NAME (alias grainlab::NAME, exported as NAME) from the
#    *.cpp files of the folders, relative to host/.
function(grainlab_add_host_module name)
  cmake_parse_arguments(M "" "" "FOLDERS;PUBLIC;PRIVATE" ${ARGN})
  set(sources "")
  foreach(folder ${M_FOLDERS})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  add_library(grainlab_${name} ${sources})
  add_library(grainlab::${name} ALIAS grainlab_${name})
  set_target_properties(grainlab_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON
                        LINKER_LANGUAGE CXX)
  target_include_directories(grainlab_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/grainlab>)
  target_link_libraries(grainlab_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  grainlab_target_defaults(grainlab_${name})
  install(TARGETS grainlab_${name} EXPORT grainlabTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Errors, exit codes, timing, progress, build information (the Kokkos version comes from
# kernels/KokkosCompat.hpp).
grainlab_add_host_module(common FOLDERS common PUBLIC grainlab::kernels PRIVATE grainlab_hdf5 Eigen3::Eigen)
target_compile_definitions(grainlab_common PRIVATE GRAINLAB_VERSION="${PROJECT_VERSION}")
# HDF5, atomic files, TOML, PNG, VTK/OBJ surfaces, material data sets.
grainlab_add_host_module(io FOLDERS io PUBLIC grainlab::common grainlab_hdf5
                         PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
# Level-set grains: analytic, sand-like, voxel import, mass properties, libraries.
grainlab_add_host_module(morphology FOLDERS morphology PUBLIC grainlab::common grainlab::io grainlab::kernels
                         PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# Meshes, elements, assembly, linear solvers, material points.
grainlab_add_host_module(fem FOLDERS fem PUBLIC grainlab::common grainlab::io Eigen3::Eigen
                         PRIVATE OpenMP::OpenMP_CXX)
# Plots and software renders.
grainlab_add_host_module(viz FOLDERS viz PUBLIC grainlab::common grainlab::io)
# The LS-DEM engine: device state, step loop, walls, periodic cells, checkpoints, snapshots.
grainlab_add_host_module(dem FOLDERS dem dem/detail PUBLIC grainlab::kernels grainlab::morphology grainlab::common
                         grainlab::io PRIVATE nlohmann_json::nlohmann_json)
# Homogenization: stress, couple stress, strain, energies, fabric, regions, material rows.
grainlab_add_host_module(homog FOLDERS homog homog/detail PUBLIC grainlab::dem grainlab::fem
                         PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
# The in-silico lab: preparation, servo control, loading stages, periodic-cell paths.
grainlab_add_host_module(lab FOLDERS lab lab/detail PUBLIC grainlab::dem grainlab::homog grainlab::viz
                         PRIVATE nlohmann_json::nlohmann_json)

add_library(grainlab_host INTERFACE)
add_library(grainlab::host ALIAS grainlab_host)
set_target_properties(grainlab_host PROPERTIES EXPORT_NAME host)
target_link_libraries(grainlab_host INTERFACE grainlab::common grainlab::io grainlab::morphology grainlab::fem
                      grainlab::viz grainlab::dem grainlab::homog grainlab::lab)
install(TARGETS grainlab_host grainlab_hdf5 EXPORT grainlabTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainlab/host
        FILES_MATCHING PATTERN "*.hpp" PATTERN "app" EXCLUDE PATTERN "cli" EXCLUDE)
