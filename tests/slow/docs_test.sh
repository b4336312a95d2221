#!/usr/bin/env bash
# The documentation against the program:
#   - docs/config-reference.md is what scripts/gen-config-reference.sh renders from the binary
#     (so from server/config/fields.hpp) now;
#   - every flag of every subcommand's --help is in README.md, and every `--flag` README.md gives
#     for a subcommand exists in its --help;
#   - the README's two set-up command lines are there, exactly;
#   - every docs/img/*.png the README shows is committed.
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

mapfile -t imgs < <(grep -oE 'docs/img/[A-Za-z0-9_.-]+\.png' "$readme" | sort -u)
for i in "${imgs[@]}"; do
  git -C "$src" ls-files --error-unmatch -- "$i" >/dev/null 2>&1 && ok "$i committed" || bad "$i (shown by the README) is not committed"
done

echo "docs: $pass passed, $fail failed"
[ "$fail" = 0 ]
