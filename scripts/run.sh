#!/usr/bin/env bash
# Installs what octosim needs, builds it, and starts the server: the dashboard, the REST API and
# the WebSocket streams at http://localhost:8080, runs kept in data/octosim.db (SQLite).
# Extra arguments go to `octosim serve` (e.g. --port 9000 --host 0.0.0.0 --token SECRET).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" build
OCTOSIM_TARGETS=octosim "$root/scripts/build.sh" "$root/build"
cd "$root"
exec "$root/build/octosim" serve "$@"
