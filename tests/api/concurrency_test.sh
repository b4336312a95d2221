#!/usr/bin/env bash
# 8 runs at once give byte-identical telemetry CSV and the same metrics (but the wall-time
# figures) as the same runs flown one at a time.
source "$(dirname "$0")/lib.sh"

config() {  # i → a config: scenarios, controllers and seeds differ between runs
  local scen=(hover paper_nominal helix figure8)
  local ctrl=(pid smc it2_adaptive pid)
  printf '{"scenario":"%s","controller":{"type":"%s"},"duration":%s,"seed":%s,"record_every":5,"sensors":{"noise_std":{"z":0.002}}}' \
    "${scen[$((i % 4))]}" "${ctrl[$((i / 2 % 4))]}" "$((6 + i))" "$i"
}
metrics_of() { req GET "/api/runs/$1"; jq -c '.metrics | del(.wall_time_s, .compute_time_s, .cpu_time_s, .realtime_factor)' "$TMP/body"; }

start_server --workers 2
declare -a together alone
for i in $(seq 0 7); do
  post_json /api/runs "$(config)"
  expect 201 "concurrent run $i"
  together[$i]=$(jqb .id)
done
for i in $(seq 0 7); do wait_status "${together[$i]}" completed; done
for i in $(seq 0 7); do
  post_json /api/runs "$(config)"
  expect 201 "sequential run $i"
  alone[$i]=$(jqb .id)
  wait_status "${alone[$i]}" completed
done
for i in $(seq 0 7); do
  a=$(curl -s "$BASE/api/runs/${together[$i]}/telemetry?format=csv" | sha256sum)
  b=$(curl -s "$BASE/api/runs/${alone[$i]}/telemetry?format=csv" | sha256sum)
  check "run $i: byte-identical CSV" [ "$a" = "$b" ]
  check "run $i: identical metrics" [ "$(metrics_of "${together[$i]}")" = "$(metrics_of "${alone[$i]}")" ]
done
n=$(curl -s "$BASE/api/runs/${together[0]}/telemetry?format=json" | jq '.rows | length')
check "run 0 recorded its rows ($n)" [ "$n" -eq 1200 ]
stop_server
finish
