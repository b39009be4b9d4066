# grainlab's test suite.
#
#  grainlab_add_test(NAME SOURCES...)   host-only test (no execution space): one binary.
#  grainlab_add_backend_test(NAME)      tests/tst${NAME}.hpp compiled once per enabled Kokkos
#                                       backend (Cabana-style translation units with
#                                       TEST_EXECSPACE / TEST_MEMSPACE), registered as
#                                       ${NAME}_serial, ${NAME}_openmp_1t, ${NAME}_openmp_2t, ${NAME}_cuda.
include(GoogleTest)

add_library(grainlab_test_main STATIC KokkosTestMain.cpp)
target_link_libraries(grainlab_test_main PUBLIC GTest::gtest grainlab::kernels)
target_include_directories(grainlab_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(GRAINLAB_TEST_ENV "OMP_PROC_BIND=false")

function(grainlab_add_test name)
  add_executable(test_${name} ${ARGN})
  target_link_libraries(test_${name} PRIVATE grainlab_test_main grainlab::host grainlab::search grainlab::ddsolver)
  grainlab_target_defaults(test_${name})
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=2" LABELS host)
endfunction()

function(grainlab_add_backend_test name)
  foreach(backend ${GRAINLAB_BACKENDS})
    string(TOLOWER ${backend} lower)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/generated/tst${name}_${lower}.cpp)
    file(WRITE ${src}.in "#include <backend/Test${backend}_Category.hpp>\n#include <tst${name}.hpp>\n")
    configure_file(${src}.in ${src} COPYONLY)
    add_executable(test_${name}_${lower} ${src})
    target_link_libraries(test_${name}_${lower} PRIVATE grainlab_test_main grainlab::host grainlab::search
                          grainlab::ddsolver)
    grainlab_target_defaults(test_${name}_${lower})
    if(backend STREQUAL "OPENMP")
      foreach(nt 1 2)
        add_test(NAME ${name}_openmp_${nt}t COMMAND test_${name}_${lower})
        set_tests_properties(${name}_openmp_${nt}t PROPERTIES
          ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=${nt}" LABELS "openmp" PROCESSORS ${nt})
      endforeach()
    else()
      add_test(NAME ${name}_${lower} COMMAND test_${name}_${lower})
      set_tests_properties(${name}_${lower} PROPERTIES ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=1"
                           LABELS "${lower}")
    endif()
  endforeach()
endfunction()

file(GLOB GRAINLAB_BACKEND_TESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/tst*.hpp)
foreach(t ${GRAINLAB_BACKEND_TESTS})
  string(REGEX REPLACE "^tst(.*)\\.hpp$" "\\1" name ${t})
  grainlab_add_backend_test(${name})
endforeach()

file(GLOB GRAINLAB_HOST_TESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/host_*.cpp)
foreach(t ${GRAINLAB_HOST_TESTS})
  string(REGEX REPLACE "^host_(.*)\\.cpp$" "\\1" name ${t})
  grainlab_add_test(${name} ${t})
endforeach()

# CLI behaviour: exit codes and messages of the installed program.
add_test(NAME cli_help COMMAND grainlab --help)
set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "grains" LABELS cli)
add_test(NAME cli_version COMMAND grainlab --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "Kokkos 3\\.[0-9]+\\.[0-9]+" LABELS cli)
add_test(NAME cli_unknown_subcommand COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "no-such-command"
         $<TARGET_FILE:grainlab> no-such-command)
set_tests_properties(cli_unknown_subcommand PROPERTIES LABELS cli)

# `grainlab grains`: generate -> info -> export, and bad input refused with a named key.
set(_lib ${CMAKE_CURRENT_BINARY_DIR}/cli_grains.h5)
add_test(NAME cli_grains_generate COMMAND grainlab grains generate --kind sand --count 4 --seed 7
         --cells-per-diameter 16 --nodes 80 -o ${_lib})
set_tests_properties(cli_grains_generate PROPERTIES FIXTURES_SETUP cli_grains LABELS cli
                     ENVIRONMENT "OMP_NUM_THREADS=2")
add_test(NAME cli_grains_info COMMAND grainlab grains info ${_lib})
set_tests_properties(cli_grains_info PROPERTIES FIXTURES_REQUIRED cli_grains LABELS cli
                     PASS_REGULAR_EXPRESSION "4 morphologies.*sphericity")
foreach(fmt obj vtk png)
  add_test(NAME cli_grains_export_${fmt} COMMAND grainlab grains export ${_lib} --ids 0-3 --format ${fmt}
           -o ${CMAKE_CURRENT_BINARY_DIR}/cli_grains.${fmt})
  set_tests_properties(cli_grains_export_${fmt} PROPERTIES FIXTURES_REQUIRED cli_grains LABELS cli
                       PASS_REGULAR_EXPRESSION "wrote .*4 grains")
endforeach()
set(_fail bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh)
add_test(NAME cli_grains_bad_count COMMAND ${_fail} "--count must be at least 1"
         $<TARGET_FILE:grainlab> grains generate --count 0 -o ${CMAKE_CURRENT_BINARY_DIR}/x.h5)
add_test(NAME cli_grains_bad_ids COMMAND ${_fail} "morphology 9 does not exist"
         $<TARGET_FILE:grainlab> grains export ${_lib} --ids 9 --format obj -o x.obj)
set_tests_properties(cli_grains_bad_ids PROPERTIES FIXTURES_REQUIRED cli_grains)
add_test(NAME cli_grains_missing_file COMMAND ${_fail} "no-such.h5"
         $<TARGET_FILE:grainlab> grains info ${CMAKE_CURRENT_BINARY_DIR}/no-such.h5)
set_tests_properties(cli_grains_bad_count cli_grains_bad_ids cli_grains_missing_file PROPERTIES LABELS cli)

# `grainlab bench dem`: a small packing, one thread, every key of the issue in the JSON.
add_test(NAME cli_bench_dem_json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_json_keys.sh
         "grains nodes_per_grain node_checks_per_s grain_steps_per_s device_bytes_per_grain threads backend"
         $<TARGET_FILE:grainlab> bench dem --grains 200 --nodes-per-grain 100 --threads 1 --steps 5 --json)
set_tests_properties(cli_bench_dem_json PROPERTIES LABELS cli PROCESSORS 1)

# Install + find_package(grainlab) from a separate project.
add_test(NAME install_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_find_package PROPERTIES LABELS install
                     RUN_SERIAL ON)
