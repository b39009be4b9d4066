#!/usr/bin/env bash
# \brief Set up, build and run grainlab's whole test suite (every enabled backend).
#
#   scripts/test.sh                 build/ (Release, Serial + OpenMP), then the CUDA
#                                   compile check (scripts/cuda_compile_check.sh) where
#                                   nvcc is installed
#   scripts/test.sh --sanitize      build-sanitize/ (address + undefined sanitizers), no
#                                   CUDA check
#
# Exits non-zero when any test fails or the CUDA configuration does not compile.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
extra=()
if [ "${1:-}" = "--sanitize" ]; then
  export GRAINLAB_BUILD_DIR="$root/build-sanitize"
  extra=(-DGRAINLAB_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo)
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0" UBSAN_OPTIONS="print_stacktrace=1"
fi
build="${GRAINLAB_BUILD_DIR:-$root/build}"
t0=$(date +%s)
"$root/scripts/setup.sh" "${extra[@]}"
t1=$(date +%s)
export OMP_NUM_THREADS=2 OMP_PROC_BIND=false
rc=0
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600 || rc=$?
t2=$(date +%s)
echo "[grainlab:test] set-up + build $((t1 - t0)) s, tests $((t2 - t1)) s"
if [ ${#extra[@]} -eq 0 ]; then
  "$root/scripts/cuda_compile_check.sh" || rc=$?
  echo "[grainlab:test] CUDA compile check $(( $(date +%s) - t2 )) s"
fi
exit "$rc"
