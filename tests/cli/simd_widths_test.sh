#!/usr/bin/env bash
# The fuzzy passes give the same bits at every width: a whole run, its telemetry recorded every
# step, is byte-identical with the AVX2 path and with OCTOSIM_SIMD=portable (128-bit), for each
# adaptive controller and footprint.
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for case in "it2_adaptive scaled" "it2_adaptive uncertain_sigma" "it2_adaptive uncertain_mean" "t1_adaptive scaled"; do
  set -- $case
  args=(run --scenario paper --controller "$1" --set duration=30 --set "controller.fou=\"$2\"" --record-every 1)
  "$bin" "${args[@]}" --csv "$tmp/best.csv" >"$tmp/best.json" 2>"$tmp/err" || { echo "FAIL $case: run failed: $(cat "$tmp/err")"; fail=1; continue; }
  OCTOSIM_SIMD=portable "$bin" "${args[@]}" --csv "$tmp/portable.csv" >/dev/null 2>"$tmp/err" || { echo "FAIL $case: portable run failed: $(cat "$tmp/err")"; fail=1; continue; }
  rows=$(wc -l <"$tmp/best.csv")
  if [ "$rows" -lt 30000 ]; then echo "FAIL $case: only $rows rows"; fail=1; continue; fi
  if cmp -s "$tmp/best.csv" "$tmp/portable.csv"; then
    echo "ok   $case: $rows rows byte-identical"
  else
    echo "FAIL $case: telemetry differs between widths"; fail=1
  fi
done
exit $fail
