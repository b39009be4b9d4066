# \brief Provide the Kokkos::kokkos target.
#
# 1. An installed Kokkos >= 3.4 is used when it has the backend asked for
#    (OpenMP, or CUDA with GRAINLAB_ENABLE_CUDA). Debian's libtrilinos-kokkos-dev
#    is Serial-only and is therefore skipped.
# 2. Otherwise Kokkos 3.4.1 is built in-tree (add_subdirectory) from the cached
#    source that scripts/fetch_kokkos.sh extracts from Debian's trilinos source
#    package and patches (scripts/patch_kokkos.sh).
#
# CUDA (GRAINLAB_ENABLE_CUDA=ON, docs/cuda.md): Kokkos 3.4 compiles every
# translation unit with nvcc, so the C++ compiler must be Kokkos' bin/nvcc_wrapper
# (patched for CUDA 13); scripts/build_cuda.sh configures such a build.
# GRAINLAB_CUDA_ARCH picks the one Kokkos GPU architecture (default HOPPER90, added
# to Kokkos 3.4 by the patches; AMPERE80 code also starts on sm_90 through PTX).
set(GRAINLAB_KOKKOS_SOURCE "" CACHE PATH
    "Kokkos 3.4.1 source folder (default: fetched into the grainlab cache by scripts/fetch_kokkos.sh)")
option(GRAINLAB_USE_INSTALLED_KOKKOS "Use an installed Kokkos when it has the requested backend" ON)

set(_want OPENMP)
if(GRAINLAB_ENABLE_CUDA)
  set(_want CUDA)
endif()

# Kokkos 3.4 architecture names for NVIDIA GPUs (HOPPER90 comes from scripts/patch_kokkos.sh).
set(GRAINLAB_KOKKOS_CUDA_ARCHS KEPLER30 KEPLER32 KEPLER35 KEPLER37 MAXWELL50 MAXWELL52 MAXWELL53
    PASCAL60 PASCAL61 VOLTA70 VOLTA72 TURING75 AMPERE80 AMPERE86 HOPPER90)
if(GRAINLAB_ENABLE_CUDA)
  set(GRAINLAB_CUDA_ARCH "HOPPER90" CACHE STRING
      "Kokkos GPU architecture (Kokkos_ARCH_<name>): HOPPER90 for H100/H200, AMPERE80 for A100, ...")
  set_property(CACHE GRAINLAB_CUDA_ARCH PROPERTY STRINGS ${GRAINLAB_KOKKOS_CUDA_ARCHS})
  if(NOT GRAINLAB_CUDA_ARCH IN_LIST GRAINLAB_KOKKOS_CUDA_ARCHS)
    message(FATAL_ERROR "grainlab: GRAINLAB_CUDA_ARCH='${GRAINLAB_CUDA_ARCH}' is not a Kokkos 3.4 NVIDIA "
                        "architecture; use one of: ${GRAINLAB_KOKKOS_CUDA_ARCHS}")
  endif()
  # CMake identifies nvcc_wrapper as GNU (its host compiler); Kokkos, like this check,
  # asks the compiler itself.
  execute_process(COMMAND "${CMAKE_CXX_COMPILER}" --version OUTPUT_VARIABLE _grainlab_cxx_version
                  ERROR_QUIET RESULT_VARIABLE _grainlab_cxx_rc)
  if(NOT _grainlab_cxx_rc EQUAL 0 OR NOT _grainlab_cxx_version MATCHES "nvcc|NVIDIA")
    message(FATAL_ERROR "grainlab: GRAINLAB_ENABLE_CUDA=ON needs Kokkos' nvcc_wrapper as the C++ compiler "
                        "(Kokkos 3.4 compiles all code with nvcc), but CMAKE_CXX_COMPILER is "
                        "'${CMAKE_CXX_COMPILER}', which is not nvcc. Configure a fresh build folder "
                        "with scripts/build_cuda.sh, or by hand with "
                        "-DCMAKE_CXX_COMPILER=<patched kokkos-3.4.1>/bin/nvcc_wrapper and "
                        "NVCC_WRAPPER_DEFAULT_COMPILER=<g++> in the environment (docs/cuda.md).")
  endif()
endif()

set(GRAINLAB_KOKKOS_ORIGIN "")
if(GRAINLAB_ENABLE_CUDA AND CMAKE_VERSION VERSION_GREATER_EQUAL 4.0 AND GRAINLAB_USE_INSTALLED_KOKKOS
   AND NOT Kokkos_ROOT AND NOT GRAINLAB_KOKKOS_SOURCE)
  # An installed CUDA Kokkos 3.4 exports a CUDA::cudart link interface that CMake 4 cannot
  # resolve; the in-tree build creates that target itself.
  message(STATUS "grainlab: CMake ${CMAKE_VERSION} with CUDA: not looking for an installed Kokkos "
                 "(pass -DKokkos_ROOT=... to force one); building Kokkos 3.4.1 in-tree")
elseif(GRAINLAB_USE_INSTALLED_KOKKOS AND NOT GRAINLAB_KOKKOS_SOURCE)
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
  set(Kokkos_ENABLE_CUDA ${GRAINLAB_ENABLE_CUDA} CACHE BOOL "" FORCE)
  if(GRAINLAB_ENABLE_CUDA)
    # KOKKOS_LAMBDA needs nvcc's extended lambdas; relaxed constexpr lets device code
    # call constexpr std:: functions (std::min, std::numeric_limits).
    set(Kokkos_ENABLE_CUDA_LAMBDA ON CACHE BOOL "" FORCE)
    set(Kokkos_ENABLE_CUDA_CONSTEXPR ON CACHE BOOL "" FORCE)
    # Exactly one GPU architecture: switch off any left in the cache by an earlier choice.
    foreach(_arch ${GRAINLAB_KOKKOS_CUDA_ARCHS})
      if(_arch STREQUAL GRAINLAB_CUDA_ARCH)
        set(Kokkos_ARCH_${_arch} ON CACHE BOOL "" FORCE)
      elseif(DEFINED CACHE{Kokkos_ARCH_${_arch}})
        set(Kokkos_ARCH_${_arch} OFF CACHE BOOL "" FORCE)
      endif()
    endforeach()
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
  if(GRAINLAB_ENABLE_CUDA)
    string(APPEND GRAINLAB_KOKKOS_ORIGIN " (CUDA architecture ${GRAINLAB_CUDA_ARCH})")
  endif()
endif()
message(STATUS "grainlab: using ${GRAINLAB_KOKKOS_ORIGIN}")

if(GRAINLAB_ENABLE_CUDA)
  # nvcc compiles host-only headers too; Eigen 3.4 marks defaulted special members
  # __host__ __device__, on which nvcc warns (#20012) once per translation unit.
  # Applies to grainlab's folders, added after this file; Kokkos keeps its own flags.
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:SHELL:-Xcudafe --diag_suppress=20012>")
endif()

# The Kokkos backends grainlab's tests and benchmarks are compiled for.
set(GRAINLAB_BACKENDS SERIAL)
if(GRAINLAB_ENABLE_OPENMP)
  list(APPEND GRAINLAB_BACKENDS OPENMP)
endif()
if(GRAINLAB_ENABLE_CUDA)
  list(APPEND GRAINLAB_BACKENDS CUDA)
endif()
