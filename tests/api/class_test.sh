#!/usr/bin/env bash
# The class: GET /api/class lists every live run as a tile (state, tracking error, a short x-y
# trace against its reference) and POST /api/class/commands sends one command to every running
# run, which each records as its own event; with --token only its bearer may broadcast.
source "$(dirname "$0")/lib.sh"

start_server --workers 2 --run-rate 0

# Three live runs (two paced paper flights, a paced hover) and one finished run, not a tile.
post_json /api/runs '{"scenario":"hover","duration":0.2}'
expect 201 "a short run"
done_id=$(jqb .id)
wait_status "$done_id" completed
ids=()
for sc in paper hover paper; do
  post_json /api/runs "{\"scenario\":\"$sc\",\"pace\":1,\"duration\":60,\"name\":\"tile $sc\"}"
  expect 201 "a paced $sc run"
  ids+=("$(jqb .id)")
done
for id in "${ids[@]}"; do wait_status "$id" running; done
sleep 1.5

req GET /api/class
expect 200 "GET /api/class"
check "three tiles, the live runs, oldest first" jq -e --arg a "${ids[0]}" --arg b "${ids[1]}" --arg c "${ids[2]}" \
  '.count == 3 and ([.runs[].id] == [$a, $b, $c])' "$TMP/body"
check "the finished run is no tile" jq -e --arg d "$done_id" '[.runs[].id] | index($d) == null' "$TMP/body"
check "each tile: scenario, controller, status, pace, t, progress, owner" jq -e '
  [.runs[].scenario] == ["paper","hover","paper"] and all(.runs[];
    .controller == "it2_adaptive" and .status == "running" and .paused == false and .pace == 1
    and .t > 0.5 and .progress > 0 and .progress < 1 and has("owner") and (.name | startswith("tile ")))' "$TMP/body"
check "the tracking error is |p - p_ref| of its axes" jq -e 'all(.runs[];
  .tracking_error_axes_m as $e | (.tracking_error_m - (($e.x*$e.x + $e.y*$e.y + $e.z*$e.z) | sqrt)) | fabs < 1e-12)' \
  "$TMP/body"
check "the trace: t ascending, x, y, x_ref, y_ref of one length, at most 120 points, ending near t" jq -e 'all(.runs[];
  .trace as $k | ($k.t | length) >= 5 and ($k.t | length) <= 120
  and ([$k.x, $k.y, $k.x_ref, $k.y_ref] | all(length == ($k.t | length)))
  and ($k.t == ($k.t | sort)) and (.t - $k.t[-1]) < 0.5)' "$TMP/body"
check "the trace's last point is the tile's position (to the millimetre)" jq -e 'all(.runs[];
  ((.trace.x[-1] - .position_m.x) | fabs) <= 0.0005 and ((.trace.y[-1] - .position_m.y) | fabs) <= 0.0005)' "$TMP/body"

# The trace's size and window, and their refusals.
req GET '/api/class?points=10&window=2'
expect 200 "GET /api/class?points=10&window=2"
check "at most 10 points within the last 2 s" jq -e 'all(.runs[]; (.trace.t | length) <= 10 and (.trace.t | length) >= 2
  and (.trace.t[-1] - .trace.t[0]) <= 2.05)' "$TMP/body"
req GET '/api/class?points=1000'
expect_problem 400 "points past 200"
check "names the parameter points" jq -e '.errors[0].parameter == "points"' "$TMP/body"
req GET '/api/class?window=-1'
expect_problem 400 "a negative window"
check "names the parameter window, with its unit" jq -e '.errors[0].parameter == "window" and (.detail | test("s, got"))' \
  "$TMP/body"

# A gust to the whole class: every running run acknowledges it and records it as an event.
post_json /api/class/commands '{"id":"class-gust","command":"gust","accel":[1.5,0,0],"duration":0.5}'
expect 200 "POST /api/class/commands"
check "sent to the three running runs, each with its ack time" jq -e --arg a "${ids[0]}" --arg b "${ids[1]}" \
  --arg c "${ids[2]}" '.sent == 3 and ([.acks[].run] | sort) == ([$a, $b, $c] | sort)
  and all(.acks[]; .ok and .command == "gust" and .t > 0)' "$TMP/body"
cp "$TMP/body" "$TMP/acks"
for id in "${ids[@]}"; do
  t=$(jq -r --arg id "$id" '.acks[] | select(.run == $id) | .t' "$TMP/acks")
  req GET "/api/runs/$id"
  check "run $id recorded the class's gust at its ack time" jq -e --argjson t "$t" \
    '[.events[] | select(.kind == "gust" and .t == $t)] | length == 1' "$TMP/body"
done
req GET "/api/runs/$done_id"
check "the finished run got nothing" jq -e '[.events[] | select(.kind == "gust")] | length == 0' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0]}'
expect_problem 400 "a gust with two components"
check "the refusal names /accel" jq -e '[.errors[].pointer] | index("/accel") != null' "$TMP/body"
req POST /api/class/commands -H 'Content-Type: application/json'
expect_problem 400 "an empty body"
for id in "${ids[@]}"; do req POST "/api/runs/$id/cancel"; done
for id in "${ids[@]}"; do wait_status "$id" cancelled; done
req GET /api/class
check "no tiles once the runs ended" jq -e '.count == 0 and .runs == []' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}'
expect 200 "a broadcast with no run flying"
check "sent to none" jq -e '.sent == 0 and .acks == []' "$TMP/body"
stop_server

# With --token: watching the class is open, broadcasting is the token's.
start_server --workers 2 --run-rate 0 --token t0ken
post_json /api/runs '{"scenario":"hover","pace":1,"duration":30}' -H 'Authorization: Bearer t0ken'
expect 201 "the teacher launches"
tid=$(jqb .id)
wait_status "$tid" running
req GET /api/class
expect 200 "GET /api/class needs no token"
check "its tile" jq -e --arg id "$tid" '[.runs[].id] == [$id]' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}'
expect_problem 401 "a broadcast without the token"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}' -H 'Authorization: Bearer wrong'
expect_problem 401 "a broadcast with a wrong token"
req GET "/api/runs/$tid"
check "no gust reached the run" jq -e '[.events[] | select(.kind == "gust")] | length == 0' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}' -H 'Authorization: Bearer t0ken'
expect 200 "the teacher's broadcast"
check "sent to the one run" jq -e '.sent == 1' "$TMP/body"
stop_server

# A lab class (--students): a student flies their own run and sees it on the class's tiles
# with their name, but the whole class is the teacher's to command.
start_server --workers 2 --run-rate 0 --students --token t0ken
post_json /api/session '{"name":"Ada"}' -c "$TMP/ada.jar"
expect 201 "Ada gets an identity"
post_json /api/runs '{"scenario":"hover","pace":1,"duration":30}' -b "$TMP/ada.jar"
expect 201 "Ada launches"
aid=$(jqb .id)
wait_status "$aid" running
req GET /api/class
check "Ada's tile carries her name" jq -e --arg id "$aid" '.runs[0].id == $id and .runs[0].owner.name == "Ada"
  and (.runs[0].owner.id | length) > 0' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}' -b "$TMP/ada.jar"
expect_problem 403 "a student's broadcast"
check "says it is the teacher's" jq -e '.detail | test("teacher")' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}'
expect_problem 401 "an anonymous broadcast"
req GET "/api/runs/$aid"
check "no gust reached Ada's run" jq -e '[.events[] | select(.kind == "gust")] | length == 0' "$TMP/body"
post_json /api/class/commands '{"command":"gust","accel":[1,0,0],"duration":0.5}' -H 'Authorization: Bearer t0ken'
expect 200 "the teacher's broadcast"
check "sent to Ada's run" jq -e --arg id "$aid" '.sent == 1 and .acks[0].run == $id' "$TMP/body"
stop_server

finish
