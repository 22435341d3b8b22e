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

# No -Werror here: the normal build (scripts/build.sh, gcc) keeps -Werror with every warning; this
# build exists to run the tests under the sanitizers, not to judge another compiler's warnings.
cxx=${CXX:-clang++-14}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g0"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DHANDEYE_WARNINGS_AS_ERRORS=OFF "${launcher[@]}" >/dev/null
cmake --build build-asan -j"$(nproc)"

# detect_leaks: every test binary is checked for leaks at exit. Suppressions (one line each,
# justified in the file) cover only third-party library internals.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/scripts/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
ctest --test-dir build-asan --output-on-failure -j2 "$@"
