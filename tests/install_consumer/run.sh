#!/usr/bin/env bash
# \brief Install grainlab from BUILD into a scratch prefix, then
#   1. configure, build and run a separate project that uses find_package(grainlab);
#   2. configure grainlab itself against the installed Kokkos (which has OpenMP) and
#      check that the in-tree Kokkos bootstrap skips itself.
set -euo pipefail
build="$1"; src="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"; top="$(cd "$src/../.." && pwd)"
scratch="$build/_install_test"; prefix="$scratch/prefix"
rm -rf "$scratch"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S "$src" -B "$scratch/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/consumer" -j 2 >/dev/null
"$scratch/consumer/consumer"
cmake -S "$top" -B "$scratch/reconfigure" -DKokkos_ROOT="$prefix/lib/cmake/Kokkos" \
  -DGRAINLAB_ENABLE_TESTS=OFF -DGRAINLAB_ENABLE_BENCH=OFF > "$scratch/reconfigure.log" 2>&1
if grep -q "grainlab: using installed Kokkos" "$scratch/reconfigure.log"; then
  echo "bootstrap skipped with installed Kokkos"
else
  cat "$scratch/reconfigure.log"; echo "installed Kokkos was not used"; exit 1
fi
rm -rf "$scratch"
