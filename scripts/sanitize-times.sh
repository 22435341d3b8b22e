#!/usr/bin/env bash
# CPU time of every test of the instrumented build, each run alone through ctest under
# /usr/bin/time, two at a time; prints "user_s system_s wall_s exit_code test" per test and the
# total. Usage (after bash scripts/sanitize.sh has built build-asan/):
#   bash scripts/sanitize-times.sh [build-dir] > times.txt
# The figures of docs/reliability.md section 7 and scripts/sanitize-costs.txt come from it.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
B=${1:-build-asan}
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/scripts/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
tmp=$(mktemp -d)
export B tmp
run() {
  local name=$1 key=${1//\//_} start end u s rc
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$tmp/$key.time" ctest --test-dir "$B" -R "^${name}\$" --output-on-failure > "$tmp/$key.log" 2>&1
  rc=$?
  end=$(date +%s.%N)
  read -r u s < "$tmp/$key.time"
  printf "%s %s %.1f %s %s\n" "$u" "$s" "$(echo "$end - $start" | bc)" "$rc" "$name"
}
export -f run
ctest --test-dir "$B" -N | grep -oE 'Test +#[0-9]+: [^ ]+' | sed 's/Test *#[0-9]*: //' |
  xargs -P2 -I{} bash -c 'run {}' | tee "$tmp/all.txt"
awk '{c += $1 + $2; if ($4 != 0) bad++} END {printf "total %.1f CPU s, %d tests, %d failed\n", c, NR, bad}' "$tmp/all.txt"
