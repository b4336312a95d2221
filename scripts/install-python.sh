#!/usr/bin/env bash
# Makes the Python module `octosim` importable by an interpreter (README "Python"): installs the
# build and python packages (scripts/install-deps.sh build python: pybind11-dev, python3-dev,
# NumPy, pandas, matplotlib), builds the module into BUILD_DIR/python (scripts/build.sh; nothing to
# do when it is current), then writes octosim.pth, naming BUILD_DIR/python, into that
# interpreter's site-packages (only when it is not already there). Nothing is copied, so a rebuild
# is picked up as it is; pip is not involved (Debian 12's is externally managed).
# Usage: scripts/install-python.sh [BUILD_DIR]     (default: build/)
#   PYTHON=/usr/bin/python3 (default): Debian's interpreter, into /usr/local/lib/python3.11/dist-packages
#   PYTHON=.venv/bin/python: a virtual environment made with
#     /usr/bin/python3 -m venv --system-site-packages .venv   (NumPy from Debian's python3-numpy)
#   OCTOSIM_PY_BUILT=1: the packages are installed and the module is built already (scripts/run.sh
#     has done both); only the .pth is written and the import checked.
#   OCTOSIM_PY_KEEP=1 (scripts/run.sh): a .pth naming another build that holds the module is left
#     as it is, so that serving from a second checkout (a clone the slow tests make and delete)
#     does not take `import octosim` away from the first.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build}
python=${PYTHON:-/usr/bin/python3}
# A relative PYTHON (.venv/bin/python) made absolute, its symlink kept: the import is checked from /,
# and the venv is known by the path it is called by.
case $python in
  /*) ;;
  */*) python=$(cd "$(dirname "$python")" && pwd)/$(basename "$python") ;;
esac
if [ "${OCTOSIM_PY_BUILT:-0}" != 1 ]; then
  "$root/scripts/install-deps.sh" build python
  OCTOSIM_TARGETS=_octosim "$root/scripts/build.sh" "$dir"
fi
dir=$(cd "$dir" && pwd)
pkg="$dir/python"
if ! ls "$pkg"/octosim/_octosim*.so >/dev/null 2>&1; then
  echo "install-python: $pkg/octosim has no _octosim module (is pybind11-dev installed?)" >&2
  exit 1
fi
site=$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
old=$(cat "$site/octosim.pth" 2>/dev/null || true)
if [ "$old" != "$pkg" ] && [ "${OCTOSIM_PY_KEEP:-0}" = 1 ] && ls "$old"/octosim/_octosim*.so >/dev/null 2>&1; then
  echo "install-python: $site/octosim.pth names $old, kept (scripts/install-python.sh names this build)"
elif [ "$old" != "$pkg" ]; then
  SUDO=""
  if [ ! -w "$site" ] && [ ! -w "$(dirname "$site")" ] && [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO mkdir -p "$site"
  echo "$pkg" | $SUDO tee "$site/octosim.pth" >/dev/null
fi
# Checked from another folder, so that the source tree's python/ cannot stand in for it.
(cd / && "$python" -c 'import octosim; print("install-python: octosim", octosim.__version__, "from", octosim.__file__)')
