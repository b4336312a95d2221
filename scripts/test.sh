#!/usr/bin/env bash
# Installs what the tests need, builds everything, and runs every test:
#   1. the Release build's whole CTest suite (unit, command line, and the slow suites unless
#      OCTOSIM_SLOW=0),
#   2. the unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" test
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
jobs=${OCTOSIM_JOBS:-$(nproc)}

if [ -f "$root/package-lock.json" ]; then
  echo "== npm packages (from package-lock.json)"
  (cd "$root" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
echo "== release build"
"$root/scripts/build.sh" "$root/build"
echo "== release tests"
(cd "$root/build" && ctest --output-on-failure -j "$jobs")

echo "== sanitizer build (ASan + UBSan)"
OCTOSIM_BUILD_TYPE=RelWithDebInfo "$root/scripts/build.sh" "$root/build-asan" -DOCTOSIM_SANITIZE=ON -DOCTOSIM_BENCH=OFF
echo "== sanitizer unit tests"
(cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j "$jobs" -L unit)

echo "== thread-sanitizer build (engine, run service)"
OCTOSIM_BUILD_TYPE=RelWithDebInfo OCTOSIM_TARGETS="unit_engine unit_service" \
  "$root/scripts/build.sh" "$root/build-tsan" -DOCTOSIM_TSAN=ON -DOCTOSIM_BENCH=OFF
echo "== thread-sanitizer engine and run-service tests"
(cd "$root/build-tsan" && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
  ctest --output-on-failure -j "$jobs" -R '^(engine|service)\.' -E 'PaperTargets')
