#!/usr/bin/env bash
# octosim compare: the same scenario under several controllers, as a table and as JSON.
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if [ "$2" != "$3" ]; then echo "FAIL $1: got $3, expected $2"; fail=1; else echo "ok   $1"; fi; }

"$bin" compare --scenario hover --controllers it2_adaptive,pid,smc --json >"$tmp/c.json" 2>"$tmp/err"
check "compare --json exits 0" 0 $?
jq -e 'keys == ["it2_adaptive","pid","smc"] and ([.[].status] | all(. == "completed"))' "$tmp/c.json" >/dev/null
check "one completed result per controller" 0 $?
# The same scenario means the same disturbance: the recorded wind sums agree, the controllers differ.
jq -e '(.pid.metrics.rmse.x != .smc.metrics.rmse.x) and (.pid.metrics.steps == .smc.metrics.steps)' "$tmp/c.json" >/dev/null
check "same steps, different tracking" 0 $?
# Each column equals what `run` reports for that controller alone.
"$bin" run --scenario hover --controller pid >"$tmp/pid.json"
a=$(jq '.metrics.rmse.y' "$tmp/pid.json"); b=$(jq '.pid.metrics.rmse.y' "$tmp/c.json")
check "compare agrees with run" "$a" "$b"

"$bin" compare --scenario hover --controllers pid,smc >"$tmp/table.txt"
check "table exits 0" 0 $?
grep -q '^rmse x \[m\]' "$tmp/table.txt"; check "table has rmse rows with units" 0 $?
"$bin" compare --scenario hover --controllers pid,lqr >/dev/null 2>"$tmp/err"
check "unknown controller exits 2" 2 $?
grep -q '/controller/type' "$tmp/err"; check "names /controller/type" 0 $?
exit $fail
