#!/usr/bin/env bash
# Renders docs/config-reference.md, every run-config field with its type, default, range, unit and
# meaning, from the one place they live: server/config/fields.hpp, as the binary reports it
# (`octosim openapi`: the RunConfig JSON Schema generated from fields.hpp, the same document
# GET /api/openapi.json serves) and `octosim scenarios` (the presets).
# Usage: scripts/gen-config-reference.sh [OCTOSIM_BINARY] [--check]
#   --check  render to a temporary file and fail when the committed docs/config-reference.md
#            differs (tests/slow/docs_test.sh runs this).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/octosim"
check=0
for a in "$@"; do
  case "$a" in
    --check) check=1 ;;
    *) bin=$a ;;
  esac
done
[ -x "$bin" ] || { echo "gen-config-reference: no $bin (build first: scripts/build.sh)" >&2; exit 1; }
out="$root/docs/config-reference.md"
tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp".*' EXIT
"$bin" openapi >"$tmp.openapi"
"$bin" scenarios >"$tmp.scenarios"

python3 - "$tmp.openapi" "$tmp.scenarios" >"$tmp" <<'PY'
import json, re, sys

doc = json.load(open(sys.argv[1]))
scenarios = json.load(open(sys.argv[2]))
schema = doc["components"]["schemas"]["RunConfig"]

def num(x):
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float) and x.is_integer() and abs(x) < 1e17:
        return str(int(x))
    return json.dumps(x, ensure_ascii=False)

def split_unit(desc):
    m = re.match(r"^(.*?)\s*\[([^\[\]]*)\]$", desc or "")
    return (m.group(1), m.group(2)) if m else (desc or "", "")

def kind(s):
    t = s.get("type")
    if isinstance(t, list):
        return " or ".join(t)
    if t == "array":
        it = s.get("items", {})
        n = s.get("minItems")
        if n is not None and n == s.get("maxItems"):
            return f"{n} × {kind(it)}"
        return f"list of {kind(it)}"
    if "enum" in s:
        return "string"
    return t or "object"

def rng(s):
    if "enum" in s:
        return ", ".join(f"`{e}`" for e in s["enum"])
    if s.get("type") == "array" and "items" in s and s["items"].get("type") != "object":
        r = rng(s["items"])
        extra = f"≤ {s['maxItems']} items" if "maxItems" in s and s.get("minItems") != s["maxItems"] else ""
        return "; ".join(x for x in (r, extra) if x)
    if s.get("type") == "array":
        return f"≤ {s['maxItems']} items" if "maxItems" in s else ""
    if "maxLength" in s:
        return f"≤ {s['maxLength']} characters"
    lo = hi = None
    if "minimum" in s: lo = "[" + num(s["minimum"])
    if "exclusiveMinimum" in s: lo = "(" + num(s["exclusiveMinimum"])
    if "maximum" in s: hi = num(s["maximum"]) + "]"
    if "exclusiveMaximum" in s: hi = num(s["exclusiveMaximum"]) + ")"
    if lo is None and hi is None:
        return ""
    return f"{lo or '(-∞'}, {hi or '∞)'}"

def default(s):
    if "default" not in s:
        return ""
    d = s["default"]
    if isinstance(d, list):
        return "`[" + ", ".join(num(x) for x in d) + "]`"
    if d is None:
        return "`null`"
    if isinstance(d, str):
        return f"`{d}`" if d else '`""`'
    return f"`{num(d)}`"

def cell(x):
    return str(x).replace("|", "\\|").replace("\n", " ")

sections = []  # (heading, description, rows)

def walk(path, s, title_desc=None, heading=None):
    rows = []
    sub = []
    for key, f in s.get("properties", {}).items():
        p = f"{path}.{key}" if path else key
        if "anyOf" in f:
            rows.append((key, "object", "", "", "", f.get("description", "") + "; by `type`: " + ", ".join(
                f"[`{t}`](#{anchor(p + ' type ' + t)})" for t in (v['properties']['type']['enum'][0] for v in f["anyOf"]))))
            sub.append(("variants", p, f))
            continue
        if f.get("type") == "object":
            rows.append((key, "object", "", "", "", f.get("description", "") + f" (see [`{p}`](#{anchor(p)}))"))
            sub.append(("object", p, f))
            continue
        if f.get("type") == "array" and f.get("items", {}).get("type") == "object":
            d, u = split_unit(f.get("description", ""))
            rows.append((key, "list of objects", default(f) if f.get("default") else "`[]`", rng(f), u,
                         d + f" (see [`{p}[]`](#{anchor(p + '[]')}))"))
            sub.append(("object", p + "[]", f["items"] | {"description": f.get("description", "")}))
            continue
        d, u = split_unit(f.get("description", ""))
        rows.append((key, kind(f), default(f), rng(f), u, d))
    sections.append((heading or path, title_desc if title_desc is not None else s.get("description", ""), rows))
    for what, p, f in sub:
        if what == "object":
            walk(p, f)
        else:
            for v in f["anyOf"]:
                t = v["properties"]["type"]["enum"][0]
                walk(p, v, f"`{p}` with `\"type\": \"{t}\"`", f"{p} type {t}")

def anchor(p):
    return re.sub(r"[^a-z0-9 _-]", "", p.lower()).replace(" ", "-")

walk("", schema, schema.get("description", ""))

print("# Run configuration reference")
print()
print("<!-- GENERATED by scripts/gen-config-reference.sh from server/config/fields.hpp (through")
print("     `octosim openapi` and `octosim scenarios`). Do not edit: edit fields.hpp and re-run. -->")
print()
print("A run is described by one JSON object; every field is optional. The preset named by")
print("`scenario` fills everything first, then the fields given, then each `--set key.path=value` of")
print("the command line. Unknown fields are errors. The defaults below are those of `paper_nominal`;")
print("`octosim scenarios` (or `GET /api/scenarios`) prints each preset's complete config. Ranges:")
print("`[a, b]` includes its ends, `(a, b]` excludes a. Units are SI; angles in rad.")
print()
print("## Scenarios")
print()
print("| name | what it flies |")
print("|---|---|")
for sc in scenarios:
    print(f"| `{sc['name']}` | {cell(sc.get('description', ''))} |")
print()
for path, desc, rows in sections:
    print(f"## {path}" if path else "## Top level")
    print()
    if desc and path:
        print(desc[0].upper() + desc[1:] + ("" if desc.endswith(".") else "."))
        print()
    print("| field | type | default | range | unit | meaning |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| `" + r[0] + "` | " + " | ".join(cell(x) for x in r[1:]) + " |")
    print()
PY

if [ "$check" = 1 ]; then
  if ! diff -u "$out" "$tmp" >"$tmp.diff"; then
    head -40 "$tmp.diff"
    echo "gen-config-reference: docs/config-reference.md is stale: run scripts/gen-config-reference.sh and commit it" >&2
    exit 1
  fi
  echo "gen-config-reference: docs/config-reference.md is up to date"
else
  mkdir -p "$root/docs"
  cp "$tmp" "$out"
  echo "gen-config-reference: wrote $out ($(wc -l <"$out") lines)"
fi
