# \brief Find each third-party dependency; a missing one stops configuration with
#        one line naming the Debian package that provides it.

# grainlab_require(<Package> <debian-package> [find_package args...])
macro(grainlab_require pkg deb)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "grainlab: ${pkg} not found. Install it with: apt-get install ${deb}  "
                        "(or run scripts/setup.sh as root, which installs everything)")
  endif()
  set_package_properties(${pkg} PROPERTIES TYPE REQUIRED PURPOSE "apt-get install ${deb}")
endmacro()

grainlab_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
grainlab_require(HDF5 libhdf5-dev COMPONENTS C)
grainlab_require(OpenMP "libgomp1 (part of g++)")
set(BLA_VENDOR OpenBLAS)  # FAISS links libblas.so.3; with OpenBLAS installed it resolves to OpenBLAS
grainlab_require(BLAS libopenblas-dev)
grainlab_require(faiss libfaiss-dev)
grainlab_require(CLI11 libcli11-dev)
grainlab_require(toml11 libtoml11-dev)
grainlab_require(nlohmann_json nlohmann-json3-dev)
if(GRAINLAB_ENABLE_TESTS)
  grainlab_require(GTest "libgtest-dev googletest")
endif()
if(GRAINLAB_ENABLE_BENCH)
  grainlab_require(benchmark libbenchmark-dev)
endif()

# HDF5's FindHDF5 gives variables; wrap them in one imported target.
if(NOT TARGET grainlab_hdf5)
  add_library(grainlab_hdf5 INTERFACE)
  target_include_directories(grainlab_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(grainlab_hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
  target_compile_definitions(grainlab_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
endif()
