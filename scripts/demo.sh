#!/usr/bin/env bash
# \brief Set up and build grainlab, then run the main job on the bundled default input.
#
#   scripts/demo.sh [output folder]     (default: out/demo)
#
# Main job: the in-silico triaxial test of examples/triaxial_demo.toml (a few hundred
# sand-like grains pluviated, consolidated to 100 kPa, drained triaxial compression to
# 10% axial strain) with `grainlab run`; the run folder gets the time series, the
# plots (plots/*.png), ParaView snapshots (snapshots/series.xdmf), checkpoints and a
# summary (summary.txt). The grain-morphology demo is examples/morphology_demo.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/demo}"
"$root/scripts/setup.sh"
grainlab="${GRAINLAB_BUILD_DIR:-$root/build}/bin/grainlab"
exec "$grainlab" run "$root/examples/triaxial_demo.toml" --out "$out"
