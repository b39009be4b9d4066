#!/usr/bin/env bash
# \brief CI's device-compilation check: compile the CUDA configuration of the library and
#        the CLI (every kernel the CLI launches: DEM, lab, homogenization, data-driven
#        solver, search) with nvcc, at -O0 (nothing runs; the check is that nvcc accepts the
#        code), into build-cuda-check/, with the Serial and Cuda backends (OpenMP off).
#        Called by scripts/test.sh.
#
# Usage: scripts/cuda_compile_check.sh [--build-dir DIR]
# Env:   GRAINLAB_CUDA_CHECK=0  skip; =1 fail when nvcc is missing (default: skip with a
#                               message when nvcc is missing)
# Exits non-zero when the CUDA configuration does not compile.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-cuda-check"
[ "${1:-}" = --build-dir ] && build="${2:?--build-dir needs a folder}"
log() { echo "[grainlab:cuda-check] $*" >&2; }
case "${GRAINLAB_CUDA_CHECK:-auto}" in
  0) log "skipped (GRAINLAB_CUDA_CHECK=0)"; exit 0 ;;
esac
if ! command -v nvcc >/dev/null 2>&1 && [ ! -x "${CUDA_ROOT:-/usr/local/cuda}/bin/nvcc" ]; then
  if [ "${GRAINLAB_CUDA_CHECK:-auto}" = 1 ]; then log "nvcc not found (GRAINLAB_CUDA_CHECK=1)"; exit 1; fi
  log "skipped: nvcc not found (set CUDA_ROOT, or GRAINLAB_CUDA_CHECK=1 to make this an error)"
  exit 0
fi
t0=$(date +%s)
# -O0 for host and device (ptxas too): nvcc accepts or refuses the same code at any level, and
# -O0 compiles a little faster (docs/performance.md, "Build time"). The OpenMP backend is off:
# every kernel-owning class is instantiated once per enabled execution space, and the OpenMP
# instantiation is host code that g++ compiles in the main build already; the check keeps the
# Serial (host) and Cuda (device) instantiations, the two nvcc must accept.
"$root/scripts/build_cuda.sh" --build-dir "$build" --target grainlab -- \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -Xptxas=-O0" -DGRAINLAB_ENABLE_OPENMP=OFF
log "CUDA configuration compiles ($(( $(date +%s) - t0 )) s, $build)"
