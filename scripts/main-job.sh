#!/usr/bin/env bash
# The main job: compare every method on every bundled dataset, on seed 000's simulated experiment
# (with its 20 test images, for Table 2), and in a 200-trial Monte Carlo of that experiment at three
# noise levels, and seed 002's repeatability (200 runs of its jia2024 scenario); write one report
# folder and say where it is (docs/REPORT.md tells how to read it).
# Needs only this repository (datasets/ is made by `handeye simulate`).
set -euo pipefail
cd "$(dirname "$0")/.."
he=${HANDEYE:-build/tools/handeye}
out=${1:-out}
mkdir -p "$out"
# Seed 000's set-up (Yang et al. 2025): 20 training and 20 test images, two outlier samples.
# --force: the simulated dataset is this job's own scratch, remade identically (seed 1) on every run;
# without it a second run of the README command stops here.
"$he" simulate --scenario yang2025 --seed 1 --out "$out/sim-yang2025" --force > /dev/null
args=()
for d in datasets/*/; do args+=(--dataset "${d%/}"); done
args+=(--dataset "$out/sim-yang2025")
"$he" compare "${args[@]}" --methods all \
  --scenario yang2025 --trials 200 --noise 0.5,1,2 --seed 1 --repeatability-runs 200 --out "$out/report"
echo "main job done: open $(pwd)/$out/report/index.html"
