#!/usr/bin/env bash
# octosim run: exit codes 0 / 2 / 3 / 6, one-line reasons on stderr, byte-identical CSV for one seed.
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # name expected-code actual-code
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, expected $2"; fail=1; else echo "ok   $1"; fi
}

"$bin" run --scenario hover --controller pid --csv "$tmp/a.csv" --metrics "$tmp/m.json" >"$tmp/out.json" 2>"$tmp/err"
check "hover completes" 0 $?
jq -e '.status == "completed" and .error == null and .metrics.steps == 20000 and (.metrics.max_abs_error.x < 0.08)' "$tmp/out.json" >/dev/null
check "metrics json" 0 $?
# Headless, the stepping is nearly all of the wall clock, and realtime_factor divides by the latter.
jq -e '.metrics | .compute_time_s > 0 and .compute_time_s <= .wall_time_s and .cpu_time_s > 0 and
       ((.realtime_factor - 20 / .wall_time_s) | fabs) < 1e-6 * .realtime_factor' "$tmp/out.json" >/dev/null
check "timing figures: compute_time_s <= wall_time_s, realtime_factor = t / wall_time_s" 0 $?
cmp -s "$tmp/out.json" "$tmp/m.json"; check "--metrics writes the same json" 0 $?
[ "$(head -1 "$tmp/a.csv" | cut -d, -f1-4)" = "t,x,y,z" ]; check "csv header" 0 $?
[ "$(wc -l < "$tmp/a.csv")" = 2001 ]; check "record_every 10 keeps 2000 rows" 0 $?

"$bin" run --scenario hover --controller pid --csv "$tmp/b.csv" >/dev/null 2>&1
cmp -s "$tmp/a.csv" "$tmp/b.csv"; check "same config, byte-identical csv" 0 $?

"$bin" run --scenario hover --controller pid --set plant.mass=-1 >/dev/null 2>"$tmp/err"
check "bad value exits 2" 2 $?
[ "$(wc -l < "$tmp/err")" = 1 ] && grep -q '/plant/mass: must be' "$tmp/err"; check "one line naming the field" 0 $?

"$bin" run --scenario nowhere >/dev/null 2>"$tmp/err"; check "unknown scenario exits 2" 2 $?
grep -q '/scenario' "$tmp/err"; check "names /scenario" 0 $?
"$bin" run --set plant.typo=1 >/dev/null 2>"$tmp/err"; check "unknown field exits 2" 2 $?
grep -q '/plant/typo: unknown field' "$tmp/err"; check "names the unknown field" 0 $?
echo '{"duration": ' >"$tmp/bad.json"
"$bin" run "$tmp/bad.json" >/dev/null 2>"$tmp/err"; check "invalid JSON file exits 2" 2 $?
# A file that cannot be read is an I/O failure (exit 1), named with the system's reason.
"$bin" run "$tmp/missing.json" >/dev/null 2>"$tmp/err"; check "missing file exits 1" 1 $?
grep -qF "$tmp/missing.json: cannot read: No such file or directory" "$tmp/err"; check "names the path and the reason" 0 $?
"$bin" run "$tmp" >/dev/null 2>"$tmp/err"; check "a folder as the config exits 1" 1 $?
grep -qF "$tmp: cannot read: Is a directory" "$tmp/err"; check "says it is a folder" 0 $?
"$bin" compare "$tmp/missing.json" --scenario hover --controllers pid >/dev/null 2>"$tmp/err"
check "compare: missing file exits 1" 1 $?
grep -qF "$tmp/missing.json: cannot read: No such file or directory" "$tmp/err"; check "compare names the path" 0 $?
"$bin" run --scenario hover --set duration=1 --csv "$tmp/no/such/dir/a.csv" >/dev/null 2>"$tmp/err"
check "an unwritable --csv exits 1" 1 $?
grep -qF "$tmp/no/such/dir/a.csv: cannot write: No such file or directory" "$tmp/err"; check "names the --csv path and the reason" 0 $?
"$bin" run --scenario hover --set duration=1 --metrics "$tmp/no/such/dir/m.json" >/dev/null 2>"$tmp/err"
check "an unwritable --metrics exits 1" 1 $?
grep -qF "$tmp/no/such/dir/m.json: cannot write:" "$tmp/err"; check "names the --metrics path" 0 $?
echo '{"duration": 1e400}' >"$tmp/huge.json"
"$bin" run "$tmp/huge.json" >/dev/null 2>&1; check "out-of-range number exits 2" 2 $?
printf '{"name":%s%s}' "$(printf '[%.0s' $(seq 1 5000))" "$(printf ']%.0s' $(seq 1 5000))" >"$tmp/deep.json"
"$bin" run "$tmp/deep.json" >/dev/null 2>"$tmp/err"; check "deep nesting exits 2" 2 $?
grep -q 'nesting' "$tmp/err"; check "says why" 0 $?
"$bin" run --bogus-flag >/dev/null 2>&1; check "unknown flag exits 2" 2 $?
# Flags that shape the MCAP file mean nothing without --mcap: refused, naming the flag.
"$bin" run --scenario hover --set duration=1 --mcap-compression none >/dev/null 2>"$tmp/err"
check "--mcap-compression without --mcap exits 2" 2 $?
grep -q -- '--mcap-compression.*--mcap' "$tmp/err"; check "names --mcap-compression and --mcap" 0 $?
"$bin" run --scenario hover --set duration=1 --mcap-profile foxglove >/dev/null 2>"$tmp/err"
check "--mcap-profile without --mcap exits 2" 2 $?
grep -q -- '--mcap-profile.*--mcap' "$tmp/err"; check "names --mcap-profile and --mcap" 0 $?
"$bin" run --scenario hover --set duration=1 --mcap "$tmp/a.mcap" --mcap-compression none >/dev/null 2>&1
check "--mcap-compression with --mcap exits 0" 0 $?
# OCTOSIM_SIMD takes best or portable (or nothing): anything else is refused before flying.
OCTOSIM_SIMD=bogus "$bin" run --scenario hover --set duration=1 >"$tmp/out.json" 2>"$tmp/err"
check "OCTOSIM_SIMD=bogus exits 2" 2 $?
grep -q 'OCTOSIM_SIMD: must be best or portable (or unset), got "bogus"' "$tmp/err" && [ ! -s "$tmp/out.json" ]
check "names the variable and its values, flies nothing" 0 $?
OCTOSIM_SIMD=bogus "$bin" compare --scenario hover --set duration=1 --controllers pid >/dev/null 2>"$tmp/err"
check "compare: OCTOSIM_SIMD=bogus exits 2" 2 $?
OCTOSIM_SIMD=best "$bin" run --scenario hover --set duration=1 >/dev/null 2>&1; check "OCTOSIM_SIMD=best flies" 0 $?

"$bin" run --scenario hover --controller pid --set initial_state.z=5 --set initial_state.phi=1.45 >/dev/null 2>"$tmp/err"
check "diverged exits 3" 3 $?
grep -q 'tilt' "$tmp/err"; check "divergence reason on stderr" 0 $?
# The time in the message is the shortest text of the run's t_end, with its unit.
"$bin" run --scenario hover --controller pid --set initial_state.z=5 --set initial_state.phi=1.45 >"$tmp/out.json" 2>"$tmp/err"
t_end=$(jq -r '.t_end' "$tmp/out.json")
# The reason ends with the judge's cause: feasible and never saturated, so unstable.
grep -qF "octosim: diverged at t = $t_end s: tilt exceeded 80 deg; unstable: feasible throughout" "$tmp/err"
check "stderr: diverged at t = $t_end s: the reason and its cause" 0 $?
jq -e '.status == "diverged" and (.error | startswith("tilt exceeded 80 deg; unstable: ")) and
       .metrics.verdict.cause == "unstable"' "$tmp/out.json" >/dev/null
check "the JSON's error is the reason, its verdict the cause" 0 $?
# 40 kg on eight 6 N rotors never lifts off: grounded (exit 6), not completed, and infeasible.
"$bin" run --scenario hover --controller pid --set plant.mass=40 --set duration=2 >"$tmp/out.json" 2>"$tmp/err"
check "grounded exits 6" 6 $?
grep -qF "octosim: grounded at t = 2 s: resting on the ground at the end" "$tmp/err"; check "stderr: grounded and why" 0 $?
jq -e '.status == "grounded" and .metrics.verdict.cause == "infeasible" and .metrics.verdict.infeasible_at == 0 and
       .events[0].kind == "infeasible"' "$tmp/out.json" >/dev/null
check "grounded, infeasible from t = 0 with an event" 0 $?

echo '{"scenario": "hover", "duration": 2, "controller": {"type": "pid"}}' >"$tmp/c.json"
"$bin" run "$tmp/c.json" --set duration=3 >"$tmp/out.json" 2>/dev/null
check "config file with --set" 0 $?
jq -e '.metrics.steps == 3000' "$tmp/out.json" >/dev/null; check "--set wins over the file" 0 $?

"$bin" run --scenario rotor_failure --set fdi.enabled=true >/dev/null 2>"$tmp/err"
check "fdi without the ekf exits 2" 2 $?
grep -q '/fdi/enabled' "$tmp/err"; check "the error names /fdi/enabled" 0 $?

"$bin" scenarios >"$tmp/s.json"; check "scenarios" 0 $?
jq -e 'map(.name) == ["hover","paper_nominal","paper","helix","figure8","rotor_failure","sensor_fusion","realistic_hover","realistic_paper"]' "$tmp/s.json" >/dev/null
check "scenario list" 0 $?

exit $fail
