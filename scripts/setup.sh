#!/usr/bin/env bash
# \brief Set up a fresh Debian 12 machine for grainlab and build it into build/.
#
#   scripts/setup.sh [extra cmake -D options...]
#
# 1. Installs the missing Debian packages (as root; otherwise prints the command).
# 2. Fetches the Kokkos 3.4.1 source into the cache (scripts/fetch_kokkos.sh)
#    unless an installed Kokkos with OpenMP is found by CMake.
# 3. Configures and builds into ${GRAINLAB_BUILD_DIR:-build}.
# Idempotent: a second run only rebuilds what changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${GRAINLAB_BUILD_DIR:-$root/build}"
log() { echo "[grainlab:setup] $*" >&2; }

packages=(cmake g++ make pkg-config python3 libeigen3-dev libhdf5-dev libfaiss-dev libopenblas-dev
          libgtest-dev googletest libbenchmark-dev libcli11-dev libtoml11-dev nlohmann-json3-dev
          zlib1g-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    log "missing Debian packages. Run as root:"
    log "  apt-get install ${missing[*]}"
    exit 1
  fi
fi

t0=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
elif [ $# -gt 0 ]; then
  cmake "$build" "$@"
fi
cmake --build "$build" -j "$(nproc)"
log "build ready in $build ($(( $(date +%s) - t0 )) s)"
