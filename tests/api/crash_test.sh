#!/usr/bin/env bash
# kill -9 while telemetry is being written, at several moments; restart on the same file:
# the database is intact, completed runs keep every row and their metrics, the rest are
# `interrupted`.
source "$(dirname "$0")/lib.sh"

csv_sum() { curl -s --max-time 20 "$BASE/api/runs/$1/telemetry?format=csv" | sha256sum | cut -d' ' -f1; }
rows() { curl -s --max-time 20 "$BASE/api/runs/$1/telemetry?format=json" | jq '.rows | length'; }

start_server
post_json /api/runs '{"scenario":"hover","controller":{"type":"pid"},"duration":8,"record_every":2}'
expect 201 "a short run"
done_id=$(jqb .id)
wait_status "$done_id" completed
done_sum=$(csv_sum "$done_id")
done_rows=$(rows "$done_id")
req GET "/api/runs/$done_id"
done_metrics=$(jq -c '.metrics.rmse' "$TMP/body")
check "completed run has 4000 rows" [ "$done_rows" -eq 4000 ]

for round in 1 2 3; do
  # A paced run that records every step: telemetry keeps arriving while we watch.
  post_json /api/runs '{"scenario":"paper","controller":{"type":"pid"},"pace":4,"record_every":1}'
  expect 201 "round $round: a long paced run"
  live=$(jqb .id)
  wait_status "$live" running
  first=0
  for _ in $(seq 1 100); do
    first=$(rows "$live")
    [ "$first" -gt 0 ] && break
    sleep 0.1
  done
  sleep "0.$((round * 3))"
  second=$(rows "$live")
  check "round $round: telemetry grows while we watch ($first then $second rows)" [ "$second" -gt "$first" ]
  kill -KILL "$PID"
  wait "$PID" 2>/dev/null || true
  PID=""
  check "round $round: integrity_check ok" [ "$(sqlite3 "$TMP/octosim.db" 'PRAGMA integrity_check;')" = ok ]

  start_server
  req GET "/api/runs/$live"
  check "round $round: the killed run is interrupted" [ "$(jqb .status)" = interrupted ]
  req GET "/api/runs/$done_id"
  check "round $round: the completed run is still completed" [ "$(jqb .status)" = completed ]
  check "round $round: its metrics are intact" [ "$(jq -c '.metrics.rmse' "$TMP/body")" = "$done_metrics" ]
  check "round $round: its telemetry is byte-identical" [ "$(csv_sum "$done_id")" = "$done_sum" ]
  req GET "/api/runs/$live/telemetry?format=json"
  expect 200 "round $round: the killed run's telemetry is readable"
  check "round $round: what it kept is whole rows in time order" \
    jq -e '.rows as $r | [range(1; $r | length)] | all(. as $k | $r[$k][0] > $r[$k - 1][0])' "$TMP/body"
done
stop_server
finish
