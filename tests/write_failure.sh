#!/usr/bin/env bash
# \brief write_failure.sh CASE GRAINLAB WORK [RECIPE]: a command whose writes fail (file size
#        limit: `ulimit -f` = setrlimit(RLIMIT_FSIZE), SIGXFSZ ignored, so write() returns
#        EFBIG as on a full disk) must exit with the I/O exit code 4 and a message naming
#        the file, never with a signal; the file it would have replaced must be
#        byte-identical afterwards, and no temporary may be left behind.
#        CASE: grains (grains generate), dd (dd generate), index (dd index build: the
#        search index file), dem (dem continue --checkpoint-every: checkpoint.h5 and
#        checkpoint.prev.h5), lab (grainlab run: the manifest must say failed, not completed).
set -u
case_="$1"; g="$2"; work="$3"; recipe="${4:-}"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "write_failure $case_: $*"; exit 1; }

# limited KIB CMD...: run CMD with a file size limit of KIB KiB and SIGXFSZ ignored; sets
# rc and out.
limited() {
  local kib="$1"; shift
  out="$( (trap '' XFSZ; ulimit -f "$kib"; exec "$@") 2>&1)"; rc=$?
  echo "$out"
}
# expect_io_failure REGEX: the last limited command exited 4 with a message matching REGEX.
expect_io_failure() {
  [ "$rc" -lt 128 ] || fail "ended by signal $((rc - 128)) (exit $rc)"
  [ "$rc" -eq 4 ] || fail "exit $rc, expected 4 (I/O failure)"
  echo "$out" | grep -Eq -- "$1" || fail "message does not match '$1'"
}
no_temporaries() {
  local left
  left="$(find "$work" -name '*.tmp-*' | head -5)"
  [ -z "$left" ] || fail "temporaries left behind: $left"
}
sum() { md5sum "$1" | cut -d' ' -f1; }

case "$case_" in
  grains)
    lib="$work/lib.h5"
    "$g" grains generate --kind sand --count 2 --seed 1 --cells-per-diameter 16 --nodes 80 -o "$lib" > /dev/null \
      || fail "first generate failed"
    before=$(sum "$lib")
    limited 16 "$g" grains generate --kind sand --count 6 --seed 2 --cells-per-diameter 24 --nodes 200 -o "$lib"
    expect_io_failure "grainlab: error: .*lib\.h5"
    [ "$(sum "$lib")" = "$before" ] || fail "$lib changed"
    "$g" grains info "$lib" > /dev/null || fail "$lib is no longer readable"
    ;;
  dd)
    data="$work/data.h5"
    "$g" dd generate elastic -o "$data" --points 3 > /dev/null || fail "first generate failed"
    before=$(sum "$data")
    limited 16 "$g" dd generate elastic -o "$data" --points 9
    expect_io_failure "grainlab: error: .*data\.h5"
    [ "$(sum "$data")" = "$before" ] || fail "$data changed"
    limited 16 "$g" dd generate j2 -o "$data" --peaks 0.01 --step 1e-5
    expect_io_failure "grainlab: error: .*data\.h5"
    [ "$(sum "$data")" = "$before" ] || fail "$data changed (in-memory writer)"
    ;;
  index)
    # dd index build: the FAISS index file is written through a temporary and renamed.
    cat > "$work/r.toml" <<TOML
version = 1
[mesh]
type = "rectangle"
size = [1.0, 1.0]
cells = [2, 2]
[[dirichlet]]
boundary = "xmin"
component = "x"
value = 0.0
[data]
file = "data.h5"
[metric]
young = 100e6
poisson = 0.3
[search]
index = "flat"
TOML
    "$g" dd generate elastic -o "$work/data.h5" --points 3 > /dev/null || fail "first generate failed"
    "$g" dd index build "$work/r.toml" -o "$work/plate.idx" > /dev/null || fail "first index build failed"
    before=$(sum "$work/plate.idx")
    "$g" dd generate elastic -o "$work/data.h5" --points 12 > /dev/null || fail "second generate failed"
    limited 16 "$g" dd index build "$work/r.toml" -o "$work/plate.idx"
    expect_io_failure "grainlab: error: search index file '.*plate\.idx'"
    [ "$(sum "$work/plate.idx")" = "$before" ] || fail "plate.idx changed"
    "$g" dd index info "$work/plate.idx" > /dev/null || fail "plate.idx is no longer readable"
    ;;
  dem)
    ck="$recipe"  # a DEM checkpoint to continue from
    dir="$work/run"
    "$g" dem continue "$ck" --steps 4 --checkpoint-every 2 --out "$dir" > /dev/null || fail "first continue failed"
    [ -f "$dir/checkpoint.prev.h5" ] || fail "no checkpoint.prev.h5 after two checkpoints"
    cur=$(sum "$dir/checkpoint.h5"); prev=$(sum "$dir/checkpoint.prev.h5")
    limited 16 "$g" dem continue "$dir/checkpoint.h5" --steps 4 --checkpoint-every 1 --out "$dir"
    expect_io_failure "grainlab: error: .*checkpoint"
    [ "$(sum "$dir/checkpoint.h5")" = "$cur" ] || fail "checkpoint.h5 changed"
    [ "$(sum "$dir/checkpoint.prev.h5")" = "$prev" ] || fail "checkpoint.prev.h5 changed"
    "$g" dem info "$dir/checkpoint.h5" > /dev/null || fail "checkpoint.h5 is no longer readable"
    ;;
  lab)
    run="$work/run"
    limited 64 "$g" run "$recipe" --out "$run" --quiet
    expect_io_failure "grainlab: error: .*checkpoints/1_insertion\.h5"
    [ ! -e "$run/checkpoints/1_insertion.h5" ] || fail "a checkpoint was left after the failed write"
    [ -f "$run/manifest.json" ] || fail "no manifest"
    grep -q '"status": "completed"' "$run/manifest.json" && fail "manifest says completed"
    grep -Eq '"status": "failed in stage .insertion.: .*1_insertion\.h5' "$run/manifest.json" \
      || fail "manifest does not record the failed write: $(grep '"status"' "$run/manifest.json")"
    ;;
  *)
    fail "unknown case"
    ;;
esac
no_temporaries
echo "write_failure $case_: exit 4 with a message, previous files intact"
