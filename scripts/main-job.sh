#!/usr/bin/env bash
# The main job: calibrate every bundled dataset with every method, print the summaries and say
# where the results are. Needs only this repository (datasets/ is made by `handeye simulate`).
set -euo pipefail
cd "$(dirname "$0")/.."
he=${HANDEYE:-build/tools/handeye}
out=${1:-out}
for d in datasets/*/; do
  name=$(basename "$d")
  echo "== $name"
  "$he" calibrate --dataset "$d" --method all --out "$out/$name"
  echo
done
echo "main job done: results in $(pwd)/$out"
