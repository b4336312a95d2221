#!/usr/bin/env bash
# Every C++ file follows the committed .clang-format. Arguments: clang-format, the source tree.
set -u
clang_format=$1
root=$2
cd "$root" || exit 1
command -v "$clang_format" >/dev/null || { echo "FAIL: clang-format not found ($clang_format): scripts/install-deps.sh test"; exit 1; }
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else
  mapfile -t files < <(find server tests -name '*.cpp' -o -name '*.hpp')
fi
[ "${#files[@]}" -gt 100 ] || { echo "FAIL: only ${#files[@]} C++ files found under $root"; exit 1; }
bad=0
for f in "${files[@]}"; do
  if ! "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "FAIL $f: not formatted (clang-format -i $f)"
    bad=1
  fi
done
[ $bad -eq 0 ] && echo "ok   ${#files[@]} files formatted"
exit $bad
