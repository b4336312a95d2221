#!/usr/bin/env bash
# Every C++ file follows the committed .clang-format. Arguments: clang-format, the source tree.
# One clang-format process checks every file (a process a file costs ~0.1 s of start-up each);
# when it finds any file unformatted, each file is checked again alone to name the ones at fault.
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
if "$clang_format" --dry-run -Werror "${files[@]}" >/dev/null 2>&1; then
  echo "ok   ${#files[@]} files formatted"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "FAIL $f: not formatted (clang-format -i $f)"
    bad=1
  fi
done
# The batch failed, so something is wrong even if no file failed alone (a file missing, say).
[ $bad -eq 0 ] && echo "FAIL: clang-format failed on the whole set but on no file alone"
exit 1
