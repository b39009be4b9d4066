# \brief Find each third-party dependency; a missing one stops configuration with
#        one line naming the Debian package that provides it.

# grainlab_require(<Package> <debian-package> [find_package args...]): all missing
# packages are collected and reported together in one message at the end.
set(_grainlab_missing_pkgs "")
set(_grainlab_missing_debs "")
macro(grainlab_require pkg deb)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    list(APPEND _grainlab_missing_pkgs ${pkg})
    list(APPEND _grainlab_missing_debs ${deb})
  else()
    set_package_properties(${pkg} PROPERTIES TYPE REQUIRED PURPOSE "apt-get install ${deb}")
  endif()
endmacro()

grainlab_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
grainlab_require(HDF5 libhdf5-dev COMPONENTS C)
grainlab_require(OpenMP libgomp1)
set(BLA_VENDOR OpenBLAS)  # FAISS links libblas.so.3; with OpenBLAS installed it resolves to OpenBLAS
grainlab_require(BLAS libopenblas-dev)
grainlab_require(faiss libfaiss-dev)
grainlab_require(CLI11 libcli11-dev)
grainlab_require(toml11 libtoml11-dev)
grainlab_require(nlohmann_json nlohmann-json3-dev)
grainlab_require(ZLIB zlib1g-dev)
if(GRAINLAB_ENABLE_TESTS)
  grainlab_require(GTest "libgtest-dev googletest")
endif()
if(GRAINLAB_ENABLE_BENCH)
  grainlab_require(benchmark libbenchmark-dev)
endif()

if(_grainlab_missing_pkgs)
  string(REPLACE ";" ", " _p "${_grainlab_missing_pkgs}")
  string(REPLACE ";" " " _d "${_grainlab_missing_debs}")
  message(FATAL_ERROR "grainlab: missing ${_p}. Install with: apt-get install ${_d}  "
                      "(scripts/setup.sh does this when run as root)")
endif()

# HDF5's FindHDF5 gives variables; wrap them in one imported target.
if(NOT TARGET grainlab_hdf5)
  add_library(grainlab_hdf5 INTERFACE)
  target_include_directories(grainlab_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(grainlab_hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
  target_compile_definitions(grainlab_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
endif()
