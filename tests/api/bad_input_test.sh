#!/usr/bin/env bash
# A corpus of bad input: each request gets a 4xx application/problem+json answer (never HTML,
# never a crash) and the server stays up.
source "$(dirname "$0")/lib.sh"

web="$TMP/web"
mkdir -p "$web/js" "$TMP/outside"
echo '<!doctype html><title>dash</title>' >"$web/index.html"
echo 'export const x = 1;' >"$web/js/main.js"
echo 'top secret' >"$TMP/outside/secret.txt"
echo 'top secret' >"$TMP/secret.txt"
ln -s "$TMP/outside" "$web/escape"
ln -s "$TMP/outside/secret.txt" "$web/link.txt"
start_server --web "$web" --run-rate 0

# bad_config DESCRIPTION BODY POINTER: a 400 naming POINTER ("-" for none in particular).
bad_config() {
  post_json /api/runs "$2"
  expect_problem 400 "$1"
  if [ "$3" != "-" ]; then
    check "$1: names $3" jq -e --arg p "$3" '.errors | any(.pointer == $p)' "$TMP/body"
  fi
  check "$1: does not echo the input as HTML" bash -c "! grep -qi '<script' '$TMP/headers' && ! grep -qi 'text/html' '$TMP/headers'"
}

# malformed JSON
bad_config "truncated object" '{' ""
bad_config "missing value" '{"duration":}' ""
bad_config "truncated array" '[1,2' ""
bad_config "bare word" 'nul' ""
bad_config "trailing garbage" '{"duration":5} x' ""
bad_config "single quotes" "{'duration':5}" ""
bad_config "invalid UTF-8" "$(printf '{"name":"\xff\xfe"}')" "-"
bad_config "HTML in a field" '{"name":"<script>alert(1)</script>","duration":-1}' "/duration"
# not an object
bad_config "an array" '[]' ""
bad_config "a number" '42' ""
bad_config "a string" '"run"' ""
bad_config "null" 'null' ""
# wrong types
bad_config "duration as a string" '{"duration":"long"}' "/duration"
bad_config "mass as a string" '{"plant":{"mass":"heavy"}}' "/plant/mass"
bad_config "controller as a number" '{"controller":5}' "/controller"
bad_config "faults as an object" '{"faults":{}}' "/faults"
bad_config "fault rotor as a float" '{"faults":[{"t":1,"rotor":2.5}]}' "/faults/0/rotor"
bad_config "bool as a string" '{"controller":{"cold_start":"yes"}}' "/controller/cold_start"
bad_config "array of the wrong length" '{"controller":{"x":{"gamma":[1,2]}}}' "/controller/x/gamma"
bad_config "seed negative" '{"seed":-1}' "/seed"
# out of range
bad_config "negative duration" '{"duration":-1}' "/duration"
bad_config "negative mass" '{"plant":{"mass":-1}}' "/plant/mass"
check "the detail says why" jq -e '.errors[0].detail | test("must be in \\(0, 1000\\] kg, got -1 kg$")' "$TMP/body"
bad_config "dt_plant too large" '{"dt_plant":1}' "/dt_plant"
bad_config "record_every 0" '{"record_every":0}' "/record_every"
bad_config "stream_hz too high" '{"stream_hz":1000}' "/stream_hz"
bad_config "rotor 9" '{"faults":[{"t":1,"rotor":9}]}' "/faults/0/rotor"
bad_config "too many gusts" "{\"disturbances\":{\"gusts\":[$(printf '{"t":1},%.0s' $(seq 1 70))\
{\"t\":1}]}}" "/disturbances/gusts"
bad_config "dt_control not a multiple" '{"dt_plant":0.001,"dt_control":0.0015}' "/dt_control"
bad_config "huge number" '{"duration":1e400}' "-"
# unknown fields, bad names
bad_config "unknown top-level field" '{"durration":10}' "/durration"
bad_config "unknown nested field" '{"plant":{"colour":"red"}}' "/plant/colour"
bad_config "unknown scenario" '{"scenario":"moon"}' "/scenario"
bad_config "unknown controller" '{"controller":{"type":"magic"}}' "/controller/type"
bad_config "name too long" "{\"name\":\"$(printf 'a%.0s' $(seq 1 201))\"}" "/name"
# nesting
deep=$(printf '[%.0s' $(seq 1 40))$(printf ']%.0s' $(seq 1 40))
bad_config "40 levels of nesting" "{\"name\":$deep}" ""
check "nesting named" jq -e '.detail | test("nesting")' "$TMP/body"
deeper=$(printf '[%.0s' $(seq 1 60000))
bad_config "60000 open brackets" "$deeper" ""
server_alive "deep nesting"
# media type, size
req POST /api/runs -H 'Content-Type: text/plain' --data-binary '{"duration":1}'
expect_problem 415 "text/plain body"
req POST /api/runs -H 'Content-Type: application/x-www-form-urlencoded' --data-binary 'duration=1'
expect_problem 415 "form body"
head -c 100000 /dev/zero | tr '\0' ' ' >"$TMP/big.json"
req POST /api/runs -H 'Content-Type: application/json' --data-binary "@$TMP/big.json"
expect_problem 413 "100 kB body"
server_alive "a large body"
head -c 3000000 /dev/zero | tr '\0' ' ' >"$TMP/huge.json"
req POST /api/runs -H 'Content-Type: application/json' --data-binary "@$TMP/huge.json"
expect_problem 413 "3 MB body"
req POST /api/runs -H 'Content-Type: application/json' -H 'Expect:' --data-binary "@$TMP/huge.json"
check "3 MB body without 100-continue: 413 or a closed connection" bash -c "[ '$STATUS' = 413 ] || [ '$STATUS' = 000 ]"
server_alive "a huge body"
req GET /api/health -H "X-Big: $(head -c 20000 /dev/zero | tr '\0' a)"
expect_problem 431 "20 kB header"
server_alive "large headers"
# malformed HTTP
resp=$(exec 3<>"/dev/tcp/127.0.0.1/$PORT"; printf 'GARBAGE\r\n\r\n' >&3; timeout 5 cat <&3 || true)
check "garbage request line: 400" bash -c "grep -q '^HTTP/1.1 400' <<<'$resp'"
resp=$(exec 3<>"/dev/tcp/127.0.0.1/$PORT"; printf 'GET / HTTP/1.1\r\nHost: x\r\nContent-Length: abc\r\n\r\n' >&3; timeout 5 cat <&3 || true)
check "bad Content-Length: 400" bash -c "grep -q '^HTTP/1.1 400' <<<'$resp'"
server_alive "malformed HTTP"
# queries
req GET "/api/runs?status=%zz"
expect_problem 400 "malformed escape in a query"
req GET "/api/runs?limit=99999999999999999999"
expect_problem 400 "limit overflow"
req GET "/api/runs?cursor=$(printf 'z%.0s' $(seq 1 100))"
expect_problem 400 "cursor too long"
req GET "/api/compare?ids=$(printf 'a,%.0s' $(seq 1 30))"
expect_problem 400 "too many compare ids"

# Every bad query parameter is named by a "parameter" member, never an empty pointer (issue 21
# finding 11). bad_query PATH NAME WHAT: a 400 bad-parameter whose one error names NAME, whose
# detail starts "query parameter NAME:" and, unless WHAT is "-", says what was given.
bad_query() {
  req GET "$1"
  expect_problem 400 "GET $1"
  check "GET $1: names the parameter $2" jq -e --arg p "$2" '.type == "urn:octosim:problem:bad-parameter"
    and (.errors | length == 1 and .[0].parameter == $p and (.[0] | has("pointer") | not))
    and (.detail | startswith("query parameter " + $p + ": "))' "$TMP/body"
  if [ "$3" != "-" ]; then
    check "GET $1: says what was given ($3)" jq -e --arg w "$3" '.errors[0].detail | contains($w)' "$TMP/body"
  fi
}
post_json /api/runs '{"scenario":"hover","duration":1}'
expect 201 "a short run for the query checks"
done_id=$(jqb .id)
wait_status "$done_id" completed
bad_query "/api/runs?status=%zz" status -
bad_query "/api/runs?%zz=1" %zz -
bad_query "/api/runs?status=flying" status '"flying"'
bad_query "/api/runs?limit=0" limit '"0"'
bad_query "/api/runs?limit=99999999999999999999" limit -
bad_query "/api/runs?cursor=$(printf 'z%.0s' $(seq 1 100))" cursor -
bad_query "/api/compare" ids -
bad_query "/api/compare?ids=$(printf 'a,%.0s' $(seq 1 30))" ids "got 30"
bad_query "/api/runs/$done_id/telemetry?format=xml" format '"xml"'
bad_query "/api/runs/$done_id/telemetry?compression=none" compression -
bad_query "/api/runs/$done_id/telemetry?format=mcap&compression=lz4" compression '"lz4"'
bad_query "/api/runs/$done_id/telemetry?profile=foxglove" profile -
bad_query "/api/runs/$done_id/telemetry?format=mcap&profile=ros" profile '"ros"'
bad_query "/api/runs/$done_id/telemetry?from=soon" from '"soon"'
bad_query "/api/runs/$done_id/telemetry?to=later" to '"later"'
bad_query "/api/runs/$done_id/telemetry?from=20&to=10" to "got 10 s"
bad_query "/api/runs/$done_id/telemetry?every=0" every '"0"'
bad_query "/api/runs/$done_id/telemetry?from=1&to=%0" to -
bad_query "/api/runs/$done_id/internals?t=0.5" axis -
bad_query "/api/runs/$done_id/internals?axis=w&t=0.5" axis '"w"'
bad_query "/api/runs/$done_id/internals?axis=x" t -
bad_query "/api/runs/$done_id/internals?axis=x&t=noon" t '"noon"'
bad_query "/api/runs/$done_id/internals?axis=x&t=1000" t -
# numbers in messages: shortest round-trip with the unit, never %.17g or %f (finding 16)
post_json /api/runs '{"scenario":"hover","duration":2.08}'
short_id=$(jqb .id)
wait_status "$short_id" completed
bad_query "/api/runs/$short_id/internals?axis=x&t=1000" t "must be in [0, 2.08 s]"
rc=0
"$OCTOSIM" run --scenario hover --set duration=120 --internals x --at 500 >"$TMP/cli.out" 2>"$TMP/cli.err" || rc=$?
check "run --at beyond the run exits 2 (got $rc)" [ "$rc" -eq 2 ]
check "run --at beyond the run: the duration as 120 s" grep -q -- '--at: must be in \[0, 120\] s' "$TMP/cli.err"
bad_config "a list given as an empty array where an object is wanted" '{"faults":[[]]}' "/faults/0"
check "the detail says an empty array was given" jq -e '.errors[0].detail == "must be an object, got an empty array"' "$TMP/body"
bad_config "a duration of 200000 s" '{"duration":200000}' "/duration"
check "200000 printed as such, with its unit" jq -e '.errors[0].detail == "must be in (0, 3600] s, got 200000 s"' "$TMP/body"
req GET "/api/runs/$done_id/stream?internals=sideways" -H 'Connection: Upgrade' -H 'Upgrade: websocket' \
  -H 'Sec-WebSocket-Version: 13' -H 'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ=='
expect_problem 400 "stream ?internals=sideways"
check "stream ?internals=sideways names the parameter" jq -e '.errors[0].parameter == "internals"' "$TMP/body"

# An empty body is not a request for every default ({} is), and a key given twice is an
# error naming it, not "the last one wins" (issue 21 finding 12).
req GET "/api/runs?limit=1000"
runs_before=$(jqb '.runs | length')
for ct in "Content-Type: application/json" "Content-Type:"; do
  req POST /api/runs -H "$ct" --data-binary ''
  expect_problem 400 "empty body ($ct)"
  check "empty body ($ct): says so and how to take the defaults" jq -e '.type == "urn:octosim:problem:empty-body"
    and (.detail | test("empty") and contains("{} takes every default"))' "$TMP/body"
done
post_json /api/runs '   '
expect_problem 400 "a body of blanks"
req GET "/api/runs?limit=1000"
check "an empty body created no run" jq -e --argjson n "$runs_before" '.runs | length == $n' "$TMP/body"
bad_config "a duplicate key" '{"plant":{"mass":1.5,"mass":2}}' "/plant/mass"
check "the duplicate's detail" jq -e '.detail == "/plant/mass: duplicate key" and .errors[0].detail == "duplicate key"' "$TMP/body"
bad_config "a duplicate top-level key" '{"duration":5,"duration":6}' "/duration"
bad_config "a duplicate key in an array's object" '{"faults":[{"t":1,"rotor":2},{"t":2,"rotor":3,"rotor":4}]}' "/faults/1/rotor"
bad_config "a duplicate key that differs only in escapes" '{"name":"a","n\u0061me":"b"}' "/name"
post_json /api/runs '{}'
expect 201 "{} still takes every default"
check "{} is the default scenario" jq -e '.config.scenario == "paper_nominal" and .config.duration == 120' "$TMP/body"
req POST "/api/runs/$(jqb .id)/cancel"
# the command line: an empty config file is refused with the same words as an empty body
: >"$TMP/empty.json"
rc=0
"$OCTOSIM" run "$TMP/empty.json" >"$TMP/cli.out" 2>"$TMP/cli.err" || rc=$?
check "run with an empty file exits 2 (got $rc)" [ "$rc" -eq 2 ]
post_json /api/runs ''
check "an empty file and an empty body: the same detail" grep -qF -- "$(jqb .detail)" "$TMP/cli.err"
# the command line: a config file and a --set value with a repeated key exit 2 naming it
printf '{"plant": {"mass": 1.5, "mass": 2}}' >"$TMP/dup.json"
rc=0
"$OCTOSIM" run "$TMP/dup.json" >"$TMP/cli.out" 2>"$TMP/cli.err" || rc=$?
check "run with a duplicate key in the file exits 2 (got $rc)" [ "$rc" -eq 2 ]
check "run names the duplicate key" grep -q 'dup.json: /plant/mass: duplicate key' "$TMP/cli.err"
rc=0
"$OCTOSIM" run --set 'plant={"mass":1.5,"mass":2}' >"$TMP/cli.out" 2>"$TMP/cli.err" || rc=$?
check "run --set with a duplicate key exits 2 (got $rc)" [ "$rc" -eq 2 ]
check "run --set names the duplicate key" grep -q '/plant/mass: duplicate key' "$TMP/cli.err"

# commands to a live run
post_json /api/runs '{"scenario":"hover","duration":20,"pace":1}'
expect 201 "a live run"
live=$(jqb .id)
wait_status "$live" running
for body in '{' '[]' '{"command":5}' '{"command":"setpoint","x":"far"}' '{"command":"gust","accel":[1,2]}' \
  '{"command":"mass","scale":-1}' '{"command":"pace","value":-2}' '{"command":"fault","rotor":0}' \
  '{"command":"pause","extra":1}' "{\"command\":\"pause\",\"id\":$deep}"; do
  post_json "/api/runs/$live/commands" "$body"
  expect_problem 400 "command $body"
done
req POST "/api/runs/$live/commands" -H 'Content-Type: application/json' --data-binary ''
expect_problem 400 "an empty command"
check "an empty command: empty-body" jq -e '.type == "urn:octosim:problem:empty-body"' "$TMP/body"
post_json "/api/runs/$live/commands" '{"command":"setpoint","x":1,"x":2}'
expect_problem 400 "a command with a duplicate key"
check "a command's duplicate key named" jq -e '.errors[0].pointer == "/x" and .errors[0].detail == "duplicate key"' "$TMP/body"
# the same over the WebSocket: the error message names the key
node --input-type=module -e "
import { createRequire } from 'node:module';
const WebSocket = createRequire('$ROOT/package.json')('ws');
const ws = new WebSocket('ws://127.0.0.1:$PORT/api/runs/$live/stream');
const out = [];
setTimeout(() => { process.stdout.write(JSON.stringify(out)); process.exit(0); }, 10000);
ws.on('message', (d) => {
  const m = JSON.parse(d.toString());
  if (m.type === 'hello') ws.send('{\"type\":\"command\",\"id\":\"d\",\"command\":\"pause\",\"command\":\"resume\"}');
  if (m.type === 'error') { out.push(m); process.stdout.write(JSON.stringify(out)); process.exit(0); }
});
" >"$TMP/ws.json"
check "a WebSocket command with a duplicate key: an error naming it" \
  jq -e 'length == 1 and .[0].detail == "/command: duplicate key"' "$TMP/ws.json"
req POST "/api/runs/$live/cancel"
expect 202 "cancel the live run"

# static files: traversal and escapes
for p in '/../secret.txt' '/js/../../secret.txt' '/%2e%2e/secret.txt' '/%2e%2e%2fsecret.txt' '/js/%2e%2e/%2e%2e/secret.txt' \
  '/..%2fsecret.txt' '/%2E%2E/%2E%2E/etc/passwd' '/escape/secret.txt' '/link.txt' '/index.html%00.js' \
  '/js%5c..%5c..%5csecret.txt' '/%zz' '/....//secret.txt' '//etc/passwd' '/js/main.js/..%2f..%2f..%2fsecret.txt'; do
  req GET "$p" --path-as-is
  CHECKS=$((CHECKS + 1))
  case "$STATUS" in
    400 | 404) ;;
    *) fail "static $p: expected 400 or 404, got $STATUS" ;;
  esac
  check "static $p: problem+json, no secret" bash -c "grep -qi '^content-type: application/problem+json' '$TMP/headers' && ! grep -q 'top secret' '$TMP/body'"
done
req GET /js/main.js
expect 200 "a good file still serves"
server_alive "the whole corpus"
stop_server
finish
