#!/usr/bin/env bash
# The documentation against the program:
#   - docs/config-reference.md is what scripts/gen-config-reference.sh renders from the binary
#     (so from server/config/fields.hpp) now;
#   - every flag of every subcommand's --help is in README.md, and every `--flag` README.md gives
#     for a subcommand exists in its --help;
#   - the README's two set-up command lines are there, exactly;
#   - the README's example my.json runs with the README's own `octosim run my.json` line.
# (That every path the README names, its images included, is committed is lint.repo_paths'
# check, tests/lint/repo_paths_test.sh.)
# Usage: tests/slow/docs_test.sh [SOURCE_TREE] [OCTOSIM_BINARY]
set -euo pipefail
if [ "${OCTOSIM_SLOW:-1}" = 0 ]; then
  echo "SKIP docs: OCTOSIM_SLOW=0"
  exit 0
fi
src=$(cd "${1:-$(dirname "$0")/../..}" && pwd)
bin=${2:-$src/build/octosim}
readme="$src/README.md"
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

if out=$("$src/scripts/gen-config-reference.sh" "$bin" --check 2>&1); then
  ok "docs/config-reference.md is up to date"
else
  echo "$out"
  bad "docs/config-reference.md is stale (scripts/gen-config-reference.sh)"
fi

for line in './scripts/run.sh' './scripts/test.sh'; do
  grep -qxF "$line" "$readme" && ok "README has the line $line" || bad "README lacks the line $line"
done

# The README section of a subcommand: from its "### `octosim NAME`" heading to the next heading.
section() { awk -v h="### \`octosim $1" 'index($0, h) == 1 { on = 1; next } on && /^#/ { exit } on' "$readme"; }
for sub in $("$bin" --help | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }'); do
  text=$(section "$sub")
  if [ -z "$text" ]; then
    bad "README has no ### \`octosim $sub\` section"
    continue
  fi
  help=$("$bin" "$sub" --help)
  mapfile -t flags < <(grep -oE '(^|[ ,])--[a-z][a-z0-9-]*' <<<"$help" | sed 's/^[ ,]*//' | sort -u | grep -vx -- '--help')
  missing=()
  for f in "${flags[@]}"; do grep -qF -- "$f" <<<"$text" || missing+=("$f"); done
  [ ${#missing[@]} -eq 0 ] && ok "octosim $sub: the README gives every --help flag" \
    || bad "octosim $sub: README lacks ${missing[*]}"
  mapfile -t given < <(grep -oE '(^|[^a-z0-9-])--[a-z][a-z0-9-]*' <<<"$text" | sed 's/^[^-]*//' | sort -u | grep -vx -- '--help')
  unknown=()
  for f in "${given[@]}"; do grep -qE -- "(^|[ ,])$f([ ,=]|$)" <<<"$help" || unknown+=("$f"); done
  [ ${#unknown[@]} -eq 0 ] && ok "octosim $sub: every README flag is in --help" \
    || bad "octosim $sub: README gives ${unknown[*]}, which --help does not know"
done

# The first ```json block after the README first names `my.json`, run as the README runs it.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
awk '/`my\.json`/ { want = 1 } want && /^```json$/ { on = 1; next } on && /^```$/ { exit } on' "$readme" >"$tmp/my.json"
read -ra cmd < <(grep -m1 -E '^build/octosim run my\.json' "$readme" | sed 's/#.*//') || true
if [ ! -s "$tmp/my.json" ]; then
  bad "README shows no \`\`\`json block for my.json"
elif [ ${#cmd[@]} -eq 0 ]; then
  bad "README has no line 'build/octosim run my.json ...'"
elif out=$(abs=$(realpath "$bin") && cd "$tmp" && "$abs" "${cmd[@]:1}" 2>&1 >/dev/null); then
  ok "README's my.json runs: octosim ${cmd[*]:1}"
else
  bad "README's my.json fails with octosim ${cmd[*]:1}: $out"
fi

echo "docs: $pass passed, $fail failed"
[ "$fail" = 0 ]
