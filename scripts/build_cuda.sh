#!/usr/bin/env bash
# \brief Configure and build grainlab with the Kokkos CUDA backend (docs/cuda.md).
#
# Usage: scripts/build_cuda.sh [--prefix DEPS_PREFIX] [--build-dir DIR] [--arch ARCH]
#                              [--kokkos SRC] [--jobs N] [-- extra cmake -D options]
#   --prefix     dependency prefix made by scripts/device_setup.sh (machines without
#                the Debian -dev packages); default: the system's packages
#   --build-dir  default: <repo>/build-cuda
#   --arch       Kokkos GPU architecture, default HOPPER90 (H100/H200, compute
#                capability 9.0); AMPERE80 code also runs on 9.0 through PTX
#   --kokkos     patched Kokkos 3.4.1 source; default: the grainlab cache when complete,
#                else <repo>/.device/kokkos-3.4.1, else scripts/fetch_kokkos.sh
#   --jobs       parallel compile jobs (default: nproc)
#   --keep-going build every target that can be built after a compile error
#                (the script still fails at the end)
#   --target T   build only target T (repeatable; default: everything)
# Env: NVCC_WRAPPER_DEFAULT_COMPILER  host compiler for nvcc (default g++)
#      CUDA_ROOT                      CUDA toolkit (default: from nvcc on PATH, else /usr/local/cuda)
#
# Kokkos 3.4 with CUDA compiles every translation unit with nvcc, so the C++
# compiler is Kokkos' bin/nvcc_wrapper; the Serial and OpenMP backends are built
# too, so the same build runs the host and the device tests. Prints the wall time of
# the configure and of the build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix=""
build="$root/build-cuda"
arch="HOPPER90"
ksrc="${GRAINLAB_KOKKOS_SOURCE:-}"
jobs="$(nproc)"
keep_going=()
targets=()
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) prefix="${2:?--prefix needs a folder}"; shift 2 ;;
    --build-dir) build="${2:?--build-dir needs a folder}"; shift 2 ;;
    --arch) arch="${2:?--arch needs a Kokkos architecture name}"; shift 2 ;;
    --kokkos) ksrc="${2:?--kokkos needs a folder}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift 2 ;;
    --keep-going) keep_going=(-- -k); shift ;;
    --target) targets+=(--target "${2:?--target needs a target name}"); shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "build_cuda: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
log() { echo "[grainlab:build-cuda] $*" >&2; }

# CUDA toolkit.
if [ -z "${CUDA_ROOT:-}" ]; then
  if command -v nvcc >/dev/null 2>&1; then
    CUDA_ROOT="$(cd "$(dirname "$(command -v nvcc)")/.." && pwd)"
  else
    CUDA_ROOT=/usr/local/cuda
  fi
fi
[ -x "$CUDA_ROOT/bin/nvcc" ] || { log "nvcc not found (looked in PATH and $CUDA_ROOT/bin); set CUDA_ROOT"; exit 1; }
export CUDA_ROOT PATH="$CUDA_ROOT/bin:$PATH"
export NVCC_WRAPPER_DEFAULT_COMPILER="${NVCC_WRAPPER_DEFAULT_COMPILER:-g++}"
command -v "$NVCC_WRAPPER_DEFAULT_COMPILER" >/dev/null 2>&1 || { log "host compiler '$NVCC_WRAPPER_DEFAULT_COMPILER' not found"; exit 1; }

# Patched Kokkos source.
if [ -z "$ksrc" ]; then
  cache="${GRAINLAB_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/grainlab}"
  if [ -f "$cache/kokkos-3.4.1/.grainlab-complete" ]; then
    ksrc="$cache/kokkos-3.4.1"
  elif [ -f "$root/.device/kokkos-3.4.1/CMakeLists.txt" ]; then
    ksrc="$root/.device/kokkos-3.4.1"
  else
    ksrc="$("$root/scripts/fetch_kokkos.sh")"
  fi
fi
ksrc="$(cd "$ksrc" && pwd)"
"$root/scripts/patch_kokkos.sh" "$ksrc"

# Dependency prefix.
cache_args=()
if [ -n "$prefix" ]; then
  prefix="$(cd "$prefix" && pwd)"
  if [ ! -f "$prefix/grainlab-deps.cmake" ] || [ ! -f "$prefix/env.sh" ]; then
    log "$prefix has no grainlab-deps.cmake/env.sh: run scripts/device_setup.sh --prefix $prefix first"; exit 1
  fi
  # shellcheck disable=SC1091
  . "$prefix/env.sh"
  cache_args=(-C "$prefix/grainlab-deps.cmake")
fi

log "nvcc $("$CUDA_ROOT/bin/nvcc" --version | sed -n 's/.*release \([0-9.]*\).*/\1/p'), host compiler" \
    "$NVCC_WRAPPER_DEFAULT_COMPILER, Kokkos $ksrc, architecture $arch, build $build"
t0=$(date +%s)
cmake "${cache_args[@]}" -S "$root" -B "$build" \
  -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$ksrc/bin/nvcc_wrapper" \
  -DGRAINLAB_ENABLE_CUDA=ON \
  -DGRAINLAB_CUDA_ARCH="$arch" \
  -DGRAINLAB_KOKKOS_SOURCE="$ksrc" \
  "${extra[@]}"
t1=$(date +%s)
rc=0
cmake --build "$build" -j "$jobs" "${targets[@]}" "${keep_going[@]}" || rc=$?
t2=$(date +%s)
log "configure $(( t1 - t0 )) s, build $(( t2 - t1 )) s with $jobs jobs: $build$([ $rc = 0 ] || echo " (FAILED, rc $rc)")"
if [ -n "$prefix" ]; then
  log "before running tests or programs: . $prefix/env.sh"
fi
exit "$rc"
