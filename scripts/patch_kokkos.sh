#!/usr/bin/env bash
# \brief Apply grainlab's patches to a Kokkos 3.4.1 source folder, idempotently.
# Usage: scripts/patch_kokkos.sh <kokkos-source>
#
# Each patch replaces one exact piece of Kokkos' text and leaves a marker
# ("grainlab-patch: <name>") in what it writes. A patch whose marker is present is
# skipped, so re-running is a no-op; a patch that finds neither its marker nor the
# text it expects stops with an error naming the file (the source is not the
# Kokkos 3.4.1 this script was written for). Needs bash and python3, not git.
#
# The CUDA-13 patches (docs/cuda.md explains each):
#   cuda13-default-arch  bin/nvcc_wrapper: default -arch sm_35 -> sm_75 (nvcc 13
#                        rejects everything below sm_75); NVCC_WRAPPER_DEFAULT_ARCH
#                        overrides it.
#   cuda13-half          Cuda/Kokkos_Cuda_Half.hpp does not compile against CUDA
#                        13's cuda_fp16.h: Kokkos' CUDA half_t is disabled for
#                        CUDA >= 13, so half_t falls back to float (grainlab does
#                        not use half precision).
#   cuda13-prefetch      Cuda/Kokkos_CudaSpace.cpp: cudaMemPrefetchAsync takes a
#                        cudaMemLocation and flags in CUDA 13.
#   hopper90-*           Kokkos 3.4 knows no Hopper: adds Kokkos_ARCH_HOPPER90
#                        (-arch=sm_90), the shared-memory table entry for compute
#                        capability 9.0, and relaxes Kokkos::Cuda::initialize's
#                        check so that code built for an older architecture of
#                        another major version (e.g. AMPERE80, run through PTX JIT)
#                        starts on a newer device instead of aborting.
# Every change is inside CUDA-only code or guarded by CUDA_VERSION, so Serial and
# OpenMP builds compile exactly what they compiled before.
set -euo pipefail
k="${1:?usage: patch_kokkos.sh <kokkos-source>}"
[ -f "$k/CMakeLists.txt" ] || { echo "patch_kokkos: $k is not a Kokkos source folder" >&2; exit 1; }
log() { echo "[grainlab:kokkos] $*" >&2; }

# Kokkos' CMake adds example/ and benchmarks/ unconditionally in some paths.
mkdir -p "$k/example" "$k/benchmarks"
[ -f "$k/example/CMakeLists.txt" ] || : > "$k/example/CMakeLists.txt"
[ -f "$k/benchmarks/CMakeLists.txt" ] || : > "$k/benchmarks/CMakeLists.txt"

command -v python3 >/dev/null 2>&1 || { echo "patch_kokkos: python3 is needed to patch $k" >&2; exit 1; }

python3 - "$k" <<'PY'
import os
import sys

root = sys.argv[1]
applied = []


def patch(rel, name, old, new):
    """Replace the single occurrence of `old` in root/rel by `new` (which holds the marker)."""
    marker = "grainlab-patch: " + name
    assert marker in new, name
    path = os.path.join(root, rel)
    if not os.path.isfile(path):
        sys.exit(f"patch_kokkos: {path} not found (patch {name})")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if marker in text:
        return
    count = text.count(old)
    if count != 1:
        sys.exit(f"patch_kokkos: patch {name}: expected text found {count} times in {path} "
                 "(neither applied nor Kokkos 3.4.1's original)")
    text = text.replace(old, new)
    tmp = path + ".grainlab-tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.chmod(tmp, os.stat(path).st_mode)
    os.replace(tmp, path)
    applied.append(name)


# (a) nvcc 13 supports compute capability 7.5 and newer only.
patch("bin/nvcc_wrapper", "cuda13-default-arch",
      'default_arch="sm_35"\n',
      '# grainlab-patch: cuda13-default-arch (nvcc 13 rejects sm_35 .. sm_72)\n'
      'default_arch="${NVCC_WRAPPER_DEFAULT_ARCH:-sm_75}"\n')

# (b) CUDA 13's cuda_fp16.h breaks Kokkos 3.4's __half wrapper: use the float fallback.
patch("core/src/Cuda/Kokkos_Cuda_Half.hpp", "cuda13-half",
      "#if !(defined(KOKKOS_COMPILER_CLANG) && KOKKOS_COMPILER_CLANG < 900) && \\\n"
      "    !(defined(KOKKOS_ARCH_KEPLER) || defined(KOKKOS_ARCH_MAXWELL50) ||  \\\n"
      "      defined(KOKKOS_ARCH_MAXWELL52))\n",
      "// grainlab-patch: cuda13-half (CUDA >= 13: half_t falls back to float)\n"
      "#if !(defined(KOKKOS_COMPILER_CLANG) && KOKKOS_COMPILER_CLANG < 900) && \\\n"
      "    !(defined(KOKKOS_ARCH_KEPLER) || defined(KOKKOS_ARCH_MAXWELL50) ||  \\\n"
      "      defined(KOKKOS_ARCH_MAXWELL52)) &&                               \\\n"
      "    !(defined(CUDA_VERSION) && CUDA_VERSION >= 13000)\n")

# (c) CUDA 13: cudaMemPrefetchAsync(ptr, bytes, cudaMemLocation, flags, stream).
patch("core/src/Cuda/Kokkos_CudaSpace.cpp", "cuda13-prefetch",
      "    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),\n"
      "                                        space.cuda_stream()));\n",
      "    // grainlab-patch: cuda13-prefetch\n"
      "#if CUDA_VERSION >= 13000\n"
      "    cudaMemLocation location{};\n"
      "    location.type = cudaMemLocationTypeDevice;\n"
      "    location.id   = space.cuda_device();\n"
      "    CUDA_SAFE_CALL(\n"
      "        cudaMemPrefetchAsync(ptr, bytes, location, 0, space.cuda_stream()));\n"
      "#else\n"
      "    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),\n"
      "                                        space.cuda_stream()));\n"
      "#endif\n")

# (d) Hopper: architecture option, flag, config macros.
patch("cmake/kokkos_arch.cmake", "hopper90-option",
      'KOKKOS_ARCH_OPTION(AMPERE86        GPU  "NVIDIA Ampere generation CC 8.6")\n',
      'KOKKOS_ARCH_OPTION(AMPERE86        GPU  "NVIDIA Ampere generation CC 8.6")\n'
      '# grainlab-patch: hopper90-option\n'
      'KOKKOS_ARCH_OPTION(HOPPER90        GPU  "NVIDIA Hopper generation CC 9.0")\n')
patch("cmake/kokkos_arch.cmake", "hopper90-flag",
      "CHECK_CUDA_ARCH(AMPERE86  sm_86)\n",
      "CHECK_CUDA_ARCH(AMPERE86  sm_86)\n"
      "# grainlab-patch: hopper90-flag\n"
      "CHECK_CUDA_ARCH(HOPPER90  sm_90)\n")
patch("cmake/kokkos_arch.cmake", "hopper90-family",
      "  IF (KOKKOS_ARCH_AMPERE80 OR KOKKOS_ARCH_AMPERE86)\n"
      "    SET(KOKKOS_ARCH_AMPERE ON)\n"
      "  ENDIF()\n",
      "  IF (KOKKOS_ARCH_AMPERE80 OR KOKKOS_ARCH_AMPERE86)\n"
      "    SET(KOKKOS_ARCH_AMPERE ON)\n"
      "  ENDIF()\n"
      "  # grainlab-patch: hopper90-family\n"
      "  IF (KOKKOS_ARCH_HOPPER90)\n"
      "    SET(KOKKOS_ARCH_HOPPER ON)\n"
      "  ENDIF()\n")
patch("cmake/KokkosCore_config.h.in", "hopper90-config",
      "#cmakedefine KOKKOS_ARCH_AMPERE86\n",
      "#cmakedefine KOKKOS_ARCH_AMPERE86\n"
      "/* grainlab-patch: hopper90-config */\n"
      "#cmakedefine KOKKOS_ARCH_HOPPER\n"
      "#cmakedefine KOKKOS_ARCH_HOPPER90\n")
# Only reached with an experimental DesiredOccupancy policy; 9.0 would otherwise throw.
patch("core/src/Cuda/Kokkos_Cuda_BlockSize_Deduction.hpp", "hopper90-shmem",
      "      case 80:\n"
      "      case 86: return 8;\n",
      "      case 80:\n"
      "      case 86:\n"
      "      case 90: return 8;  // grainlab-patch: hopper90-shmem\n")
# Code compiled for compute capability X runs on any device >= X when PTX is embedded
# (nvcc -arch=sm_XX embeds it); the query kernel having run at all proves it loaded.
patch("core/src/Cuda/Kokkos_Cuda_Instance.cpp", "hopper90-arch-check",
      "    if (compiled_major != cudaProp.major || compiled_minor > cudaProp.minor) {\n",
      "    // grainlab-patch: hopper90-arch-check (older major: PTX JIT is fine)\n"
      "    if (compiled_major > cudaProp.major ||\n"
      "        (compiled_major == cudaProp.major && compiled_minor > cudaProp.minor)) {\n")

if applied:
    print("[grainlab:kokkos] applied patches to %s: %s" % (root, " ".join(applied)), file=sys.stderr)
PY
