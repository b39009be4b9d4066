#!/usr/bin/env bash
# \brief expect_failure.sh REGEX COMMAND...: passes when COMMAND exits non-zero AND its
#        output (stdout+stderr) matches REGEX (extended grep). Used for bad-input tests.
set -u
regex="$1"; shift
out="$("$@" 2>&1)"; rc=$?
echo "$out"
[ "$rc" -ne 0 ] || { echo "expect_failure: command exited 0"; exit 1; }
echo "$out" | grep -Eq -- "$regex" || { echo "expect_failure: output does not match '$regex'"; exit 1; }
echo "expect_failure: exit $rc with the expected message"
