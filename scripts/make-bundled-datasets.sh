#!/usr/bin/env bash
# Regenerates the bundled datasets in datasets/ with `handeye simulate`, and their expected/
# results with `handeye calibrate`. The datasets are committed; run this only to change them.
set -euo pipefail
cd "$(dirname "$0")/.."
he=${HANDEYE:-build/tools/handeye}
[ -x "$he" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }

make_one() {  # name, then simulate flags
  local name=$1; shift
  # Keep the hand-written README; everything else is regenerated.
  local readme=""
  [ -f "datasets/$name/README.md" ] && readme=$(cat "datasets/$name/README.md")
  rm -rf "datasets/$name"
  "$he" simulate --out "datasets/$name" "$@"
  [ -n "$readme" ] && printf '%s\n' "$readme" > "datasets/$name/README.md"
  local tmp; tmp=$(mktemp -d)
  "$he" calibrate --dataset "datasets/$name" --out "$tmp/out" > /dev/null
  mkdir -p "datasets/$name/expected"
  for d in "$tmp"/out/*/; do
    m=$(basename "$d")
    cp "$d/result.json" "datasets/$name/expected/$m.json"
  done
  rm -rf "$tmp"
}

make_one sim-eye-in-hand --seed 1 --samples 20 --noise-px 0.3 --robot-noise-deg 0.01 --robot-noise-mm 0.1
make_one sim-eye-to-hand --seed 2 --samples 20 --setup eye-to-hand --noise-px 0.3 --robot-noise-deg 0.01 --robot-noise-mm 0.1
