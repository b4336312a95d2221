#!/usr/bin/env bash
# octosim run --internals AXIS --at T: one subsystem's insides at the control step of T, as the
# JSON of the internals contract, equal to what the full run records at that step.
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if [ "$2" != "$3" ]; then echo "FAIL $1: got $3, expected $2"; fail=1; else echo "ok   $1"; fi; }

"$bin" run --scenario paper --set duration=15 --internals x --at 12.3 >"$tmp/i.json" 2>"$tmp/err"
check "--internals x --at 12.3 exits 0" 0 $?
jq -e '.axis == "x" and .controller == "it2_adaptive" and .t == 12.3 and .step == 12300' "$tmp/i.json" >/dev/null
check "axis, controller, t, step" 0 $?
jq -e '(.firing.lower | length) == 49 and (.firing.upper | length) == 49 and
       (.theta_F.left | length) == 49 and (.theta_g.right | length) == 49 and
       ([.inputs[].grades.lower | length] == [7, 7]) and ([.inputs[].grades.upper | length] == [7, 7]) and
       ([.inputs[].name] == ["x", "x_dot"])' "$tmp/i.json" >/dev/null
check "7 grades per input, 49 rules" 0 $?
# rule (i, j) at 7 i + j fires with the product of the grades
jq -e '[range(0; 7) as $i | range(0; 7) as $j |
        (.firing.upper[7 * $i + $j] == .inputs[0].grades.upper[$i] * .inputs[1].grades.upper[$j]) and
        (.firing.lower[7 * $i + $j] == .inputs[0].grades.lower[$i] * .inputs[1].grades.lower[$j])] | all' \
  "$tmp/i.json" >/dev/null
check "firing = products of grades, in rule order" 0 $?
jq -e '.type_reduced.F.value == (.type_reduced.F.yl + .type_reduced.F.yr) / 2 and
       .hitting.term == .hitting.eta * .hitting.t1flc and .fou.kind == "scaled"' "$tmp/i.json" >/dev/null
check "F value, hitting term, footprint" 0 $?

# The full run's row at t = 12.3 records the same s, F̂ and ĝ.
"$bin" run --scenario paper --set duration=15 --csv "$tmp/run.csv" >/dev/null
row=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
               $1 == "12.300000000000001" || $1 == "12.3" { print $col["s_x"] "," $col["Fhat_x"] "," $col["ghat_x"] }' "$tmp/run.csv")
IFS=, read -r s_x fhat ghat <<<"$row"
jq -e --arg s "$s_x" --arg f "$fhat" --arg g "$ghat" \
  '.s == ($s | tonumber) and .type_reduced.F.value == ($f | tonumber) and .type_reduced.g.value == ($g | tonumber)' \
  "$tmp/i.json" >/dev/null
check "s, F̂, ĝ equal the recorded row at 12.3 ($row)" 0 $?

"$bin" run --scenario hover --controller t1_adaptive --internals phi --at 2 | jq -e '.fou.kind == "type1" and .firing.lower == .firing.upper' >/dev/null
check "t1_adaptive: crisp firing" 0 $?
"$bin" run --scenario hover --controller smc --internals z --at 2 | jq -e '.controller == "smc" and (.terms | has("switching_term")) and (has("firing") | not)' >/dev/null
check "smc: its terms" 0 $?

"$bin" run --scenario paper --internals q --at 1 >/dev/null 2>"$tmp/err"
check "bad axis exits 2" 2 $?
grep -q -- '--internals' "$tmp/err"; check "names --internals" 0 $?
"$bin" run --scenario paper --internals x --at 500 >/dev/null 2>"$tmp/err"
check "t past the end exits 2" 2 $?
grep -q -- '--at' "$tmp/err"; check "names --at" 0 $?
grep -qF -- "--at: must be in [0, 120] s, the run's duration, got 500" "$tmp/err"
check "the duration as its shortest text, with its unit" 0 $?
"$bin" run --scenario paper --internals x --at -1 >/dev/null 2>"$tmp/err"
check "negative t exits 2" 2 $?
"$bin" run --scenario paper --internals x --at soon >/dev/null 2>"$tmp/err"
check "t not a number exits 2" 2 $?
grep -q -- '--at' "$tmp/err"; check "names --at" 0 $?
"$bin" run --scenario paper --internals x >/dev/null 2>"$tmp/err"
check "--internals without --at exits 2" 2 $?
"$bin" run --scenario paper --at 3 >/dev/null 2>"$tmp/err"
check "--at without --internals exits 2" 2 $?
grep -q -- '--internals' "$tmp/err"; check "names --internals" 0 $?
exit $fail
