#!/usr/bin/env bash
# \brief Fetch the Kokkos 3.4.1 source from Debian's trilinos source package into
#        grainlab's cache (outside any build tree) and apply grainlab's patches.
#
# Usage: scripts/fetch_kokkos.sh            prints the cached Kokkos source folder
# Env:   GRAINLAB_CACHE  cache root (default: ${XDG_CACHE_HOME:-$HOME/.cache}/grainlab)
#
# Only packages/kokkos is extracted from the 166 MB orig tarball; the tarball is
# deleted afterwards. Re-running is a no-op once the cache is complete.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="${GRAINLAB_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/grainlab}"
dest="$cache/kokkos-3.4.1"
log() { echo "[grainlab:kokkos] $*" >&2; }

if [ -f "$dest/.grainlab-complete" ]; then
  "$here/patch_kokkos.sh" "$dest" >&2
  echo "$dest"; exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  log "apt-get not found: put the Kokkos 3.4.1 source in $dest or pass -DKokkos_ROOT=<install with OpenMP or CUDA>"
  exit 1
fi

srcfile=/etc/apt/sources.list.d/grainlab-deb-src.sources
if ! apt-get source --print-uris trilinos >/dev/null 2>&1; then
  if [ "$(id -u)" != 0 ]; then
    log "no deb-src entry for Debian's archive; as root, run: $0 (it writes $srcfile)"
    exit 1
  fi
  log "adding a deb-src entry in $srcfile (debian.sources is left untouched)"
  suite="$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")"
  cat > "$srcfile" <<SRC
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: $suite
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  apt-get update -qq
fi

work="$cache/.download"
rm -rf "$work"; mkdir -p "$work"
cd "$work"
log "downloading trilinos source package (about 166 MB) into $work"
apt-get source --download-only -qq trilinos >/dev/null
orig=$(ls trilinos_*.orig.tar.* | head -n 1)
log "extracting packages/kokkos from $orig"
tar -xzf "$orig" --wildcards '*/packages/kokkos/*'
top=$(ls -d */ | head -n 1)
rm -rf "$dest.tmp"; mv "${top}packages/kokkos" "$dest.tmp"
grep -q 'KOKKOS_VERSION_MAJOR 3\|Kokkos_VERSION_MAJOR 3' "$dest.tmp/CMakeLists.txt" || { log "unexpected Kokkos version in $orig"; exit 1; }
touch "$dest.tmp/.grainlab-complete"
rm -rf "$dest"; mv "$dest.tmp" "$dest"
cd "$cache"; rm -rf "$work"
"$here/patch_kokkos.sh" "$dest" >&2
log "Kokkos source ready in $dest"
echo "$dest"
