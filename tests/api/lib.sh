# Shared by the tests/api/*_test.sh suites: start a server on a free port with a temporary
# database, make requests with curl, check answers with jq. Sourced, with $1 the octosim binary
# and $2 the source tree.
set -euo pipefail

OCTOSIM=${1:?usage: $0 <octosim binary> <source tree>}
ROOT=${2:?usage: $0 <octosim binary> <source tree>}
TMP=$(mktemp -d)
PID=""
FAILS=0
CHECKS=0

cleanup() {
  if [ -n "$PID" ] && kill -0 "$PID" 2>/dev/null; then
    kill -KILL "$PID" 2>/dev/null || true
  fi
  rm -rf "$TMP"
}
trap cleanup EXIT

# start_server [serve flags...]: sets PID, PORT, BASE.
start_server() {
  : >"$TMP/server.log"
  local workers=(--workers 2)
  case " $* " in *" --workers "*) workers=() ;; esac
  "$OCTOSIM" serve --host 127.0.0.1 --port 0 --db "$TMP/octosim.db" "${workers[@]}" "$@" 2>"$TMP/server.log" &
  PID=$!
  PORT=""
  for _ in $(seq 1 100); do
    PORT=$(sed -n 's#.*serving http://127\.0\.0\.1:\([0-9]*\)/.*#\1#p' "$TMP/server.log" | head -1)
    [ -n "$PORT" ] && break
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.1
  done
  if [ -z "$PORT" ]; then
    echo "server did not start:" >&2
    cat "$TMP/server.log" >&2
    exit 1
  fi
  BASE="http://127.0.0.1:$PORT"
}

# stop_server: SIGTERM, expect exit 0 within 5 s.
stop_server() {
  kill -TERM "$PID"
  local rc=0
  for _ in $(seq 1 50); do
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$PID" 2>/dev/null; then
    fail "server still running 5 s after SIGTERM"
    kill -KILL "$PID"
  fi
  wait "$PID" || rc=$?
  check "server exits 0 on SIGTERM (got $rc)" [ "$rc" -eq 0 ]
  PID=""
}

fail() {
  echo "FAIL: $*" >&2
  FAILS=$((FAILS + 1))
}

# check DESCRIPTION command...: counts a check, reports a failure.
check() {
  local what=$1
  shift
  CHECKS=$((CHECKS + 1))
  if ! "$@" >/dev/null; then fail "$what"; fi
}

# req METHOD PATH [curl args...]: body in $TMP/body, headers in $TMP/headers, status in $STATUS.
req() {
  local method=$1 path=$2
  shift 2
  STATUS=$(curl -s -o "$TMP/body" -D "$TMP/headers" -w '%{http_code}' --max-time 20 -X "$method" "$@" "$BASE$path" || true)
}

# post_json PATH JSON [curl args...]
post_json() {
  local path=$1 body=$2
  shift 2
  req POST "$path" -H 'Content-Type: application/json' --data-binary "$body" "$@"
}

body() { cat "$TMP/body"; }
header() { grep -i "^$1:" "$TMP/headers" | head -1 | cut -d' ' -f2- | tr -d '\r'; }
jqb() { jq -r "$@" "$TMP/body"; }

# expect STATUS DESCRIPTION: the last request's status.
expect() {
  CHECKS=$((CHECKS + 1))
  if [ "$STATUS" != "$1" ]; then
    fail "$2: expected $1, got $STATUS: $(head -c 400 "$TMP/body")"
    return 1
  fi
}

# expect_problem STATUS DESCRIPTION: status, problem+json content type and members.
expect_problem() {
  expect "$1" "$2" || return 0
  CHECKS=$((CHECKS + 1))
  case "$(header Content-Type)" in
    application/problem+json*) ;;
    *) fail "$2: content type $(header Content-Type), not problem+json" ;;
  esac
  CHECKS=$((CHECKS + 1))
  if ! jq -e --argjson s "$1" '.status == $s and (.type|type) == "string" and (.title|type) == "string"
        and (.detail|type) == "string" and ((.errors // []) | all((has("pointer") or has("parameter")) and has("detail")))' \
      "$TMP/body" >/dev/null 2>&1; then
    fail "$2: not a problem document: $(head -c 400 "$TMP/body")"
  fi
}

# server_alive DESCRIPTION
server_alive() {
  req GET /api/health
  expect 200 "server alive after $1" || true
}

# wait_status ID STATUS...: polls GET /api/runs/ID until its status is one of them (<= 30 s).
wait_status() {
  local id=$1
  shift
  for _ in $(seq 1 300); do
    req GET "/api/runs/$id"
    local s
    s=$(jqb .status 2>/dev/null || echo "")
    for want in "$@"; do
      if [ "$s" = "$want" ]; then return 0; fi
    done
    sleep 0.1
  done
  fail "run $id never reached $* (last: $(jqb .status 2>/dev/null))"
  echo "--- the run: $(head -c 2000 "$TMP/body")" >&2
  echo "--- /metrics:" >&2
  curl -s --max-time 5 "$BASE/metrics" | grep -E '^octosim_(store|runs|queue|active|busy)' >&2 || true
  echo "--- server log" >&2
  tail -50 "$TMP/server.log" >&2 || true
  return 1
}

finish() {
  echo "$CHECKS checks, $FAILS failures"
  if [ "$FAILS" -ne 0 ]; then
    echo "--- server log" >&2
    tail -50 "$TMP/server.log" >&2 || true
    exit 1
  fi
}
