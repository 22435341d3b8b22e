#!/usr/bin/env bash
# Runs the benchmark cases, writes docs/bench/results.csv and regenerates the tables of
# docs/benchmarks.md (tools/bench/run_benchmarks.py). Usage, from the source directory:
#   tools/bench/run_benchmarks.sh [build-dir [case-regex]]
# case-regex keeps some cases only, e.g. 'closed-loop|opencv-tsai/1000$'; the other rows of the
# CSV are kept.
set -euo pipefail
exec python3 "$(dirname "$0")/run_benchmarks.py" --build "${1:-build}" --filter "${2:-}"
