#!/usr/bin/env bash
# A newcomer's first minutes: clone the repository (its committed HEAD) into a temporary folder
# and check the README's two set-up commands, read out of README.md's "Quick start" section (its
# first two ```sh blocks: run, then test), so the README cannot drift from what works:
#   1. the test command is exactly what CI runs: the one command of the clone's .ci/run (CI runs
#      it from a clean clone, so the suite is not run a second time here);
#   2. the run command, run as written in the clone, in the background, builds and serves:
#      GET /api/health answers ok on :8080 with the clone's commit, GET / is the dashboard,
#      data/octosim.db is made, `import octosim` works in Debian's python3 (run.sh installs the
#      module); then SIGTERM, and it must exit 0. The octosim.pth the run command writes into
#      python3's site-packages is put back as it was (or removed) at the end.
# Usage: tests/slow/fresh_clone_test.sh [SOURCE_TREE]
# Env: OCTOSIM_SLOW=0 skips. The clone shares ccache with the source tree (scripts/build.sh sets
# CCACHE_BASEDIR), so its build mostly hits the cache.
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

# The run command makes the module importable through site-packages' octosim.pth (scripts/
# install-python.sh): what was there before is restored, so the deleted clone is not left named.
site=$(/usr/bin/python3 -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
pth="$site/octosim.pth"
pth_before=""
[ -f "$pth" ] && pth_before=$(cat "$pth")

cleanup() {
  local rc=$?
  set +e
  if [ -n "$pth_before" ]; then
    printf '%s\n' "$pth_before" >"$pth"
  else
    rm -f "$pth"
  fi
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

# ---- 1. the test command is what CI runs: .ci/run's one command, after its cd to the root.
ci="$tmp/octosim/.ci/run"
[ -x "$ci" ] || die ".ci/run is not in the clone, or not executable"
# shellcheck disable=SC2016  # the pattern is .ci/run's literal cd "$(dirname "$0")/.."
mapfile -t ci_cmds < <(grep -vE '^[[:space:]]*(#|$)|^set -|^cd "\$\(dirname "\$0"\)/\.\."$' "$ci")
[ "${#ci_cmds[@]}" -eq 1 ] || die ".ci/run runs ${#ci_cmds[@]} commands, not one: ${ci_cmds[*]}"
[ "${ci_cmds[0]}" = "$test_cmd" ] || die "README's test command '$test_cmd' is not .ci/run's '${ci_cmds[0]}'"
log ".ci/run runs the README's test command: ${ci_cmds[0]}"
script=${test_cmd%% *}
[ -x "$tmp/octosim/$script" ] || die "the test command's script $script is not executable in the clone"

# ---- 2. the run command builds and serves, until /api/health answers on :8080.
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
echo "$health" | jq -e '.status == "ok"' >/dev/null || die "/api/health is not ok: $health"
page=$("${in_ns[@]}" curl -fsS --max-time 5 http://127.0.0.1:8080/) || die "GET / failed"
if ! grep -q '<title>octosim dashboard</title>' <<<"$page" || ! grep -q 'data-testid="launch"' <<<"$page"; then
  die "GET / is not the dashboard: $(head -c 300 <<<"$page")"
fi
log "GET / is the dashboard"
[ -f "$tmp/octosim/data/octosim.db" ] || die "no data/octosim.db in the clone"
# From /, so that no source tree's python/ can stand in for the installed module.
mod=$(cd / && /usr/bin/python3 -c 'import octosim; print(octosim.__file__)') || die "import octosim fails after the run command"
log "import octosim after the run command: $mod"
kill -TERM -- "-$pgid"
rc=0
wait "$pgid" || rc=$?
pgid=""
[ "$rc" = 0 ] || { tail -20 "$tmp/run.log"; die "the server exited $rc on SIGTERM"; }
log "stopped by SIGTERM, exit code 0"

log "1 passed, 0 failed ($(($(date +%s) - t0)) s)"
