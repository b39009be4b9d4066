#!/usr/bin/env bash
# \brief lab_dem_failure.sh GRAINLAB RECIPE WORK: a DEM failure inside `grainlab run` on a
#        valid recipe (tests/data/lab_dem_failure.toml) exits 3 (numerical_failure,
#        docs/cli.md), never 1, 2 or a signal; the message names the step, the cause and
#        the grains; the manifest records "failed in stage '<stage>': <reason>" (not
#        completed) and the diagnostic snapshot snapshots/failure_<stage>.h5 is written.
set -u
g="$1"; recipe="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "lab_dem_failure: $*"; exit 1; }
out="$("$g" run "$recipe" --out "$work/run" --quiet 2>&1)"; rc=$?
echo "$out"
[ "$rc" -lt 128 ] || fail "ended by signal $((rc - 128)) (exit $rc)"
[ "$rc" -eq 3 ] || fail "exit $rc, expected 3 (numerical failure)"
echo "$out" | grep -q "internal error" && fail "an internal error"
echo "$out" | grep -Eq "grainlab: error: DEM run failed at step [0-9]+ \(t = [^)]*\): .*grains? [0-9]+ \(specimen 0\)" \
  || fail "the message does not name the step and the grains"
m="$work/run/manifest.json"
[ -f "$m" ] || fail "no manifest"
grep -q '"status": "completed"' "$m" && fail "manifest says completed"
grep -Eq '"status": "failed in stage .squeeze.: DEM run failed at step [0-9]+ .*grain' "$m" \
  || fail "manifest does not record the failure: $(grep '"status"' "$m")"
[ -f "$work/run/snapshots/failure_squeeze.h5" ] || fail "no diagnostic snapshot snapshots/failure_squeeze.h5"
echo "lab_dem_failure: exit 3 naming the grains, manifest failed, diagnostic snapshot written"
