#!/usr/bin/env bash
# The OpenAPI document (`octosim openapi`, the one GET /api/openapi.json serves) passes
# `redocly lint` with Redocly's recommended rules (npm @redocly/cli, from package-lock.json):
# any error fails; the warnings are counted and printed.
#   tests/api/openapi_lint_test.sh <octosim binary> <source tree>
set -euo pipefail
OCTOSIM=${1:?usage: $0 <octosim binary> <source tree>}
ROOT=$(cd "${2:?usage: $0 <octosim binary> <source tree>}" && pwd)
redocly="$ROOT/node_modules/.bin/redocly"
[ -x "$redocly" ] || { echo "FAIL: $redocly is missing: run npm ci in $ROOT"; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

"$OCTOSIM" openapi >"$TMP/tmp.json"
jq -e '.openapi == "3.1.0"' "$TMP/tmp.json" >/dev/null || { echo "FAIL: octosim openapi printed no OpenAPI 3.1 document"; exit 1; }

# Run from the temporary folder, so no redocly.yaml of the caller's is picked up; no telemetry
# and no update check (the tests run offline).
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true NO_COLOR=1
rc=0
(cd "$TMP" && "$redocly" lint --extends=recommended --format=json tmp.json >report.json 2>lint.log) || rc=$?
if ! jq -e '.totals.errors | type == "number"' "$TMP/report.json" >/dev/null 2>&1; then
  echo "FAIL: redocly lint gave no report (exit $rc):"
  cat "$TMP/lint.log"
  exit 1
fi
errors=$(jq '.totals.errors' "$TMP/report.json")
warnings=$(jq '.totals.warnings' "$TMP/report.json")
version=$(jq -r '.version' "$TMP/report.json")
jq -r '.problems[] | "  \(.severity)\t\(.ruleId)\t\(.location[0].pointer)\t\(.message)"' "$TMP/report.json"
echo "redocly $version lint --extends=recommended: $errors errors, $warnings warnings"
if [ "$errors" -ne 0 ] || [ "$rc" -ne 0 ]; then
  echo "FAIL: the OpenAPI document has $errors lint errors (redocly exit $rc)"
  exit 1
fi
echo "1 passed, 0 failed"
