#!/usr/bin/env bash
# \brief On the accelerator machine: unpack the packed dependencies, build grainlab with
#        CUDA, run the whole test suite and `grainlab info`, and keep every log.
#
# Usage: scripts/device_cuda_check.sh [LOG_DIR]   (default: $OUT when set, else ./device-logs)
# Needs .device/ from scripts/device_pack.sh (carry it). Writes at most 8 files into
# LOG_DIR: nvidia-smi.txt, env.txt, setup.log, build.log, ctest.log, info.log (with the
# cuobjdump listing), summary.txt and sanitizer.txt. Each step runs even when an earlier
# one failed, so that one call brings back everything there is to see; the exit status is the first failure.
# Env: GRAINLAB_CHECK_BUILD_S / GRAINLAB_CHECK_TEST_S  time limits (default 300 / 120 s)
#      GRAINLAB_CHECK_TEST_TIMEOUT  per-test limit (default 300 s: small systems step
#                            slowly on a GPU, see docs/cuda.md "Known limitations")
#      GRAINLAB_CHECK_SANITIZE_S  re-run aborted CUDA tests under compute-sanitizer (s each)
#      GRAINLAB_CHECK_SCOPE  all (default: every target, every test) or cuda (only what
#                            runs on the GPU: the *_cuda backend tests, the grainlab
#                            program with its cli tests, and the benchmarks; about half
#                            the compile time, since every translation unit goes through nvcc)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
logs="${1:-${OUT:-$root/device-logs}}"
prefix=/tmp/grainlab-deps
build=/tmp/grainlab-build-cuda
mkdir -p "$logs"
rc=0
step() {  # step NAME SECONDS-TAKEN RC
  echo "$1 rc=$3 ${2}s" | tee -a "$logs/summary.txt"
  [ "$rc" != 0 ] || rc=$3
}

nvidia-smi > "$logs/nvidia-smi.txt" 2>&1
nvidia-smi -L | tee -a "$logs/summary.txt"
{ uname -a; cat /etc/os-release; cmake --version; g++ --version
  (nvcc --version || /usr/local/cuda/bin/nvcc --version); nproc; } > "$logs/env.txt" 2>&1

# A warm machine keeps /tmp between calls: a second call skips the set-up and continues
# the build where the first one's time limit stopped it.
t=$(date +%s)
if [ -f "$prefix/env.sh" ] && [ -f "$prefix/grainlab-deps.cmake" ]; then
  echo "prefix $prefix already set up (warm machine)" > "$logs/setup.log"
else
  "$root/scripts/device_setup.sh" --prefix "$prefix" > "$logs/setup.log" 2>&1
fi
r=$?; step setup $(( $(date +%s) - t )) $r

scope="${GRAINLAB_CHECK_SCOPE:-all}"
targets=()
labels=()
if [ "$scope" = cuda ]; then
  targets+=(--target tests_cuda)  # every CUDA backend test executable (tests/CMakeLists.txt)
  for t in "$root"/bench/bench_*.cpp; do targets+=(--target "$(basename "$t" .cpp)"); done
  targets+=(--target grainlab)
  labels=(-L 'cuda|cli')
fi
t=$(date +%s)
timeout "${GRAINLAB_CHECK_BUILD_S:-300}" "$root/scripts/build_cuda.sh" --prefix "$prefix" \
  --build-dir "$build" --jobs "$(nproc)" --keep-going "${targets[@]}" > "$logs/build.log" 2>&1
r=$?; step build $(( $(date +%s) - t )) $r
grep -E ' error' "$logs/build.log" | sort | uniq -c | sort -rn | head -20 | tee -a "$logs/summary.txt"

# shellcheck disable=SC1091
. "$prefix/env.sh"
t=$(date +%s)
timeout "${GRAINLAB_CHECK_TEST_S:-120}" ctest --test-dir "$build" --output-on-failure \
  --timeout "${GRAINLAB_CHECK_TEST_TIMEOUT:-300}" -j 4 "${labels[@]}" > "$logs/ctest.log" 2>&1
r=$?; step ctest $(( $(date +%s) - t )) $r
grep -E 'tests passed|Not Run|Failed|Timeout' "$logs/ctest.log" | tee -a "$logs/summary.txt"

# A CUDA test that aborted (illegal instruction, illegal address) is re-run once under
# compute-sanitizer, which names the kernel and the access (GRAINLAB_CHECK_SANITIZE_S, default 0 = off).
if [ "${GRAINLAB_CHECK_SANITIZE_S:-0}" -gt 0 ] && command -v compute-sanitizer > /dev/null 2>&1; then
  for name in $(grep -B1 -E 'Subprocess aborted|Exception' "$logs/ctest.log" | sed -n 's/.*Test *#[0-9]*: \([A-Za-z]*\)_cuda .*/\1/p' | sort -u); do
    # The test file's executable and gtest filter (several test files share an executable).
    read -r _ exe filter < <(awk -v n="$name" '$1 == n' "$build/tests/backend_test_groups.txt")
    timeout "$GRAINLAB_CHECK_SANITIZE_S" compute-sanitizer --tool memcheck --print-limit 20 \
      "$build/tests/${exe}_cuda" "--gtest_filter=$filter" >> "$logs/sanitizer.txt" 2>&1
  done
fi

t=$(date +%s); timeout 30 "$build/bin/grainlab" info > "$logs/info.log" 2>&1
r=$?; step info $(( $(date +%s) - t )) $r
cat "$logs/info.log"

# Which machine code the CUDA test binaries carry (sm_90 SASS for HOPPER90).
for exe in "$build"/tests/test_*_cuda; do
  [ -x "$exe" ] || continue
  echo "== $exe"; cuobjdump --list-elf "$exe"; cuobjdump --list-ptx "$exe"
done >> "$logs/info.log" 2>&1
exit "$rc"
