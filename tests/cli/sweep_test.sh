#!/usr/bin/env bash
# octosim sweep run | merge | report: a sweep flown whole and as 3 shards gives byte-identical
# per-case results once merged; merging is idempotent; a missing shard is named; shards of
# different specs are refused, leaving nothing behind; bad specs, bad shards and unknown env
# indices exit 2 naming the problem; a file that is not there exits 1 naming it (spec, report,
# merge); the table has no exponents; estimation and fdi metrics aggregate, a flight lacking
# one has it missing; a crashed flight exits 4; a shard killed with kill -9
# completes when rerun; the summary gives the sweep's totals; times move only when flights do.
set -u
bin=$(realpath "$1")
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
fail=0
check() {  # name expected-code actual-code
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, expected $2"; fail=1; else echo "ok   $1"; fi
}
js() {  # file [jq options...] jq-filter: true when the file is JSON (not empty) and the filter holds
  local f=$1
  shift
  [ -s "$f" ] && jq -e "$@" "$f" >/dev/null
}
same() {  # file file: both non-empty and byte-identical
  [ -s "$1" ] && [ -s "$2" ] && cmp -s "$1" "$2"
}
cd "$tmp" || exit 1
unset JOB_COMPLETION_INDEX SLURM_ARRAY_TASK_ID

# hover, 2 s; a 2 × 2 grid × 3 random draws × 2 controllers = 12 cases, 24 flights.
cat >spec.json <<'EOF'
{"name": "cli test",
 "base": {"scenario": "hover", "duration": 2},
 "controllers": ["it2_adaptive", "pid"],
 "grid": {"/plant/mass": [1.4, 1.8], "/disturbances/wind_accel": [[0, 0.3, 0], [0.2, 0, 0]]},
 "random": {"n": 3, "seed": 7,
            "draws": {"/plant/Ix": {"dist": "uniform", "min": 0.03, "max": 0.06},
                      "/initial_state/z": {"dist": "normal", "mean": 0.5, "sd": 0.2, "min": 0}}},
 "metrics": ["rmse/z", "max_abs_error/z", "max_tilt", "effort"]}
EOF

"$bin" sweep run spec.json --out whole --workers 2 >whole.json 2>err
check "unsharded sweep" 0 $?
[ -f whole/sweep.db ]; check "writes DIR/sweep.db" 0 $?
js whole.json '.flights == 24 and .flights_recorded == 24 and .cases == 12 and .status == "completed"'
check "summary on stdout" 0 $?
[ "$(wc -l <err)" = 1 ] && grep -q 'sweep .*: 12 of 12 cases' err; check "quiet when stderr is not a terminal: one line" 0 $?
# Run again with nothing left to fly: the summary still gives the sweep's totals, what this
# invocation flew apart, and the sweep's times do not move (issue 21, findings 8 and 7).
times() { sqlite3 "file:$1?mode=ro" "SELECT started_at || ' ' || finished_at FROM sweeps WHERE shard_count = 1"; }
t_whole=$(times whole/sweep.db)
sleep 0.05
"$bin" sweep run spec.json --out whole --workers 2 >again.json 2>err
check "run again, nothing left" 0 $?
js again.json --argjson first "$(cat whole.json)" '.flights_recorded == 24 and .cases_done == 12
  and .completed == $first.completed and .diverged == $first.diverged and .crashed == $first.crashed
  and .successes == $first.successes and .completed + .diverged + .crashed == 24 and .completed > 0
  and .this_invocation.flights_flown == 0 and .this_invocation.flights_already_recorded == 24
  and .this_invocation.completed == 0 and .this_invocation.successes == 0'
rc=$?  # before the description's $(...) sets $?
check "the summary counts the sweep's flights, and this invocation's apart ($(jq -c '{completed, successes, this_invocation}' again.json))" 0 $rc
js whole.json '.this_invocation.flights_flown == 24 and .this_invocation.completed == .completed
  and .this_invocation.successes == .successes and .this_invocation.elapsed_s > 0'
check "the first run flew them all" 0 $?
grep -q '24 of 24 flights recorded' err && grep -q 'this invocation flew 0 in' err
check "the last line says both" 0 $?
[ "$(times whole/sweep.db)" = "$t_whole" ]; check "nothing flown: the sweep's times stay ($t_whole)" 0 $?
"$bin" sweep report whole --csv >whole.csv; check "report --csv" 0 $?
[ "$(wc -l <whole.csv)" = 25 ]; check "one row per case and controller" 0 $?
[ "$(head -1 whole.csv)" = 'case,controller,/disturbances/wind_accel,/plant/mass,/initial_state/z,/plant/Ix,status,success,rmse/z,max_abs_error/z,max_tilt,effort,error' ]
check "csv header: case, controller, params, status, success, metrics, error" 0 $?

for i in 0 1 2; do
  "$bin" sweep run spec.json --out shards --shard $i/3 --workers 1 >/dev/null 2>&1
  check "shard $i/3" 0 $?
done
ls shards/shard-0-of-3.db shards/shard-1-of-3.db shards/shard-2-of-3.db >/dev/null; check "DIR/shard-I-of-N.db" 0 $?
"$bin" sweep merge shards --out merged >merge.json 2>err; check "merge" 0 $?
js merge.json '.flights_added == 24 and .missing_cases == 0'; check "merge summary" 0 $?
"$bin" sweep report merged --csv >merged.csv
same whole.csv merged.csv; check "merged shards: report --csv byte-identical to the unsharded sweep" 0 $?
t_merged=$(times merged/sweep.db)
first_start=$(for i in 0 1 2; do sqlite3 "file:shards/shard-$i-of-3.db?mode=ro" 'SELECT started_at FROM sweeps'; done | sort -g | head -1)
last_finish=$(for i in 0 1 2; do sqlite3 "file:shards/shard-$i-of-3.db?mode=ro" 'SELECT finished_at FROM sweeps'; done | sort -g | tail -1)
[ "$t_merged" = "$first_start $last_finish" ]
check "the merged sweep spans its shards' flying ($t_merged; shards $first_start to $last_finish)" 0 $?
sleep 0.05
"$bin" sweep merge shards whole --out merged >merge2.json 2>/dev/null; check "merge again, with an overlapping sweep" 0 $?
[ "$(times merged/sweep.db)" = "$t_merged" ]; check "a merge that adds nothing moves no time" 0 $?
js merge2.json '.flights_added == 0 and .flights_recorded == 24'; check "merging twice adds nothing" 0 $?
"$bin" sweep report merged --csv >merged2.csv; same merged2.csv whole.csv; check "still byte-identical" 0 $?

"$bin" sweep report merged >report.txt; check "report (text)" 0 $?
grep -q '^it2_adaptive: 12 flights' report.txt && grep -q '^paired differences it2_adaptive - pid' report.txt \
  && grep -q '^worst flights by rmse/z' report.txt
check "text: per controller, paired differences, worst cases" 0 $?
"$bin" sweep report merged --json >report.json; check "report --json" 0 $?
js report.json '(.cases | length) == 24 and (.aggregates.controllers | length) == 2 and .aggregates.controllers[0].metrics["rmse/z"].n == 12
       and (.aggregates.paired[0].metrics["effort"].ci95 | length) == 2 and .sweep.status == "completed"'
check "json: aggregates and cases" 0 $?
"$bin" sweep report merged --json --csv >/dev/null 2>&1; check "--json and --csv exclude each other" 2 $?
"$bin" sweep report merged --worst rmse/q >/dev/null 2>&1; check "--worst of an unknown metric" 2 $?
# A database that is not there is an I/O failure (exit 1) naming the path and the system's reason.
"$bin" sweep report shards >/dev/null 2>err; check "report of a folder without sweep.db exits 1" 1 $?
grep -q 'shards/sweep.db: cannot read: No such file or directory' err && grep -q 'merge' err
check "names the file, the reason, and says to merge first" 0 $?
"$bin" sweep report nowhere.db >/dev/null 2>err; check "report of a missing file exits 1" 1 $?
grep -q '^octosim: nowhere.db: cannot read: No such file or directory$' err; rc=$?
check "names it: $(head -1 err)" 0 $rc
"$bin" sweep merge nowhere shards --out gone >/dev/null 2>err; check "merge of a missing input exits 1" 1 $?
grep -q '^octosim: nowhere: cannot read: No such file or directory$' err && [ ! -e gone ]
check "names it, and merges nothing" 0 $?
mkdir empty
"$bin" sweep merge empty --out gone >/dev/null 2>err; check "merge with no shard found exits 1" 1 $?
grep -q '^octosim: empty: no sweep databases' err && [ ! -e gone ]; check "names the folder, writes nothing" 0 $?

# The table is for people: no exponents at ordinary magnitudes (12 s: some 12000 steps).
jq '.base.duration = 12 | .controllers = ["pid"] | del(.random) | .grid = {"/plant/mass": [1.5]}
    | .metrics = ["steps", "effort"]' spec.json >big.json
"$bin" sweep run big.json --out big >/dev/null 2>&1; check "a 12 s sweep" 0 $?
"$bin" sweep report big >big.txt && steps=$("$bin" sweep report big --json | jq '.aggregates.controllers[0].metrics.steps.p50')
grep -Eq "^  steps +1 +$steps " big.txt && [ "$steps" -ge 10000 ] && ! grep -q 'e+' big.txt
rc=$?  # before the description's $(...) sets $?
check "report: $steps steps read $steps, no e+: $(grep '^  steps' big.txt)" 0 $rc

# The estimation and fdi metrics of octosim run are a sweep's too; a flight without fdi lacks
# its metrics: they are recorded as missing (null) and the report counts and names them.
cat >fdi.json <<'EOF'
{"base": {"scenario": "sensor_fusion", "duration": 1.5}, "controllers": ["it2_adaptive"],
 "grid": {"/fdi/enabled": [false, true]},
 "metrics": ["fdi/detections", "fdi/false_alarms", "estimation/nees_mean", "estimation/position_rmse/x"]}
EOF
"$bin" sweep run fdi.json --out fdi >/dev/null 2>err; check "a sensor_fusion sweep of estimation and fdi metrics" 0 $?
"$bin" sweep report fdi --json >fdi.out
js fdi.out '.aggregates.controllers[0].metrics as $m | $m["fdi/detections"].n == 1 and $m["fdi/detections"].missing == 1
  and $m["estimation/nees_mean"].n == 2 and $m["estimation/nees_mean"].missing == 0
  and (.cases[0].metrics["fdi/detections"] == null) and (.cases[1].metrics["fdi/detections"] | type) == "number"'
check "aggregated; the flight without fdi has it missing" 0 $?
"$bin" sweep report fdi | grep -q 'fdi/detections: missing from 1 of 2 completed flights'
check "the text report names the missing metric" 0 $?

# A missing shard is named, and the merge exits 5.
mkdir partial && cp shards/shard-0-of-3.db shards/shard-2-of-3.db partial/
"$bin" sweep merge partial --out partial >/dev/null 2>err; check "merge with a shard missing exits 5" 5 $?
grep -q '4 of 12 cases missing: 1, 4, 7, 10' err && grep -q '1/3 (4 of 4 cases)' err; check "names the missing cases and shard" 0 $?
cp shards/shard-1-of-3.db partial/
"$bin" sweep merge partial --out partial >/dev/null 2>&1; check "merging the missing shard in completes it" 0 $?

# Shards of different specs are refused, naming both hashes.
jq '.random.seed = 8' spec.json >other.json
"$bin" sweep run other.json --out other --shard 1/3 >/dev/null 2>&1
mkdir mixed && cp shards/shard-0-of-3.db mixed/ && cp other/shard-1-of-3.db mixed/
h1=$(jq -r .spec_hash whole.json)
h2=$("$bin" sweep run other.json --out other --shard 1/3 2>/dev/null | jq -r .spec_hash)
"$bin" sweep merge mixed --out mixedout >/dev/null 2>err; check "different specs refused" 2 $?
grep -q "$h1" err && grep -q "$h2" err; check "names both spec hashes" 0 $?
[ ! -e mixedout ]; check "a refused merge leaves nothing behind (issue 21, finding 14)" 0 $?
mkdir mixedout2
"$bin" sweep merge mixed --out mixedout2 >/dev/null 2>&1; check "refused into an existing folder" 2 $?
[ -z "$(ls -A mixedout2)" ]; check "which stays empty" 0 $?
"$bin" sweep merge mixed shards --out merged >/dev/null 2>&1; check "refused into an existing sweep.db" 2 $?
[ "$(times merged/sweep.db)" = "$t_merged" ] && "$bin" sweep report merged --csv | cmp -s - whole.csv
check "which is as it was" 0 $?
"$bin" sweep run other.json --out whole >/dev/null 2>err; check "another spec into a used DIR refused" 2 $?

# Bad input: exit 2 before anything flies, naming the place in the spec.
jq '.grid["/plant/mass"] = [1.4, 1.8, -1]' spec.json >bad.json
"$bin" sweep run bad.json --out bad >/dev/null 2>err; check "bad value exits 2" 2 $?
grep -q '/grid/~1plant~1mass/2: case 6, controller 0 (it2_adaptive): /plant/mass: must be in (0, 1000] kg, got -1 kg' err
check "names the pointer, the case and the field" 0 $?
[ ! -e bad ]; check "nothing written" 0 $?
jq '.grid["/plant/mas"] = [1]' spec.json >bad.json
"$bin" sweep run bad.json >/dev/null 2>err; check "unknown pointer exits 2" 2 $?
grep -q '/grid/~1plant~1mas: .*unknown field' err; check "names the unknown pointer" 0 $?
jq '.random.draws["/plant/Ix"].min = 0.07' spec.json >bad.json
"$bin" sweep run bad.json >/dev/null 2>err; check "min > max exits 2" 2 $?
grep -q '/random/draws/~1plant~1Ix/min: must be <= max' err; check "names min" 0 $?
jq '.max_cases = 5' spec.json >bad.json
"$bin" sweep run bad.json >/dev/null 2>err; check "more cases than max_cases exits 2" 2 $?
jq '.random.n = 200000' spec.json >bad.json
"$bin" sweep run bad.json >/dev/null 2>err; check "200000 draws exit 2" 2 $?
grep -q '/random/n: the sweep has 800000 cases (grid 4 x random 200000), more than max_cases (100000)' err && ! grep -q 'e+' err
rc=$?  # before the description's $(...) sets $?
check "counts are whole numbers: $(head -1 err)" 0 $rc
jq '.grid["/plant/mass"] = []' spec.json >bad.json
"$bin" sweep run bad.json >/dev/null 2>err; check "an empty grid axis exits 2" 2 $?
grep -q 'must be a non-empty list of values, got an empty array' err; rc=$?
check "says what it got: $(head -1 err)" 0 $rc
"$bin" sweep run spec.json --case-cap 10 >/dev/null 2>err; check "more cases than the hard cap exits 2" 2 $?
grep -q 'more than max_cases (10)' err; check "says so" 0 $?
echo '{"base": ' >bad.json
"$bin" sweep run bad.json >/dev/null 2>&1; check "invalid JSON exits 2" 2 $?
"$bin" sweep run missing.json >/dev/null 2>err; check "missing spec file exits 1 (I/O)" 1 $?
grep -q '^octosim: missing.json: cannot read: No such file or directory$' err; rc=$?
check "names it with the reason: $(head -1 err)" 0 $rc
mkdir specdir
"$bin" sweep run specdir >/dev/null 2>err; check "a folder as the spec exits 1" 1 $?
grep -q '^octosim: specdir: cannot read: Is a directory$' err; rc=$?
check "says why: $(head -1 err)" 0 $rc

# Shards: out of range, malformed, from the environment.
"$bin" sweep run spec.json --out s --shard 3/3 >/dev/null 2>err; check "shard 3/3 exits 2" 2 $?
grep -q 'out of range' err; check "says out of range" 0 $?
"$bin" sweep run spec.json --out s --shard 1 >/dev/null 2>&1; check "shard without COUNT exits 2" 2 $?
"$bin" sweep run spec.json --out s --shard env/3 >/dev/null 2>err; check "env index unset exits 2" 2 $?
grep -q 'JOB_COMPLETION_INDEX' err && grep -q 'SLURM_ARRAY_TASK_ID' err; check "names both variables" 0 $?
JOB_COMPLETION_INDEX=2 SLURM_ARRAY_TASK_ID=0 "$bin" sweep run spec.json --out envk --shard env/3 >/dev/null 2>&1
check "JOB_COMPLETION_INDEX (Kubernetes)" 0 $?
SLURM_ARRAY_TASK_ID=0 "$bin" sweep run spec.json --out envk --shard env/3 >/dev/null 2>&1
check "SLURM_ARRAY_TASK_ID (Slurm)" 0 $?
SLURM_ARRAY_TASK_ID=1 "$bin" sweep run spec.json --out envk --shard env/3 >/dev/null 2>&1
ls envk/shard-2-of-3.db envk/shard-0-of-3.db envk/shard-1-of-3.db >/dev/null; check "each index its own file" 0 $?
"$bin" sweep merge envk --out envk >/dev/null 2>&1 && "$bin" sweep report envk --csv >envk.csv && same envk.csv whole.csv
check "env-indexed shards merge to the same bytes" 0 $?
SLURM_ARRAY_TASK_ID=x "$bin" sweep run spec.json --out s --shard env/3 >/dev/null 2>&1; check "a non-numeric env index exits 2" 2 $?

# A diverged flight is a result (exit 0); a crashed one (its controller throws) exits 4. The
# crash: MF widths of 5e-324, which the config accepts and the fuzzy system's Gaussian refuses.
cat >div.json <<'EOF'
{"base": {"scenario": "hover", "duration": 1},
 "controllers": ["pid", {"type": "it2_adaptive", "x": {"range": [5e-324, 2]}}],
 "grid": {"/initial_state": [{"z": 0}, {"z": 5, "phi": 1.45}]}}
EOF
"$bin" sweep run div.json --out div >div.out 2>err; check "crashed flights exit 4" 4 $?
js div.out '.diverged == 1 and .crashed == 2 and .flights_recorded == 4'; check "recorded as diverged and crashed" 0 $?
"$bin" sweep report div --csv | grep -q '^0,it2_adaptive,.*,crashed,0,.*sigma'; check "the crash message in the csv" 0 $?
jq '.controllers = ["pid"]' div.json >div2.json
"$bin" sweep run div2.json --out div2 >/dev/null 2>&1; check "a diverged flight alone exits 0" 0 $?

# kill -9 of a shard mid-way, then the same command again, completes it, with the same results.
cat >long.json <<'EOF'
{"base": {"scenario": "hover"}, "controllers": ["it2_adaptive", "pid"],
 "grid": {"/plant/mass": [1.4, 1.8], "/plant/Ix": [0.035, 0.05]},
 "random": {"n": 10, "seed": 3, "draws": {"/disturbances/wind_accel/1": {"dist": "normal", "mean": 0.2, "sd": 0.1}}}}
EOF
"$bin" sweep run long.json --out long --shard 1/3 --workers 1 >/dev/null 2>&1 &
pid=$!
pids+=("$pid")
recorded=0
for _ in $(seq 1 200); do
  recorded=$(sqlite3 "file:long/shard-1-of-3.db?mode=ro" 'SELECT COUNT(*) FROM sweep_flights' 2>/dev/null || echo 0)
  [ "${recorded:-0}" -ge 3 ] && break
  sleep 0.02
done
{ kill -9 "$pid" && wait "$pid"; } 2>/dev/null
check "shard killed with kill -9 (after $recorded flights were recorded)" 137 $?
"$bin" sweep run long.json --out long --shard 1/3 --workers 2 >rerun.json 2>/dev/null; check "rerun of the killed shard" 0 $?
js rerun.json '.this_invocation.flights_already_recorded > 0 and .this_invocation.flights_already_recorded < 26
  and .this_invocation.flights_flown == 26 - .this_invocation.flights_already_recorded and .flights_recorded == 26
  and .completed + .diverged + .crashed == 26'
rc=$?  # before the description's $(...) sets $?
check "the rerun resumed ($(jq -c '{flights_recorded, this_invocation}' rerun.json))" 0 $rc
"$bin" sweep run long.json --out longref --shard 1/3 --workers 2 >/dev/null 2>&1
"$bin" sweep report long/shard-1-of-3.db --csv >long.csv && "$bin" sweep report longref/shard-1-of-3.db --csv >longref.csv \
  && same long.csv longref.csv
check "the resumed shard is byte-identical to one flown at once" 0 $?

# SIGTERM (a scheduler's preemption) stops a shard cleanly: what landed is committed, exit 143.
"$bin" sweep run long.json --out term --shard 1/3 --workers 1 >term.json 2>/dev/null &
pid=$!
pids+=("$pid")
for _ in $(seq 1 200); do
  recorded=$(sqlite3 "file:term/shard-1-of-3.db?mode=ro" 'SELECT COUNT(*) FROM sweep_flights' 2>/dev/null || echo 0)
  [ "${recorded:-0}" -ge 2 ] && break
  sleep 0.02
done
kill -TERM "$pid"
wait "$pid"
check "SIGTERM stops the shard with 143" 143 $?
js term.json '.status == "cancelled" and .flights_recorded > 0 and .flights_recorded < 26'; check "what landed is recorded" 0 $?
"$bin" sweep run long.json --out term --shard 1/3 >/dev/null 2>&1 && "$bin" sweep report term/shard-1-of-3.db --csv >term.csv \
  && same term.csv longref.csv
check "resumed after SIGTERM, the same results" 0 $?

"$bin" sweep --help >help.txt; check "sweep --help" 0 $?
grep -q -- '--shard' help.txt && grep -q -- '--worst' help.txt; check "lists every subcommand's flags" 0 $?

exit $fail
