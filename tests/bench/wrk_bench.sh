#!/usr/bin/env bash
# Benchmark, not a test: prints figures and asserts nothing on time (issue #10, "the I/O threads
# only read, route and write").
#   tests/bench/wrk_bench.sh <octosim> <source tree>
# Starts its own server (temporary database, free port, --workers 2, --run-rate 0), fills the
# database with ~200 finished short runs, then measures with wrk (2 threads, 50 connections,
# 10 s each; WRK_THREADS, WRK_CONNECTIONS, WRK_DURATION and BENCH_RUNS override these):
#   GET /api/runs/{id}       a finished run
#   GET /api/health
#   GET /api/runs?limit=20   the newest 20 of the ~200 runs
# and prints req/s, mean and 99th-percentile latency, and any non-2xx answers or socket errors,
# as a table. wrk shares the machine's cores with the server.
source "$(dirname "$0")/../api/lib.sh"

THREADS=${WRK_THREADS:-2}
CONNS=${WRK_CONNECTIONS:-50}
DURATION=${WRK_DURATION:-10s}
RUNS=${BENCH_RUNS:-200}
command -v wrk >/dev/null || { echo "wrk is not installed (scripts/install-deps.sh test)" >&2; exit 1; }

start_server --run-rate 0 --queue 256 --migrations "$ROOT/db" --web "$ROOT/web"

# ~200 short runs; a 503 (queue full) is met by waiting its Retry-After.
first=""
for _ in $(seq 1 "$RUNS"); do
  for _try in $(seq 1 100); do
    post_json /api/runs '{"scenario":"hover","duration":1,"record_every":100}'
    [ "$STATUS" = 201 ] && break
    if [ "$STATUS" = 503 ] || [ "$STATUS" = 429 ]; then
      ra=$(header Retry-After || true)
      sleep "${ra:-1}"
      continue
    fi
    echo "POST /api/runs answered $STATUS: $(body)" >&2
    exit 1
  done
  [ -n "$first" ] || first=$(jqb .id)
done
# Wait (with a deadline) until nothing is queued or running.
deadline=$((SECONDS + 300))
until req GET /api/health && [ "$(jqb '.queue_depth + .active_runs')" = 0 ]; do
  [ "$SECONDS" -lt "$deadline" ] || { echo "runs still queued after 300 s" >&2; exit 1; }
  sleep 0.2
done
req GET "/api/runs/$first"
[ "$(jqb .status)" = completed ] || { echo "run $first is $(jqb .status)" >&2; exit 1; }
req GET "/api/runs?limit=1000"
in_db=$(jqb '.runs | length')
req GET "/api/runs?limit=20"
if [ "$STATUS" != 200 ] || [ "$(jqb '.runs | length')" != 20 ]; then
  echo "the list is not 20 runs: $(body | head -c 300)" >&2
  exit 1
fi

# wrk_one NAME PATH: one wrk run; appends a table row to $TMP/rows and a JSON object to $TMP/json.
wrk_one() {
  local name=$1 path=$2 out="$TMP/wrk-$1.txt"
  wrk -t"$THREADS" -c"$CONNS" -d"$DURATION" --latency "$BASE$path" >"$out" 2>&1
  local rps avg p99 non2xx sockerr
  rps=$(awk '/^Requests\/sec:/ {print $2}' "$out")
  avg=$(awk '$1 == "Latency" {print $2; exit}' "$out")
  p99=$(awk '$1 == "99%" {print $2}' "$out")
  non2xx=$(awk '/Non-2xx or 3xx responses:/ {print $NF}' "$out")
  sockerr=$(sed -n 's/.*Socket errors: //p' "$out")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$path" "${rps:-?}" "${avg:-?}" "${p99:-?}" "${non2xx:-0}" "${sockerr:-none}" >>"$TMP/rows"
  jq -nc --arg name "$name" --arg path "$path" --arg rps "${rps:-0}" --arg avg "${avg:-}" --arg p99 "${p99:-}" \
    --arg non2xx "${non2xx:-0}" --arg sockerr "${sockerr:-}" \
    '{name: $name, path: $path, req_per_s: ($rps | tonumber), latency_avg: $avg, latency_p99: $p99,
      non_2xx: ($non2xx | tonumber), socket_errors: $sockerr}' >>"$TMP/json"
}

: >"$TMP/rows"
: >"$TMP/json"
echo "wrk -t$THREADS -c$CONNS -d$DURATION against $BASE ($in_db runs in the database)" >&2
wrk_one run "/api/runs/$first"
wrk_one health /api/health
wrk_one list "/api/runs?limit=20"
stop_server >/dev/null

load=$(cut -d' ' -f1 /proc/loadavg)
jq -s --arg bin "$OCTOSIM" --argjson runs "$in_db" --arg t "$THREADS" --arg c "$CONNS" --arg d "$DURATION" \
  --argjson load "$load" \
  '{bench: "wrk_bench", binary: $bin, runs_in_db: $runs, threads: ($t | tonumber), connections: ($c | tonumber),
    duration: $d, load_avg_1min_at_end: $load, results: .}' "$TMP/json"
echo
{
  printf 'endpoint\tpath\treq/s\tlatency avg\tp99\tnon-2xx\tsocket errors\n'
  cat "$TMP/rows"
} | column -t -s $'\t'
