#!/usr/bin/env bash
# Configures and builds octosim. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# BUILD_DIR defaults to build/. Uses ccache when present; paths are hashed relative to the source
# tree (CCACHE_BASEDIR, CCACHE_NOHASHDIR), so another clone of the project hits the same cache.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build}
shift || true
jobs=${OCTOSIM_JOBS:-$(nproc)}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
# A build with precompiled headers (OCTOSIM_PCH) is cached only with these: ccache then takes the
# PCH's own hash for the macros it defines and leaves __DATE__/__TIME__ (which nothing uses) alone.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros}
# The compiler runs in the C locale whatever the caller's (ccache keys its results on LANG and
# LC_*, which only change the language of the messages): a build in the Docker image, which sets
# no LANG, then finds what a build on the host compiled (tests/slow/docker_steps_test.sh).
unset LANG LC_ALL LC_CTYPE LC_MESSAGES
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=${OCTOSIM_BUILD_TYPE:-Release} "$@" >/dev/null
if [ -n "${OCTOSIM_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$dir" -j "$jobs" --target $OCTOSIM_TARGETS
else
  cmake --build "$dir" -j "$jobs"
fi
