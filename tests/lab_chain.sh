#!/usr/bin/env bash
# \brief lab_chain.sh GRAINLAB RECIPE WORKDIR: `grainlab run` end to end on a small recipe,
#        then `grainlab sample` of its run folder, then a second recipe that starts from
#        the first run's consolidation checkpoint. Checks the run folder's files, the
#        manifest, and that the continued run starts exactly where the first left off.
set -euo pipefail
grainlab="$1"; recipe="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
run="$work/run"
"$grainlab" run "$recipe" --out "$run" --quiet | tee "$work/run.log"
for f in manifest.json recipe.toml timeseries.csv timeseries.h5 material_data.h5 summary.txt \
         snapshots/series.xdmf plots/q_over_p.png plots/volumetric_strain.png plots/stress_path.png \
         plots/void_ratio.png checkpoints/1_insertion.h5 checkpoints/2_consolidation.h5 checkpoints/3_compression.h5; do
  [ -s "$run/$f" ] || { echo "lab_chain: missing or empty $run/$f"; exit 1; }
done
grep -q '"status": "completed"' "$run/manifest.json" || { echo "lab_chain: manifest status is not completed"; exit 1; }
grep -q '"peak_friction_angle_deg"' "$run/manifest.json" || { echo "lab_chain: no triaxial figures"; exit 1; }
# One strain convention (extension positive) in the manifest and the time series: the
# triaxial stage's final volumetric strain is the stage's last eps_v row, its peak axial
# strain one of the stage's eps_zz rows (both negative in compression).
python3 - "$run" << 'PY' || { echo "lab_chain: manifest strains differ from the time series"; exit 1; }
import csv, json, sys
run = sys.argv[1]
t = json.load(open(run + "/manifest.json"))["triaxial"][0]
rows = [r for r in csv.DictReader(open(run + "/timeseries.csv")) if r["stage"] == t["stage"]]
ev, ez = float(rows[-1]["eps_v"]), [float(r["eps_zz"]) for r in rows]
assert abs(t["final_volumetric_strain"] - ev) <= 1e-12 * max(1.0, abs(ev)), (t["final_volumetric_strain"], ev)
assert t["peak_axial_strain"] < 0 and min(abs(t["peak_axial_strain"] - z) for z in ez) <= 1e-12, t["peak_axial_strain"]
assert t["min_volumetric_strain"] <= 0 and t["min_volumetric_strain"] <= ev + 1e-15
PY
# Homogenized data per region from the stored states.
"$grainlab" sample "$run" --regions boxes:2x2x2 -o "$work/boxes.h5" | tee "$work/sample.log"
grep -q "8 regions x 3 states" "$work/sample.log" || { echo "lab_chain: unexpected sample output"; exit 1; }
"$grainlab" sample "$run/checkpoints/2_consolidation.h5" "$run/checkpoints/3_compression.h5" \
  --regions gauss:1x1x1 -o "$work/gauss.h5" | grep -q "8 regions x 2 states"
# A second recipe from the consolidation checkpoint: the same compression again.
cat > "$work/continue.toml" <<TOML
version = 1
[run]
name = "continued"
start = "run/checkpoints/2_consolidation.h5"
[[stage]]
type = "triaxial"
name = "compression"
axial_strain = 0.01
lateral_pressure = 50e3
inertial_number = 1e-2
TOML
"$grainlab" run "$work/continue.toml" --out "$work/continued" --quiet | tee "$work/continue.log"
# Same state, same stage: the compression's last time-series row is identical on host
# backends (bitwise reproducible). A device build (CUDA) adds pair forces to the grains with
# atomics, whose order varies from run to run (kernels/ForceAccumulationTraits.hpp), so two
# runs of the same stage differ by round-off grown over the stage's 551 steps: there every
# number must agree to a relative 1e-8 (on the CUDA backend the largest difference is
# 1.6e-10, in the smallest column, a kinetic energy ratio of 8e-9; most agree to 1e-13) and the
# non-numeric fields exactly.
a="$(grep '^compression,' "$run/timeseries.csv" | tail -1)"
b="$(grep '^compression,' "$work/continued/timeseries.csv" | tail -1)"
if "$grainlab" --version | grep -q '^Kokkos .*backends:.*Cuda'; then
  awk -v a="$a" -v b="$b" 'BEGIN {
    n = split(a, x, ","); m = split(b, y, ",");
    if (n != m) exit 1;
    for (i = 1; i <= n; ++i) {
      if (x[i] == y[i]) continue;
      if (x[i] !~ /^[-+0-9.eE]+$/ || y[i] !~ /^[-+0-9.eE]+$/) exit 1;
      d = x[i] - y[i]; if (d < 0) d = -d;
      s = (x[i] < 0 ? -x[i] : x[i]); t = (y[i] < 0 ? -y[i] : y[i]); if (t > s) s = t;
      if (d > 1e-8 * s) { printf "column %d: %s against %s\n", i, x[i], y[i]; exit 1 }
    }
  }' || { echo "lab_chain: continued run differs by more than a relative 1e-8 (device build):"; echo "$a"; echo "$b"; exit 1; }
else
  [ "$a" = "$b" ] || { echo "lab_chain: continued run differs:"; echo "$a"; echo "$b"; exit 1; }
fi
echo "lab_chain: ok"
