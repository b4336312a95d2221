#!/usr/bin/env bash
# The same run told by `octosim run` and by the server: the same error text for a diverged run,
# the same metric names, and timing figures that mean what their names say (a paced run's
# wall_time_s is its wall clock, equal to timings.wall_s; compute_time_s is its stepping time).
# OCTOSIM_SIMD is checked before anything flies, by `run` and by `serve` alike.
source "$(dirname "$0")/../api/lib.sh" "$1" "$(cd "$(dirname "$0")/../.." && pwd)"

# A run that diverges at once: the CLI's JSON carries the server's error.
diverge='{"scenario":"hover","duration":2,"controller":{"type":"pid"},"initial_state":{"z":5,"phi":1.45}}'
echo "$diverge" >"$TMP/diverge.json"
rc=0
"$OCTOSIM" run "$TMP/diverge.json" >"$TMP/cli.json" 2>"$TMP/cli.err" || rc=$?
check "the CLI's run diverges, exit 3 (got $rc)" [ "$rc" -eq 3 ]
cli_error=$(jq -r .error "$TMP/cli.json")
check "the CLI's JSON names the error and its cause (got $cli_error)" [ "${cli_error%%; unstable: feasible throughout*}" = "tilt exceeded 80 deg" -a "$cli_error" != "tilt exceeded 80 deg" ]
check "the CLI's stderr says the same" grep -qF "$cli_error" "$TMP/cli.err"
"$OCTOSIM" run --scenario hover --controller pid --set duration=1 >"$TMP/ok.json"
check "a completed run's error is null" jq -e '.error == null and .status == "completed"' "$TMP/ok.json"

start_server
post_json /api/runs "$diverge"
expect 201 "create the diverging run"
id=$(jqb .id)
wait_status "$id" diverged
cp "$TMP/body" "$TMP/server.json"
server_error=$(jq -r .error "$TMP/server.json")
check "the server's error equals the CLI's ($server_error = $cli_error)" [ "$server_error" = "$cli_error" ]
check "the same metric names in both" \
  jq -e -n --slurpfile c "$TMP/cli.json" --slurpfile s "$TMP/server.json" \
  '($c[0].metrics | keys) == ($s[0].metrics | keys)'
# Apart from the timing figures the metrics are the same numbers.
check "the same metrics but the timing figures" \
  jq -e -n --slurpfile c "$TMP/cli.json" --slurpfile s "$TMP/server.json" \
  '[$c[0], $s[0]] | map(.metrics | del(.wall_time_s, .compute_time_s, .cpu_time_s, .realtime_factor)) | .[0] == .[1]'
check "the timing figures, each named once" \
  jq -e '.metrics | [keys[] | select(test("_time_s$|realtime"))] == ["compute_time_s", "cpu_time_s", "realtime_factor", "wall_time_s"]' \
  "$TMP/cli.json"

# A paced run: 2 s of flight at pace 1 take 2 s of wall clock, of which little is stepping.
post_json /api/runs '{"scenario":"hover","duration":2,"pace":1,"controller":{"type":"pid"}}'
expect 201 "create the paced run"
paced=$(jqb .id)
wait_status "$paced" completed
cp "$TMP/body" "$TMP/paced.json"
check "wall_time_s is the wall clock: $(jq -c .metrics.wall_time_s "$TMP/paced.json") s for 2 s at pace 1" \
  jq -e '.metrics.wall_time_s >= 1.9 and .metrics.wall_time_s < 10' "$TMP/paced.json"
check "timings.wall_s is the same value as metrics.wall_time_s" \
  jq -e '.timings.wall_s == .metrics.wall_time_s' "$TMP/paced.json"
check "compute_time_s, the stepping, is a small part of it: $(jq -c .metrics.compute_time_s "$TMP/paced.json") s" \
  jq -e '.metrics.compute_time_s > 0 and .metrics.compute_time_s < .metrics.wall_time_s / 2' "$TMP/paced.json"
check "realtime_factor = sim time / wall_time_s, about the pace: $(jq -c .metrics.realtime_factor "$TMP/paced.json")" \
  jq -e '(.metrics.realtime_factor - .sim_time / .metrics.wall_time_s | fabs) < 1e-9 and
         .metrics.realtime_factor > 0.8 and .metrics.realtime_factor <= 1.05' "$TMP/paced.json"
check "cpu_time_s is positive" jq -e '.metrics.cpu_time_s > 0' "$TMP/paced.json"
stop_server

# OCTOSIM_SIMD takes best or portable: anything else is refused, naming the variable (a server
# that starts instead is stopped by the timeout).
rc=0
OCTOSIM_SIMD=bogus timeout 20 "$OCTOSIM" serve --host 127.0.0.1 --port 0 --db "$TMP/refused.db" >/dev/null 2>"$TMP/simd.err" || rc=$?
check "serve with OCTOSIM_SIMD=bogus refuses to start, exit 2 (got $rc)" [ "$rc" -eq 2 ]
check "and names the variable and its values: $(cat "$TMP/simd.err")" grep -q 'OCTOSIM_SIMD: must be best or portable' "$TMP/simd.err"
check "no database was created" [ ! -e "$TMP/refused.db" ]
finish
