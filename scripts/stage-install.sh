#!/usr/bin/env bash
# Lays out a built octosim for deployment (the Docker image's runtime stage copies it whole):
#   PREFIX/octosim   the binary (stripped)
#   PREFIX/db/       the migrations (found next to the binary: store::find_migrations_dir)
#   PREFIX/web/      the dashboard's static files
#   PREFIX/lessons/  the lessons (lessons/README.md), served by `octosim serve --lessons`
#   PREFIX/api/      openapi.yaml and the JSON Schemas (for reference)
# Usage: scripts/stage-install.sh BUILD_DIR PREFIX
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: stage-install.sh BUILD_DIR PREFIX}
prefix=${2:?usage: stage-install.sh BUILD_DIR PREFIX}
[ -x "$build/octosim" ] || { echo "stage-install: no $build/octosim (run scripts/build.sh first)" >&2; exit 1; }
mkdir -p "$prefix/db" "$prefix/web" "$prefix/lessons" "$prefix/api"
install -m 0755 "$build/octosim" "$prefix/octosim"
strip --strip-unneeded "$prefix/octosim" 2>/dev/null || true
install -m 0644 "$root"/db/*.sql "$prefix/db/"
cp -R "$root/web/." "$prefix/web/"
cp -R "$root/lessons/." "$prefix/lessons/"
[ -d "$root/api" ] && cp -R "$root/api/." "$prefix/api/"
chmod -R a+rX "$prefix"
echo "stage-install: $prefix ($(du -sh "$prefix" | cut -f1))"
