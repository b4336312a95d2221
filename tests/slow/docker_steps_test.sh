#!/usr/bin/env bash
# The Docker image's steps, checked without a Docker engine.
#
# Reads the top-level Dockerfile and replays it: each FROM starts a fresh Debian 12 tree (made
# once with mmdebstrap --variant=minbase and cached), WORKDIR/ENV/USER are tracked, COPY copies
# from the build context (the working tree less .dockerignore) or from an earlier stage, and each
# RUN line is run in the tree with chroot (/proc, /dev mounted; a `--mount=type=cache` target
# bind-mounted from a cache folder, the ccache one from the host's ccache: see host_ccache below).
# Every RUN line must call one committed script (no shell lists). Then the last stage is started as the image would
# be (its USER, ENV, WORKDIR, ENTRYPOINT + CMD) in a network namespace of its own, so it listens
# on 0.0.0.0:8080 exactly as in a container; the HEALTHCHECK command must pass, a short run is
# created and completes (the database under the VOLUME, written as the non-root user), then
# SIGTERM must stop the server with exit code 0. Everything is unmounted and removed on exit,
# on failure too.
#
# Usage: tests/slow/docker_steps_test.sh [SOURCE_TREE]      (root; needs mmdebstrap)
# Env: OCTOSIM_SLOW=0 skips. OCTOSIM_CACHE (default ~/.cache/octosim) keeps the base tree, the
# apt downloads and the cache mounts. OCTOSIM_KEEP=1 keeps the trees for a look afterwards.
set -euo pipefail

if [ "${OCTOSIM_SLOW:-1}" = 0 ]; then
  echo "SKIP docker_steps: OCTOSIM_SLOW=0"
  exit 0
fi
src=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP docker_steps: needs root (mount, chroot)"
  exit 0
fi
command -v mmdebstrap >/dev/null || { echo "FAIL docker_steps: mmdebstrap missing (scripts/install-deps.sh test)"; exit 1; }

t0=$(date +%s)
cache=${OCTOSIM_CACHE:-$HOME/.cache/octosim}/docker-steps
# The ccache cache mount (/root/.cache/ccache) is the host's own ccache folder, as a builder that
# built this tree before would have it. A compile in the tree is a hit only when the compiler
# binary, the flags, every header and the source are the same as in a compile done on the host
# (scripts/test.sh's release build of the same commit), so each one is still checked against the
# image's own compiler and -dev packages, and the link is always done anew. OCTOSIM_STEPS_CCACHE
# names another folder; OCTOSIM_STEPS_CCACHE=private uses a folder of the test's cache.
host_ccache=${OCTOSIM_STEPS_CCACHE:-${CCACHE_DIR:-$HOME/.cache/ccache}}
[ "$host_ccache" = private ] && host_ccache=""
mkdir -p "$cache"
work=$(mktemp -d /tmp/octosim-docker-steps.XXXXXX)
netns="octosim-steps-$$"
mounts=()      # mounted paths, unmounted in reverse order
server_pid=""
checks=0
fails=0

log() { printf '[docker_steps %4ss] %s\n' "$(($(date +%s) - t0))" "$*"; }
ok() { checks=$((checks + 1)); log "ok: $*"; }
bad() { checks=$((checks + 1)); fails=$((fails + 1)); log "FAIL: $*"; }
die() { log "FAIL: $*"; exit 1; }

cleanup() {
  local rc=$?
  set +e
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -KILL "$server_pid" 2>/dev/null
    wait "$server_pid" 2>/dev/null
  fi
  # Anything still running inside a tree (a RUN interrupted half way) goes too.
  for p in /proc/[0-9]*; do
    local r
    r=$(readlink "$p/root" 2>/dev/null) || continue
    case "$r" in "$work"/*) kill -KILL "${p#/proc/}" 2>/dev/null ;; esac
  done
  local i
  for ((i = ${#mounts[@]} - 1; i >= 0; i--)); do
    umount "${mounts[i]}" 2>/dev/null || umount -l "${mounts[i]}" 2>/dev/null
  done
  ip netns delete "$netns" 2>/dev/null
  if findmnt -rn -o TARGET | grep -q "^$work"; then
    echo "docker_steps: something is still mounted under $work; not removing it" >&2
    rc=1
  elif [ "${OCTOSIM_KEEP:-0}" = 1 ]; then
    echo "docker_steps: trees kept in $work" >&2
  else
    rm -rf --one-file-system "$work"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mnt() {  # mnt TARGET mount-args...: mounts and remembers
  local target=$1
  shift
  mkdir -p "$target"
  mount "$@" "$target"
  mounts+=("$target")
}
unmnt_under() {  # unmounts what was mounted under $1 (newest first)
  local i
  for ((i = ${#mounts[@]} - 1; i >= 0; i--)); do
    case "${mounts[i]}" in
      "$1" | "$1"/*) umount "${mounts[i]}" || umount -l "${mounts[i]}"; unset 'mounts[i]' ;;
    esac
  done
  mounts=("${mounts[@]}")
}

# ---- the base tree: Debian 12 minbase (what debian:bookworm and -slim are made of), cached.
base="$cache/bookworm-minbase.tar"
if [ ! -s "$base" ] || [ -n "$(find "$base" -mtime +7 2>/dev/null)" ]; then
  log "mmdebstrap: Debian 12 minbase"
  rm -rf "$base.tmp"
  mmdebstrap --quiet --variant=minbase --format=tar bookworm "$base.tmp" \
    "deb http://deb.debian.org/debian bookworm main" \
    "deb http://deb.debian.org/debian bookworm-updates main" \
    "deb http://deb.debian.org/debian-security bookworm-security main"
  mv "$base.tmp" "$base"
fi

# ---- the build context: the working tree less .dockerignore (anchored at the top, as Docker does).
context="$work/context"
mkdir -p "$context"
excludes=()
if [ -f "$src/.dockerignore" ]; then
  while IFS= read -r pat || [ -n "$pat" ]; do
    pat=${pat%%#*}
    pat=$(echo "$pat" | sed 's/[[:space:]]*$//')
    [ -z "$pat" ] && continue
    [ "${pat#!}" != "$pat" ] && die ".dockerignore: negations (!) are not replayed here: $pat"
    pat=${pat%/}
    pat=${pat#/}
    excludes+=("--exclude=./$pat")
  done <"$src/.dockerignore"
fi
tar -C "$src" --anchored "${excludes[@]}" -cf - . | tar -C "$context" -xf -
log "context: $(du -sh "$context" | cut -f1)"
# A file is committed when git tracks it (the context's own .git, or the source tree's).
committed() { git -C "$src" ls-files --error-unmatch -- "$1" >/dev/null 2>&1; }

# ---- Dockerfile: instructions, continuation lines joined, comments dropped.
mapfile -t instructions < <(awk '
  /^[[:space:]]*#/ && cont == "" { next }
  /^[[:space:]]*$/ && cont == "" { next }
  {
    line = $0
    if (line ~ /\\[[:space:]]*$/) { sub(/\\[[:space:]]*$/, "", line); cont = cont line " "; next }
    print cont line; cont = ""
  }' "$src/Dockerfile")
[ ${#instructions[@]} -gt 0 ] || die "no Dockerfile instructions"

declare -A stage_root=()        # stage name or index -> tree
declare -A origin=()            # absolute path in the current tree -> context path it came from
stage=-1
root=""
workdir=/
user=root
envs=()
expose=()
volumes=()
healthcheck=""
entrypoint=""
cmd=""
stopsignal=""

json_words() {  # ["a","b"] -> a b (one per line); a shell-form string stays one line
  local v=$1
  if [[ $v == \[* ]]; then
    python3 -c 'import json,sys; print("\n".join(json.loads(sys.argv[1])))' "$v"
  else
    printf '%s\n' "$v"
  fi
}
envv=()
chroot_env() {  # sets envv: the environment of a RUN (or, with a HOME, of the container)
  envv=("PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin" "HOME=${1:-/root}" "${envs[@]}")
}
abs_in_tree() {  # the absolute path of $1 (relative to WORKDIR)
  case "$1" in /*) printf '%s' "$1" ;; *) printf '%s/%s' "${workdir%/}" "$1" ;; esac
}

end_stage() {
  [ -n "$root" ] && unmnt_under "$root"
  return 0
}

start_stage() {  # start_stage IMAGE [NAME]
  end_stage
  stage=$((stage + 1))
  case "$1" in
    debian:bookworm | debian:bookworm-slim | debian:12 | debian:12-slim) ;;
    *) die "FROM $1: only Debian 12 images are replayed here" ;;
  esac
  root="$work/stage$stage"
  mkdir -p "$root"
  tar -C "$root" -xf "$base"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  mnt "$root/proc" -t proc proc
  mnt "$root/dev" --bind /dev
  stage_root[$stage]=$root
  [ -n "${2:-}" ] && stage_root[$2]=$root
  workdir=/
  user=root
  envs=()
  origin=()
  # Downloads are kept between runs, one folder a stage (a stage may apt-get clean its own).
  mnt "$root/var/cache/apt/archives" --bind "$(mkdir -p "$cache/apt/stage$stage/partial" && echo "$cache/apt/stage$stage")"
  log "FROM $1${2:+ AS $2} -> $root"
}

do_copy() {  # do_copy ARGS...: [--from=STAGE] [--chown=..] SRC... DEST
  local from="" args=()
  for a in "$@"; do
    case "$a" in
      --from=*) from=${a#--from=} ;;
      --chown=* | --chmod=* | --link) ;;
      *) args+=("$a") ;;
    esac
  done
  local n=${#args[@]}
  [ "$n" -ge 2 ] || die "COPY needs a source and a destination"
  local dest=${args[n - 1]} srcroot
  if [ -n "$from" ]; then
    srcroot=${stage_root[$from]:-}
    [ -n "$srcroot" ] || die "COPY --from=$from: no such stage"
  else
    srcroot=$context
  fi
  local d
  d=$(abs_in_tree "$dest")
  local i s
  for ((i = 0; i < n - 1; i++)); do
    s=${args[i]}
    local sp="$srcroot/${s#/}"
    [ -e "$sp" ] || die "COPY $s: not found in ${from:-the context}"
    if [ -d "$sp" ]; then
      mkdir -p "$root$d"
      cp -a "$sp/." "$root$d/"
      if [ -z "$from" ]; then
        while IFS= read -r f; do origin["${d%/}/$f"]="${s%/}/$f"; origin["${d%/}/$f"]=${origin["${d%/}/$f"]#./}; done \
          < <(cd "$sp" && find . -type f -printf '%P\n')
      fi
    else
      if [[ $dest == */ ]] || [ "$n" -gt 2 ]; then
        mkdir -p "$root$d"
        cp -a "$sp" "$root$d/"
        [ -z "$from" ] && origin["${d%/}/$(basename "$s")"]=$s
      else
        mkdir -p "$(dirname "$root$d")"
        cp -a "$sp" "$root$d"
        [ -z "$from" ] && origin["$d"]=$s
      fi
    fi
  done
  log "COPY $* ok"
}

do_run() {  # do_run LINE
  local line=$1 mounts_here=()
  # BuildKit flags: --mount=type=cache,target=DIR becomes a bind mount of a cache folder.
  while [[ $line == --* ]]; do
    local flag=${line%% *}
    line=${line#"$flag"}
    line=${line#"${line%%[![:space:]]*}"}
    case "$flag" in
      --mount=*)
        local spec=${flag#--mount=} target="" type=""
        IFS=, read -ra kv <<<"$spec"
        for x in "${kv[@]}"; do
          case "$x" in target=* | dst=* | destination=*) target=${x#*=} ;; type=*) type=${x#type=} ;; esac
        done
        [ "$type" = cache ] || die "RUN $flag: only cache mounts are replayed"
        local key from
        key=$(echo "$target" | tr '/' '_')
        from="$cache/mounts/$key"
        if [ "${target%/}" = /root/.cache/ccache ] && [ -n "$host_ccache" ]; then
          from=$host_ccache
          log "cache mount $target: the host's ccache, $host_ccache"
        fi
        mkdir -p "$from"
        mnt "$root$target" --bind "$from"
        mounts_here+=("$root$target")
        ;;
      --network=* | --security=*) ;;
      *) die "RUN $flag: unknown flag" ;;
    esac
  done
  [[ $line == \[* ]] && die "RUN in exec form is not replayed: $line"
  # One committed script a line: VAR=value ... path/to/script args (no ; && || | or $( )).
  if [[ $line =~ (\;|\&|\||\$\(|\`|\>|\<) ]]; then
    bad "RUN $line: more than one command (call one committed script)"
  else
    local words w prog=""
    read -ra words <<<"$line"
    for w in "${words[@]}"; do
      [[ $w =~ ^[A-Za-z_][A-Za-z0-9_]*= ]] && continue
      prog=$w
      break
    done
    local p
    p=$(abs_in_tree "$prog")
    p=$(realpath -m "$p")
    local from_ctx=${origin[$p]:-}
    if [ -z "$from_ctx" ]; then
      bad "RUN $line: $prog was not copied from the build context"
    elif ! committed "$from_ctx"; then
      bad "RUN $line: $from_ctx is not committed"
    else
      ok "RUN calls the committed script $from_ctx"
    fi
  fi
  log "RUN $line"
  local t1
  t1=$(date +%s)
  mkdir -p "$root$workdir"
  # shellcheck disable=SC2016
  chroot_env
  if ! env -i "${envv[@]}" chroot "$root" /bin/sh -c 'cd "$0" && exec /bin/sh -c "$1"' "$workdir" "$line" \
    >"$work/run.log" 2>&1; then
    tail -40 "$work/run.log"
    die "RUN $line failed"
  fi
  tail -3 "$work/run.log" | sed 's/^/    /'
  log "RUN took $(($(date +%s) - t1)) s"
  local m
  for m in "${mounts_here[@]}"; do unmnt_under "$m"; done
}

for ins in "${instructions[@]}"; do
  ins=${ins#"${ins%%[![:space:]]*}"}
  kw=${ins%% *}
  rest=${ins#"$kw"}
  rest=${rest#"${rest%%[![:space:]]*}"}
  kw=${kw^^}
  case "$kw" in
    FROM)
      read -ra w <<<"$rest"
      name=""
      [ "${#w[@]}" -ge 3 ] && [ "${w[1],,}" = as ] && name=${w[2]}
      start_stage "${w[0]}" "$name"
      expose=(); volumes=(); healthcheck=""; entrypoint=""; cmd=""
      ;;
    WORKDIR) workdir=$(abs_in_tree "$rest"); mkdir -p "$root$workdir" ;;
    ENV)
      read -ra w <<<"$rest"
      for kv in "${w[@]}"; do
        [[ $kv == *=* ]] || die "ENV $rest: use the KEY=value form"
        envs+=("$kv")
      done
      ;;
    ARG | LABEL | ONBUILD | SHELL) ;;
    USER) user=$rest ;;
    COPY | ADD)
      read -ra w <<<"$rest"
      do_copy "${w[@]}"
      ;;
    RUN) do_run "$rest" ;;
    EXPOSE) read -ra w <<<"$rest"; expose+=("${w[@]}") ;;
    VOLUME) read -ra w <<<"$rest"; volumes+=("${w[@]}") ;;
    HEALTHCHECK)
      healthcheck=$(echo "$rest" | sed -E 's/^(--[a-z-]+=[^ ]+ +)*//')
      healthcheck=${healthcheck#CMD }
      ;;
    ENTRYPOINT) entrypoint=$rest ;;
    CMD) cmd=$rest ;;
    STOPSIGNAL) stopsignal=$rest ;;
    *) die "Dockerfile: $kw is not replayed here" ;;
  esac
done

# ---- the image: the last stage, as `docker run` starts it.
log "the runtime image: $(du -sh --one-file-system "$root" | cut -f1) (a minbase tree plus what the Dockerfile added)"
[ "$user" != root ] && [ "$user" != 0 ] && ok "runs as $user" || bad "the runtime stage runs as root"
[[ " ${expose[*]} " == *" 8080 "* ]] && ok "EXPOSE 8080" || bad "no EXPOSE 8080"
[[ " ${volumes[*]} " == *" /data "* ]] && ok "VOLUME /data" || bad "no VOLUME /data"
[[ " ${envs[*]} " == *" OCTOSIM_HOST=0.0.0.0 "* ]] && ok "OCTOSIM_HOST=0.0.0.0" || bad "OCTOSIM_HOST is not 0.0.0.0"
[[ " ${envs[*]} " == *" OCTOSIM_DB=/data/"* ]] && ok "the database under /data" || bad "OCTOSIM_DB is not under /data"
[ -n "$healthcheck" ] && ok "HEALTHCHECK: $healthcheck" || bad "no HEALTHCHECK"
[ -z "$stopsignal" ] || [ "$stopsignal" = SIGTERM ] || bad "STOPSIGNAL $stopsignal (the server drains on SIGTERM)"
if chroot "$root" sh -c 'command -v g++ || command -v cmake || command -v c++' >/dev/null 2>&1; then
  bad "the runtime stage has a compiler"
else
  ok "no compiler in the runtime stage"
fi
mapfile -t prog < <(json_words "$entrypoint"; json_words "$cmd")
[ -n "${prog[0]:-}" ] || die "no ENTRYPOINT/CMD"
if chroot "$root" ldd "${prog[0]}" 2>&1 | grep -q "not found"; then
  chroot "$root" ldd "${prog[0]}"
  bad "runtime libraries missing"
else
  ok "every library of ${prog[0]} is in the runtime stage"
fi

uidgid=$(chroot "$root" getent passwd "$user" | cut -d: -f3,4)
[ -n "$uidgid" ] || die "USER $user has no account in the image"
home=$(chroot "$root" getent passwd "$user" | cut -d: -f6)
for v in "${volumes[@]}"; do
  owner=$(stat -c %u:%g "$root$v")
  [ "$owner" = "$uidgid" ] && ok "$v belongs to $user" || bad "$v belongs to $owner, not $user ($uidgid)"
done

# Its own network namespace, as a container has: the server binds 0.0.0.0:8080 for real.
ip netns add "$netns"
ip netns exec "$netns" ip link set lo up
in_image() {  # in_image CMD...: runs a command in the image as its user, in its namespace
  chroot_env "$home"
  env -i "${envv[@]}" ip netns exec "$netns" chroot --userspec="$uidgid" "$root" \
    /bin/sh -c 'cd "$0" && exec "$@"' "$workdir" "$@"
}
log "docker run: ${prog[*]} (as $user, in $workdir)"
in_image "${prog[@]}" >"$work/server.log" 2>&1 &
launcher=$!   # ip netns exec forks: the server is its child, found by its root folder
for _ in $(seq 1 50); do
  for p in /proc/[0-9]*; do
    [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] || continue
    [ "$(readlink "$p/exe" 2>/dev/null)" = "$root${prog[0]}" ] && server_pid=${p#/proc/} && break
  done
  [ -n "$server_pid" ] && break
  sleep 0.1
done
[ -n "$server_pid" ] || { cat "$work/server.log"; die "the server did not start"; }
healthy=0
for _ in $(seq 1 60); do
  if in_image /bin/sh -c "$healthcheck" >/dev/null 2>&1; then
    healthy=1
    break
  fi
  kill -0 "$server_pid" 2>/dev/null || break
  sleep 1
done
if [ "$healthy" = 1 ]; then
  ok "HEALTHCHECK passes: $(in_image curl -fsS http://127.0.0.1:8080/api/health)"
else
  cat "$work/server.log"
  die "the HEALTHCHECK never passed"
fi
grep -q "0.0.0.0:8080" "$work/server.log" && ok "listens on 0.0.0.0:8080" || bad "not on 0.0.0.0:8080: $(cat "$work/server.log")"
in_image curl -fsS -o /dev/null http://127.0.0.1:8080/ && ok "the dashboard is served" || bad "GET / failed"

created=$(in_image curl -fsS -X POST -H 'Content-Type: application/json' \
  -d '{"scenario":"hover","duration":2,"record_every":20}' http://127.0.0.1:8080/api/runs) || die "POST /api/runs failed"
id=$(printf '%s' "$created" | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
status=""
for _ in $(seq 1 120); do
  status=$(in_image curl -fsS "http://127.0.0.1:8080/api/runs/$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["status"])')
  case "$status" in queued | running) sleep 0.5 ;; *) break ;; esac
done
[ "$status" = completed ] && ok "a run completes ($id)" || bad "the run ended $status"
rows=$(in_image curl -fsS "http://127.0.0.1:8080/api/runs/$id/telemetry?format=csv" | wc -l)
[ "$rows" -gt 5 ] && ok "its telemetry is stored ($rows CSV lines)" || bad "telemetry: $rows lines"
db=""
for e in "${envs[@]}"; do case "$e" in OCTOSIM_DB=*) db=${e#OCTOSIM_DB=} ;; esac; done
[ -n "$db" ] && [ "$(stat -c %u:%g "$root$db" 2>/dev/null)" = "$uidgid" ] && ok "$db written by $user" \
  || bad "$db missing or not $user's"

kill -TERM "$server_pid"
rc=0
for _ in $(seq 1 100); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$server_pid" 2>/dev/null; then
  bad "still running 10 s after SIGTERM"
else
  wait "$launcher" || rc=$?   # ip netns exec exits with its child's code
  server_pid=""
  [ "$rc" = 0 ] && ok "SIGTERM: stopped, exit code 0" || bad "SIGTERM: exit code $rc"
fi
end_stage

log "$((checks - fails)) passed, $fails failed ($(($(date +%s) - t0)) s)"
[ "$fails" = 0 ]
