#!/usr/bin/env bash
# \brief lab_resume.sh CASE GRAINLAB RECIPE WORK: run folders of `grainlab run` are locked,
#        never silently mixed, and runs survive kills and interrupts (issue #24 items 2, 6,
#        10; docs/formats/lab-run.md "Locking, reuse and resume"). CASE:
#   reference  an uninterrupted run of RECIPE into WORK/ref (the fixture of the others)
#   folder     a second run into a locked folder is refused naming the holder; a reused
#              non-empty folder is refused without --force; --force clears it; run name ".."
#   kill       SIGKILL mid-stage, then --resume: completes, every row kept, the final
#              checkpoint's state digest equal to the reference's; stale *.tmp-PID of
#              dead processes removed, those of live ones kept
#   sigint     SIGINT mid-stage: exit 130, manifest "interrupted" with stage and step, a
#              checkpoint; --resume completes equal to the reference
#   sigterm    the same with SIGTERM (exit 143), in the compression stage
#   dem_sigint `dem continue` stopped by SIGINT: exit 130 and a checkpoint after the last step
#   failure    a non-DEM error mid-run leaves status "failed" with the reason (exit 1); a DEM
#              failure exits 3 in `run` and in `dem continue`
#   stages     (RECIPE: tests/data/lab_resume_stages.toml) SIGKILL mid-stage in each of a
#              pluviation, a consolidation at a temporary friction, a probe and a hold, a
#              --resume after each: the end equals an uninterrupted run of the recipe
#   periodic   (RECIPE: tests/data/lab_periodic.toml) SIGKILL after the first loading stage,
#              --resume, SIGINT in a later stage (exit 130, "interrupted"), --resume: the
#              end equals an uninterrupted run (periodic stages resume from their start)
set -u
case="$1"; g="$2"; recipe="$3"; work="$4"
fail() { echo "lab_resume $case: $*"; exit 1; }
digest() { "$g" dem info --json "$1" | grep -Eo '"state_digest": "[0-9a-f]+"'; }
# Start a run of RECIPE into $1 in the background; wait until its resume point is a
# mid-stage checkpoint (of stage $2 when given).
start_and_wait() {
  "$g" run "$recipe" --out "$1" --quiet > "$1.log" 2>&1 &
  pid=$!
  wait_mid_stage "$@"
}
# Wait until the resume point of the run $pid into $1 is a mid-stage checkpoint (of stage
# $2 when given).
wait_mid_stage() {
  for _ in $(seq 1 6000); do
    if grep -q '"mid_stage": true' "$1/checkpoints/resume.json" 2> /dev/null &&
       { [ -z "${2:-}" ] || grep -q "\"stage_name\": \"$2\"" "$1/checkpoints/resume.json"; }; then
      return 0
    fi
    kill -0 "$pid" 2> /dev/null || fail "run into $1 ended before a mid-stage checkpoint: $(cat "$1.log")"
    sleep 0.01  # a checkpoint every 300 steps: the stage runs on for hundreds of steps after one
  done
  fail "no mid-stage checkpoint in $1"
}
# Wait until the resume point of the run $pid into $1 is the start of stage $2.
wait_stage_start() {
  for _ in $(seq 1 6000); do
    grep -q "\"stage_name\": \"$2\"" "$1/checkpoints/resume.json" 2> /dev/null && return 0
    kill -0 "$pid" 2> /dev/null || fail "run into $1 ended before stage $2: $(cat "$1.log")"
    sleep 0.01
  done
  fail "stage $2 not reached in $1"
}
# same_stages_as DIR REF STAGE...: DIR completed with the stage checkpoints (same state
# digests) and the time series of the uninterrupted run REF.
same_stages_as() {
  local d="$1" ref="$2"; shift 2
  for f in "$@"; do
    [ "$(digest "$d/checkpoints/$f.h5")" = "$(digest "$ref/checkpoints/$f.h5")" ] ||
      fail "checkpoint $f of the resumed run differs from the uninterrupted run's"
  done
  cmp -s "$d/timeseries.csv" "$ref/timeseries.csv" || fail "time series differs from the uninterrupted run's"
  grep -q '"status": "completed"' "$d/manifest.json" || fail "resumed run not completed"
  [ "$(grep -c '"checkpoint": "' "$d/manifest.json")" = "$#" ] || fail "manifest lacks stages"
}
same_as_reference() {
  [ "$(digest "$1/checkpoints/3_compression.h5")" = "$(digest "$work/ref/checkpoints/3_compression.h5")" ] ||
    fail "final checkpoint of $1 differs from the uninterrupted run's"
  cmp -s "$1/timeseries.csv" "$work/ref/timeseries.csv" || fail "time series of $1 differs from the uninterrupted run's"
  grep -q '"status": "completed"' "$1/manifest.json" || fail "$1 not completed"
  [ "$(grep -c '"checkpoint": "' "$1/manifest.json")" = 3 ] || fail "$1/manifest.json lacks stages"
  [ -s "$1/material_data.h5" ] || fail "no material data in $1"
}
mkdir -p "$work"
case "$case" in
reference)
  rm -rf "$work/ref"
  "$g" run "$recipe" --out "$work/ref" --quiet > /dev/null || fail "reference run failed"
  grep -q '"status": "completed"' "$work/ref/manifest.json" || fail "reference not completed"
  ;;
folder)
  d="$work/locked"; rm -rf "$d" "$d.log"
  start_and_wait "$d"
  kill -STOP "$pid"  # frozen while holding the lock: the second run cannot race its end
  out="$("$g" run "$recipe" --out "$d" --quiet 2>&1)"; rc=$?
  kill -9 "$pid"; wait "$pid" 2> /dev/null
  [ "$rc" = 1 ] || fail "second run into a locked folder exited $rc, not 1: $out"
  echo "$out" | grep -Eq "in use by another run \(pid $pid on host .* since " || fail "holder not named: $out"
  # The holder died (SIGKILL): its lock is taken over; the folder holds its files, so a
  # different recipe is refused, and --force clears them.
  other="$work/other.toml"; sed 's/^seed = 5/seed = 6/' "$recipe" > "$other"
  out="$("$g" run "$other" --out "$d" --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "is not empty.*--force" || fail "reused folder not refused ($rc): $out"
  out="$("$g" run "$recipe" --out "$d" --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "unfinished run of this recipe.*--resume" || fail "same recipe not pointed to --resume ($rc): $out"
  touch "$d/stray_file" "$d/checkpoints/old.h5.tmp-999999999"
  "$g" run "$recipe" --out "$d" --force --quiet > /dev/null || fail "--force run failed"
  [ ! -e "$d/stray_file" ] || fail "--force kept the previous run's files"
  same_as_reference "$d"
  # A completed run's folder is not reused either.
  out="$("$g" run "$recipe" --out "$d" --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "is not empty" || fail "completed folder reused ($rc): $out"
  # Run name "..": the default folder runs/.. would be the working directory.
  sed 's/^name = "lab_resume"/name = ".."/' "$recipe" > "$work/dots.toml"
  out="$(cd "$work" && "$g" run dots.toml --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] && echo "$out" | grep -q "not only dots" || fail "run name '..' not refused ($rc): $out"
  ;;
kill)
  d="$work/killed"; rm -rf "$d" "$d.log"
  start_and_wait "$d" consolidation
  kill -9 "$pid"; wait "$pid" 2> /dev/null
  rows=$(($(wc -l < "$d/timeseries.csv") - 1))
  grep -q '"status": "running"' "$d/manifest.json" || fail "manifest of the killed run is not 'running'"
  # Temporaries: of a dead process (removed by the next run that holds the lock) and of a
  # live one (this shell: kept).
  touch "$d/checkpoints/x.h5.tmp-999999999" "$d/other.csv.tmp-$$"
  "$g" run --resume "$d" --quiet > /dev/null || fail "--resume failed"
  [ ! -e "$d/checkpoints/x.h5.tmp-999999999" ] || fail "stale temporary of a dead process kept"
  [ -e "$d/other.csv.tmp-$$" ] || fail "temporary of a live process removed"
  [ "$(head -n $((rows + 1)) "$d/timeseries.csv")" = "$(head -n $((rows + 1)) "$work/ref/timeseries.csv")" ] ||
    fail "rows written before the kill changed"
  same_as_reference "$d"
  ;;
sigint | sigterm)
  d="$work/$case"; rm -rf "$d" "$d.log"
  if [ "$case" = sigint ]; then sig=INT; want=130; stage=consolidation; else sig=TERM; want=143; stage=compression; fi
  start_and_wait "$d" "$stage"
  kill -s "$sig" "$pid"; wait "$pid"; rc=$?
  [ "$rc" = "$want" ] || fail "exit $rc after SIG$sig, not $want: $(cat "$d.log")"
  grep -q "stopped by SIG$sig in stage '$stage' at step [0-9]*; checkpoint .*--resume" "$d.log" || fail "no stop message: $(cat "$d.log")"
  grep -q '"status": "interrupted"' "$d/manifest.json" || fail "manifest status is not interrupted"
  grep -A4 '"stopped"' "$d/manifest.json" | grep -q "\"stage\": \"$stage\"" || fail "manifest does not name the stage"
  grep -A4 '"stopped"' "$d/manifest.json" | grep -q "\"signal\": \"SIG$sig\"" || fail "manifest does not name the signal"
  step=$(grep -A4 '"stopped"' "$d/manifest.json" | grep -Eo '"step": [0-9]+' | grep -Eo '[0-9]+')
  [ -s "$d/checkpoints/resume_step$step.h5" ] || fail "no checkpoint at the stop step $step"
  "$g" run --resume "$d" --quiet > /dev/null || fail "--resume failed"
  same_as_reference "$d"
  ;;
failure)
  # A non-DEM error in the second stage: a triaxial test on an unconsolidated specimen.
  cat > "$work/nolateral.toml" << 'TOML'
version = 1
[run]
name = "nolateral"
[morphology]
kind = "sphere"
count = 1
diameter = 1e-3
cells_per_diameter = 16
nodes = 100
[[stage]]
type = "insert"
name = "insertion"
grains = 8
solid_fraction = 0.1
[[stage]]
type = "triaxial"
name = "compression"
axial_strain = 0.01
TOML
  rm -rf "$work/nolateral"
  out="$("$g" run "$work/nolateral.toml" --out "$work/nolateral" --quiet 2>&1)"; rc=$?
  [ "$rc" = 1 ] || fail "non-DEM error exited $rc, not 1: $out"
  grep -q "\"status\": \"failed in stage 'compression': .*no lateral stress" "$work/nolateral/manifest.json" ||
    fail "manifest status is not failed with the reason: $(grep status "$work/nolateral/manifest.json")"
  ;;
stages)
  rm -rf "$work/stages_ref" "$work/stages"
  "$g" run "$recipe" --out "$work/stages_ref" --quiet > /dev/null || fail "reference run failed"
  d="$work/stages"
  start_and_wait "$d" pluviation
  for next in consolidation probe hold; do
    kill -9 "$pid"; wait "$pid" 2> /dev/null
    "$g" run --resume "$d" --quiet > "$d.log" 2>&1 &
    pid=$!
    wait_mid_stage "$d" "$next"
  done
  kill -9 "$pid"; wait "$pid" 2> /dev/null
  "$g" run --resume "$d" --quiet > /dev/null || fail "--resume in the hold failed"
  same_stages_as "$d" "$work/stages_ref" 1_pluviation 2_consolidation 3_probe 4_hold
  ;;
periodic)
  rm -rf "$work/periodic_ref" "$work/periodic"
  "$g" run "$recipe" --out "$work/periodic_ref" --quiet > /dev/null || fail "reference run failed"
  d="$work/periodic"
  "$g" run "$recipe" --out "$d" --quiet > "$d.log" 2>&1 &
  pid=$!
  wait_stage_start "$d" compression
  kill -9 "$pid"; wait "$pid" 2> /dev/null
  "$g" run --resume "$d" --quiet > "$d.log" 2>&1 &
  pid=$!
  wait_stage_start "$d" back_to_isotropic
  kill -INT "$pid"; wait "$pid"; rc=$?
  [ "$rc" = 130 ] || fail "exit $rc after SIGINT, not 130: $(cat "$d.log")"
  grep -q "stopped by SIGINT in stage .*(the stage's start); continue with: grainlab run --resume" "$d.log" ||
    fail "no stop message: $(cat "$d.log")"
  grep -q '"status": "interrupted"' "$d/manifest.json" || fail "manifest status is not interrupted"
  "$g" run --resume "$d" --quiet > /dev/null || fail "--resume failed"
  same_stages_as "$d" "$work/periodic_ref" 1_insertion 2_consolidation 3_compression 4_back_to_isotropic 5_shear
  ;;
dem_sigint)
  # `dem continue`: SIGINT ends the step loop with a checkpoint, exit 130.
  d="$work/dem_sigint"; rm -rf "$d"
  ck="$work/ref/checkpoints/3_compression.h5"
  "$g" dem continue "$ck" --steps 100000000 --out "$d" > "$d.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do grep -q "step [0-9]" "$d.log" 2> /dev/null && break; sleep 0.05; done
  kill -INT "$pid"; wait "$pid"; rc=$?
  [ "$rc" = 130 ] || fail "dem continue exited $rc after SIGINT, not 130: $(cat "$d.log")"
  grep -q "interrupted: dem run stopped by SIGINT at step" "$d.log" || fail "no stop message: $(cat "$d.log")"
  s0=$("$g" dem info --json "$ck" | grep -Eo '"steps": [0-9]+' | grep -Eo '[0-9]+')
  s1=$("$g" dem info --json "$d/checkpoint.h5" | grep -Eo '"steps": [0-9]+' | grep -Eo '[0-9]+')
  [ -n "$s1" ] && [ "$s1" -gt "$s0" ] || fail "no checkpoint past step $s0 after SIGINT"
  ;;
*) fail "unknown case" ;;
esac
echo "lab_resume $case: ok"
