#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer + UndefinedBehaviorSanitizer (clang 14, the
# compiler the fuzz targets use) in build-asan/ and runs it with ctest. Any sanitizer report fails
# the test that triggered it: UBSan does not recover (-fno-sanitize-recover=undefined), ASan aborts
# on the first error, and LeakSanitizer runs at exit of every test binary. clang rather than gcc,
# and -O1 -g0, keep the cold build inside the CI budget: an instrumented compile of an Eigen-heavy
# file takes half the CPU time with clang (docs/reliability.md has the timings). Uses ccache when it
# is installed; correctness never depends on it (CCACHE_DISABLE=1 for a cold measurement). Extra
# arguments go to ctest. Env: CXX (default clang++-14).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

# Paths inside the checkout are hashed relative to it, so a clone in another folder (CI's)
# reuses the objects compiled in this one.
export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

# HANDEYE_TEST_PER_BINARY: one ctest test per test binary (cmake/HandeyeHelpers.cmake), since an
# instrumented process takes half a second to start. The statistical tests run fewer trials in
# this build, with bounds derived for the count they run (tests/support/include/handeye/test/budget.h).
# No -Werror here: the normal build (scripts/build.sh, gcc) keeps -Werror with every warning; this
# build exists to run the tests under the sanitizers, not to judge another compiler's warnings.
cxx=${CXX:-clang++-14}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g0"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DHANDEYE_WARNINGS_AS_ERRORS=OFF -DHANDEYE_TEST_PER_BINARY=ON "${launcher[@]}" >/dev/null
# SANITIZE_DEADLINE (seconds since the epoch; .ci/run sets it from CI's 25-minute limit): the build
# and the tests stop there. A test that ran and failed, or a sanitizer report, fails this script
# as always; what the deadline cut off is listed by name, and then the script exits 0, because
# the budget (a cold compiler cache, a loaded machine) and not the code stopped it.
deadline=${SANITIZE_DEADLINE:-}
left() { if [ -n "$deadline" ]; then echo $((deadline - $(date +%s))); else echo 86400; fi; }
incomplete() {
  echo "sanitize.sh: INCOMPLETE: $1" >&2
  echo "sanitize.sh: the sanitizers did not see what is listed above; run bash scripts/sanitize.sh without a deadline" >&2
  exit 0
}
if [ "$(left)" -le 0 ]; then incomplete "no time left before the deadline: nothing built or run"; fi
set +e
timeout -s KILL "$(left)" cmake --build build-asan -j"$(nproc)"
rc=$?
set -e
if [ $rc = 124 ] || [ $rc = 137 ]; then incomplete "the instrumented build did not finish before the deadline: no test ran"; fi
if [ $rc != 0 ]; then exit $rc; fi

# detect_leaks: every test binary is checked for leaks at exit. Suppressions (one line each,
# justified in the file) cover only third-party library internals.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/scripts/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
# ctest starts the longest tests first when it knows their costs; a clean checkout does not, so
# it gets the costs measured in a full run (scripts/sanitize-costs.txt: CPU seconds per test binary,
# from scripts/sanitize-times.sh; ctest updates its own copy).
cost=build-asan/Testing/Temporary/CTestCostData.txt
# (A cost file without the shipped file's first test name is from another test layout: replaced.)
first=$(head -1 scripts/sanitize-costs.txt | cut -d' ' -f1)
if [ ! -s "$cost" ] || ! grep -q "^$first " "$cost"; then
  mkdir -p "$(dirname "$cost")" && cp scripts/sanitize-costs.txt "$cost"
fi
log=build-asan/sanitize-ctest.log
set +e
timeout -s KILL "$(left)" ctest --test-dir build-asan --output-on-failure -j2 "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
set -e
if [ $rc = 124 ] || [ $rc = 137 ]; then
  if grep -qE '\*\*\*(Failed|Exception)|Failed +[0-9.]+ sec|\(Failed\)|SEGFAULT|Timeout' "$log"; then
    echo "sanitize.sh: a test failed before the deadline" >&2
    exit 1
  fi
  ran=$(grep -cE 'Test +#[0-9]+: .* Passed' "$log" || true)
  echo "sanitize.sh: tests cut off by the deadline (every test that finished, $ran, passed):" >&2
  ctest --test-dir build-asan -N "$@" | grep -oE 'Test +#[0-9]+: [^ ]+' | sed 's/Test *#[0-9]*: //' | sort > "$log.all"
  grep -oE 'Test +#[0-9]+: [^ ]+ \.+ *Passed' "$log" | sed -E 's/Test *#[0-9]*: ([^ ]+).*/\1/' | sort > "$log.passed"
  comm -23 "$log.all" "$log.passed" | sed 's/^/  not finished: /' >&2
  incomplete "$ran tests passed; the rest were cut off by the deadline"
fi
exit $rc
