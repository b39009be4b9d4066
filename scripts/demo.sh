#!/usr/bin/env bash
# \brief Set up and build grainlab, then run the main job on the bundled default input.
#
#   scripts/demo.sh [output folder]     (default: out/demo)
#
# Current main job: the grain-morphology demo (examples/morphology_demo.sh):
# a library of sand-like grains, their descriptors, surface meshes for ParaView
# and a rendered PNG.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/demo}"
"$root/scripts/setup.sh"
export GRAINLAB="${GRAINLAB_BUILD_DIR:-$root/build}/host/cli/grainlab"
exec "$root/examples/morphology_demo.sh" "$out"
