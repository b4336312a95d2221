#!/usr/bin/env bash
# Installs what octosim needs, builds it, and runs the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" build
"$root/scripts/build.sh" "$root/build" -DOCTOSIM_TESTS=OFF
exec "$root/build/octosim" run --scenario paper "$@"
