#!/usr/bin/env bash
# \brief kill_during_checkpoint.sh GRAINLAB CHECKPOINT DIR: continue a DEM run that writes
#        a checkpoint every step, SIGKILL it at several moments (some land during a
#        write), and check after every kill that DIR/checkpoint.h5 is still a complete,
#        readable DEM checkpoint whose step never goes backwards.
set -u
g="$1"; ck="$2"; dir="$3"
rm -rf "$dir"; mkdir -p "$dir"
"$g" dem continue "$ck" --steps 2 --out "$dir" > /dev/null || { echo "first continue failed"; exit 1; }
step_of() { "$g" dem info --json "$1" | tr -d ' \n' | grep -Eo '"steps":[0-9]+' | head -1 | cut -d: -f2; }
last=$(step_of "$dir/checkpoint.h5")
[ -n "$last" ] || { echo "no step in dem info --json"; exit 1; }
for i in 1 2 3 4 5 6; do
  "$g" dem continue "$dir/checkpoint.h5" --steps 1000000 --out "$dir" --checkpoint-every 1 > /dev/null 2>&1 &
  pid=$!
  sleep "0.$((RANDOM % 9 + 1))"
  kill -9 "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
  now=$(step_of "$dir/checkpoint.h5") || true
  [ -n "$now" ] || { echo "kill $i: $dir/checkpoint.h5 is not a readable checkpoint"; exit 1; }
  [ "$now" -ge "$last" ] || { echo "kill $i: step went back from $last to $now"; exit 1; }
  echo "kill $i: checkpoint intact at step $now"
  last=$now
done
echo "kill_during_checkpoint: checkpoint survived 6 kills"
