#!/usr/bin/env bash
# \brief Pack the CUDA executables of a build made on the CPU machine (scripts/build_cuda.sh),
#        with their CTest files and shared libraries, for scripts/device_run_binaries.sh.
#
# Usage: scripts/cuda_pack_binaries.sh [BUILD_DIR] [PACK_DIR]
#        scripts/cuda_pack_binaries.sh --baseline [BUILD_DIR] [PACK_DIR]
#   BUILD_DIR  default <repo>/build-k-cuda; PACK_DIR default <repo>/.device-run
# Writes PACK_DIR/grainlab-cuda.tar.xz and PACK_DIR/manifest.txt (commit, build folder,
# files, sizes). --baseline packs only the benchmark executables, as
# PACK_DIR/baseline.tar.xz (manifest PACK_DIR/baseline-manifest.txt): run it before the
# build changes, so that scripts/device_run_binaries.sh can run the old benchmarks
# (bench lines "baseline/bench_dem ...") in the same call as the new ones; they use the
# shared libraries of the main pack. The executables are stripped (the sm_90 fat binaries are kept); the
# shared libraries are every one `ldd` resolves except the C library family, libstdc++,
# libgcc_s and the CUDA runtime, which the device machine has in newer versions.
#
# Why: nvcc compiles every translation unit of a Kokkos 3.4 CUDA build, so the build does
# not fit a device call (docs/cuda.md, "Build here, run there"); compiled here it only runs there.
# Both machines are x86-64; the binaries need glibc >= this machine's (Debian 12: 2.36)
# and the device has 2.39.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
name=grainlab-cuda
manifest=manifest.txt
if [ "${1:-}" = --baseline ]; then
  name=baseline; manifest=baseline-manifest.txt; shift
fi
build="$(cd "${1:-$root/build-k-cuda}" && pwd)"
pack="${2:-$root/.device-run}"
log() { echo "[grainlab:cuda-pack] $*" >&2; }
[ -f "$build/CMakeCache.txt" ] || { log "$build is not a CMake build folder"; exit 1; }
grep -q '^GRAINLAB_ENABLE_CUDA:BOOL=ON' "$build/CMakeCache.txt" ||
  { log "$build is not a CUDA build (GRAINLAB_ENABLE_CUDA is not ON)"; exit 1; }

# The source folder the build was configured from (its CTest files name it).
src="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")"
[ -n "$src" ] || src="$root"

stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage/build" "$stage/lib"
exes=()
candidates=("$build"/bin/grainlab "$build"/tests/test_*_cuda "$build"/bench/bench_*)
[ "$name" = baseline ] && candidates=("$build"/bench/bench_*)
for f in "${candidates[@]}"; do
  [ -x "$f" ] && [ -f "$f" ] && exes+=("$f")
done
[ "${#exes[@]}" -gt 0 ] || { log "no executables in $build"; exit 1; }
for f in "${exes[@]}"; do
  rel="${f#"$build"/}"
  mkdir -p "$stage/build/$(dirname "$rel")"
  strip --strip-unneeded -o "$stage/build/$rel" "$f"
done
# CTest files (every folder, so that ctest's subdirs() resolve) and the test inputs the
# configure step wrote into the build folder.
(cd "$build" && find . -name CTestTestfile.cmake -print0 | xargs -0 -I{} cp --parents {} "$stage/build/")
(cd "$build" && find tests -maxdepth 1 -type f \( -name '*.toml' -o -name '*.json' -o -name '*.txt' \) \
  -print0 | xargs -0 -r -I{} cp --parents {} "$stage/build/")
# Shared libraries.
for f in "${exes[@]}"; do ldd "$f"; done | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | sort -u |
  while read -r name path; do
    case "$name" in
      libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|libresolv.so*|ld-linux*|libstdc++.so*|libgcc_s.so*|libcudart.so*) ;;
      *) cp -L "$path" "$stage/lib/$name" ;;
    esac
  done
{
  echo "commit $(git -C "$src" rev-parse HEAD 2>/dev/null || echo unknown)$(git -C "$src" diff --quiet 2>/dev/null || echo ' (with uncommitted changes)') of $src"
  echo "build_dir $build"
  echo "source_dir $src"
  echo "packed $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname)"
  (cd "$stage" && find build lib -type f -printf '%s %p\n' | sort -k2)
} > "$stage/manifest.txt"
mkdir -p "$pack"
[ "$name" = baseline ] && rm -rf "$stage/lib" && mkdir "$stage/lib"
tmp="$pack/$name.tar.xz.tmp"
tar -C "$stage" -cf - manifest.txt build lib | xz -T0 -6 > "$tmp"
mv "$tmp" "$pack/$name.tar.xz"
cp "$stage/manifest.txt" "$pack/$manifest"
log "$(ls -l "$pack/$name.tar.xz" | awk '{print $5}') bytes: ${#exes[@]} executables, $(ls "$stage/lib" | wc -l) libraries -> $pack/$name.tar.xz"
