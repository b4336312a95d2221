#!/usr/bin/env bash
# The /api/sweeps contract (issue 12): bad specs are a 400 naming the spec's pointer before
# anything flies; a sweep runs to completed with a progress stream that ends; its cases page
# and sort as the store does; a case flown again as a run gives the same metrics; its CSV is
# byte-identical to `octosim sweep report --csv` of the same spec flown by the command line; an
# interactive run launched during a large sweep gets the workers within a couple of flights;
# cancel, delete, the queue, import of a sweep file (idempotent), and a stopped or killed server
# resuming its sweep to the same results; a spec's own body limit; controllers by name; every
# refused query parameter named; times that move only when flights do.
source "$(dirname "$0")/lib.sh"

start_server --max-sweep-cases 500 --run-rate 0

# --- bad specs: 400, problem+json, the pointer named, nothing created
post_json /api/sweeps '{"base":{"scenario":"hover"},"controllers":["pid"],"grid":{"/plant/nope":[1]}}'
expect_problem 400 "unknown pointer"
check "unknown pointer named" jq -e '[.errors[].pointer] | index("/grid/~1plant~1nope")' "$TMP/body"
post_json /api/sweeps '{"base":{"scenario":"hover"},"controllers":["pid"],"grid":{"/plant/mass":[1.2,-3]}}'
expect_problem 400 "a value the field rejects"
check "bad grid value's pointer" jq -e '[.errors[].pointer] | index("/grid/~1plant~1mass/1")' "$TMP/body"
post_json /api/sweeps '{"base":{"scenario":"hover"},"controllers":["pid"],"random":{"n":3,"seed":1,"draws":{"/plant/mass":{"dist":"uniform","min":2,"max":1}}}}'
expect_problem 400 "min > max"
check "min > max names the draw" jq -e '[.errors[].pointer] | any(startswith("/random/draws/~1plant~1mass"))' "$TMP/body"
post_json /api/sweeps '{"base":{"scenario":"hover"},"controllers":["pid"],"grid":{"/plant/mass":[]}}'
expect_problem 400 "an empty grid"
post_json /api/sweeps '{"base":{"scenario":"hover"},"controllers":["pid"],"random":{"n":501,"seed":1,"draws":{"/plant/mass":{"dist":"uniform","min":1,"max":2}}}}'
expect_problem 400 "more cases than the server's cap (--max-sweep-cases 500)"
check "the cap is named" jq -e '.detail | test("500")' "$TMP/body"
post_json /api/sweeps 'not json'
expect_problem 400 "not JSON"
req GET /api/sweeps
expect 200 "list"
check "nothing was created by the bad specs" jq -e '.sweeps == []' "$TMP/body"

# --- a small sweep: hover, 2 controllers, a grid × random draws
spec='{"name": "api test", "base": {"scenario": "hover", "duration": 2},
 "controllers": ["it2_adaptive", "pid"],
 "grid": {"/plant/mass": [1.4, 1.8]},
 "random": {"n": 4, "seed": 11, "draws": {"/plant/Ix": {"dist": "uniform", "min": 0.03, "max": 0.06},
   "/initial_state/z": {"dist": "normal", "mean": 0.5, "sd": 0.2, "min": 0}}},
 "metrics": ["rmse/z", "max_abs_error/z", "max_tilt", "effort"], "max_cases": 500}'
# max_cases as given: the server's cap (500) would otherwise be this spec's, and its hash not the
# command line's, which the import of the command line's file below needs.
echo "$spec" >"$TMP/spec.json"
post_json /api/sweeps "$spec"
expect 202 "POST /api/sweeps"
check "202 body: queued, 8 cases, 16 flights, links, normalised spec" jq -e '(.id|test("^[0-9a-z]{16}$"))
  and (.status == "queued" or .status == "running") and .n_cases == 8 and .n_flights == 16
  and .links.self == "/api/sweeps/\(.id)" and .spec.random.n == 4 and .progress.flights_total == 16' "$TMP/body"
sid=$(jqb .id)
check "Location" [ "$(header Location)" = "/api/sweeps/$sid" ]

# The progress stream: progress events, then end, then the body ends.
curl -sN --max-time 60 "$BASE/api/sweeps/$sid/progress" >"$TMP/sse" || true
check "progress stream has progress events" grep -q '^event: progress' "$TMP/sse"
check "progress stream ends with end: completed" bash -c "tail -3 '$TMP/sse' | grep -q 'data: {\"status\":\"completed\"}'"
check "last progress is 16 of 16" bash -c "grep '^data: {\"cases' '$TMP/sse' | tail -1 | cut -c7- | jq -e '.flights_done == 16 and .fraction == 1 and .cases_done == 8'"

req GET "/api/sweeps/$sid"
expect 200 "GET sweep"
check "completed with aggregates per controller and paired" jq -e '.status == "completed" and .flights_recorded == 16
  and .controllers == ["it2_adaptive","pid"] and .metrics == ["rmse/z","max_abs_error/z","max_tilt","effort"]
  and .params == ["/plant/mass","/initial_state/z","/plant/Ix"]
  and (.aggregates.controllers | length) == 2 and all(.aggregates.controllers[]; .flights == 8
    and (.metrics["rmse/z"] | .n == 8 and .p25 <= .p50 and .p50 <= .p75 and .min <= .p5 and .p95 <= .max))
  and (.aggregates.paired | length) == 1' "$TMP/body"
req GET "/api/sweeps/$sid?aggregates=false"
check "aggregates=false leaves them out (no member at all)" jq -e '(has("aggregates") | not) and .progress.flights_done == 16' "$TMP/body"
req GET "/api/sweeps/$sid?worst_by=nope"
expect_problem 400 "worst_by must be a metric"

# Every query parameter a sweep route refuses is named in the problem's errors, as the run
# routes name theirs (issue 21, findings 10 and 11).
for q in "?worst_by=nope worst_by" "?worst_n=x worst_n" "?aggregates=maybe aggregates" \
  "/cases?sort=nope sort" "/cases?order=up order" "/cases?status=exploded status" "/cases?limit=0 limit" \
  "/cases?offset=-1 offset" "/cases?controller=smc controller" "/cases?controller=7 controller"; do
  set -- $q
  req GET "/api/sweeps/$sid$1"
  expect_problem 400 "$1"
  check "$1: the problem names $2 ($(head -c 300 "$TMP/body"))" jq -e --arg p "$2" \
    '(.errors | length) == 1 and (.errors[0] | tostring | contains($p)) and (.detail | contains($p))' "$TMP/body"
done
req GET "/api/sweeps/$sid/cases?controller=smc"
check "an unknown controller: the sweep's are listed, by name and index" jq -e '.detail | contains("it2_adaptive (0), pid (1)")' "$TMP/body"

# Cases: paged, sorted by a metric as the values say, filtered by controller.
req GET "/api/sweeps/$sid/cases?limit=5&offset=0"
expect 200 "cases page"
check "page of 5 of 16, by case then controller" jq -e '.total == 16 and (.cases|length) == 5
  and [.cases[] | [.case, .controller_index]] == [[0,0],[0,1],[1,0],[1,1],[2,0]]' "$TMP/body"
req GET "/api/sweeps/$sid/cases?sort=effort&order=desc&limit=1000"
expect 200 "cases sorted by effort"
check "sorted descending by effort" jq -e '[.cases[].metrics.effort] as $v | ($v|length) == 16 and $v == ($v|sort|reverse)' "$TMP/body"
req GET "/api/sweeps/$sid/cases?controller=1&limit=1000"
check "controller filter" jq -e '.total == 8 and all(.cases[]; .controller == "pid")' "$TMP/body"
req GET "/api/sweeps/$sid/cases?controller=pid&limit=1000"
expect 200 "a controller by its name"
check "controller=pid: its 8 flights" jq -e '.total == 8 and all(.cases[]; .controller == "pid" and .controller_index == 1)' "$TMP/body"
req GET "/api/sweeps/$sid/cases/5/pid"
expect 200 "one flight, its controller by name"
check "case 5 of pid" jq -e '.case == 5 and .controller_index == 1' "$TMP/body"
req GET "/api/sweeps/$sid/cases?sort=nope"
expect_problem 400 "sort by an unknown metric"
check "the sweep's metrics are listed" jq -e '.detail | test("rmse/z")' "$TMP/body"
req GET "/api/sweeps/$sid/cases?limit=0"
expect_problem 400 "limit 0"
req GET "/api/sweeps/$sid/cases?status=exploded"
expect_problem 400 "unknown status"

# A case flown again as an ordinary run: the same config, the same metrics (deterministic).
req GET "/api/sweeps/$sid/cases/5/1"
expect 200 "one flight"
check "flight 5/pid with its config" jq -e '.case == 5 and .controller == "pid" and .config.controller.type == "pid"
  and .config.plant.mass == .params["/plant/mass"] and .config.plant.Ix == .params["/plant/Ix"]' "$TMP/body"
cp "$TMP/body" "$TMP/flight.json"
post_json /api/runs "$(jq -c .config "$TMP/flight.json")"
expect 201 "the flight's config as a run"
rid=$(jqb .id)
wait_status "$rid" completed
check "the run's metrics are the flight's" jq -e --slurpfile f "$TMP/flight.json" '.metrics.rmse.z == $f[0].metrics["rmse/z"]
  and .metrics.effort == $f[0].metrics.effort and .metrics.max_tilt == $f[0].metrics.max_tilt' "$TMP/body"
req GET "/api/sweeps/$sid/cases/99/0"
expect_problem 404 "no such case"
req GET "/api/sweeps/$sid/cases/0/7"
expect_problem 404 "no such controller"

# The CSV: streamed, the same bytes as the command line's report of the same spec.
req GET "/api/sweeps/$sid/results.csv"
expect 200 "results.csv"
check "CSV content type" bash -c "[[ '$(header Content-Type)' == text/csv* ]]"
check "chunked" bash -c "grep -qi '^transfer-encoding: chunked' '$TMP/headers'"
cp "$TMP/body" "$TMP/server.csv"
"$OCTOSIM" sweep run "$TMP/spec.json" --out "$TMP/cli" --workers 2 >/dev/null 2>&1
"$OCTOSIM" sweep report "$TMP/cli" --csv >"$TMP/cli.csv"
check "CSV has 17 lines" [ "$(wc -l <"$TMP/server.csv")" -eq 17 ]
check "server CSV == octosim sweep report --csv" cmp -s "$TMP/server.csv" "$TMP/cli.csv"

# The same spec's file imported into the server that flew it: nothing added, and the sweep's
# times, elapsed time and rate stay those of its flying, however often (issue 21, finding 7).
pace() { req GET "/api/sweeps/$sid?aggregates=false"; jq -c '[.status, .started_at, .finished_at, .progress.elapsed_s, .progress.rate_flights_per_s]' "$TMP/body"; }
pace_before=$(pace)
check "a finished sweep has a pace ($pace_before)" jq -e '.progress.elapsed_s > 0 and .progress.rate_flights_per_s > 0' "$TMP/body"
for i in 1 2; do
  sleep 0.2
  req POST /api/sweeps/import -H 'Content-Type: application/vnd.sqlite3' --data-binary "@$TMP/cli/sweep.db"
  expect 201 "import the command line's file of the same spec ($i)"
  check "it is the server's own sweep, nothing added" jq -e --arg id "$sid" '.ids == [$id] and .flights_added == 0' "$TMP/body"
done
check "its times and pace did not move ($pace_before, now $(pace))" [ "$(pace)" = "$pace_before" ]

# A spec has its own body limit, 4 MiB: one of 1.3 MB (100000 choices) flies; a larger body is a
# 413 of our own problem type; the run body's limit stays 64 KiB (issue 21, finding 9).
jq -nc '{name: "a long list of masses", base: {scenario: "hover", duration: 0.5}, controllers: ["pid"],
  random: {n: 2, seed: 1, draws: {"/plant/mass": {dist: "choice", values: [range(0; 100000) | 1.4 + . * 1e-6]}}}}' >"$TMP/longspec.json"
check "the spec is over 1 MB ($(wc -c <"$TMP/longspec.json") bytes)" [ "$(wc -c <"$TMP/longspec.json")" -gt 1000000 ]
req POST /api/sweeps -H 'Content-Type: application/json' --data-binary "@$TMP/longspec.json"
expect 202 "POST a 1.3 MB spec"
long_id=$(jqb .id)
for _ in $(seq 1 300); do
  req GET "/api/sweeps/$long_id?aggregates=false"
  [ "$(jqb .status)" = completed ] && break
  sleep 0.1
done
check "the long spec flew" jq -e '.status == "completed" and .flights_recorded == 2' "$TMP/body"
head -c $((4 * 1024 * 1024 + 1)) /dev/zero | tr '\0' ' ' >"$TMP/huge.json"
req POST /api/sweeps -H 'Content-Type: application/json' --data-binary "@$TMP/huge.json"
expect_problem 413 "a spec over 4 MiB"
check "413 has our problem type and names the limit" jq -e '.type == "urn:octosim:problem:body-too-large" and (.detail | contains("4194304 bytes"))' "$TMP/body"
head -c 70000 /dev/zero | tr '\0' ' ' >"$TMP/70k.json"
req POST /api/runs -H 'Content-Type: application/json' --data-binary "@$TMP/70k.json"
expect_problem 413 "a run body over 64 KiB"
check "the run body's 413, typed" jq -e '.type == "urn:octosim:problem:body-too-large" and (.detail | contains("65536 bytes"))' "$TMP/body"

# --- cancel, delete, 404s
req POST "/api/sweeps/$sid/cancel"
expect_problem 409 "cancel a completed sweep"
req GET /api/sweeps/zzzzzzzzzzzzzzzz
expect_problem 404 "unknown sweep"
req GET /api/sweeps/not-an-id/cases
expect_problem 404 "junk id"

# --- fairness: a large paper sweep holds both workers; a run launched meanwhile starts within
# a couple of flights (a paper flight is ≈ 0.25 s here: "within a second"). Counted in flights
# recorded by the sweep between the POST's answer and the run's first simulated time, not in wall time.
big='{"name":"big","base":{"scenario":"paper"},"controllers":["it2_adaptive","smc"],
 "random":{"n":30,"seed":5,"draws":{"/plant/mass":{"dist":"uniform","min":1.6,"max":2.4}}}}'
post_json /api/sweeps "$big"
expect 202 "big sweep"
big_id=$(jqb .id)
post_json /api/sweeps "$spec"
expect 202 "a second sweep waits"
queued_id=$(jqb .id)
check "the second is queued, first in line" jq -e '.status == "queued" and .progress.queue_position == 1' "$TMP/body"
for _ in $(seq 1 200); do  # until the big sweep has flights landing
  req GET "/api/sweeps/$big_id?aggregates=false"
  [ "$(jqb .progress.flights_done)" -ge 4 ] && break
  sleep 0.05
done
t0=$(date +%s.%N)
post_json /api/runs '{"scenario":"hover","duration":30,"pace":1}'
expect 201 "an interactive run during the sweep"
live=$(jqb .id)
# Counted from the 201, when the run is in the engine's queue: what the POST itself took (the
# service's executor and SQLite, slower on a loaded machine) is not the engine's fairness.
req GET "/api/sweeps/$big_id?aggregates=false"
before=$(jqb .progress.flights_done)
echo "POST /api/runs answered after $(awk "BEGIN{printf \"%.3f\", $(date +%s.%N) - $t0}") s"
for _ in $(seq 1 1000); do  # one curl per look, nothing else: the loop's own cost stays small
  st=$(curl -s --max-time 5 "$BASE/api/runs/$live" | sed -n 's/.*"sim_time":\([-0-9.e+]*\).*/\1/p')
  case "$st" in "" | 0 | 0.0) ;; *) break ;; esac
done
t1=$(date +%s.%N)
req GET "/api/sweeps/$big_id?aggregates=false"
after=$(jqb .progress.flights_done)
echo "interactive run's first step after $(awk "BEGIN{printf \"%.3f\", $t1 - $t0}") s; the sweep recorded $((after - before)) flights meanwhile"
check "the run started while the sweep recorded at most 6 flights (got $((after - before)))" [ $((after - before)) -le 6 ]
req POST "/api/runs/$live/cancel"

req DELETE "/api/sweeps/$big_id"
expect_problem 409 "delete a running sweep"
req POST "/api/sweeps/$queued_id/cancel"
expect 202 "cancel the queued sweep"
check "it was queued" jq -e '.was == "queued"' "$TMP/body"
req GET "/api/sweeps/$queued_id?aggregates=false"
check "cancelled, nothing flown" jq -e '.status == "cancelled" and .flights_recorded == 0' "$TMP/body"

# --- a server stopped mid-sweep resumes it at the next start, to the same results
stop_server
start_server --max-sweep-cases 500 --run-rate 0
req GET "/api/sweeps/$big_id?aggregates=false"
check "after the restart the sweep is queued or running again" jq -e '.status == "running" or .status == "queued"' "$TMP/body"
# Killed with SIGKILL mid-sweep: it is still found running and resumed.
for _ in $(seq 1 200); do
  req GET "/api/sweeps/$big_id?aggregates=false"
  [ "$(jqb .progress.flights_done)" -ge 30 ] && break
  sleep 0.05
done
kill -KILL "$PID"
wait "$PID" 2>/dev/null || true
PID=""
start_server --max-sweep-cases 500 --run-rate 0
for _ in $(seq 1 600); do
  req GET "/api/sweeps/$big_id?aggregates=false"
  [ "$(jqb .status)" = completed ] && break
  sleep 0.1
done
check "the resumed sweep completed with every flight once" jq -e '.status == "completed" and .flights_recorded == 60
  and .progress.completed + .progress.diverged + .progress.grounded + .progress.crashed == 60' "$TMP/body"
req GET "/api/sweeps/$big_id/results.csv"
cp "$TMP/body" "$TMP/resumed.csv"
echo "$big" >"$TMP/big.json"
"$OCTOSIM" sweep run "$TMP/big.json" --out "$TMP/bigcli" --workers 2 >/dev/null 2>&1
"$OCTOSIM" sweep report "$TMP/bigcli" --csv >"$TMP/bigcli.csv"
check "interrupted twice, the results are the command line's, byte for byte" cmp -s "$TMP/resumed.csv" "$TMP/bigcli.csv"

req DELETE "/api/sweeps/$big_id"
expect 204 "delete a finished sweep"
req GET "/api/sweeps/$big_id"
expect_problem 404 "deleted"

# --- import: a sweep file from the command line; importing again adds nothing
req POST /api/sweeps/import -H 'Content-Type: application/vnd.sqlite3' --data-binary "@$TMP/bigcli/sweep.db"
expect 201 "import a sweep file"
check "one sweep, 60 flights added" jq -e '(.ids|length) == 1 and .flights_added == 60' "$TMP/body"
imp=$(jqb '.ids[0]')
span=$(sqlite3 "file:$TMP/bigcli/sweep.db?mode=ro" 'SELECT finished_at - started_at FROM sweeps')
req GET "/api/sweeps/$imp?aggregates=false"
check "the imported sweep's elapsed time is its flying's ($span s), not the import's" jq -e --argjson s "$span" \
  '(.progress.elapsed_s - $s | fabs) < 1e-6 and (.progress.rate_flights_per_s - 60 / $s | fabs) < 1e-6' "$TMP/body"
imp_pace=$(jq -c '[.started_at, .finished_at, .progress.elapsed_s]' "$TMP/body")
req GET "/api/sweeps/$imp/results.csv"
check "the imported sweep's CSV is the file's" cmp -s "$TMP/body" "$TMP/bigcli.csv"
req POST /api/sweeps/import -H 'Content-Type: application/vnd.sqlite3' --data-binary "@$TMP/bigcli/sweep.db"
expect 201 "import again"
check "idempotent: nothing added, the same sweep" jq -e --arg id "$imp" '.flights_added == 0 and .ids == [$id]' "$TMP/body"
req GET "/api/sweeps/$imp?aggregates=false"
check "imported again: its times stay" [ "$(jq -c '[.started_at, .finished_at, .progress.elapsed_s]' "$TMP/body")" = "$imp_pace" ]
head -c 4096 /dev/urandom >"$TMP/junk.db"
req POST /api/sweeps/import -H 'Content-Type: application/vnd.sqlite3' --data-binary "@$TMP/junk.db"
expect_problem 400 "import junk"
req POST /api/sweeps/import -H 'Content-Type: application/json' --data-binary '{}'
expect_problem 415 "import with the wrong media type"

server_alive "the sweeps suite"
stop_server
finish
