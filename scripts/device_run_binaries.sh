#!/usr/bin/env bash
# \brief On the accelerator machine: unpack the executables packed by
#        scripts/cuda_pack_binaries.sh and run the CUDA tests, the compute-sanitizer
#        re-runs, the GPU benchmarks (with the 16-core OpenMP baseline) and the
#        narrow-phase profile, keeping every log.
#
# Usage: scripts/device_run_binaries.sh [LOG_DIR]   (default: $OUT when set, else ./device-logs)
# Needs .device-run/grainlab-cuda.tar.xz (carry .device-run). Steps (GRAINLAB_RUN_STEPS,
# comma list, default tests,sanitize,bench,ncu,example), each with its own time limit so that
# one call brings back everything there is to see:
#   tests     ctest -L 'cuda|cli' (GRAINLAB_RUN_TEST_S, default 240 s; per test
#             GRAINLAB_RUN_TEST_TIMEOUT, default 150 s; GRAINLAB_RUN_TESTS: ctest -R regex)
#   sanitize  compute-sanitizer memcheck on each GRAINLAB_RUN_SANITIZE entry
#             "Exe:gtest-filter" (space separated; default: none), Exe the test file's
#             name (tests/tst<Exe>.hpp), e.g. 'Homogenization:*static_packing*' runs
#             test_Homogenization_cuda
#   bench     each line of GRAINLAB_RUN_BENCH ("[NAME=value ...] name args...", '|'
#             separated; leading NAME=value words set that run's environment, e.g.
#             GRAINLAB_CONTACT_LAUNCH=1,32,2; default: the programs of docs/performance.md),
#             limit GRAINLAB_RUN_BENCH_S each; a name "baseline/bench_x" runs bench_x of
#             .device-run/baseline.tar.xz (scripts/cuda_pack_binaries.sh --baseline: the
#             executables of an older build, for a before/after comparison in one call)
#   ncu       Nsight Compute on one pair-force launch of each GRAINLAB_RUN_NCU_EXES entry
#             (default bench_dem; "baseline/bench_dem" too), run as the bench's child
#             process (GRAINLAB_RUN_NCU_ARGS), limit GRAINLAB_RUN_NCU_S each; besides the
#             sections, the metrics GRAINLAB_RUN_NCU_METRICS (comma list; default the bytes
#             moved at DRAM, L2 and L1, shared-memory wavefronts and instructions; empty: none)
#   nsys      Nsight Systems timeline statistics (CUDA API calls, kernels, memory copies) of
#             the bench line GRAINLAB_RUN_NSYS (e.g. "bench_cells --batch 1 --backends device",
#             or a path in the build such as "tests/test_LabServo_cuda --gtest_filter=*servo*";
#             none by default), collecting GRAINLAB_RUN_NSYS_DURATION seconds (default 45;
#             the program is stopped then), limit GRAINLAB_RUN_NSYS_S: where a step's time goes
#   example   `grainlab run` of each recipe in GRAINLAB_RUN_EXAMPLES (space separated, relative
#             to the repository; limit GRAINLAB_RUN_EXAMPLE_S each): its summary and the
#             last rows of its time series
# Writes at most 8 files: summary.txt, env.txt, ctest.log, sanitizer.txt, bench.txt
# (each benchmark's command line, then its JSON), bench-stderr.txt, profile.txt (ncu and
# nsys), example.txt.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
logs="${1:-${OUT:-$root/device-logs}}"
pack="$root/.device-run/grainlab-cuda.tar.xz"
run=/tmp/grainlab-cuda-run
mkdir -p "$logs"
rc=0
step() {  # step NAME SECONDS RC (RC captured right after the command: r=$?)
  echo "$1 rc=$3 ${2}s" | tee -a "$logs/summary.txt"
  [ "$rc" != 0 ] || rc=$3
}
[ -f "$pack" ] || { echo "no $pack: run scripts/cuda_pack_binaries.sh and carry .device-run" | tee -a "$logs/summary.txt"; exit 1; }

nvidia-smi -L | tee -a "$logs/summary.txt"
{ nvidia-smi; uname -a; cat /etc/os-release; nproc; free -g; } > "$logs/env.txt" 2>&1

t=$(date +%s); r=0
if [ ! -f "$run/manifest.txt" ] || ! cmp -s "$run/manifest.txt" "$root/.device-run/manifest.txt"; then
  rm -rf "$run"; mkdir -p "$run"
  xz -dc "$pack" | tar -C "$run" -xf -
  r=$?
  # The CTest files name the build and source folders of the CPU machine.
  old_build="$(sed -n 's/^build_dir //p' "$run/manifest.txt")"
  old_src="$(sed -n 's/^source_dir //p' "$run/manifest.txt")"
  find "$run/build" -name CTestTestfile.cmake -print0 |
    xargs -0 sed -i -e "s|$old_build|$run/build|g" -e "s|$old_src|$root|g"
fi
if [ -f "$root/.device-run/baseline.tar.xz" ] &&
   { [ ! -f "$run-baseline/manifest.txt" ] || ! cmp -s "$run-baseline/manifest.txt" "$root/.device-run/baseline-manifest.txt"; }; then
  rm -rf "$run-baseline"; mkdir -p "$run-baseline"
  xz -dc "$root/.device-run/baseline.tar.xz" | tar -C "$run-baseline" -xf - || r=$?
fi
head -1 "$run/manifest.txt" | tee -a "$logs/summary.txt"
[ -f "$run-baseline/manifest.txt" ] && sed 's/^/baseline: /;q' "$run-baseline/manifest.txt" | tee -a "$logs/summary.txt"
step unpack $(( $(date +%s) - t )) $r
cuda_lib="$(dirname "$(command -v nvcc 2>/dev/null || echo /usr/local/cuda/bin/nvcc)")/../lib64"
export LD_LIBRARY_PATH="$run/lib:$cuda_lib:/usr/local/cuda/lib64${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMP_PROC_BIND=false
b="$run/build"
steps=",${GRAINLAB_RUN_STEPS:-tests,sanitize,bench,ncu,example},"

if [[ "$steps" == *,tests,* ]]; then
  t=$(date +%s)
  sel=(-L 'cuda|cli')
  [ -n "${GRAINLAB_RUN_TESTS:-}" ] && sel=(-R "$GRAINLAB_RUN_TESTS")
  timeout "${GRAINLAB_RUN_TEST_S:-240}" ctest --test-dir "$b" --output-on-failure \
    --timeout "${GRAINLAB_RUN_TEST_TIMEOUT:-150}" -j "${GRAINLAB_RUN_TEST_JOBS:-4}" "${sel[@]}" \
    > "$logs/ctest.log" 2>&1
  r=$?; step ctest $(( $(date +%s) - t )) $r
  grep -E 'tests passed|\*\*\*|Failed|Timeout|Not Run' "$logs/ctest.log" | tee -a "$logs/summary.txt"
fi

if [[ "$steps" == *,sanitize,* ]]; then
  for entry in ${GRAINLAB_RUN_SANITIZE:-}; do
    t=$(date +%s)
    exe="$b/tests/test_${entry%%:*}_cuda"
    filter="${entry#*:}"
    echo "== compute-sanitizer $exe --gtest_filter=$filter" >> "$logs/sanitizer.txt"
    timeout "${GRAINLAB_RUN_SANITIZE_S:-200}" compute-sanitizer --tool memcheck --print-limit 20 \
      "$exe" "--gtest_filter=$filter" >> "$logs/sanitizer.txt" 2>&1
    r=$?; step "sanitize $entry" $(( $(date +%s) - t )) $r
  done
fi

default_bench="bench_dem --grains 10000,50000,200000 --threads 16 --backends host,device|\
bench_homog --grains 50000 --threads 16 --backends host,device|\
bench_cells --batch 256 --grains 500 --backends host,device|\
bench_search --data 10000000 --dims 12 --queries 100000 --indexes flat;bruteforce --exact-sample 1000 --no-fixed-point --no-warm-test"
if [[ "$steps" == *,bench,* ]]; then
  IFS='|' read -r -a benches <<< "${GRAINLAB_RUN_BENCH:-$default_bench}"
  for line in "${benches[@]}"; do
    read -r -a args <<< "$line"
    # Leading NAME=value words are environment settings of that run only.
    envs=()
    while [ "${#args[@]}" -gt 0 ] && [[ "${args[0]}" =~ ^[A-Z_][A-Z0-9_]*= ]]; do
      envs+=("${args[0]}"); args=("${args[@]:1}")
    done
    [ "${#args[@]}" -gt 0 ] || continue
    t=$(date +%s)
    echo "== OMP_NUM_THREADS=16 ${envs[*]} ${args[*]}" >> "$logs/bench.txt"
    echo "== ${envs[*]} ${args[*]}" >> "$logs/bench-stderr.txt"
    exe="$b/bench/${args[0]}"
    [[ "${args[0]}" == baseline/* ]] && exe="$run-baseline/build/bench/${args[0]#baseline/}"
    env OMP_NUM_THREADS=16 "${envs[@]}" timeout "${GRAINLAB_RUN_BENCH_S:-300}" "$exe" "${args[@]:1}" \
      >> "$logs/bench.txt" 2>> "$logs/bench-stderr.txt"
    r=$?; step "${envs[*]} ${args[0]}" $(( $(date +%s) - t )) $r
  done
fi

if [[ "$steps" == *,ncu,* ]]; then
  # The child process of bench_dem directly (through the parent, which starts the child with
  # popen, ncu finds no kernel); one pair-force launch, after the first 250.
  ncu --version >> "$logs/profile.txt" 2>&1
  # Byte counts of each memory level (bytes per node check: docs/performance.md).
  metrics="${GRAINLAB_RUN_NCU_METRICS-dram__bytes_read.sum,dram__bytes_write.sum,lts__t_bytes.sum,l1tex__t_bytes.sum,l1tex__data_pipe_lsu_wavefronts_mem_shared.sum,smsp__inst_executed.sum}"
  for name in ${GRAINLAB_RUN_NCU_EXES:-bench_dem}; do
    t=$(date +%s)
    exe="$b/bench/$name"
    [[ "$name" == baseline/* ]] && exe="$run-baseline/build/bench/${name#baseline/}"
    echo "== ncu $name" >> "$logs/profile.txt"
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=16 timeout "${GRAINLAB_RUN_NCU_S:-240}" ncu --target-processes all \
      --kernel-name-base demangled --kernel-name regex:GrainPairForces --launch-skip 250 --launch-count 1 \
      --section SpeedOfLight --section Occupancy --section LaunchStats --section MemoryWorkloadAnalysis \
      --section ComputeWorkloadAnalysis --section WarpStateStats ${metrics:+--metrics "$metrics"} \
      "$exe" ${GRAINLAB_RUN_NCU_ARGS:---child --backends device --grains 50000 --threads 16 --nodes-per-grain 500 --cells 30 --morphologies 32 --steps 5 --fraction 0.6 --relax-steps 300 --seed 1} \
      >> "$logs/profile.txt" 2>&1
    r=$?; step "ncu $name" $(( $(date +%s) - t )) $r
  done
fi
if [[ "$steps" == *,nsys,* ]] && [ -n "${GRAINLAB_RUN_NSYS:-}" ]; then
  t=$(date +%s)
  read -r -a args <<< "$GRAINLAB_RUN_NSYS"
  echo "== nsys ${args[*]}" >> "$logs/profile.txt"
  exe="$b/bench/${args[0]}"
  [[ "${args[0]}" == */* ]] && exe="$b/${args[0]}"  # e.g. tests/test_LabServo_cuda --gtest_filter=...
  OMP_NUM_THREADS=16 timeout "${GRAINLAB_RUN_NSYS_S:-240}" nsys profile --trace cuda --stats true --duration "${GRAINLAB_RUN_NSYS_DURATION:-45}" \
    --force-overwrite true -o /tmp/grainlab-nsys "$exe" "${args[@]:1}" >> "$logs/profile.txt" 2>&1
  r=$?; step "nsys ${args[0]}" $(( $(date +%s) - t )) $r
fi
if [[ "$steps" == *,example,* ]]; then
  for recipe in ${GRAINLAB_RUN_EXAMPLES:-}; do
    t=$(date +%s)
    dir="/tmp/grainlab-example-$(basename "$(dirname "$recipe")")"
    rm -rf "$dir"
    echo "== grainlab run $recipe -o $dir" >> "$logs/example.txt"
    OMP_NUM_THREADS=16 timeout "${GRAINLAB_RUN_EXAMPLE_S:-300}" "$b/bin/grainlab" run "$root/$recipe" \
      -o "$dir" --quiet >> "$logs/example.txt" 2>&1
    r=$?; step "example $recipe" $(( $(date +%s) - t )) $r
    { cat "$dir/summary.txt"; head -1 "$dir/timeseries.csv"; tail -3 "$dir/timeseries.csv"; } >> "$logs/example.txt" 2>&1
  done
fi
exit "$rc"
