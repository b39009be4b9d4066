#!/usr/bin/env bash
# \brief Grain-morphology demo (the main job until the DEM lab lands):
#   1. a library of 200 sand-like grains (d_eq 1 mm, 40 cells per diameter, 500 nodes),
#   2. its descriptor table and summary (text and JSON),
#   3. surfaces of 16 grains for ParaView (VTK) and Blender (OBJ), and a PNG render.
#
#   examples/morphology_demo.sh OUTPUT_FOLDER      ($GRAINLAB: the grainlab program)
set -euo pipefail
out="${1:?usage: morphology_demo.sh OUTPUT_FOLDER}"
gl="${GRAINLAB:-grainlab}"
mkdir -p "$out"
t0=$(date +%s)
echo "== 1/3 generating 200 sand-like grains"
"$gl" grains generate --kind sand --count 200 --seed 2020 --diameter 1e-3 --diameter-std 1e-4 \
  --elongation 0.75 --elongation-std 0.08 --flatness 0.75 --flatness-std 0.08 \
  --irregularity 0.12 --roughness 0.02 --cells-per-diameter 40 --nodes 500 -o "$out/sand.h5"
echo "== 2/3 descriptors"
"$gl" grains info "$out/sand.h5" | tee "$out/sand_info.txt" | tail -n 12
"$gl" grains info "$out/sand.h5" --json > "$out/sand_info.json"
echo "== 3/3 surfaces and render"
"$gl" grains export "$out/sand.h5" --ids 0-15 --format vtk -o "$out/sand_surfaces.vtk"
"$gl" grains export "$out/sand.h5" --ids 0-15 --format obj -o "$out/sand_surfaces.obj"
"$gl" grains export "$out/sand.h5" --ids 0-15 --format png --width 1200 -o "$out/sand_grains.png"
echo "demo finished in $(( $(date +%s) - t0 )) s; outputs in $out:"
ls -l "$out"
