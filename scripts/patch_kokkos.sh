#!/usr/bin/env bash
# \brief Apply grainlab's patches to a Kokkos 3.4.1 source folder, idempotently.
# Usage: scripts/patch_kokkos.sh <kokkos-source>
# Each patch checks a marker before it changes anything, so re-running is a no-op.
set -euo pipefail
k="${1:?usage: patch_kokkos.sh <kokkos-source>}"
[ -f "$k/CMakeLists.txt" ] || { echo "patch_kokkos: $k is not a Kokkos source folder" >&2; exit 1; }
log() { echo "[grainlab:kokkos] $*" >&2; }

# Kokkos' CMake adds example/ and benchmarks/ unconditionally in some paths.
mkdir -p "$k/example" "$k/benchmarks"
[ -f "$k/example/CMakeLists.txt" ] || : > "$k/example/CMakeLists.txt"
[ -f "$k/benchmarks/CMakeLists.txt" ] || : > "$k/benchmarks/CMakeLists.txt"
