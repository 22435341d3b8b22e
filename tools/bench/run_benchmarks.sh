#!/usr/bin/env bash
# Runs every benchmark case of handeye_bench in its own process (so peak_rss_MB is that case's),
# one after the other, and prints one CSV line per case. Usage:
#   tools/bench/run_benchmarks.sh [build-dir [case-regex]] > bench.csv
# case-regex (grep -E) keeps some cases only, e.g. 'closed-loop|opencv-tsai/1000$'.
set -euo pipefail
build=${1:-build}
filter=${2:-.}
bin="$build/tools/bench/handeye_bench"
# Google Benchmark writes user counters in alphabetical order: peak_rss_MB, then rss_before_MB.
echo "name,iterations,real_time_ms,cpu_time_ms,peak_rss_MB,rss_before_MB"
"$bin" --benchmark_list_tests | grep -E -- "$filter" | while read -r name; do
  "$bin" --benchmark_filter="^${name}\$" --benchmark_format=csv --benchmark_min_time=0.2 2>/dev/null |
    awk -F, -v n="$name" 'NR>1 && $1 ~ n { gsub(/"/, "", $1);
      printf "%s,%s,%s,%s,%s,%s\n", $1, $2, $3, $4, $(NF-1), $NF }'
done
