#!/usr/bin/env bash
# Data-driven plate with a hole: generate linear elastic data on a regular strain grid,
# solve, and leave ParaView files, CSV tables and PNG plots in ./output.
#   GRAINLAB=path/to/grainlab ./run.sh [points-per-dimension]
set -euo pipefail
cd "$(dirname "$0")"
GRAINLAB=${GRAINLAB:-grainlab}
N=${1:-21}
# The grid spans the strain range of the plate's FEM solution (eps11, eps22, sqrt2*eps12)
# with a margin; sigma = C eps with E = 100 MPa, nu = 0.3.
"$GRAINLAB" dd generate elastic -o data.h5 --young 100e6 --poisson 0.3 \
  --components 0,1,5 --lo 0.0,-0.015,-0.016 --hi 0.034,0.003,0.004 --points "$N"
"$GRAINLAB" dd info data.h5
"$GRAINLAB" dd solve recipe.toml
echo "open output/solution.pvd in ParaView; see output/steps.csv (rms_strain, rms_stress) and output/convergence.png"
