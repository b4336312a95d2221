#!/usr/bin/env bash
# A newcomer's first minutes: clone the repository (its committed HEAD) into a temporary folder
# and run the README's two set-up commands exactly as the README writes them. The commands are
# read out of README.md's "Quick start" section (its first two ```sh blocks: run, then test), so
# the README cannot drift from what works.
#   1. the run command, in the background, until GET /api/health answers on :8080; then SIGTERM
#      and it must exit 0;
#   2. the test command, with OCTOSIM_SLOW=0 (so this test does not run itself again).
# Usage: tests/slow/fresh_clone_test.sh [SOURCE_TREE]
# Env: OCTOSIM_SLOW=0 skips. The clone shares ccache with the source tree (scripts/build.sh sets
# CCACHE_BASEDIR), so its builds mostly hit the cache.
set -euo pipefail

if [ "${OCTOSIM_SLOW:-1}" = 0 ]; then
  echo "SKIP fresh_clone: OCTOSIM_SLOW=0"
  exit 0
fi
src=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
t0=$(date +%s)
tmp=$(mktemp -d /tmp/octosim-fresh-clone.XXXXXX)
pgid=""
netns=""
log() { printf '[fresh_clone %4ss] %s\n' "$(($(date +%s) - t0))" "$*"; }
die() { log "FAIL: $*"; exit 1; }

cleanup() {
  local rc=$?
  set +e
  if [ -n "$pgid" ]; then
    kill -KILL -- "-$pgid" 2>/dev/null
    wait 2>/dev/null
  fi
  [ -n "$netns" ] && ip netns delete "$netns" 2>/dev/null
  rm -rf --one-file-system "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- the commands, from the README.
readme="$src/README.md"
[ -f "$readme" ] || die "no README.md"
mapfile -t cmds < <(awk '
  /^## / { inside = ($0 ~ /^## Quick start/) ; next }
  inside && /^```(sh|bash|shell)[[:space:]]*$/ { block = 1; next }
  inside && block && /^```/ { block = 0; next }
  inside && block && NF { print }
' "$readme")
[ "${#cmds[@]}" -ge 2 ] || die "README.md: the Quick start section has no two sh blocks"
run_cmd=${cmds[0]}
test_cmd=${cmds[1]}
log "README run command:  $run_cmd"
log "README test command: $test_cmd"

# ---- the clone: the committed HEAD, nothing from the working tree.
git clone --quiet --no-hardlinks "$src" "$tmp/octosim"
head=$(git -C "$tmp/octosim" rev-parse --short=12 HEAD)
log "cloned $head into $tmp/octosim"
cd "$tmp/octosim"

# ---- 1. the run command, until /api/health answers on :8080.
port_busy() { (exec 3<>/dev/tcp/127.0.0.1/8080) 2>/dev/null; }
in_ns=()
if port_busy; then
  # Something else (a developer's server) has :8080: run in a network namespace of our own,
  # where the README's port is free. The packages are installed already (the outer test run).
  [ "$(id -u)" -eq 0 ] && command -v ip >/dev/null || die ":8080 is taken and no network namespace can be made"
  netns="octosim-fresh-$$"
  ip netns add "$netns"
  ip netns exec "$netns" ip link set lo up
  in_ns=(ip netns exec "$netns")
  log ":8080 is taken here: the run command runs in network namespace $netns"
fi
t1=$(date +%s)
setsid "${in_ns[@]}" bash -c "$run_cmd" >"$tmp/run.log" 2>&1 </dev/null &
pgid=$!
health=""
for _ in $(seq 1 1800); do
  if health=$("${in_ns[@]}" curl -fsS --max-time 2 http://127.0.0.1:8080/api/health 2>/dev/null); then
    break
  fi
  health=""
  kill -0 "$pgid" 2>/dev/null || { tail -40 "$tmp/run.log"; die "the run command ended before serving"; }
  sleep 1
done
[ -n "$health" ] || { tail -40 "$tmp/run.log"; die "no answer from /api/health within 30 min"; }
log "the run command serves after $(($(date +%s) - t1)) s: $health"
echo "$health" | grep -q "\"git_commit\":\"$head\"" || die "/api/health does not report the clone's commit $head"
"${in_ns[@]}" curl -fsS -o /dev/null http://127.0.0.1:8080/ || die "GET / failed"
[ -f "$tmp/octosim/data/octosim.db" ] || die "no data/octosim.db in the clone"
kill -TERM -- "-$pgid"
rc=0
wait "$pgid" || rc=$?
pgid=""
[ "$rc" = 0 ] || { tail -20 "$tmp/run.log"; die "the server exited $rc on SIGTERM"; }
log "stopped by SIGTERM, exit code 0"

# ---- 2. the test command, without the slow suites.
t2=$(date +%s)
if ! OCTOSIM_SLOW=0 bash -c "$test_cmd" >"$tmp/test.log" 2>&1 </dev/null; then
  tail -60 "$tmp/test.log"
  die "the test command failed"
fi
grep -E "tests passed|tests failed" "$tmp/test.log" | sed 's/^/    /'
log "the test command passed in $(($(date +%s) - t2)) s"
log "1 passed, 0 failed ($(($(date +%s) - t0)) s)"
