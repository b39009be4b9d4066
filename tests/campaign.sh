#!/usr/bin/env bash
# \brief campaign.sh CASE GRAINLAB RECIPE WORK: `grainlab campaign` (docs/lab.md
#        "Campaigns", docs/formats/campaign-recipe.md, campaign-run.md). RECIPE is
#        tests/data/campaign/campaign.toml (two strain-path tables and four Rendulic strain
#        probes from the base state of base.toml, batches of 4). CASE:
#   check   --check counts the specimens; a typo key, 'angles' with 'count', a bad CSV and
#           a missing base are refused (exit 1 / 4) naming the file and key
#   batch   the campaign in batches of 4 and in batches of 1 (every specimen alone): the
#           same time series bit for bit (host, 1 thread); the outputs (summary with a row
#           per specimen, material data with a trajectory per specimen, plots) are there
#   resume  SIGKILL inside a batch, --resume; SIGINT inside the next batch (exit 130,
#           status "interrupted"), --resume: the end equals an uninterrupted campaign
#   sizing  [batch] size = 0: one batch of 6 in the machine's memory; with
#           GRAINLAB_MEMORY_LIMIT set so that 2.5 specimens' measured bytes fill
#           memory_fraction of it, 3 batches of 2; the same time series bit for bit
#   mixed   mixed control: a drained triaxial table (triaxial.csv: eps_zz prescribed, the
#           other stresses held) and two Rendulic stress probes beside the strain paths; in
#           batches of 4 and of 1 bit for bit, the held stresses within 1% of the start
#           pressure, and SIGKILL + --resume equal to the uninterrupted campaign
#   walls   wall boxes (base_walls.toml: 27 spheres consolidated in a box): an oedometric
#           and a drained triaxial table and two stress probes; a shearing table refused
#           at --check naming it; batches of 4 and of 1 bit for bit; the wall stresses
#           within 1% of p of the homogenized stress; SIGKILL + --resume equal to the
#           uninterrupted campaign
#   settle  stress probes that settle after loading and unloading ([[probes]] settle, an
#           [equilibrium] table): a bad [equilibrium] key and a negative settle refused at
#           --check; batches of 2 and of 1 bit for bit; every settle segment met the
#           criteria before its longest duration (summary.json "settle"), so the batch ran
#           fewer engine steps than its bound; SIGKILL + --resume equal to the
#           uninterrupted campaign. Kinetic-energy bound 0.1: these frictional spheres keep
#           rolling modes no contact damping removes (the skeleton's ratio levels off at
#           about 0.025 while the unbalanced-force ratio falls below 1e-5)
#   failure a batch with a path no cell survives (explode.csv): that specimen is reported
#           (exit 3, campaign.json "failures", status "failed", a diagnostic snapshot) and
#           stopped; the others finish with the rows of a campaign without it, bit for bit
set -u
case="$1"; g="$2"; recipe="$3"; work="$4"
data="$(dirname "$recipe")"
fail() { echo "campaign $case: $*"; exit 1; }
mkdir -p "$work"
refused() {  # refused CODE PATTERN ARGS...: the command exits CODE with PATTERN on stderr
  local want="$1" pat="$2"; shift 2
  out="$("$g" "$@" 2>&1)"; rc=$?
  [ "$rc" = "$want" ] || fail "exit $rc, not $want: $*: $out"
  echo "$out" | grep -Eq "$pat" || fail "message lacks /$pat/: $out"
}
wait_for() {  # wait_for FILE: until FILE exists while the campaign $pid (log $d.log) runs
  for _ in $(seq 1 6000); do
    [ -e "$1" ] && return 0
    kill -0 "$pid" 2> /dev/null || fail "campaign ended before $1: $(cat "$d.log")"
    sleep 0.01
  done
  fail "no $1"
}
killed_at_first_checkpoint() {  # killed_at_first_checkpoint RECIPE DIR: SIGKILL at batch 0's checkpoint
  d="$2"
  "$g" campaign "$1" --out "$d" --quiet > "$d.log" 2>&1 &
  pid=$!
  wait_for "$d/checkpoints/batch_0.json"
  kill -9 "$pid"; wait "$pid" 2> /dev/null
}
case "$case" in
check)
  "$g" campaign "$recipe" --check | grep -q "valid (6 specimens: 6 paths x 1 base state(s))" || fail "--check"
  cp "$data"/*.csv "$data"/base.toml "$work/"
  sed 's/^sample_every = 100/sampel_every = 100/' "$recipe" > "$work/typo.toml"
  refused 1 "typo.toml.*\[output\]: unknown key 'sampel_every'" campaign "$work/typo.toml" --check
  sed 's/^count = 4/count = 4\nangles = [0, 90]/' "$recipe" > "$work/both.toml"
  refused 1 "both.toml.*\[\[probes\]\] #1: give either 'angles' or 'count'" campaign "$work/both.toml" --check
  printf 't,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy\n0,0,0,0,0,0,0\n0,0,0,-1e-3,0,0,0\n' > "$work/shear.csv"
  cp "$recipe" "$work/badcsv.toml"
  refused 1 "badcsv.toml.*\[\[path\]\] #2 key 'csv'.*shear.csv.*times must increase strictly" campaign "$work/badcsv.toml" --check
  sed 's#^recipe = "base.toml"#checkpoint = "missing.h5"#' "$recipe" > "$work/nobase.toml"
  refused 4 "nobase.toml.*\[base\]: checkpoint '.*missing.h5' does not exist" campaign "$work/nobase.toml" --check
  ;;
batch)
  rm -rf "$work/b4" "$work/b1"
  rm -rf "$work/data"; cp -r "$data" "$work/data"
  sed 's/^size = 4/size = 1/' "$recipe" > "$work/data/one.toml"
  "$g" campaign "$recipe" --out "$work/b4" --quiet > /dev/null || fail "campaign in batches of 4 failed"
  "$g" campaign "$work/data/one.toml" --out "$work/b1" --quiet > /dev/null || fail "campaign in batches of 1 failed"
  grep -q '"status": "completed"' "$work/b4/campaign.json" || fail "not completed"
  [ "$(grep -c '"index"' "$work/b4/campaign.json")" = 2 ] || fail "6 specimens in batches of 4 are not 2 batches"
  [ "$(grep -c '"index"' "$work/b1/campaign.json")" = 6 ] || fail "6 specimens in batches of 1 are not 6 batches"
  cmp -s "$work/b4/timeseries.csv" "$work/b1/timeseries.csv" ||
    fail "specimens in a batch of 4 differ from the same specimens alone"
  [ "$(($(wc -l < "$work/b4/summary.csv") - 1))" = 6 ] || fail "summary.csv has not 6 specimens"
  for f in timeseries.h5 summary.json material_data.h5 plots/stress_path.png plots/deviatoric_response.png \
           plots/volumetric_strain.png paths/probe_00.csv paths/pure_shear.csv; do
    [ -s "$work/b4/$f" ] || fail "no $f"
  done
  "$g" dd info "$work/b4/material_data.h5" | grep -q "trajectories: 6" || fail "material data lacks trajectories"
  # Every probe returns to zero strain (load, then unload to the start).
  awk -F, 'NR > 1 && $1 ~ /^probe/ { e = $10 < 0 ? -$10 : $10; if (e > 1e-9) bad = 1 } END { exit bad }' \
    "$work/b4/summary.csv" || fail "a probe did not return to zero strain"
  [ -z "$(ls "$work/b4/checkpoints")" ] || fail "checkpoints of finished batches left behind"
  ;;
resume)
  rm -rf "$work/ref" "$work/r"
  "$g" campaign "$recipe" --out "$work/ref" --quiet > /dev/null || fail "reference campaign failed"
  killed_at_first_checkpoint "$recipe" "$work/r"
  grep -q '"status": "running"' "$d/campaign.json" || fail "campaign.json of the killed campaign is not 'running'"
  out="$("$g" campaign "$recipe" --out "$d" --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "unfinished campaign of this recipe.*--resume" || fail "reuse not refused ($rc): $out"
  "$g" campaign --resume "$d" --quiet > "$d.log" 2>&1 &
  pid=$!
  wait_for "$d/checkpoints/batch_1.json"
  kill -INT "$pid"; wait "$pid"; rc=$?
  [ "$rc" = 130 ] || fail "exit $rc after SIGINT, not 130: $(cat "$d.log")"
  grep -q "stopped by SIGINT in batch 1 at step [0-9]*; checkpoint .*continue with: grainlab campaign --resume" "$d.log" ||
    fail "no stop message: $(cat "$d.log")"
  grep -q '"status": "interrupted"' "$d/campaign.json" || fail "campaign.json status is not interrupted"
  "$g" campaign --resume "$d" --quiet > /dev/null || fail "--resume failed"
  grep -q '"status": "completed"' "$d/campaign.json" || fail "resumed campaign not completed"
  for f in timeseries.csv summary.csv; do
    cmp -s "$d/$f" "$work/ref/$f" || fail "$f of the resumed campaign differs from the uninterrupted one's"
  done
  out="$("$g" campaign --resume "$d" 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "no unfinished campaign" || fail "completed campaign resumed ($rc): $out"
  ;;
sizing)
  rm -rf "$work/data" "$work/free" "$work/tight"; cp -r "$data" "$work/data"
  sed 's/^size = 4/size = 0/' "$recipe" > "$work/data/auto.toml"
  "$g" campaign "$work/data/auto.toml" --out "$work/free" --quiet > /dev/null || fail "campaign failed"
  j="$work/free/campaign.json"
  grep -q '"chosen_by": "memory"' "$j" && grep -q '"batch_size": 6' "$j" || fail "not one batch of 6 from memory: $(grep -A10 batch_sizing "$j")"
  bytes=$(grep -Eo '"bytes_per_specimen": [0-9.e+]+' "$j" | grep -Eo '[0-9.e+]+$')
  limit=$(awk -v b="$bytes" 'BEGIN { printf "%.0f", 2.5 * b / 0.5 }')
  GRAINLAB_MEMORY_LIMIT=$limit "$g" campaign "$work/data/auto.toml" --out "$work/tight" --quiet > /dev/null ||
    fail "campaign with GRAINLAB_MEMORY_LIMIT=$limit failed"
  j="$work/tight/campaign.json"
  grep -q '"batch_size": 2' "$j" && [ "$(grep -c '"index"' "$j")" = 3 ] ||
    fail "not 3 batches of 2 with $limit bytes: $(grep -A10 batch_sizing "$j")"
  cmp -s "$work/free/timeseries.csv" "$work/tight/timeseries.csv" || fail "batches of 2 differ from one batch of 6"
  ;;
mixed)
  rm -rf "$work/data" "$work/m4" "$work/m1" "$work/mr"; cp -r "$data" "$work/data"
  { awk '/^\[\[probes\]\]/ { exit } { print }' "$recipe"
    printf '[[path]]\ncsv = "triaxial.csv"\n[[probes]]\nname = "sprobe"\ncontrol = "stress"\n'
    printf 'count = 2\nfirst_angle = 60\nmagnitude = 2e3\nduration = 1e-3\n'; } > "$work/data/mixed.toml"
  sed 's/^size = 4/size = 1/' "$work/data/mixed.toml" > "$work/data/mixed1.toml"
  "$g" campaign "$work/data/mixed.toml" --check | grep -q "valid (5 specimens" || fail "--check of the mixed recipe"
  "$g" campaign "$work/data/mixed.toml" --out "$work/m4" --quiet > /dev/null || fail "mixed campaign failed"
  "$g" campaign "$work/data/mixed1.toml" --out "$work/m1" --quiet > /dev/null || fail "mixed campaign alone failed"
  cmp -s "$work/m4/timeseries.csv" "$work/m1/timeseries.csv" ||
    fail "mixed paths in a batch of 4 differ from the same paths alone"
  # Held stresses (columns sig_xx 12, sig_yy 13, sig_yz 15, sig_xz 16, sig_xy 17; p 18):
  # every row of the triaxial cell within 1% of the start pressure of the start values.
  awk -F, '$1 == "triaxial" { if (!n++) { for (c = 12; c <= 17; ++c) s[c] = $c; p = $18; next }
             for (c = 12; c <= 17; ++c) if (c != 14) { d = $c - s[c]; if (d < 0) d = -d; if (d > w) w = d } }
           END { if (n < 10 || w > 0.01 * p) { print "rows " n ", worst " w " Pa of p " p; exit 1 } }' \
    "$work/m4/timeseries.csv" || fail "the triaxial cell did not hold its lateral and shear stresses"
  grep -q '^t,sig_xx,sig_yy,sig_zz,sig_yz,sig_xz,sig_xy$' "$work/m4/paths/sprobe_00.csv" ||
    fail "the run folder's table of a stress probe lacks its stress columns"
  killed_at_first_checkpoint "$work/data/mixed.toml" "$work/mr"
  "$g" campaign --resume "$d" --quiet > /dev/null || fail "--resume of the mixed campaign failed"
  cmp -s "$d/timeseries.csv" "$work/m4/timeseries.csv" || fail "the resumed mixed campaign differs"
  ;;
walls)
  rm -rf "$work/data" "$work/w4" "$work/w1" "$work/wr"; cp -r "$data" "$work/data"
  printf 'version = 1\n[campaign]\nname = "walls"\n[base]\nrecipe = "base_walls.toml"\n[batch]\nsize = 4\n' > "$work/data/walls.toml"
  printf '[output]\nsample_every = 100\ncheckpoint_every_steps = 400\n[[path]]\ncsv = "compression.csv"\n' >> "$work/data/walls.toml"
  printf '[[path]]\ncsv = "triaxial.csv"\n[[probes]]\nname = "sprobe"\ncontrol = "stress"\ncount = 2\n' >> "$work/data/walls.toml"
  printf 'first_angle = 60\nmagnitude = 2e3\nduration = 1e-3\n' >> "$work/data/walls.toml"
  sed 's/^size = 4/size = 1/' "$work/data/walls.toml" > "$work/data/walls1.toml"
  "$g" campaign "$work/data/walls.toml" --check | grep -q "valid (4 specimens" || fail "--check of the wall recipe"
  sed 's/^csv = "compression.csv"/csv = "shear.csv"/' "$work/data/walls.toml" > "$work/data/shearbox.toml"
  refused 1 "shearbox.toml.*path 'shear'.*wall box.*neither shears nor holds a shear stress" campaign "$work/data/shearbox.toml" --check
  "$g" campaign "$work/data/walls.toml" --out "$work/w4" --quiet > /dev/null || fail "wall campaign failed"
  "$g" campaign "$work/data/walls1.toml" --out "$work/w1" --quiet > /dev/null || fail "wall campaign alone failed"
  cmp -s "$work/w4/timeseries.csv" "$work/w1/timeseries.csv" || fail "wall boxes in a batch of 4 differ from alone"
  [ "$(($(wc -l < "$work/w4/summary.csv") - 1))" = 4 ] || fail "summary.csv has not 4 specimens"
  # The wall stresses (columns wall_sig_xx 34 .. wall_sig_zz 36) against the homogenized
  # stress over the box (sig_xx 12 .. sig_zz 14; p 18): two measures of one stress, within
  # 1% of p at every row (measured 0.31%: the grains' wall contacts against the contact
  # network's Love-Weber sum over the box volume).
  head -1 "$work/w4/timeseries.csv" | grep -q ',wall_sig_xx,wall_sig_yy,wall_sig_zz$' || fail "no wall stress columns"
  awk -F, 'NR > 1 { for (a = 0; a < 3; ++a) { d = $(34 + a) - $(12 + a); if (d < 0) d = -d; if (d / $18 > w) w = d / $18 } }
           END { if (w > 0.01) { print "worst " w " of p"; exit 1 } }' "$work/w4/timeseries.csv" ||
    fail "wall stresses and the homogenized stress over the box disagree"
  for f in material_data.h5 plots/stress_path.png paths/sprobe_00.csv; do [ -s "$work/w4/$f" ] || fail "no $f"; done
  killed_at_first_checkpoint "$work/data/walls.toml" "$work/wr"
  grep -q '"integral"' "$d/checkpoints/batch_0.json" || fail "the cursor lacks the wall servo states"
  "$g" campaign --resume "$d" --quiet > /dev/null || fail "--resume of the wall campaign failed"
  cmp -s "$d/timeseries.csv" "$work/w4/timeseries.csv" || fail "the resumed wall campaign differs"
  ;;
settle)
  rm -rf "$work/data" "$work/s2" "$work/s1" "$work/sr"; cp -r "$data" "$work/data"
  { awk '/^\[\[path\]\]/ { exit } { print }' "$recipe" | sed 's/^size = 4/size = 2/; s/^checkpoint_every_steps = 400/checkpoint_every_steps = 200/'
    printf '[equilibrium]\ncheck_every = 100\nunbalanced_force_ratio = 1e-3\nkinetic_energy_ratio = 0.1\n'
    printf '[[probes]]\nname = "sprobe"\ncontrol = "stress"\ncount = 2\nfirst_angle = 60\nmagnitude = 2e3\n'
    printf 'duration = 5e-4\nsettle = 0.005\n'; } > "$work/data/settle.toml"
  sed 's/^size = 2/size = 1/' "$work/data/settle.toml" > "$work/data/settle1.toml"
  "$g" campaign "$work/data/settle.toml" --check | grep -q "valid (2 specimens" || fail "--check of the settle recipe"
  sed 's/^check_every = 100/chek_every = 100/' "$work/data/settle.toml" > "$work/data/typo.toml"
  refused 1 "typo.toml.*\[equilibrium\]: unknown key 'chek_every'" campaign "$work/data/typo.toml" --check
  sed 's/^settle = 0.005/settle = -1/' "$work/data/settle.toml" > "$work/data/negative.toml"
  refused 1 "negative.toml.*settle.*out of range" campaign "$work/data/negative.toml" --check
  "$g" campaign "$work/data/settle.toml" --out "$work/s2" --quiet > /dev/null || fail "settle campaign failed"
  "$g" campaign "$work/data/settle1.toml" --out "$work/s1" --quiet > /dev/null || fail "settle campaign alone failed"
  cmp -s "$work/s2/timeseries.csv" "$work/s1/timeseries.csv" || fail "settling probes in a batch of 2 differ from alone"
  python3 - "$work/s2" <<'PY' || fail "settle segments"
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
specimens = s["specimens"] if isinstance(s, dict) else s
for x in specimens:
    st = x.get("settle", {})
    assert sorted(st) == ["2", "4"], (x["name"], st)
    assert all(v.startswith("met at step") for v in st.values()), st
m = json.load(open(d + "/campaign.json"))
steps = m["batches"][0]["engine_steps"]
assert 0 < steps < m["specimen_steps"] // 2, (steps, m["specimen_steps"])
PY
  grep -q '^t,sig_xx,sig_yy,sig_zz,sig_yz,sig_xz,sig_xy,settle$' "$work/s2/paths/sprobe_00.csv" ||
    fail "the run folder's table of a settling probe lacks its settle column"
  killed_at_first_checkpoint "$work/data/settle.toml" "$work/sr"
  grep -q '"segment_end"' "$d/checkpoints/batch_0.json" || fail "the cursor lacks the segment schedule"
  "$g" campaign --resume "$d" --quiet > /dev/null || fail "--resume of the settle campaign failed"
  cmp -s "$d/timeseries.csv" "$work/s2/timeseries.csv" || fail "the resumed settle campaign differs"
  ;;
failure)
  rm -rf "$work/data" "$work/with" "$work/without"; cp -r "$data" "$work/data"
  awk '/^\[\[probes\]\]/ { exit } { print }' "$recipe" |
    sed 's/^size = 4/size = 3/; s/^csv = "shear.csv"/csv = "explode.csv"\n[[path]]\ncsv = "shear.csv"/' > "$work/data/with.toml"
  grep -v "^\[\[probes\]\]" "$work/data/with.toml" |
    awk '/^csv = "explode.csv"/ { skip = 1; next } skip && /^\[\[path\]\]/ { skip = 0; next } { print }' > "$work/data/without.toml"
  out="$("$g" campaign "$work/data/with.toml" --out "$work/with" --quiet 2>&1)"; rc=$?
  [ "$rc" = 3 ] || fail "exit $rc, not 3, with a failing specimen: $out"
  echo "$out" | grep -q "1 specimen(s) failed and were stopped.*: explode" || fail "failure not reported: $out"
  grep -q '"status": "completed"' "$work/with/campaign.json" || fail "campaign with a failure not completed"
  grep -A6 '"failures"' "$work/with/campaign.json" | grep -q "overlap beyond bound\|not finite\|runaway" ||
    fail "campaign.json lacks the failure"
  grep -q "^explode,explode,0,0,1,failed," "$work/with/summary.csv" || fail "summary does not mark explode failed"
  [ -s "$work/with/failures/explode.h5" ] && [ -s "$work/with/failures/explode.xdmf" ] || fail "no diagnostic snapshot"
  "$g" campaign "$work/data/without.toml" --out "$work/without" --quiet > /dev/null || fail "campaign without it failed"
  for n in compression pure_shear; do
    cmp -s <(grep "^$n," "$work/with/timeseries.csv") <(grep "^$n," "$work/without/timeseries.csv") ||
      fail "$n beside a failing specimen differs from $n without it"
  done
  ;;
*) fail "unknown case" ;;
esac
echo "campaign $case: ok"
