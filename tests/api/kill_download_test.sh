#!/usr/bin/env bash
# kill -9 during a large telemetry download, then a restart on the same database file: the
# database passes integrity_check, the run is still completed with the same telemetry_rows, and
# its CSV downloads again whole, byte-identical to a download made before the kill, with one line
# per recorded row. Done twice: killed early in the body (1 MB received) and halfway through.
source "$(dirname "$0")/lib.sh"

CURL_PID=""
stop_curl() {
  if [ -n "$CURL_PID" ] && kill -0 "$CURL_PID" 2>/dev/null; then kill -KILL "$CURL_PID" 2>/dev/null || true; fi
  CURL_PID=""
}
trap 'stop_curl; cleanup' EXIT

size_of() { stat -c %s "$1" 2>/dev/null || echo 0; }
# download ID FILE [curl args...]: the run's full CSV into FILE; echoes curl's exit code.
download() {
  local id=$1 file=$2
  shift 2
  local rc=0
  curl -sS --max-time 120 -o "$file" -w '%{http_code}' "$@" "$BASE/api/runs/$id/telemetry?format=csv" >"$file.status" || rc=$?
  echo "$rc"
}

start_server --run-rate 0
# A 30 s paper run recorded at every step: 30 000 rows, some 28 MB of CSV.
post_json /api/runs '{"scenario":"paper","duration":30,"record_every":1}'
expect 201 "a large run" || { finish; exit 1; }
id=$(jqb .id)
wait_status "$id" completed || { finish; exit 1; }
req GET "/api/runs/$id"
rows=$(jqb .telemetry_rows)
check "the run recorded a row a step (telemetry_rows $rows)" [ "$rows" -ge 30000 ]

rc=$(download "$id" "$TMP/ref.csv")
check "the reference download succeeds (curl exit $rc)" [ "$rc" -eq 0 ]
check "the reference download is 200 (got $(cat "$TMP/ref.csv.status"))" [ "$(cat "$TMP/ref.csv.status")" = 200 ]
ref_sum=$(sha256sum "$TMP/ref.csv" | cut -d' ' -f1)
ref_size=$(size_of "$TMP/ref.csv")
ref_lines=$(wc -l <"$TMP/ref.csv")
check "the reference is a header and telemetry_rows lines ($ref_lines lines for $rows rows)" \
  [ "$ref_lines" -eq $((rows + 1)) ]
check "the reference starts with the column names" [ "$(head -c 2 "$TMP/ref.csv")" = "t," ]
echo "reference: $ref_size bytes, $ref_lines lines, sha256 $ref_sum"

# kill_during THRESHOLD RATE: a slow download (RATE bytes/s) in the background; kill -9 the server
# once THRESHOLD bytes arrived, then wait for curl to end. Sets got_at_kill, got, curl_rc.
kill_during() {
  local threshold=$1 rate=$2
  rm -f "$TMP/partial.csv"
  curl -sS --max-time 120 --limit-rate "$rate" -o "$TMP/partial.csv" "$BASE/api/runs/$id/telemetry?format=csv" \
    2>"$TMP/curl.err" &
  CURL_PID=$!
  deadline=$((SECONDS + 60))
  while [ "$(size_of "$TMP/partial.csv")" -lt "$threshold" ]; do
    if ! kill -0 "$CURL_PID" 2>/dev/null; then break; fi
    if [ "$SECONDS" -ge "$deadline" ]; then break; fi
    sleep 0.05
  done
  got_at_kill=$(size_of "$TMP/partial.csv")
  kill -KILL "$PID"
  wait "$PID" 2>/dev/null || true
  PID=""
  # The client sees the connection end short of the whole body.
  deadline=$((SECONDS + 30))
  while kill -0 "$CURL_PID" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.05; done
  curl_rc=0
  if kill -0 "$CURL_PID" 2>/dev/null; then
    fail "round $round: curl still running 30 s after the server was killed"
    stop_curl
  else
    wait "$CURL_PID" || curl_rc=$?
  fi
  CURL_PID=""
  got=$(size_of "$TMP/partial.csv")
}

round=0
for threshold in 1000000 $((ref_size / 2)); do
  round=$((round + 1))
  # What was already in the kernel's socket buffers when the server died still arrives (several
  # MB on loopback). On a loaded machine the kill can land so late that the server had handed the
  # whole body to the kernel: then the kill was not during the download, and the round is flown
  # again, slower (so that the kill lands closer to the threshold), up to three times.
  for rate in 2M 1M 1M; do
    [ -z "$PID" ] && start_server --run-rate 0
    kill_during "$threshold" "$rate"
    [ "$got" -lt "$ref_size" ] && break
    echo "round $round: killed at $got_at_kill bytes, after the server had sent all $ref_size (at $rate/s)"
  done
  echo "round $round: kill -9 with $got_at_kill of $ref_size bytes received"
  check "round $round: $threshold bytes or more arrived before the kill ($got_at_kill)" [ "$got_at_kill" -ge "$threshold" ]
  check "round $round: the download is still under way at the kill ($got_at_kill of $ref_size bytes)" [ "$got_at_kill" -lt "$ref_size" ]
  check "round $round: the interrupted download is short ($got of $ref_size bytes)" [ "$got" -lt "$ref_size" ]
  check "round $round: curl reports the cut (exit $curl_rc)" [ "$curl_rc" -ne 0 ]

  check "round $round: integrity_check ok" [ "$(sqlite3 "$TMP/octosim.db" 'PRAGMA integrity_check;')" = ok ]
  start_server --run-rate 0
  req GET "/api/runs/$id"
  expect 200 "round $round: the run after the restart" || true
  check "round $round: the run is still completed (got $(jqb .status))" [ "$(jqb .status)" = completed ]
  check "round $round: telemetry_rows unchanged (got $(jqb .telemetry_rows))" [ "$(jqb .telemetry_rows)" = "$rows" ]
  rc=$(download "$id" "$TMP/again.csv")
  check "round $round: the download after the restart succeeds (curl exit $rc)" [ "$rc" -eq 0 ]
  check "round $round: it is 200 (got $(cat "$TMP/again.csv.status"))" [ "$(cat "$TMP/again.csv.status")" = 200 ]
  again_lines=$(wc -l <"$TMP/again.csv")
  check "round $round: it has the header and telemetry_rows lines ($again_lines lines)" [ "$again_lines" -eq $((rows + 1)) ]
  check "round $round: it is byte-identical to the reference" \
    [ "$(sha256sum "$TMP/again.csv" | cut -d' ' -f1)" = "$ref_sum" ]
done
stop_server
finish
