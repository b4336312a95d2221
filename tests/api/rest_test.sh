#!/usr/bin/env bash
# The REST contract of api/openapi.yaml: every endpoint and its status codes.
source "$(dirname "$0")/lib.sh"

web="$TMP/web"
mkdir -p "$web/js"
echo '<!doctype html><title>dash</title>' >"$web/index.html"
echo 'export const x = 1;' >"$web/js/main.js"
echo 'body{}' >"$web/style.css"
echo 'secret' >"$web/notes.xyz"
start_server --web "$web"

# --- health, scenarios, controllers, openapi
req GET /api/health
expect 200 health
check "health fields" jq -e '.status == "ok" and (.version|type) == "string" and (.workers >= 1) and (.queue_depth|type) == "number"' "$TMP/body"
check "health nosniff" [ "$(header X-Content-Type-Options)" = nosniff ]
check "no CORS headers unless configured" [ -z "$(header Access-Control-Allow-Origin)" ]
req GET /api/scenarios
expect 200 scenarios
check "scenarios include hover, paper, rotor_failure with configs" jq -e '[.scenarios[].name] as $n
  | ($n | index("hover")) and ($n | index("paper")) and ($n | index("rotor_failure")) and ($n | index("paper_nominal"))
  and all(.scenarios[]; .config.duration > 0)' "$TMP/body"
req GET /api/controllers
expect 200 controllers
check "four controller types with full configs" jq -e '[.controllers[].type] == ["it2_adaptive","t1_adaptive","smc","pid"]
  and all(.controllers[]; .config.type == .type and (.config.x.c > 0) and (.config.pid.x.kp >= 0))' "$TMP/body"
req GET /api/openapi.json
expect 200 openapi
check "openapi 3.1 with a strict RunConfig schema" jq -e '.openapi == "3.1.0"
  and .components.schemas.RunConfig.additionalProperties == false
  and .components.schemas.RunConfig.properties.plant.properties.mass.exclusiveMinimum == 0
  and (.paths | has("/api/runs/{id}/telemetry"))' "$TMP/body"
check "api/openapi.yaml is what the server serves (regenerate: octosim openapi > api/openapi.yaml)" \
  bash -c "diff <(jq -S 'del(.info.version)' '$ROOT/api/openapi.yaml') <(jq -S 'del(.info.version)' '$TMP/body') >/dev/null"

# --- create a short run
post_json /api/runs '{"scenario":"hover","duration":2,"name":"short one","record_every":5}'
expect 201 "POST /api/runs"
check "201 body" jq -e '(.id|test("^[0-9a-z]{16}$")) and .status == "queued" and .config.duration == 2
  and .config.name == "short one" and .config.plant.mass > 0 and .links.self == "/api/runs/\(.id)"
  and .links.stream == "/api/runs/\(.id)/stream"' "$TMP/body"
id=$(jqb .id)
check "Location header" [ "$(header Location)" = "/api/runs/$id" ]
wait_status "$id" completed
check "GET run: completed with metrics, timings, config, build" jq -e '.status == "completed" and .progress == 1
  and .metrics.steps == 2000 and (.metrics.rmse.z|type) == "number" and .timings.started_at != null
  and .timings.finished_at != null and .config.scenario == "hover" and .error == null and (.events|type) == "array"
  and (.version|length) > 0 and (.git_commit|length) > 0 and (.config_hash|length) > 0' "$TMP/body"

# --- telemetry
req GET "/api/runs/$id/telemetry"
expect 200 "telemetry json"
check "telemetry columns and rows" jq -e '.columns[0] == "t" and (.columns|index("F8")) and (.rows|length) == 400
  and all(.rows[]; length == ($c|length))' --argjson c "$(jqb .columns)" "$TMP/body"
req GET "/api/runs/$id/telemetry?from=0.5&to=1.0&every=10"
expect 200 "telemetry from/to/every"
check "telemetry window" jq -e '(.rows|length) > 0 and all(.rows[]; .[0] >= 0.5 and .[0] <= 1.0)' "$TMP/body"
req GET "/api/runs/$id/telemetry?format=csv&every=100"
expect 200 "telemetry csv"
check "csv content type" bash -c "grep -qi '^content-type: text/csv' '$TMP/headers'"
check "csv header line and rows" bash -c "head -1 '$TMP/body' | grep -q '^t,x,y,z,' && [ \$(wc -l <'$TMP/body') -eq 5 ]"
req GET "/api/runs/$id/telemetry?format=json&every=1"
json_rows=$(jqb '.rows[37][3]')
req GET "/api/runs/$id/telemetry?format=csv"
csv_val=$(sed -n '39p' "$TMP/body" | cut -d, -f4)
check "csv numbers round-trip exactly like json ($csv_val vs $json_rows)" \
  jq -ne --arg a "$csv_val" --arg b "$json_rows" '($a|tonumber) == ($b|tonumber)'
cp "$TMP/body" "$TMP/whole.csv"
check "telemetry is streamed (chunked)" bash -c "grep -qi '^transfer-encoding: chunked' '$TMP/headers'"
req GET "/api/runs/$id/telemetry?format=csv" -H 'Accept-Encoding: gzip'
check "gzip when asked" bash -c "grep -qi '^content-encoding: gzip' '$TMP/headers'"
check "gzip body is the same CSV" bash -c "gzip -dc '$TMP/body' | cmp -s - '$TMP/whole.csv'"
check "gzip body is smaller" bash -c "[ \$(stat -c %s '$TMP/body') -lt \$(stat -c %s '$TMP/whole.csv') ]"
req GET "/api/runs/$id/telemetry?format=json" -H 'Accept-Encoding: gzip;q=0, identity'
check "no gzip at q=0" bash -c "! grep -qi '^content-encoding:' '$TMP/headers'"
check "json body whole" jq -e '(.rows|length) > 0' "$TMP/body"
req GET "/api/runs?cursor=not-a-cursor"
expect_problem 400 "list with a cursor the server did not issue"
check "the problem names cursor" jq -e '.detail | test("cursor")' "$TMP/body"
req GET "/api/runs/$id/telemetry?format=xml"
expect_problem 400 "telemetry bad format"
req GET "/api/runs/$id/telemetry?from=abc"
expect_problem 400 "telemetry bad from"
req GET "/api/runs/$id/telemetry?from=2&to=1"
expect_problem 400 "telemetry from > to"
req GET "/api/runs/$id/telemetry?every=0"
expect_problem 400 "telemetry every=0"

# --- list, filters, paging
post_json /api/runs '{"scenario":"hover","duration":1,"controller":{"type":"pid"}}'
expect 201 "second run"
id2=$(jqb .id)
wait_status "$id2" completed
req GET /api/runs
expect 200 "list"
check "list newest first with summary metrics" jq -e --arg a "$id" --arg b "$id2" '.runs[0].id == $b and .runs[1].id == $a
  and (.runs[0].metrics.rmse|type) == "object" and .runs[0].controller == "pid"' "$TMP/body"
req GET "/api/runs?limit=1"
expect 200 "list limit"
check "one run and a cursor" jq -e '(.runs|length) == 1 and (.next_cursor|type) == "string"' "$TMP/body"
cursor=$(jqb .next_cursor)
req GET "/api/runs?limit=1&cursor=$cursor"
expect 200 "list cursor"
check "next page" jq -e --arg a "$id" '.runs[0].id == $a' "$TMP/body"
req GET "/api/runs?status=completed"
expect 200 "list status"
check "status filter" jq -e 'all(.runs[]; .status == "completed") and (.runs|length) == 2' "$TMP/body"
req GET "/api/runs?status=running"
check "no running runs" jq -e '(.runs|length) == 0' "$TMP/body"
req GET "/api/runs?status=bogus"
expect_problem 400 "list bad status"
req GET "/api/runs?limit=0"
expect_problem 400 "list limit 0"
req GET "/api/runs?limit=ten"
expect_problem 400 "list limit text"

# --- compare
req GET "/api/compare?ids=$id,$id2"
expect 200 compare
check "compare side by side" jq -e --arg a "$id" --arg b "$id2" '.ids == [$a, $b] and (.runs|length) == 2
  and (.metrics["rmse/z"]|length) == 2 and .runs[1].controller == "pid"' "$TMP/body"
req GET "/api/compare?ids=$id,0000000000000000"
expect_problem 404 "compare unknown id"
req GET "/api/compare"
expect_problem 400 "compare without ids"

# --- live run: commands, cancel, delete conflicts
post_json /api/runs '{"scenario":"hover","duration":30,"pace":1}'
expect 201 "paced run"
live=$(jqb .id)
wait_status "$live" running
post_json "/api/runs/$live/commands" '{"id":"c1","command":"setpoint","x":0.5,"y":0,"z":1.5,"psi":0}'
expect 200 "command setpoint"
check "ack with the client's id" jq -e '.type == "ack" and .id == "c1" and (.t|type) == "number"' "$TMP/body"
post_json "/api/runs/$live/commands" '{"id":"c2","command":"gust","accel":[0.5,0,0],"duration":0.5}'
expect 200 "command gust"
post_json "/api/runs/$live/commands" '{"id":"c3","command":"warp"}'
expect_problem 400 "unknown command"
post_json "/api/runs/$live/commands" '{"id":"c4","command":"fault","rotor":9,"effectiveness":0}'
expect_problem 400 "fault rotor out of range"
check "the error names the field" jq -e '.errors | any(.pointer == "/rotor")' "$TMP/body"
req DELETE "/api/runs/$live"
expect_problem 409 "delete a running run"
req GET "/api/runs/$live"
check "live status and progress" jq -e '.status == "running" and .progress > 0 and .progress < 1' "$TMP/body"
sleep 0.3
req GET "/api/runs/$live"
check "applied commands are events" jq -e '[.events[].kind] | (index("setpoint") != null) and (index("gust") != null)' "$TMP/body"
check "the run counts its events by kind" jq -e '.event_counts == {"setpoint": 1, "gust": 1}' "$TMP/body"
req GET /api/runs
check "the list counts a live run's events: one gust; a run without any has {}" jq -e --arg l "$live" --arg a "$id" \
  '(.runs[] | select(.id == $l) | .event_counts.gust == 1 and .event_counts.setpoint == 1)
   and (.runs[] | select(.id == $a) | .event_counts == {})' "$TMP/body"
req POST "/api/runs/$live/cancel"
expect 202 "cancel"
wait_status "$live" cancelled
req GET /api/runs
check "a finished run's counts come from the store" jq -e --arg l "$live" \
  '.runs[] | select(.id == $l) | .event_counts == {"setpoint": 1, "gust": 1}' "$TMP/body"
req POST "/api/runs/$live/cancel"
expect_problem 409 "cancel a finished run"
post_json "/api/runs/$live/commands" '{"id":"c5","command":"pause"}'
expect_problem 409 "command to a finished run"
req GET "/api/runs/$live/telemetry"
expect 200 "telemetry of a cancelled run"

# --- delete
req DELETE "/api/runs/$id2"
expect 204 "delete"
req GET "/api/runs/$id2"
expect_problem 404 "deleted run is gone"
req DELETE "/api/runs/$id2"
expect_problem 404 "delete twice"
req GET "/api/runs/0000000000000000"
expect_problem 404 "unknown run"
req GET "/api/runs/not-an-id"
expect_problem 404 "junk id"
req GET "/api/runs/0000000000000000/telemetry"
expect_problem 404 "telemetry of an unknown run"
post_json "/api/runs/0000000000000000/commands" '{"command":"pause"}'
expect_problem 404 "command to an unknown run"
req POST "/api/runs/0000000000000000/cancel"
expect_problem 404 "cancel an unknown run"
req PUT /api/runs
expect_problem 405 "PUT /api/runs"
check "405 Allow header" [ -n "$(header Allow)" ]
req GET /api/nothing
expect_problem 404 "unknown endpoint"
req GET "/api/runs/$id/stream"
expect_problem 426 "stream without upgrade"

# --- metrics
req GET /metrics
expect 200 metrics
check "prometheus families" bash -c "grep -q '^octosim_runs{status=\"completed\"} 1' '$TMP/body' &&
  grep -q '^octosim_queue_depth ' '$TMP/body' && grep -q '^octosim_busy_workers ' '$TMP/body' &&
  grep -q '^octosim_steps_per_second ' '$TMP/body' && grep -q '^octosim_websocket_clients ' '$TMP/body' &&
  grep -q '^octosim_websocket_dropped_frames_total ' '$TMP/body' && grep -q '^octosim_http_requests_total{code=\"201\"} ' '$TMP/body'"

# --- static files
req GET /
expect 200 "index"
check "index.html for /" bash -c "grep -q dash '$TMP/body' && grep -qi '^content-type: text/html' '$TMP/headers'"
req GET /js/main.js
expect 200 "js"
check "js MIME and nosniff" bash -c "grep -qi '^content-type: text/javascript' '$TMP/headers' && grep -qi '^x-content-type-options: nosniff' '$TMP/headers'"
req HEAD /style.css -I
expect 200 "HEAD"
check "HEAD has the length, no body" bash -c "grep -qi '^content-length: 7' '$TMP/headers' && ! grep -q 'body{}' '$TMP/body'"
req GET /notes.xyz
expect_problem 404 "extension not on the allow list"
req GET /missing.html
expect_problem 404 "missing file"
req POST /index.html
expect_problem 405 "POST to a static file"

stop_server

# --- a restart keeps the runs; the missing web folder gives a placeholder
start_server --web "$TMP/no-such-dir"
req GET /
expect 200 "placeholder page"
check "placeholder mentions the API" grep -q '/api/health' "$TMP/body"
req GET "/api/runs/$id"
check "runs survive a restart" jq -e '.status == "completed" and .metrics.steps == 2000' "$TMP/body"
stop_server
finish
