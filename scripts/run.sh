#!/usr/bin/env bash
# Installs what octosim needs, builds it, and starts the server: the dashboard, the REST API and
# the WebSocket streams at http://localhost:8080, runs kept in data/octosim.db (SQLite).
# On the way it builds the Python module octosim too and makes it importable by /usr/bin/python3
# (or PYTHON; scripts/install-python.sh; a .pth naming another checkout's built module is kept),
# with pandas and matplotlib for the notebooks (docs/notebooks/). When all is current, that adds
# about 0.6 s to the start (1.7 s against 1.1 s).
# Extra arguments go to `octosim serve` (e.g. --port 9000 --host 0.0.0.0 --token SECRET).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" build python
OCTOSIM_TARGETS="octosim _octosim" "$root/scripts/build.sh" "$root/build"
OCTOSIM_PY_BUILT=1 OCTOSIM_PY_KEEP=1 "$root/scripts/install-python.sh" "$root/build"
cd "$root"
exec "$root/build/octosim" serve "$@"
