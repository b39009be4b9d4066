#!/usr/bin/env bash
# \brief Unpack the Debian packages packed by scripts/device_pack.sh into a prefix on a
#        machine with no network and no package manager, and make the prefix usable.
#
# Usage: scripts/device_setup.sh [--prefix DIR] [--debs DIR]
#   --prefix  where to unpack (default: $GRAINLAB_DEPS_PREFIX or /tmp/grainlab-deps)
#   --debs    the .deb files (default: <repo>/.device/debs)
# Writes into the prefix:
#   grainlab-deps.cmake  initial CMake cache (cmake -C) that points find_package at it
#   env.sh               to source before building or running (LD_LIBRARY_PATH)
#   runtime-lib/         links to the packed shared libraries this machine lacks
# Then: scripts/build_cuda.sh --prefix DIR (it reads both files). Re-running unpacks
# afresh. Nothing outside the prefix is touched.
#
# Fix-ups, since dpkg -x runs no maintainer scripts and the packages assume /usr:
#  - absolute symbolic links (e.g. libz.so -> /lib/x86_64-linux-gnu/libz.so.1.2.13)
#    are re-pointed into the prefix;
#  - the update-alternatives links of OpenBLAS (libblas.so.3, liblapack.so.3,
#    libopenblas.so.0 and their -dev .so names) are created;
#  - hard-coded /usr paths in CMake package files (faiss-targets.cmake links
#    /usr/lib/x86_64-linux-gnu/libblas.so; OpenBLASConfig.cmake) are rewritten;
#  - FAISS 1.7.3's headers get the #include <cstdint> that g++ 13 needs;
#  - HDF5 is Debian's "serial" flavour: headers in usr/include/hdf5/serial, library
#    usr/lib/x86_64-linux-gnu/hdf5/serial/libhdf5.so; both are named in the cache
#    file, so CMake's FindHDF5 needs no h5cc wrapper (not packed: its paths are /usr).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${GRAINLAB_DEPS_PREFIX:-/tmp/grainlab-deps}"
debs="$root/.device/debs"
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) prefix="${2:?--prefix needs a folder}"; shift 2 ;;
    --debs) debs="${2:?--debs needs a folder}"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "device_setup: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
log() { echo "[grainlab:device-setup] $*" >&2; }
multiarch=x86_64-linux-gnu

shopt -s nullglob
pkgs=("$debs"/*.deb)
[ ${#pkgs[@]} -gt 0 ] || { log "no .deb files in $debs: run scripts/device_pack.sh on a Debian 12 machine first"; exit 1; }
# Only an empty folder or one this script made before: the prefix is wiped and refilled.
if [ -d "$prefix" ] && [ -n "$(ls -A "$prefix")" ] && [ ! -f "$prefix/.grainlab-deps-prefix" ]; then
  log "refusing to unpack into $prefix: it is not empty and was not made by device_setup.sh"; exit 1
fi
mkdir -p "$prefix"
prefix="$(cd "$prefix" && pwd)"
[ "$prefix" != / ] || { log "refusing to use / as the prefix"; exit 1; }
touch "$prefix/.grainlab-deps-prefix"

log "unpacking ${#pkgs[@]} packages into $prefix"
rm -rf "${prefix:?}/usr" "${prefix:?}/lib" "${prefix:?}/etc" "${prefix:?}/runtime-lib"
for deb in "${pkgs[@]}"; do
  if command -v dpkg >/dev/null 2>&1; then
    dpkg -x "$deb" "$prefix"
  else
    # dpkg-less fallback: a .deb is an ar archive holding data.tar.{xz,zst,gz}
    member=$(ar t "$deb" | grep '^data\.tar')
    case "$member" in
      *.xz) ar p "$deb" "$member" | tar -xJ -C "$prefix" ;;
      *.zst) ar p "$deb" "$member" | zstd -dc | tar -x -C "$prefix" ;;
      *.gz) ar p "$deb" "$member" | tar -xz -C "$prefix" ;;
      *) log "cannot unpack $deb (member '$member')"; exit 1 ;;
    esac
  fi
done

# 1. Absolute links point at this machine's /usr: re-point them into the prefix.
while IFS= read -r -d '' link; do
  target="$(readlink "$link")"
  ln -sfn "$prefix$target" "$link"
done < <(find "$prefix" -type l -lname '/*' -print0)

# 2. OpenBLAS (pthread flavour) as the BLAS/LAPACK of the prefix, as update-alternatives would.
libdir="$prefix/usr/lib/$multiarch"
for name in libblas.so.3 liblapack.so.3 libopenblas.so.0 libblas.so liblapack.so libopenblas.so; do
  [ -e "$libdir/openblas-pthread/$name" ] || { log "OpenBLAS file openblas-pthread/$name missing from the packages"; exit 1; }
  ln -sfn "openblas-pthread/$name" "$libdir/$name"
done

# 3. CMake package files with /usr baked in. The pattern only matches /usr right after
#    a quote, blank, ';' or '(' so that a second run does not prefix twice.
while IFS= read -r -d '' f; do
  sed -i -E "s#([\"' ;(])/usr/#\\1$prefix/usr/#g" "$f"
done < <(find "$prefix/usr" -name '*.cmake' -type f -print0)

# 3b. FAISS 1.7.3's headers use uint8_t/int64_t without including <cstdint>; g++ 13's
#     libstdc++ no longer includes it transitively ("identifier uint8_t is undefined").
marker='// grainlab: device_setup.sh, FAISS 1.7.3 headers need <cstdint> with g++ >= 13'
while IFS= read -r -d '' h; do
  grep -qF "$marker" "$h" || sed -i "1i #include <cstdint>  $marker" "$h"
done < <(find "$prefix/usr/include/faiss" -name '*.h' -type f -print0)

# 4. Shared libraries this machine lacks: expose those alone, so that the system's own
#    libraries (newer, and shared with everything else) are never shadowed.
mkdir -p "$prefix/runtime-lib"
have="$(ldconfig -p 2>/dev/null | awk '{print $1}' | sort -u)"
exposed=()
for dir in "$prefix/lib/$multiarch" "$libdir" "$libdir/openblas-pthread" "$libdir/hdf5/serial"; do
  [ -d "$dir" ] || continue
  for so in "$dir"/lib*.so.[0-9]*; do
    name="$(basename "$so")"
    if ! grep -qxF "$name" <<<"$have" && [ ! -e "$prefix/runtime-lib/$name" ]; then
      ln -s "$so" "$prefix/runtime-lib/$name"
      exposed+=("$name")
    fi
  done
done
log "exposed ${#exposed[@]} library names this machine lacks: ${exposed[*]:-none}"

# 5. Files the build reads.
cat > "$prefix/env.sh" <<ENV
# grainlab dependency prefix (written by scripts/device_setup.sh); source before building or running.
export GRAINLAB_DEPS_PREFIX="$prefix"
export LD_LIBRARY_PATH="$prefix/runtime-lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
ENV
cat > "$prefix/grainlab-deps.cmake" <<CACHE
# Initial cache (cmake -C) for a grainlab build against $prefix (scripts/device_setup.sh).
set(CMAKE_PREFIX_PATH "$prefix/usr" CACHE STRING "grainlab dependency prefix")
set(CMAKE_LIBRARY_ARCHITECTURE "$multiarch" CACHE STRING "")
set(HDF5_NO_FIND_PACKAGE_CONFIG_FILE ON CACHE BOOL "")
set(HDF5_C_COMPILER_EXECUTABLE "" CACHE FILEPATH "h5cc is not used: the packed one has /usr baked in")
set(HDF5_C_INCLUDE_DIR "$prefix/usr/include/hdf5/serial" CACHE PATH "")
set(HDF5_hdf5_LIBRARY_RELEASE "$libdir/hdf5/serial/libhdf5.so" CACHE FILEPATH "")
set(BLAS_openblas_LIBRARY "$libdir/libopenblas.so" CACHE FILEPATH "")
set(ZLIB_INCLUDE_DIR "$prefix/usr/include" CACHE PATH "")
set(ZLIB_LIBRARY_RELEASE "$libdir/libz.so" CACHE FILEPATH "")
CACHE

# 6. Check that the libraries grainlab links resolve all their dependencies here.
# shellcheck disable=SC1091
. "$prefix/env.sh"
bad=0
for so in "$libdir/hdf5/serial/libhdf5.so" "$libdir/libopenblas.so.0" "$libdir/libbenchmark.so.1" \
          "$libdir/libblas.so.3" "$libdir/liblapack.so.3"; do
  missing="$(ldd "$so" 2>&1 | grep 'not found' || true)"
  if [ -n "$missing" ]; then
    log "ERROR: $so has unresolved dependencies on this machine:"; echo "$missing" >&2; bad=1
  fi
done
for f in "$prefix/usr/include/hdf5/serial/hdf5.h" "$prefix/usr/include/eigen3/Eigen/Core" \
         "$libdir/cmake/faiss/faiss-config.cmake" "$libdir/cmake/GTest/GTestConfig.cmake"; do
  [ -e "$f" ] || { log "ERROR: $f missing after unpacking"; bad=1; }
done
[ "$bad" = 0 ] || exit 1
log "prefix ready: $prefix (cmake -C $prefix/grainlab-deps.cmake; . $prefix/env.sh)"
