#!/usr/bin/env bash
# Micropolar data-driven plate with a hole: generate micropolar data on a uniform grid over
# the plane-stress (sigma, mu) subspace, solve, and leave ParaView files (displacement,
# microrotation, stress, couple stress, strain, curvature, data ids), CSV tables and PNG
# plots in ./output.
#   GRAINLAB=path/to/grainlab ./run.sh [points-per-dimension]
set -euo pipefail
cd "$(dirname "$0")"
GRAINLAB=${GRAINLAB:-grainlab}
N=${1:-5}
# The grid spans the range of the classical solution's (sigma11, sigma12, sigma21, sigma22
# [Pa], mu31, mu32 [Pa m]) on this mesh (bench_micropolar's box), rounded outwards;
# strains and curvatures from the plane-stress micropolar law of the recipe's [reference].
"$GRAINLAB" dd generate micropolar -o data.h5 --plane stress \
  --lambda 1e9 --mu 1e9 --kappa 0.5e9 --beta 0.5e7 --gamma 0.5e7 \
  --lo 2.0e5,-8.2e5,-8.2e5,2.0e5,-480,-480 --hi 2.01e6,-1.0e3,-1.0e3,2.01e6,480,480 --points "$N"
"$GRAINLAB" dd info data.h5
"$GRAINLAB" dd solve recipe.toml
echo "open output/solution.pvd in ParaView; see output/steps.csv (rms_strain = RMS_W, rms_stress = RMS_W*) and output/convergence.png"
