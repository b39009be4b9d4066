#!/usr/bin/env bash
# \brief Pack what a CUDA build of grainlab needs on a machine with no network and no
#        package manager (the accelerator machine, docs/cuda.md) into .device/.
#
# Usage (on a Debian 12 machine with apt): scripts/device_pack.sh
#   .device/debs/          the Debian packages of grainlab's dependencies (headers,
#                          CMake configs, static and shared libraries) and the
#                          run-time closure of their shared libraries
#   .device/kokkos-3.4.1/  the patched Kokkos 3.4.1 source (no .git)
# Then, on the other machine: scripts/device_setup.sh and scripts/build_cuda.sh
# (docs/cuda.md). .device/ is git-ignored; it must stay under 60 MiB because the
# device tool carries at most 64 MiB of ignored paths. Re-running replaces both.
#
# Env: GRAINLAB_DEVICE_DIR  output folder (default: <repo>/.device)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${GRAINLAB_DEVICE_DIR:-$root/.device}"
log() { echo "[grainlab:device-pack] $*" >&2; }
limit_mib=60

command -v apt-get >/dev/null 2>&1 || { log "apt-get not found: run this on a Debian 12 machine"; exit 1; }

# Development packages: taken as they are (their own -dev dependencies, such as
# libcurl4-openssl-dev for HDF5's static link line, are not needed for a shared link).
dev_packages=(libeigen3-dev libhdf5-dev libfaiss-dev libopenblas-dev libopenblas-pthread-dev
              libgtest-dev googletest libbenchmark-dev libcli11-dev libtoml11-dev
              nlohmann-json3-dev zlib1g-dev libaec-dev)
# Shared libraries those link against: taken with their whole run-time closure.
runtime_roots=(libhdf5-103-1 libopenblas0 libopenblas0-pthread libbenchmark1debian zlib1g
               libsz2 libaec0 libgfortran5)
# Provided by every glibc/g++ system and never to be shadowed (device_setup.sh
# exposes only libraries the target machine lacks, but these are not even packed).
base_packages=(libc6 libgcc-s1 libstdc++6 gcc-12-base libgomp1 libcrypt1 debconf perl-base dpkg
               tar libselinux1 libpcre2-8-0)

log "resolving the run-time closure of ${runtime_roots[*]}"
mapfile -t closure < <(python3 - "${#base_packages[@]}" "${base_packages[@]}" "${runtime_roots[@]}" <<'PY'
import re
import subprocess
import sys

n_base = int(sys.argv[1])
base = set(sys.argv[2:2 + n_base])
roots = sys.argv[2 + n_base:]
shown = {}


def show(pkg):
    if pkg not in shown:
        r = subprocess.run(["apt-cache", "show", "--no-all-versions", pkg],
                           capture_output=True, text=True)
        shown[pkg] = r.stdout if r.returncode == 0 and r.stdout.strip() else None
    return shown[pkg]


def depends(pkg):
    """First installable alternative of each Depends / Pre-Depends group."""
    out = []
    for line in show(pkg).splitlines():
        m = re.match(r"^(Depends|Pre-Depends): (.*)", line)
        if not m:
            continue
        for group in m.group(2).split(","):
            for alt in group.split("|"):
                name = re.sub(r"\(.*?\)|:any", "", alt).strip()
                if show(name) is not None:
                    out.append(name)
                    break
    return out


seen, todo = set(), list(roots)
while todo:
    p = todo.pop()
    if p in seen or p in base:
        continue
    if show(p) is None:
        sys.exit(f"device_pack: package {p} is unknown to apt-cache")
    seen.add(p)
    todo.extend(depends(p))
print("\n".join(sorted(seen)))
PY
)

mkdir -p "$out"
rm -rf "$out/debs.tmp"; mkdir -p "$out/debs.tmp"
mapfile -t all < <(printf '%s\n' "${dev_packages[@]}" "${closure[@]}" | sort -u)
log "downloading ${#all[@]} packages"
(cd "$out/debs.tmp" && apt-get download -qq "${all[@]}" >/dev/null)
printf '%s\n' "${all[@]}" > "$out/debs.tmp/PACKAGES"
rm -rf "$out/debs"; mv "$out/debs.tmp" "$out/debs"

# The patched Kokkos source, without the .git a developer may keep in the cache.
ksrc="${GRAINLAB_KOKKOS_SOURCE:-$("$root/scripts/fetch_kokkos.sh")}"
"$root/scripts/patch_kokkos.sh" "$ksrc"
log "copying the patched Kokkos source from $ksrc"
rm -rf "$out/kokkos-3.4.1.tmp"; mkdir -p "$out/kokkos-3.4.1.tmp"
tar -C "$ksrc" --exclude=.git -cf - . | tar -C "$out/kokkos-3.4.1.tmp" -xf -
rm -rf "$out/kokkos-3.4.1"; mv "$out/kokkos-3.4.1.tmp" "$out/kokkos-3.4.1"

size_kib=$(du -sk "$out" | cut -f1)
log "$out holds $(( size_kib / 1024 )) MiB ($(find "$out/debs" -name "*.deb" | wc -l) .deb files + Kokkos source)"
if [ "$size_kib" -gt $(( limit_mib * 1024 )) ]; then
  log "ERROR: $out is over $limit_mib MiB; the device tool carries at most 64 MiB"
  exit 1
fi
