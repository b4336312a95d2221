#!/usr/bin/env bash
# Installs the Debian 12 packages octosim needs. Idempotent and quiet when all is present.
# Usage: scripts/install-deps.sh [build|python|runtime|test|all]...   (default: all)
# OCTOSIM_APT_CLEAN=1 empties apt's package cache and lists afterwards (a smaller image layer).
#   build    compiler, cmake, ccache and the -dev libraries (pybind11, python3-dev and NumPy: the
#            Python module, python/)
#   python   what the module's users want beside it: pandas (octosim.sweep's per-case table as a
#            DataFrame), matplotlib (the notebooks' plots, docs/notebooks/) and websockets
#            (octosim.Client.stream); scripts/run.sh and scripts/install-python.sh install it, the
#            Docker image's build stage does not
#   runtime  the shared libraries the octosim binary links (for a slim image)
#   test     build + python + test tools (GoogleTest, Benchmark, pytest, nbclient and
#            ipykernel (the notebooks run as tests), curl, jq, wrk, chromium, node, ...; Slurm
#            and munge: tests/deploy/slurm_test.sh starts its own cluster, not their services)
set -euo pipefail

profiles=("$@")
[ ${#profiles[@]} -eq 0 ] && profiles=(all)

build_pkgs=(g++ make cmake ccache git pkg-config libboost1.81-dev nlohmann-json3-dev libeigen3-dev
  libsqlite3-dev libcli11-dev zlib1g-dev libzstd-dev libssl-dev pybind11-dev python3-dev python3-numpy)
python_pkgs=(python3-pandas python3-matplotlib python3-websockets)
runtime_pkgs=(libsqlite3-0 zlib1g libzstd1 libssl3 libstdc++6 ca-certificates curl)
test_pkgs=(libgtest-dev libgmock-dev googletest libbenchmark-dev curl jq wrk sqlite3 chromium
  mmdebstrap iproute2 valgrind gnuplot-nox clang-format python3 python3-yaml python3-pytest
  python3-nbclient python3-nbformat python3-ipykernel
  slurmctld slurmd slurm-client munge)

want=()
for p in "${profiles[@]}"; do
  case "$p" in
    build) want+=("${build_pkgs[@]}") ;;
    python) want+=("${python_pkgs[@]}") ;;
    runtime) want+=("${runtime_pkgs[@]}") ;;
    test) want+=("${build_pkgs[@]}" "${python_pkgs[@]}" "${test_pkgs[@]}") ;;
    all) want+=("${build_pkgs[@]}" "${python_pkgs[@]}" "${runtime_pkgs[@]}" "${test_pkgs[@]}") ;;
    *) echo "install-deps: unknown profile '$p' (build, python, runtime, test, all)" >&2; exit 2 ;;
  esac
done

need_node=0
for p in "${profiles[@]}"; do
  case "$p" in test|all) need_node=1 ;; esac
done

missing=()
for pkg in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
# A Node.js from elsewhere may already be installed; Debian's npm would conflict with it.
if [ "$need_node" = 1 ]; then
  command -v node >/dev/null 2>&1 || missing+=(nodejs)
  command -v npm >/dev/null 2>&1 || missing+=(npm)
fi

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  mapfile -t uniq < <(printf '%s\n' "${missing[@]}" | sort -u)
  $SUDO apt-get install -y -q --no-install-recommends "${uniq[@]}"
fi
if [ "${OCTOSIM_APT_CLEAN:-0}" = 1 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get clean
  $SUDO rm -rf /var/lib/apt/lists/*
fi
