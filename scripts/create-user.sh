#!/usr/bin/env bash
# Creates the unprivileged account the server runs as, and its data folder (the database).
# Usage: scripts/create-user.sh [NAME] [DATA_DIR] [UID]   (default: octosim /data 10001)
# Idempotent.
set -euo pipefail
name=${1:-octosim}
data=${2:-/data}
uid=${3:-10001}
if ! getent group "$name" >/dev/null; then
  groupadd --gid "$uid" "$name"
fi
if ! getent passwd "$name" >/dev/null; then
  useradd --uid "$uid" --gid "$name" --home-dir "$data" --no-create-home \
    --shell /usr/sbin/nologin "$name"
fi
mkdir -p "$data"
chown "$name:$name" "$data"
chmod 0750 "$data"
