#!/usr/bin/env bash
# Controller internals (issue 14): GET /api/runs/{id}/internals of a finished run equals, field
# for field, what the live stream sent at the same control step (?internals= at connect and the
# internals message); 400 naming axis or t, 404 for an unknown run, 409 for a live run that has
# not reached t; the stream refuses a bad ?internals= with 400.
source "$(dirname "$0")/lib.sh"
start_server --run-rate 0
WS="ws://127.0.0.1:$PORT"

# A paced run, so that it is live for a few seconds of wall-clock time.
post_json /api/runs '{"scenario": "paper", "duration": 8, "pace": 2, "record_every": 10}'
expect 201 "create a paced run"
id=$(jqb .id)
node "$(dirname "$0")/internals_ws.mjs" "$ROOT" "$WS" "$id" x theta >"$TMP/ws.json"
check "the stream ended" jq -e '.end == true and .refused == null' "$TMP/ws.json"
check "internals of x, then theta, at recorded steps" jq -e '
  ([.internals[] | select(.axis == "x")] | length) >= 5 and ([.internals[] | select(.axis == "theta")] | length) >= 5
  and all(.internals[]; .type == "internals" and .step % 10 == 0 and .controller == "it2_adaptive")' "$TMP/ws.json"
check "at most 10 Hz of wall-clock time (4 s of flight at pace 2)" jq -e '(.internals | length) <= 45' "$TMP/ws.json"
check "the acks" jq -e '(.acks | any(.id == "more" and .command == "internals" and .axis == "theta" and (.t | type) == "number"))
  and (.acks | any(.id == "stop" and .command == "internals" and .axis == null))' "$TMP/ws.json"
# One axis a viewer: theta replaces x, null stops them (one message may be on its way).
check "after theta's ack, at most one x" jq -e '.log | (index("ack:theta")) as $a | .[$a:] | map(select(. == "internals:x")) | length <= 1' "$TMP/ws.json"
check "after the null ack, at most one more" jq -e '.log | (index("ack:null")) as $a | .[$a:] | map(select(startswith("internals"))) | length <= 1' "$TMP/ws.json"
check "steps ascending" jq -e '[.internals[].step] | . == sort' "$TMP/ws.json"
check "a bad axis is an error naming /axis" jq -e '[.errors[] | select(.id == "bad" or .id == "bad2") | .detail | startswith("/axis")] == [true, true]' "$TMP/ws.json"
wait_status "$id" completed

# The same steps by REST, after the run: every field equal (numbers to the bit, as JSON text).
n=0
for t in $(jq -r '[.internals[] | select(.axis == "x")] | .[0, 3, -1] | .t' "$TMP/ws.json") \
         $(jq -r '[.internals[] | select(.axis == "theta")] | .[1] | .t' "$TMP/ws.json"); do
  for axis in x theta; do
    jq -c --argjson t "$t" --arg a "$axis" '.internals[] | select(.t == $t and .axis == $a) | del(.type)' \
      "$TMP/ws.json" | head -1 >"$TMP/live.json"
    [ -s "$TMP/live.json" ] || continue
    req GET "/api/runs/$id/internals?axis=$axis&t=$t"
    expect 200 "GET internals axis=$axis t=$t"
    check "run id in the body ($axis, $t)" jq -e --arg id "$id" '.run == $id' "$TMP/body"
    jq -c 'del(.run)' "$TMP/body" >"$TMP/rest.json"
    check "REST at t=$t ($axis) equals the stream's" cmp -s <(jq -S . "$TMP/live.json") <(jq -S . "$TMP/rest.json")
    check "checked against the stored row at t=$t" jq -e --argjson r "$(header Octosim-Checked-Row-T)" '.t == $r' "$TMP/rest.json"
    n=$((n + 1))
  done
done
check "compared at least 4 steps (got $n)" [ "$n" -ge 4 ]
req GET "/api/runs/$id/internals?axis=z&t=3.21"
expect 200 "z at a recorded step"
check "the shape: 7 grades per input, 49 firings and consequents, F and g reduced" jq -e '
  (.inputs | length) == 2 and all(.inputs[]; (.grades.lower | length) == 7 and (.grades.upper | length) == 7)
  and (.firing.lower | length) == 49 and (.firing.upper | length) == 49 and (.theta_F.left | length) == 49
  and (.theta_g.right | length) == 49 and (.type_reduced.F | has("yl") and has("yr") and has("kl") and has("kr"))
  and (.type_reduced.g | has("yl") and has("yr")) and .step == 3210 and .t == 3.21' "$TMP/body"
check "the checked row is the step's own" [ "$(header Octosim-Checked-Row-T)" = "3.21" ]
req GET "/api/runs/$id/internals?axis=z&t=3.215"
expect 200 "z between recorded rows"
check "the step nearest t, checked against the row before it" jq -e '.step == 3215' "$TMP/body"
check "row before" [ "$(header Octosim-Checked-Row-T)" = "3.21" ]

# A run changed by a live command: before it, the re-flight of its config is the run; after, 409.
post_json /api/runs '{"scenario": "hover", "duration": 3, "pace": 3, "record_every": 10}'
expect 201 "a run to command"
cmd=$(jqb .id)
wait_status "$cmd" running
sleep 0.3
post_json "/api/runs/$cmd/commands" '{"command": "setpoint", "x": 0.5, "y": 0.2, "z": 1.5, "psi": 0, "blend": 0.2}'
expect 200 "a setpoint"
tc=$(jqb .t)
wait_status "$cmd" completed
check "the setpoint came after t = 0.1 (at $tc)" jq -en --argjson t "$tc" '$t > 0.1'
req GET "/api/runs/$cmd/internals?axis=x&t=0.1"
expect 200 "before the command"
req GET "/api/runs/$cmd/internals?axis=x&t=2.9"
expect_problem 409 "after the command, the config no longer flies the run"
check "says so" jq -e '.detail | contains("does not reproduce")' "$TMP/body"

# Errors.
req GET "/api/runs/$id/internals?axis=w&t=1"
expect_problem 400 "bad axis"
check "names axis" jq -e '.errors[0].parameter == "axis"' "$TMP/body"
req GET "/api/runs/$id/internals?t=1"
expect_problem 400 "missing axis"
check "names axis" jq -e '.errors[0].parameter == "axis"' "$TMP/body"
req GET "/api/runs/$id/internals?axis=x"
expect_problem 400 "missing t"
check "names t" jq -e '.errors[0].parameter == "t"' "$TMP/body"
req GET "/api/runs/$id/internals?axis=x&t=soon"
expect_problem 400 "t not a number"
check "names t" jq -e '.errors[0].parameter == "t"' "$TMP/body"
for bad in -1 8.5 1e9; do
  req GET "/api/runs/$id/internals?axis=x&t=$bad"
  expect_problem 400 "t=$bad outside the run"
  check "names t ($bad)" jq -e '.errors[0].parameter == "t"' "$TMP/body"
done
req GET "/api/runs/0000000000000000/internals?axis=x&t=1"
expect_problem 404 "unknown run"
req GET "/api/runs/nope/internals?axis=x&t=1"
expect_problem 404 "not a run id"

# A live run that has not reached t: 409; the stream refuses a bad ?internals=.
post_json /api/runs '{"scenario": "hover", "duration": 60, "pace": 1}'
expect 201 "a slow live run"
live=$(jqb .id)
wait_status "$live" running
req GET "/api/runs/$live/internals?axis=x&t=50"
expect_problem 409 "live, not reached t"
req GET "/api/runs/$live/internals?axis=x&t=0"
expect 200 "live, t already flown"
node "$(dirname "$0")/internals_ws.mjs" "$ROOT" "$WS" "$live" sideways >"$TMP/refused.json"
check "?internals=sideways is refused with 400" jq -e '.refused == 400' "$TMP/refused.json"
req POST "/api/runs/$live/cancel"
server_alive "internals"
stop_server
finish
