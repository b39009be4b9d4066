# \brief Provide the Kokkos::kokkos target.
#
# 1. An installed Kokkos >= 3.4 is used when it has the backend asked for
#    (OpenMP, or CUDA with GRAINLAB_ENABLE_CUDA). Debian's libtrilinos-kokkos-dev
#    is Serial-only and is therefore skipped.
# 2. Otherwise Kokkos 3.4.1 is built in-tree (add_subdirectory) from the cached
#    source that scripts/fetch_kokkos.sh extracts from Debian's trilinos source
#    package and patches (scripts/patch_kokkos.sh).
set(GRAINLAB_KOKKOS_SOURCE "" CACHE PATH
    "Kokkos 3.4.1 source folder (default: fetched into the grainlab cache by scripts/fetch_kokkos.sh)")
option(GRAINLAB_USE_INSTALLED_KOKKOS "Use an installed Kokkos when it has the requested backend" ON)

set(_want OPENMP)
if(GRAINLAB_ENABLE_CUDA)
  set(_want CUDA)
endif()

set(GRAINLAB_KOKKOS_ORIGIN "")
if(GRAINLAB_USE_INSTALLED_KOKKOS AND NOT GRAINLAB_KOKKOS_SOURCE)
  find_package(Kokkos 3.4 QUIET)
  if(Kokkos_FOUND)
    if(Kokkos_DEVICES MATCHES "${_want}")
      set(GRAINLAB_KOKKOS_ORIGIN "installed Kokkos ${Kokkos_VERSION} at ${Kokkos_DIR} (${Kokkos_DEVICES})")
    else()
      message(STATUS "grainlab: installed Kokkos ${Kokkos_VERSION} at ${Kokkos_DIR} has backends "
                     "'${Kokkos_DEVICES}', not ${_want}: building Kokkos 3.4.1 in-tree instead")
      unset(Kokkos_FOUND)
      unset(Kokkos_DIR CACHE)
    endif()
  endif()
endif()

if(NOT GRAINLAB_KOKKOS_ORIGIN)
  if(NOT GRAINLAB_KOKKOS_SOURCE)
    execute_process(COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/fetch_kokkos.sh"
                    OUTPUT_VARIABLE _ksrc OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE _krc)
    if(NOT _krc EQUAL 0 OR NOT EXISTS "${_ksrc}/CMakeLists.txt")
      message(FATAL_ERROR "grainlab: no usable Kokkos. Run scripts/setup.sh as root (it fetches the "
                          "Kokkos 3.4.1 source from Debian's trilinos source package), or pass "
                          "-DGRAINLAB_KOKKOS_SOURCE=<kokkos source> or -DKokkos_ROOT=<install with ${_want}>")
    endif()
    set(GRAINLAB_KOKKOS_SOURCE "${_ksrc}" CACHE PATH "Kokkos source folder" FORCE)
  else()
    execute_process(COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/patch_kokkos.sh" "${GRAINLAB_KOKKOS_SOURCE}"
                    RESULT_VARIABLE _prc)
    if(NOT _prc EQUAL 0)
      message(FATAL_ERROR "grainlab: patching Kokkos in ${GRAINLAB_KOKKOS_SOURCE} failed")
    endif()
  endif()
  set(Kokkos_ENABLE_SERIAL ON CACHE BOOL "" FORCE)
  set(Kokkos_ENABLE_OPENMP ${GRAINLAB_ENABLE_OPENMP} CACHE BOOL "" FORCE)
  if(GRAINLAB_ENABLE_CUDA)
    set(Kokkos_ENABLE_CUDA ON CACHE BOOL "" FORCE)
    set(Kokkos_ENABLE_CUDA_LAMBDA ON CACHE BOOL "" FORCE)
    set(GRAINLAB_CUDA_ARCH "AMPERE80" CACHE STRING
        "Kokkos CUDA architecture (Kokkos 3.4 has no Hopper option: AMPERE80 + PTX runs on sm_90)")
    set(Kokkos_ARCH_${GRAINLAB_CUDA_ARCH} ON CACHE BOOL "" FORCE)
  endif()
  set(Kokkos_ENABLE_TESTS OFF CACHE BOOL "" FORCE)
  set(Kokkos_ENABLE_EXAMPLES OFF CACHE BOOL "" FORCE)
  set(Kokkos_ENABLE_BENCHMARKS OFF CACHE BOOL "" FORCE)
  if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.25)
    add_subdirectory("${GRAINLAB_KOKKOS_SOURCE}" "${CMAKE_BINARY_DIR}/_kokkos" SYSTEM)
  else()
    add_subdirectory("${GRAINLAB_KOKKOS_SOURCE}" "${CMAKE_BINARY_DIR}/_kokkos")
  endif()
  set(GRAINLAB_KOKKOS_ORIGIN "Kokkos 3.4.1 built in-tree from ${GRAINLAB_KOKKOS_SOURCE}")
endif()
message(STATUS "grainlab: using ${GRAINLAB_KOKKOS_ORIGIN}")

# The Kokkos backends grainlab's tests and benchmarks are compiled for.
set(GRAINLAB_BACKENDS SERIAL)
if(GRAINLAB_ENABLE_OPENMP)
  list(APPEND GRAINLAB_BACKENDS OPENMP)
endif()
if(GRAINLAB_ENABLE_CUDA)
  list(APPEND GRAINLAB_BACKENDS CUDA)
endif()
