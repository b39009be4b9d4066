# grainlab's test suite.
#
#  grainlab_add_test(NAME SOURCES...)   host-only test (no execution space): one binary.
#  tests/tst${NAME}.hpp                 backend test: compiled once per enabled Kokkos backend
#                                       (Cabana-style translation units with TEST_EXECSPACE /
#                                       TEST_MEMSPACE) into test_${NAME}_${backend}, registered
#                                       as ${NAME}_serial, ${NAME}_openmp_1t, ${NAME}_openmp_2t,
#                                       ${NAME}_cuda.
include(GoogleTest)

add_library(grainlab_test_main STATIC KokkosTestMain.cpp)
target_link_libraries(grainlab_test_main PUBLIC GTest::gtest grainlab::kernels)
target_include_directories(grainlab_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(GRAINLAB_TEST_ENV "OMP_PROC_BIND=false;GRAINLAB_TEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data")

# The libraries every test executable links.
set(GRAINLAB_TEST_LIBRARIES grainlab::app_lab grainlab::host grainlab::search grainlab::ddsolver)

function(grainlab_add_test name)
  add_executable(test_${name} ${ARGN})
  target_link_libraries(test_${name} PRIVATE grainlab_test_main ${GRAINLAB_TEST_LIBRARIES})
  grainlab_target_defaults(test_${name})
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=2" LABELS host)
endfunction()

# \brief Register tests/tst${name}.hpp on every enabled backend: one executable
#        test_${name}_${backend} per backend from a generated one-line translation unit (the
#        engine classes are explicitly instantiated in the libraries, so a test file compiles
#        alone), with the test suite ${backend}_${name} (TEST_CATEGORY), as CTest entries
#        ${name}_serial, ${name}_openmp_1t, ${name}_openmp_2t, ${name}_cuda.
function(grainlab_add_backend_test name)
  foreach(backend ${GRAINLAB_BACKENDS})
    string(TOLOWER ${backend} lower)
    set(exe test_${name}_${lower})
    set(src ${CMAKE_CURRENT_BINARY_DIR}/generated/${exe}.cpp)
    file(WRITE ${src}.in "#include <backend/Test${backend}_Category.hpp>\n#undef TEST_CATEGORY\n"
                         "#define TEST_CATEGORY ${lower}_${name}\n#include <tst${name}.hpp>\n")
    configure_file(${src}.in ${src} COPYONLY)
    add_executable(${exe} ${src})
    target_link_libraries(${exe} PRIVATE grainlab_test_main ${GRAINLAB_TEST_LIBRARIES})
    grainlab_target_defaults(${exe})
    set(filter --gtest_filter=${lower}_${name}.*)
    if(backend STREQUAL "OPENMP")
      foreach(nt 1 2)
        add_test(NAME ${name}_openmp_${nt}t COMMAND ${exe} ${filter})
        set_tests_properties(${name}_openmp_${nt}t PROPERTIES
          ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=${nt}" LABELS "openmp" PROCESSORS ${nt})
      endforeach()
    else()
      add_test(NAME ${name}_${lower} COMMAND ${exe} ${filter})
      set_tests_properties(${name}_${lower} PROPERTIES ENVIRONMENT "${GRAINLAB_TEST_ENV};OMP_NUM_THREADS=1"
                           LABELS "${lower}")
      if(backend STREQUAL "CUDA")
        # One CUDA test at a time (ctest -j runs the host tests beside it): processes that
        # share a GPU are time-sliced, and the lab tests' many small launches then slow down
        # several-fold.
        set_tests_properties(${name}_${lower} PROPERTIES RESOURCE_LOCK grainlab_gpu)
      endif()
    endif()
    list(APPEND GRAINLAB_BACKEND_TEST_EXES_${lower} ${exe})
    set(GRAINLAB_BACKEND_TEST_EXES_${lower} ${GRAINLAB_BACKEND_TEST_EXES_${lower}} PARENT_SCOPE)
  endforeach()
  # name, executable stem (append _serial, _openmp, _cuda) and gtest filter, for the scripts
  # that re-run one test file by hand (scripts/device_cuda_check.sh).
  file(APPEND ${CMAKE_CURRENT_BINARY_DIR}/backend_test_groups.txt "${name} test_${name} *_${name}.*\n")
endfunction()

file(GLOB GRAINLAB_BACKEND_TESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/tst*.hpp)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/backend_test_groups.txt "")
foreach(t ${GRAINLAB_BACKEND_TESTS})
  string(REGEX REPLACE "^tst(.*)\\.hpp$" "\\1" name ${t})
  grainlab_add_backend_test(${name})
endforeach()
# tests_serial, tests_openmp, tests_cuda: every backend test executable of one backend.
foreach(backend ${GRAINLAB_BACKENDS})
  string(TOLOWER ${backend} lower)
  add_custom_target(tests_${lower} DEPENDS ${GRAINLAB_BACKEND_TEST_EXES_${lower}})
endforeach()

file(GLOB GRAINLAB_HOST_TESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/host_*.cpp)
foreach(t ${GRAINLAB_HOST_TESTS})
  string(REGEX REPLACE "^host_(.*)\\.cpp$" "\\1" name ${t})
  grainlab_add_test(${name} ${t})
endforeach()
# The `dd solve` recipe tests run the application layer (recipe parsing and runners).
target_link_libraries(test_DdRecipe PRIVATE grainlab::app_dd)
target_link_libraries(test_DdMicropolarRecipe PRIVATE grainlab::app_dd)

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
# `grainlab bench campaign`: two small cells, every figure of the issue's acceptance (b).
add_test(NAME cli_bench_campaign_json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_json_keys.sh
         "paths grains_per_cell sequential_specimen_steps_per_s batched_specimen_steps_per_s uncontrolled_specimen_steps_per_s batch_speedup control_share rows device"
         $<TARGET_FILE:grainlab> bench campaign --paths 2 --grains 60 --nodes-per-grain 60 --cells 12
         --morphologies 2 --steps 50 --compress-steps 500 --backends host --json)
set_tests_properties(cli_bench_campaign_json PROPERTIES LABELS cli PROCESSORS 1 ENVIRONMENT "OMP_NUM_THREADS=1")
# The same for wall boxes on stress probes (acceptance (a)).
add_test(NAME cli_bench_campaign_walls_json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_json_keys.sh
         "boundary start_pressure probe_norm sequential_specimen_steps_per_s batched_specimen_steps_per_s uncontrolled_specimen_steps_per_s batch_speedup control_share rows"
         $<TARGET_FILE:grainlab> bench campaign --boundary walls --paths 2 --grains 60 --nodes-per-grain 60 --cells 12
         --morphologies 2 --steps 50 --compress-steps 500 --backends host --json)
set_tests_properties(cli_bench_campaign_walls_json PROPERTIES LABELS cli PROCESSORS 1 ENVIRONMENT "OMP_NUM_THREADS=1")

# `grainlab dem`: grains generate -> dem pack -> info (text, JSON) -> continue -> clone
# -> info of the batch, and bad input refused with a message naming the option or file.
# Small: 8 grains of 100 nodes, 16 cells per diameter, 300 + 50 steps (a few s each).
set(_dem ${CMAKE_CURRENT_BINARY_DIR}/cli_dem)
add_test(NAME cli_dem_library COMMAND grainlab grains generate --kind sand --count 4 --seed 3
         --cells-per-diameter 16 --nodes 100 -o ${_dem}_lib.h5)
set_tests_properties(cli_dem_library PROPERTIES FIXTURES_SETUP cli_dem_lib LABELS cli ENVIRONMENT "OMP_NUM_THREADS=2")
add_test(NAME cli_dem_pack COMMAND grainlab dem pack ${_dem}_lib.h5 --grains 8 --out ${_dem}_pack
         --settle-steps 300 --checkpoint-every 150 --snapshot-every 150)
set_tests_properties(cli_dem_pack PROPERTIES FIXTURES_REQUIRED cli_dem_lib FIXTURES_SETUP cli_dem_packed LABELS cli
                     ENVIRONMENT "OMP_NUM_THREADS=2" PROCESSORS 2
                     PASS_REGULAR_EXPRESSION
                     "dem pack: 8 grains.*settled 300 steps.*kinetic / work of gravity.*weight.*checkpoint [^ ]*cli_dem_pack/checkpoint.h5.*series")
add_test(NAME cli_dem_info COMMAND grainlab dem info ${_dem}_pack/checkpoint.h5)
set_tests_properties(cli_dem_info PROPERTIES FIXTURES_REQUIRED cli_dem_packed LABELS cli
                     PASS_REGULAR_EXPRESSION "grains: 8\n.*steps: 300\n.*walls: 6")
add_test(NAME cli_dem_info_json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_json_keys.sh
         "file format schema_version grains walls specimens materials morphologies steps time dt skin"
         $<TARGET_FILE:grainlab> dem info ${_dem}_pack/checkpoint.h5 --json)
set_tests_properties(cli_dem_info_json PROPERTIES FIXTURES_REQUIRED cli_dem_packed LABELS cli)
add_test(NAME cli_dem_continue COMMAND grainlab dem continue ${_dem}_pack/checkpoint.h5 --steps 50
         --out ${_dem}_continued)
set_tests_properties(cli_dem_continue PROPERTIES FIXTURES_REQUIRED cli_dem_packed LABELS cli
                     ENVIRONMENT "OMP_NUM_THREADS=2" PROCESSORS 2
                     PASS_REGULAR_EXPRESSION "50 steps to step 350 .*last: [^ ]*cli_dem_continued/checkpoint.h5")
add_test(NAME cli_dem_clone COMMAND grainlab dem clone ${_dem}_pack/checkpoint.h5 --copies 3 -o ${_dem}_batch.h5)
set_tests_properties(cli_dem_clone PROPERTIES FIXTURES_REQUIRED cli_dem_packed FIXTURES_SETUP cli_dem_cloned
                     LABELS cli PASS_REGULAR_EXPRESSION "x 3 -> .*\\(24 grains\\)")
add_test(NAME cli_dem_clone_info COMMAND grainlab dem info ${_dem}_batch.h5)
set_tests_properties(cli_dem_clone_info PROPERTIES FIXTURES_REQUIRED cli_dem_cloned LABELS cli
                     PASS_REGULAR_EXPRESSION "grains: 24\n.*specimens: 3\n")
# `dem pack --restitution` reaches the material (issue #25 item 8), shown by `dem info`;
# values outside (0, 1] are refused.
add_test(NAME cli_dem_pack_restitution COMMAND grainlab dem pack ${_dem}_lib.h5 --grains 8 --out ${_dem}_pack_e
         --settle-steps 10 --restitution 0.3)
set_tests_properties(cli_dem_pack_restitution PROPERTIES FIXTURES_REQUIRED cli_dem_lib
                     FIXTURES_SETUP cli_dem_pack_e LABELS cli PASS_REGULAR_EXPRESSION "restitution 0.3")
add_test(NAME cli_dem_info_restitution COMMAND grainlab dem info --json ${_dem}_pack_e/checkpoint.h5)
set_tests_properties(cli_dem_info_restitution PROPERTIES FIXTURES_REQUIRED cli_dem_pack_e LABELS cli
                     PASS_REGULAR_EXPRESSION "\"restitution\": 0.3[,\n]")
add_test(NAME cli_dem_pack_bad_restitution COMMAND ${_fail} "--restitution must lie in \\(0, 1\\].*got 1.5"
         $<TARGET_FILE:grainlab> dem pack ${_dem}_lib.h5 --grains 8 --out ${_dem}_bad_e --restitution 1.5)
set_tests_properties(cli_dem_pack_bad_restitution PROPERTIES FIXTURES_REQUIRED cli_dem_lib LABELS cli)
add_test(NAME cli_dem_pack_bad_grains COMMAND ${_fail} "--grains must be >= 1 \\(got 0\\)"
         $<TARGET_FILE:grainlab> dem pack ${_dem}_lib.h5 --grains 0 --out ${_dem}_bad)
add_test(NAME cli_dem_pack_missing_library COMMAND ${_fail} "library '.*no-such-library.h5' does not exist"
         $<TARGET_FILE:grainlab> dem pack ${_dem}_no-such-library.h5 --grains 8 --out ${_dem}_bad)
add_test(NAME cli_dem_pack_too_dense COMMAND ${_fail} "--fraction 0.9 is too dense"
         $<TARGET_FILE:grainlab> dem pack ${_dem}_lib.h5 --grains 8 --fraction 0.9 --out ${_dem}_bad)
add_test(NAME cli_dem_continue_not_checkpoint COMMAND ${_fail} "cli_dem_lib.h5' is not a DEM checkpoint"
         $<TARGET_FILE:grainlab> dem continue ${_dem}_lib.h5 --steps 5 --out ${_dem}_bad)
set_tests_properties(cli_dem_pack_bad_grains cli_dem_pack_too_dense cli_dem_continue_not_checkpoint PROPERTIES
                     FIXTURES_REQUIRED cli_dem_lib)
set_tests_properties(cli_dem_pack_bad_grains cli_dem_pack_missing_library cli_dem_pack_too_dense
                     cli_dem_continue_not_checkpoint PROPERTIES LABELS cli)

# A checkpoint survives SIGKILL at any moment of a run that checkpoints every step.
add_test(NAME cli_dem_kill_during_checkpoint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_during_checkpoint.sh
         $<TARGET_FILE:grainlab> ${_dem}_pack/checkpoint.h5 ${_dem}_killed)
set_tests_properties(cli_dem_kill_during_checkpoint PROPERTIES FIXTURES_REQUIRED cli_dem_packed LABELS cli
                     ENVIRONMENT "OMP_NUM_THREADS=1" PASS_REGULAR_EXPRESSION "survived 6 kills")

# Search-module errors are bad input (exit 1, "error:"), not internal errors.
add_test(NAME cli_dd_index_info_not_an_index COMMAND ${_fail} "grainlab: error: .*not a grainlab search index"
         $<TARGET_FILE:grainlab> dd index info ${_dem}_lib.h5)
set_tests_properties(cli_dd_index_info_not_an_index PROPERTIES FIXTURES_REQUIRED cli_dem_lib LABELS cli)

# `grainlab dd solve` of micropolar recipes (tests/dd_micropolar.sh, tests/data/dd_micropolar_*.toml):
# data from `dd generate micropolar`, the exact homogeneous solution, convergence in the data
# on the plate with a hole, and bad input (Cauchy data, a metric coefficient at the constraint
# boundary, a singular mesh) refused with the file / key named.
set(_mp ${CMAKE_CURRENT_BINARY_DIR}/cli_dd_micropolar)
set(_mp_script bash ${CMAKE_CURRENT_SOURCE_DIR}/dd_micropolar.sh)
add_test(NAME cli_dd_micropolar_setup COMMAND ${_mp_script} setup $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data ${_mp})
set_tests_properties(cli_dd_micropolar_setup PROPERTIES FIXTURES_SETUP cli_dd_micropolar LABELS cli)
foreach(case uniaxial plate plastic)
  add_test(NAME cli_dd_micropolar_${case} COMMAND ${_mp_script} ${case} $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data ${_mp})
  set_tests_properties(cli_dd_micropolar_${case} PROPERTIES FIXTURES_REQUIRED cli_dd_micropolar LABELS cli
                       ENVIRONMENT "OMP_NUM_THREADS=2" PROCESSORS 2)
endforeach()
# A micropolar recipe of the fixture that `dd solve` must refuse with a message matching `regex`.
function(grainlab_dd_micropolar_refusal case recipe regex)
  add_test(NAME cli_dd_micropolar_${case} COMMAND ${_fail} "${regex}" $<TARGET_FILE:grainlab> dd solve
           ${_mp}/${recipe} -o ${_mp}/bad_out)
  set_tests_properties(cli_dd_micropolar_${case} PROPERTIES FIXTURES_REQUIRED cli_dd_micropolar LABELS cli)
endfunction()
grainlab_dd_micropolar_refusal(cauchy_data bad_data.toml
  "grainlab: error: .*bad_data.toml' \\[data\\] file '.*cauchy.h5': material data set has no column 'gam_11'.*couple-stress columns")
grainlab_dd_micropolar_refusal(metric_boundary bad_metric.toml
  "grainlab: error: .*bad_metric.toml': \\[metric\\].*Eq. 6.11.*kappa = 0 must be > 0")
grainlab_dd_micropolar_refusal(singular_mesh singular.toml
  "grainlab: error: .*singular.toml' \\[mesh\\]: .*dd_singular.msh': element 0 .* is inverted or degenerate")
grainlab_dd_micropolar_refusal(history_columns bad_history.toml
  "grainlab: error: .*bad_history.toml' \\[data\\] file '.*uniaxial.h5': material data set has no column 'A', 'D'")

# Install + find_package(grainlab) from a separate project.
add_test(NAME install_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_find_package PROPERTIES LABELS install
                     RUN_SERIAL ON)

# Sanitizer builds: every test gets the LeakSanitizer suppressions of third-party leaks
# (tests/sanitizer/lsan.supp, each entry with its reason) and UBSan stack traces.
if(GRAINLAB_SANITIZE)
  get_property(_all_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS _all_tests)
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT
                 "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/lsan.supp:print_suppressions=0"
                 "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endforeach()
endif()

# `grainlab run` (lab recipes) and `grainlab sample`: a small recipe end to end, sampling of its
# run folder, a second recipe from its checkpoint; bad recipes refused with the key named.
add_test(NAME cli_lab_chain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_chain.sh $<TARGET_FILE:grainlab>
         ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_small.toml ${CMAKE_CURRENT_BINARY_DIR}/cli_lab)
set_tests_properties(cli_lab_chain PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=2" PROCESSORS 2)
# Run folders locked and never mixed, kills and interrupts never lose work, exit codes
# (issue #24 items 2, 6, 10): tests/lab_resume.sh, each case against one uninterrupted run.
set(_resume ${CMAKE_CURRENT_BINARY_DIR}/cli_run_resume)
add_test(NAME cli_run_resume_reference COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.sh reference
         $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_resume.toml ${_resume})
set_tests_properties(cli_run_resume_reference PROPERTIES FIXTURES_SETUP cli_run_resume LABELS cli
                     ENVIRONMENT "OMP_NUM_THREADS=1")
foreach(case folder kill sigint sigterm failure dem_sigint)
  add_test(NAME cli_run_resume_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.sh ${case}
           $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_resume.toml ${_resume})
  set_tests_properties(cli_run_resume_${case} PROPERTIES FIXTURES_REQUIRED cli_run_resume LABELS cli
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
add_test(NAME cli_run_resume_stages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.sh stages
         $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_resume_stages.toml ${_resume})
set_tests_properties(cli_run_resume_stages PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli_run_resume_periodic COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.sh periodic
         $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_periodic.toml ${_resume})
set_tests_properties(cli_run_resume_periodic PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1")
# `grainlab campaign` (tests/campaign.sh): recipe checks, batch = alone bit for bit, resume
# after SIGKILL and SIGINT. One thread: the host reductions are bitwise only at a fixed
# thread count.
foreach(_case check batch resume sizing mixed walls settle failure)
  add_test(NAME cli_campaign_${_case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign.sh ${_case}
           $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/campaign/campaign.toml
           ${CMAKE_CURRENT_BINARY_DIR}/cli_campaign_${_case})
  set_tests_properties(cli_campaign_${_case} PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
add_test(NAME cli_campaign_check_demo COMMAND grainlab campaign ${PROJECT_SOURCE_DIR}/examples/campaign_demo/campaign.toml --check)
set_tests_properties(cli_campaign_check_demo PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "valid \\(24 specimens: 24 paths x 1 base state\\(s\\)\\)")
add_test(NAME cli_run_check_demo COMMAND grainlab run ${PROJECT_SOURCE_DIR}/examples/triaxial_demo.toml --check)
set_tests_properties(cli_run_check_demo PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "valid \\(3 stages\\)")
set(_bad_recipe ${CMAKE_CURRENT_BINARY_DIR}/cli_lab_bad.toml)
file(WRITE ${_bad_recipe} "version = 1\n[morphology]\nkind = \"sphere\"\ncount = 1\n[[stage]]\ntype = \"insert\"\ngrains = 8\n[[stage]]\ntype = \"consolidate\"\npresure = 5e4\n")
add_test(NAME cli_run_typo_key COMMAND ${_fail} "cli_lab_bad.toml.*stage\\]\\] #2: unknown key 'presure'"
         $<TARGET_FILE:grainlab> run ${_bad_recipe})
set_tests_properties(cli_run_typo_key PROPERTIES LABELS cli)
set(_neg_recipe ${CMAKE_CURRENT_BINARY_DIR}/cli_lab_negative.toml)
file(WRITE ${_neg_recipe} "version = 1\n[morphology]\nkind = \"sphere\"\ncount = 1\n[[stage]]\ntype = \"insert\"\ngrains = 8\n[[stage]]\ntype = \"consolidate\"\nname = \"iso\"\npressure = -5e4\n")
add_test(NAME cli_run_negative_pressure COMMAND ${_fail} "cli_lab_negative.toml.*'iso'.*pressure"
         $<TARGET_FILE:grainlab> run ${_neg_recipe})
set_tests_properties(cli_run_negative_pressure PROPERTIES LABELS cli)

# A DEM failure inside `grainlab run` on a valid recipe (tests/lab_dem_failure.sh): exit 3
# naming the grains, the manifest "failed in stage ...", the diagnostic snapshot written.
add_test(NAME cli_run_dem_failure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab_dem_failure.sh
         $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_dem_failure.toml
         ${CMAKE_CURRENT_BINARY_DIR}/cli_run_dem_failure)
set_tests_properties(cli_run_dem_failure PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1"
                     PASS_REGULAR_EXPRESSION "exit 3 naming the grains, manifest failed")

# Failed writes (file size limit, SIGXFSZ ignored: tests/write_failure.sh): exit 4 with a
# message, never a signal; the previous file byte-identical; a lab run not reported completed.
set(_wf bash ${CMAKE_CURRENT_SOURCE_DIR}/write_failure.sh)
add_test(NAME cli_write_failure_grains COMMAND ${_wf} grains $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_wf_grains)
add_test(NAME cli_write_failure_dd COMMAND ${_wf} dd $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_wf_dd)
add_test(NAME cli_write_failure_index COMMAND ${_wf} index $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_wf_index)
add_test(NAME cli_write_failure_dem COMMAND ${_wf} dem $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_wf_dem
         ${_dem}_pack/checkpoint.h5)
set_tests_properties(cli_write_failure_dem PROPERTIES FIXTURES_REQUIRED cli_dem_packed)
add_test(NAME cli_write_failure_lab COMMAND ${_wf} lab $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_wf_lab
         ${CMAKE_CURRENT_SOURCE_DIR}/data/lab_small.toml)
set_tests_properties(cli_write_failure_grains cli_write_failure_dd cli_write_failure_index cli_write_failure_dem
                     cli_write_failure_lab
                     PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1"
                     PASS_REGULAR_EXPRESSION "exit 4 with a message, previous files intact")

# Issue #24 items 3, 4, 5, 7 and 9: bad sizes, wrapping integers, huge values, skipped
# checks and malformed geometry given to the CLI (tests/cli_limits.sh): each exits 1 with a
# message naming the key, the value and the range (or the estimate and the memory
# available), never "internal error" or a signal; a border grain gives a warning.
set(_limits_cases
  lab_grains_wrap lab_negative_seed sample_regions_wrap dd_cells_not_integer
  lab_hold_huge lab_density_huge lab_kn_huge lab_pressure_huge lab_friction_huge lab_dt_tiny dem_pack_mu_huge
  dd_dirichlet_huge
  lab_grains_memory grains_count_memory grains_vertices_huge dem_pack_grains_memory dem_clone_copies
  dem_clone_memory gmsh_negative_nodes oom_is_bad_input dd_generate_points_memory
  dd_path_steps_wrap
  lab_library_dt lab_check_missing_library lab_check_missing_start dd_check_missing_data
  gmsh_duplicate_element gmsh_repeated_node voxel_two_blobs voxel_border_warning label_version_wrap)
if(TARGET bench_micropolar)
  list(APPEND _limits_cases bench_micropolar_out)
  set(_limits_bench $<TARGET_FILE:bench_micropolar>)
endif()
foreach(case ${_limits_cases})
  add_test(NAME cli_limits_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_limits.sh ${case}
           $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_limits ${_limits_bench})
  set_tests_properties(cli_limits_${case} PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
if(GRAINLAB_SANITIZE)
  set_tests_properties(cli_limits_oom_is_bad_input PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
                       "OMP_NUM_THREADS=1;GRAINLAB_SANITIZED=1")
endif()
# Bad option values of the benchmark programs: exit 1 naming the option, value and range.
foreach(b dem homog cells grains dd search micropolar)
  if(TARGET bench_${b})
    add_test(NAME cli_limits_bench_${b}_args COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_limits.sh
             bench_${b}_args $<TARGET_FILE:grainlab> ${CMAKE_CURRENT_BINARY_DIR}/cli_limits
             $<TARGET_FILE:bench_${b}>)
    set_tests_properties(cli_limits_bench_${b}_args PROPERTIES LABELS cli ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endforeach()

# Fuzz corpus (tests/fuzz/fuzz_cli.py, docs/testing.md): malformed recipes, meshes, data
# sets, checkpoints, libraries and label volumes; every case must end in a clean exit.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_fuzz_corpus COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_cli.py
           --grainlab $<TARGET_FILE:grainlab> --data ${CMAKE_CURRENT_SOURCE_DIR}/data
           --work ${CMAKE_CURRENT_BINARY_DIR}/cli_fuzz --seed 1 --per-base 24
           --report ${CMAKE_CURRENT_BINARY_DIR}/cli_fuzz_report.json)
  set_tests_properties(cli_fuzz_corpus PROPERTIES LABELS cli TIMEOUT 900)
endif()
