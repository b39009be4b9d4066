#!/usr/bin/env bash
# \brief expect_json_keys.sh "KEY1 KEY2 ..." COMMAND...: passes when COMMAND exits 0 and
#        its stdout contains every KEY as a JSON object key ("KEY": value) with a
#        non-null value. Used for the JSON output of benchmarks.
set -u
keys="$1"; shift
out="$("$@")"; rc=$?
echo "$out"
[ "$rc" -eq 0 ] || { echo "expect_json_keys: command exited $rc"; exit 1; }
for k in $keys; do
  echo "$out" | grep -Eq -- "\"$k\": *[^ n,]" || { echo "expect_json_keys: key '$k' missing or null"; exit 1; }
done
echo "expect_json_keys: all keys present"
