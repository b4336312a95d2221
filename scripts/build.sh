#!/usr/bin/env bash
# Configures and builds octosim. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# BUILD_DIR defaults to build/. Uses ccache when present.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build}
shift || true
jobs=${OCTOSIM_JOBS:-$(nproc)}
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=${OCTOSIM_BUILD_TYPE:-Release} "$@" >/dev/null
cmake --build "$dir" -j "$jobs"
