#!/usr/bin/env bash
# Sweep benchmarks (issue 12): flights per second with 1 and 2 workers on 40 flights of `paper`
# cut to 20 s; the per-flight overhead of a sweep over `octosim run` of the same configs; peak
# memory for 100 and 1000 cases of a very short flight (flat: results stream into SQLite).
# Usage: tests/bench/sweep_bench.sh [OCTOSIM_BINARY]. Needs /usr/bin/time, sqlite3, jq.
set -euo pipefail
bin=$(realpath "${1:-build/octosim}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

cat >paper.json <<'EOF'
{"base": {"scenario": "paper", "duration": 20},
 "controllers": ["it2_adaptive", "pid"],
 "random": {"n": 20, "seed": 1,
            "draws": {"/plant/mass": {"dist": "uniform", "min": 1.4, "max": 1.8},
                      "/disturbances/torque_ratio": {"dist": "uniform", "min": 0.05, "max": 0.15}}},
 "metrics": ["rmse/x", "max_abs_error/x", "wall_time_s", "cpu_time_s"]}
EOF
measure() {  # label, command...: prints "label wall_s user_s sys_s max_rss_kb", stdout to label.out
  local label=$1
  shift
  /usr/bin/time -f "%e %U %S %M" -o t.txt "$@" >"$label.out" 2>/dev/null
  echo "$label $(cat t.txt)"
}
echo "== flights per second, 40 flights of paper (20 s)"
# The runner's own time (.this_invocation.elapsed_s: flying and storing) leaves out the process's fixed cost
# (start, validation, creating the database: ~0.1 s, most of it fdatasync).
for w in 1 2; do
  read -r _ wall user sys rss < <(measure "w$w" "$bin" sweep run paper.json --out "w$w" --workers "$w")
  run=$(jq .this_invocation.elapsed_s "w$w.out")
  flown=$(sqlite3 "w$w/sweep.db" "SELECT SUM(json_extract(metrics_json, '$.\"wall_time_s\"')) FROM sweep_flights")
  cpu=$(sqlite3 "w$w/sweep.db" "SELECT SUM(json_extract(metrics_json, '$.\"cpu_time_s\"')) FROM sweep_flights")
  printf 'workers %d: process %5.2f s wall, %5.2f s CPU, peak RSS %d kB; runner %5.2f s: %5.2f flights/s; the flights alone %5.2f s wall, %5.2f s CPU\n' \
    "$w" "$wall" "$(echo "$user + $sys" | bc)" "$rss" "$run" "$(echo "40 / $run" | bc -l)" "$flown" "$cpu"
  eval "wall_$w=$wall"
  eval "run_$w=$run"
  eval "flown_$w=$flown"
done
printf 'speed-up, 2 workers over 1: runner %.3f, whole process %.3f\n' "$(echo "$run_1 / $run_2" | bc -l)" \
  "$(echo "$wall_1 / $wall_2" | bc -l)"
printf 'per-flight overhead in the runner, 1 worker (runner - flights) / flights: %.2f %%\n' \
  "$(echo "100 * ($run_1 - $flown_1) / $flown_1" | bc -l)"

echo "== octosim run of the same 40 configs, one process each"
sqlite3 w1/sweep.db "SELECT case_index || '-' || controller_index, config_json FROM sweep_flights" |
  while IFS='|' read -r name cfg; do printf '%s' "$cfg" >"cfg-$name.json"; done
start=$(date +%s.%N)
for f in cfg-*.json; do "$bin" run "$f" >/dev/null; done
end=$(date +%s.%N)
runs=$(echo "$end - $start" | bc -l)
printf 'octosim run x 40: %6.2f s; sweep --workers 1: %6.2f s; sweep per flight vs run: %+.2f %%\n' \
  "$runs" "$wall_1" "$(echo "100 * ($wall_1 - $runs) / $runs" | bc -l)"

echo "== peak memory, very short flights (hover, 0.05 s), 1 controller"
for n in 100 1000 10000; do
  cat >short.json <<EOF
{"base": {"scenario": "hover", "duration": 0.05}, "controllers": ["pid"],
 "random": {"n": $n, "seed": 1, "draws": {"/plant/mass": {"dist": "uniform", "min": 1.4, "max": 1.8}}}}
EOF
  read -r _ wall user sys rss < <(measure "n$n" "$bin" sweep run short.json --out "s$n" --workers 2)
  printf '%6d cases: %6.2f s wall, peak RSS %6d kB\n' "$n" "$wall" "$rss"
done
