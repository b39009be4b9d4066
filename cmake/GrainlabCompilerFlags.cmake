# \brief Warning and sanitizer flags, applied to grainlab's own targets only.
add_library(grainlab_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(grainlab_warnings INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wshadow=local -Wno-unknown-pragmas>)
endif()

if(GRAINLAB_SANITIZE)
  # Applied globally (Kokkos included) so that allocations and checks agree.
  set(_san "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${_san}")
  set(CMAKE_C_FLAGS "${CMAKE_C_FLAGS} ${_san}")
  set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS} -fsanitize=address,undefined")
  set(CMAKE_SHARED_LINKER_FLAGS "${CMAKE_SHARED_LINKER_FLAGS} -fsanitize=address,undefined")
endif()

# \brief grainlab_target_defaults(TGT): warnings for a grainlab target; in a sanitizer
#        build, libraries also export the sanitizer link flag, so that a project linking
#        the installed (instrumented) static libraries links the sanitizer runtimes.
function(grainlab_target_defaults tgt)
  target_link_libraries(${tgt} PRIVATE $<BUILD_INTERFACE:grainlab_warnings>)
  get_target_property(_type ${tgt} TYPE)
  if(GRAINLAB_SANITIZE AND _type MATCHES "LIBRARY")
    target_link_options(${tgt} INTERFACE -fsanitize=address,undefined)
  endif()
endfunction()
