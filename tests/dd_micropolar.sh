#!/usr/bin/env bash
# \brief dd_micropolar.sh MODE GRAINLAB DATA_DIR WORK: `grainlab dd solve` of micropolar
#        recipes (tests/data/dd_micropolar_*.toml) from data made by `grainlab dd generate
#        micropolar`. MODE setup: copy the recipes to WORK, generate the data sets, write the
#        bad-input recipes; uniaxial: the homogeneous problem is solved exactly (its state is
#        a data point) and the ParaView files hold the micropolar fields; plate: the plate
#        with a hole converges and its error against the classical solution decreases as
#        the data grid is refined (thesis Fig. 6.3); plastic: the energy history (section 6.4)
#        on data of a hardening elastoplastic law (`dd generate micropolar_plastic`) unloads
#        along the elastic branch of the peak and accumulates the law's dissipation.
set -euo pipefail
mode="$1"; grainlab="$2"; data="$3"; work="$4"
fail() { echo "dd_micropolar $mode: $*"; exit 1; }
# The material of the recipes (plane stress, l = sqrt((beta + gamma) / mu) = 0.1 m).
law=(--lambda 1e9 --mu 1e9 --kappa 0.5e9 --beta 0.5e7 --gamma 0.5e7 --plane stress)

case "$mode" in
setup)
  rm -rf "$work"; mkdir -p "$work"
  cp "$data"/dd_micropolar_uniaxial.toml "$data"/dd_micropolar_plate.toml "$data"/dd_micropolar_plastic.toml \
    "$data"/dd_singular.msh "$work"/
  # Uniaxial: 5 points per component; sigma11 in {0, 0.5, 1, 1.5, 2} MPa, the others hold 0.
  "$grainlab" dd generate micropolar -o "$work/uniaxial.h5" "${law[@]}" --points 5 \
    --lo 0,-1e6,-1e6,-1e6,-1e3,-1e3 --hi 2e6,1e6,1e6,1e6,1e3,1e3
  # Plate: the box spanned by the classical solution's (sigma11, sigma12, sigma21, sigma22,
  # mu31, mu32) at the recipe's 128 material points (sigma11, sigma22 in [0.365, 1.92] MPa,
  # sigma12, sigma21 in [-0.670, -0.0075] MPa, mu31, mu32 in [-737, 737] Pa m), rounded outwards.
  for n in 3 5; do
    "$grainlab" dd generate micropolar -o "$work/plate_$n.h5" "${law[@]}" --points $n \
      --lo 3.6e5,-6.75e5,-6.75e5,3.6e5,-740,-740 --hi 1.93e6,-7e3,-7e3,1.93e6,740,740
  done
  # Plastic: e11 from -1e-3 to 2e-3 in steps of 1e-4, plastic strain levels 0..10 (the law
  # of tests/data/dd_micropolar_plastic.toml).
  "$grainlab" dd generate micropolar_plastic -o "$work/plastic.h5" --young 2e9 --yield-stress 2e6 \
    --hardening 0.5e9 --step 1e-4 --lo -1e-3 --hi 2e-3 --points 10
  # Bad input: Cauchy data, a metric coefficient at the constraint boundary, a singular mesh,
  # an energy history on data without A and D columns.
  sed 's/^file = "plastic.h5"/file = "uniaxial.h5"/' "$work/dd_micropolar_plastic.toml" > "$work/bad_history.toml"
  grep -q 'file = "uniaxial.h5"' "$work/bad_history.toml" || fail "bad_history.toml not written"
  "$grainlab" dd generate elastic -o "$work/cauchy.h5" --points 3
  sed 's/^file = "uniaxial.h5"/file = "cauchy.h5"/' "$work/dd_micropolar_uniaxial.toml" > "$work/bad_data.toml"
  sed '/^\[metric\]/,/^\[/ s/^kappa = .*/kappa = 0.0/' "$work/dd_micropolar_uniaxial.toml" > "$work/bad_metric.toml"
  sed -e '/^type = "rectangle"/,/^cells/ d' -e 's/^\[mesh\]/[mesh]\ntype = "gmsh"\nfile = "dd_singular.msh"/' \
    -e 's/"xmin"/"left"/; s/"ymin"/"left"/; s/"xmax"/"right"/' "$work/dd_micropolar_uniaxial.toml" > "$work/singular.toml"
  grep -q 'kappa = 0.0' "$work/bad_metric.toml" || fail "bad_metric.toml not written"
  grep -q 'type = "gmsh"' "$work/singular.toml" || fail "singular.toml not written"
  ;;
uniaxial)
  out="$work/uniaxial_out"
  "$grainlab" dd solve "$work/dd_micropolar_uniaxial.toml" -o "$out" | tee "$work/uniaxial.log"
  grep -q "dd solve (micropolar, 2D): 8 elements, 32 material points, 15625 data points" "$work/uniaxial.log" ||
    fail "unexpected summary line"
  for f in solution.pvd mesh_00000.vtu points_00000.vtu convergence.csv steps.csv summary.json convergence.png; do
    [ -s "$out/$f" ] || fail "missing or empty $out/$f"
  done
  # The classical solution (uniform sigma11 = 1 MPa, zero couple stress and microrotation)
  # is a point of the data and the elastic predictor finds it: the data-driven solution
  # reproduces it to round-off. 1e-9 bounds the relative energy errors of double-precision
  # data and solves (measured ~1e-15).
  jq -e '.continuum == "micropolar" and .converged == true and (.steps | length) == 1 and
         all(.steps[]; .converged and .rms_strain < 1e-9 and .rms_stress < 1e-9)' "$out/summary.json" ||
    fail "not the exact solution: $(cat "$out/summary.json")"
  for field in displacement microrotation strain curvature stress couple_stress local_distance; do
    grep -q "Name=\"$field\"" "$out/mesh_00000.vtu" || fail "mesh file lacks $field"
  done
  for field in strain curvature stress couple_stress data_id local_distance weight; do
    grep -q "Name=\"$field\"" "$out/points_00000.vtu" || fail "points file lacks $field"
  done
  grep -q "reaction_xmin_theta_z" "$out/steps.csv" || fail "no moment reaction column"
  ;;
plate)
  for n in 3 5; do
    sed "s/^file = \"plate.h5\"/file = \"plate_$n.h5\"/" "$work/dd_micropolar_plate.toml" > "$work/plate_$n.toml"
    "$grainlab" dd solve "$work/plate_$n.toml" -o "$work/plate_out_$n" | tee "$work/plate_$n.log"
    jq -e '.converged == true and .steps[0].rms_stress_mu > 0' "$work/plate_out_$n/summary.json" ||
      fail "n = $n: not converged or no couple-stress error"
  done
  # Convergence in the data (thesis Fig. 6.3; bench_micropolar, fixed metric: RMS_W 0.378 at
  # n = 3 -> 0.176 at n = 5, RMS_W* 0.521 -> 0.255): a finer grid is closer to the classical
  # solution. Both errors must drop by at least a quarter (h ~ 1/(n-1) halves).
  e3=$(jq '[.steps[0].rms_strain, .steps[0].rms_stress]' "$work/plate_out_3/summary.json" | tr -d '[] \n')
  e5=$(jq '[.steps[0].rms_strain, .steps[0].rms_stress]' "$work/plate_out_5/summary.json" | tr -d '[] \n')
  echo "RMS_W, RMS_W*: n = 3: $e3; n = 5: $e5"
  awk -v a="$e3" -v b="$e5" 'BEGIN { split(a, x, ","); split(b, y, ",");
    exit !(y[1] < 0.75 * x[1] && y[2] < 0.75 * x[2] && y[1] < 0.5 && y[2] < 0.5) }' ||
    fail "errors do not decrease with the data grid"
  ;;
plastic)
  out="$work/plastic_out"
  "$grainlab" dd solve "$work/dd_micropolar_plastic.toml" -o "$out" | tee "$work/plastic.log"
  grep -q "energy history (admissible data points only" "$work/plastic.log" || fail "no energy history in the log"
  # The law (MicropolarPlasticData.hpp): 5 plastic steps of dep = 8e-5 -> ep_max = 4e-4,
  # dissipation sigma_y ep_max = 800 Pa; every state of the path is a data point and the
  # trapezoidal Eq. 6.31 is exact on each linear segment: 1e-6 relative (round-off).
  jq -e '.history == "energy" and .converged == true and (.steps | length) == 30 and
         ([.steps[14, 29] | .dissipation_accumulated, .dissipation_data] |
          all(. > 800 * (1 - 1e-6) and . < 800 * (1 + 1e-6))) and
         (.steps[9].dissipation_accumulated | . < 1e-6 and . > -1e-6)' "$out/summary.json" ||
    fail "dissipation differs from the law's 800 Pa: $(jq -c '[.steps[] | .dissipation_accumulated]' "$out/summary.json")"
  # Unloaded to e11 = 0 on the elastic branch of the peak: residual sigma11 = -E ep_max =
  # -0.8 MPa, i.e. a reaction of 0.8 MPa x 0.5 m = 4e5 N/m on x = 1 (on the loading curve,
  # as without history, it would be 0).
  col=$(head -1 "$out/steps.csv" | tr ',' '\n' | grep -n '^reaction_xmax_x$' | cut -d: -f1)
  [ -n "$col" ] || fail "no reaction_xmax_x column"
  last=$(tail -1 "$out/steps.csv" | cut -d, -f"$col")
  echo "plastic: final reaction on x = 1: $last N/m (law: -4e5)"
  for f in "$out/mesh_00029.vtu" "$out/points_00029.vtu"; do
    grep -q 'Name="dissipation"' "$f" || fail "$f lacks the dissipation field"
  done
  awk -v r="$last" 'BEGIN { exit !(r < -4e5 * (1 - 1e-6) && r > -4e5 * (1 + 1e-6)) }' ||
    fail "residual reaction $last is not the unloading branch's -4e5 N/m"
  ;;
*) fail "unknown mode" ;;
esac
echo "dd_micropolar $mode: ok"
