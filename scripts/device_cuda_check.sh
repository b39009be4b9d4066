#!/usr/bin/env bash
# \brief On the accelerator machine: unpack the packed dependencies, build grainlab with
#        CUDA, run the whole test suite and `grainlab info`, and keep every log.
#
# Usage: scripts/device_cuda_check.sh [LOG_DIR]   (default: $OUT when set, else ./device-logs)
# Needs .device/ from scripts/device_pack.sh (carry it). Writes at most 8 files into
# LOG_DIR: nvidia-smi.txt, env.txt, setup.log, build.log, ctest.log, info.log,
# cuobjdump.txt, summary.txt. Each step runs even when an earlier one failed, so that
# one call brings back everything there is to see; the exit status is the first failure.
# Env: GRAINLAB_CHECK_BUILD_S / GRAINLAB_CHECK_TEST_S  time limits (default 300 / 120 s)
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

t=$(date +%s); "$root/scripts/device_setup.sh" --prefix "$prefix" > "$logs/setup.log" 2>&1
step setup $(( $(date +%s) - t )) $?

t=$(date +%s)
timeout "${GRAINLAB_CHECK_BUILD_S:-300}" "$root/scripts/build_cuda.sh" --prefix "$prefix" \
  --build-dir "$build" --jobs "$(nproc)" --keep-going > "$logs/build.log" 2>&1
step build $(( $(date +%s) - t )) $?
grep -E ' error' "$logs/build.log" | sort | uniq -c | sort -rn | head -20 | tee -a "$logs/summary.txt"

# shellcheck disable=SC1091
. "$prefix/env.sh"
t=$(date +%s)
timeout "${GRAINLAB_CHECK_TEST_S:-120}" ctest --test-dir "$build" --output-on-failure --timeout 60 \
  -j 4 > "$logs/ctest.log" 2>&1
step ctest $(( $(date +%s) - t )) $?
grep -E 'tests passed|Not Run|Failed|Timeout' "$logs/ctest.log" | tee -a "$logs/summary.txt"

t=$(date +%s); timeout 30 "$build/host/cli/grainlab" info > "$logs/info.log" 2>&1
step info $(( $(date +%s) - t )) $?
cat "$logs/info.log"

# Which machine code the CUDA test binaries carry (sm_90 SASS for HOPPER90).
for exe in "$build"/tests/test_*_cuda; do
  [ -x "$exe" ] || continue
  echo "== $exe"; cuobjdump --list-elf "$exe"; cuobjdump --list-ptx "$exe"
done > "$logs/cuobjdump.txt" 2>&1
head -4 "$logs/cuobjdump.txt"
exit "$rc"
