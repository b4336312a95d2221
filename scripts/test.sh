#!/usr/bin/env bash
# Installs what the tests need, builds everything, and runs every test:
#   1. the Release build's whole CTest suite: unit, command line, REST, WebSocket, dashboard and
#      deployment tests, then the slow suites (label slow; they print SKIP when OCTOSIM_SLOW=0),
#   2. the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer,
#   3. the engine and run-service tests under ThreadSanitizer.
# The slow suites spend most of their time in apt, dpkg and the network, not on the CPU, so they
# run in the background while the two sanitizer builds compile; their output is printed when they
# end. Each build compiles only what its tests run (OCTOSIM_TARGETS).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" test
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
jobs=${OCTOSIM_JOBS:-$(nproc)}
# Each stage's wall time is printed when the next one starts (the budget is 30 min on a fresh
# 2-core machine with an empty ccache; CI allows 90).
t0=$(date +%s)
stage_t=$t0
stage_name=""
stage() {  # stage TITLE
  local now
  now=$(date +%s)
  [ -n "$stage_name" ] && echo "== ($stage_name: $((now - stage_t)) s)"
  stage_name=$1
  stage_t=$now
  [ -n "$1" ] && echo "== $1"
  return 0
}

if [ -f "$root/package-lock.json" ]; then
  stage "npm packages (from package-lock.json)"
  (cd "$root" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
stage "release build"
"$root/scripts/build.sh" "$root/build"
stage "release tests (all but the slow suites)"
(cd "$root/build" && ctest --output-on-failure -j "$jobs" -LE '^slow$')

echo "== slow suites (in the background, one at a time; output below when they end)"
slow_log=$(mktemp /tmp/octosim-slow.XXXXXX)
(cd "$root/build" && ctest --output-on-failure -L '^slow$') >"$slow_log" 2>&1 &
slow_pid=$!
slow_rc=""
wait_slow() {  # waits for the slow suites (once) and prints their output
  [ -n "$slow_rc" ] && return 0
  slow_rc=0
  wait "$slow_pid" || slow_rc=$?
  echo "== slow suites (exit $slow_rc, ended $(($(date +%s) - t0)) s after the start)"
  cat "$slow_log"
  rm -f "$slow_log"
}
# On an early exit (a sanitizer build or test failing), the slow suites' output is still shown.
trap 'rc=$?; [ -z "$slow_rc" ] && wait_slow; exit $rc' EXIT

unit_targets="unit_core unit_sim unit_control unit_estimation unit_config unit_engine unit_store unit_service unit_http unit_sweep unit_export unit_foxglove unit_identity unit_learning"
# The sanitizer builds are the longest stages of this script. -O1: about half the compile time of
# -O2 with both sanitizers on (their checks are inserted all the same; AddressSanitizer's own
# advice is -O1 or higher). -g1: line tables only, all a sanitizer report prints (file:line of
# every frame), without the variable locations that cost a large part of the -g build.
# OCTOSIM_PCH: the heavy headers parsed once per build (cmake/octosim_pch.cmake).
stage "sanitizer build (ASan + UBSan; the unit test programs)"
OCTOSIM_BUILD_TYPE=RelWithDebInfo OCTOSIM_TARGETS=$unit_targets \
  "$root/scripts/build.sh" "$root/build-asan" -DOCTOSIM_SANITIZE=ON -DOCTOSIM_BENCH=OFF -DOCTOSIM_PCH=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
stage "sanitizer unit tests"
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$jobs" -L unit)

# No PCH here: with it, GCC 12's -O2 TSan build reports -Warray-bounds and -Wstringop-overread
# falsely inside std::string's concatenation (engine/command_json.cpp), which it does not without.
stage "thread-sanitizer build (engine, run service, environment)"
OCTOSIM_BUILD_TYPE=RelWithDebInfo OCTOSIM_TARGETS="unit_engine unit_service unit_learning" \
  "$root/scripts/build.sh" "$root/build-tsan" -DOCTOSIM_TSAN=ON -DOCTOSIM_BENCH=OFF -DOCTOSIM_PCH=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
stage "thread-sanitizer engine, run-service and environment tests"
(cd "$root/build-tsan" && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
  ctest --output-on-failure -j "$jobs" -R '^(engine|service|learning)\.' -E 'PaperTargets')
stage "waiting for the slow suites"

wait_slow
stage ""
echo "== all stages: $(($(date +%s) - t0)) s"
exit "$slow_rc"
