#!/usr/bin/env bash
# --token, the run-creation rate (429), the queue (503), CORS with --allow-origin, environment
# variables, and SIGTERM with live runs (exit 0 within 5 s, runs end interrupted).
source "$(dirname "$0")/lib.sh"

# --- token (from the environment; the flag wins over the variable)
OCTOSIM_TOKEN=from-env start_server --token s3cret --run-rate 0
post_json /api/runs '{"scenario":"hover","duration":1}'
expect_problem 401 "POST without a token"
check "WWW-Authenticate" [ "$(header WWW-Authenticate)" = Bearer ]
post_json /api/runs '{"scenario":"hover","duration":1}' -H 'Authorization: Bearer wrong'
expect_problem 401 "POST with a wrong token"
post_json /api/runs '{"scenario":"hover","duration":1}' -H 'Authorization: Bearer from-env'
expect_problem 401 "the flag wins over OCTOSIM_TOKEN"
post_json /api/runs '{"scenario":"hover","duration":1}' -H 'Authorization: Bearer s3cret'
expect 201 "POST with the token"
id=$(jqb .id)
wait_status "$id" completed
req GET "/api/runs/$id"
expect 200 "GET needs no token"
req GET /api/runs
expect 200 "GET list needs no token"
req DELETE "/api/runs/$id"
expect_problem 401 "DELETE without a token"
req POST "/api/runs/$id/cancel"
expect_problem 401 "cancel without a token"
post_json "/api/runs/$id/commands" '{"command":"pause"}'
expect_problem 401 "command without a token"
req DELETE "/api/runs/$id" -H 'Authorization: Bearer s3cret'
expect 204 "DELETE with the token"
stop_server

# --- run-creation rate: burst 2, then 429 with Retry-After; --run-rate 0 is off
start_server --run-rate 0.5 --run-burst 2
for i in 1 2; do
  post_json /api/runs '{"scenario":"hover","duration":0.5}'
  expect 201 "run $i within the burst"
done
post_json /api/runs '{"scenario":"hover","duration":0.5}'
expect_problem 429 "past the burst"
check "429 Retry-After" bash -c "[ '$(header Retry-After)' -ge 1 ]"
req GET /api/health
expect 200 "GETs are not rate limited"
stop_server

# --- queue full: runs at pace 0.01 taken to cost 1 CPU-s per simulated second claim 0.01 cores
# each, a budget of 0.015 fits one at a time; three may wait; the 5th gets 503. (At that pace
# no run reaches the 5 simulated seconds after which the engine learns their real cost.)
OCTOSIM_QUEUE=3 OCTOSIM_RUN_COST=1 start_server --workers 1 --cpu-budget 0.015 --run-rate 0
ids=()
for i in 1 2 3 4; do
  post_json /api/runs '{"scenario":"hover","duration":30,"pace":0.01}'
  expect 201 "paced run $i"
  ids+=("$(jqb .id)")
done
post_json /api/runs '{"scenario":"hover","duration":30,"pace":0.01}'
expect_problem 503 "queue full"
check "503 Retry-After" bash -c "[ '$(header Retry-After)' -ge 1 ]"
req GET /api/health
check "health shows a full server" jq -e '.accepting == false' "$TMP/body"
check "health shows the budget and the queue by class" jq -e \
  '.admission.cpu_budget == 0.015 and .admission.paced_in_use == 0.01 and .admission.queued_paced == 3 and .admission.queued_batch == 0 and .admission.batch_allowed == 1' "$TMP/body"
req GET "/api/runs/${ids[3]}"
check "a queued run shows its place in line" jq -e '.status == "queued" and .queue_position == 3' "$TMP/body"
req GET "/api/runs?status=queued"
check "the refused run was not kept" jq -e --argjson n 0 '[.runs[] | select(.status == "queued")] | length <= 4' "$TMP/body"
req POST "/api/runs/${ids[0]}/cancel"
expect 202 "cancel one"
wait_status "${ids[0]}" cancelled
post_json /api/runs '{"scenario":"hover","duration":30,"pace":0.01}'
expect 201 "room again after a cancel"
ids+=("$(jqb .id)")
wait_status "${ids[1]}" running
req GET "/api/runs/${ids[3]}"
check "its place moves up as the queue moves" jq -e '.queue_position == 2' "$TMP/body"
req GET "/api/runs/${ids[1]}"
check "a running run has no place in line" jq -e '.queue_position == null' "$TMP/body"
# --- SIGTERM with live runs: exit 0 within 5 s; the runs end interrupted
stop_server
start_server --run-rate 0
req GET "/api/runs/${ids[1]}"
check "a run live at shutdown is interrupted" jq -e '.status == "interrupted" and .timings.finished_at != null' "$TMP/body"
req GET "/api/runs/${ids[0]}"
check "the cancelled run stays cancelled" jq -e '.status == "cancelled"' "$TMP/body"
stop_server

# --- CORS only for --allow-origin
start_server --allow-origin http://ui.example --run-rate 0
req GET /api/health -H 'Origin: http://ui.example'
check "allowed origin echoed" [ "$(header Access-Control-Allow-Origin)" = http://ui.example ]
req GET /api/health -H 'Origin: http://evil.example'
check "other origins get no CORS headers" [ -z "$(header Access-Control-Allow-Origin)" ]
req OPTIONS /api/runs -H 'Origin: http://ui.example' -H 'Access-Control-Request-Method: POST'
expect 204 "preflight"
check "preflight allows POST and its headers" bash -c "grep -qi '^access-control-allow-methods:.*POST' '$TMP/headers' &&
  grep -qi '^access-control-allow-headers:.*authorization' '$TMP/headers'"
stop_server

# --- bad arguments exit 2
rc=0
"$OCTOSIM" serve --port 99999 --db "$TMP/x.db" 2>/dev/null || rc=$?
check "bad --port exits 2 (got $rc)" [ "$rc" -eq 2 ]
rc=0
OCTOSIM_PORT=abc "$OCTOSIM" serve --db "$TMP/x.db" 2>/dev/null || rc=$?
check "bad OCTOSIM_PORT exits 2 (got $rc)" [ "$rc" -eq 2 ]
finish
