#!/usr/bin/env bash
# Configures and builds handeye in ./build (Release, Ninja). Warnings in our own code are errors:
# the project promises none.
#   bash scripts/build.sh            everything: library, tools, test binaries, benchmarks
#   bash scripts/build.sh handeye    only the library and the handeye tool (the main job's needs)
# Arguments that start with -D go to cmake's configure step, the others are build targets.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake_args=()
targets=()
for a in "$@"; do
  case "$a" in
    -D*) cmake_args+=("$a") ;;
    *) targets+=(--target "$a") ;;
  esac
done
# ccache only speeds up rebuilds; the build is the same without it.
# Paths inside the checkout are hashed relative to it, so a clone in another folder (CI's)
# reuses the objects compiled in this one.
export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O2, not CMake's Release default -O3: gcc 12 spends twice the CPU time on our Eigen-heavy files at
# -O3 (lib/solvers/src/tcp.cpp: 37 s against 17 s), which is most of a cold build and so of CI.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DHANDEYE_WARNINGS_AS_ERRORS=ON "${launcher[@]}" "${cmake_args[@]}" >/dev/null
cmake --build build -j"$(nproc)" "${targets[@]}"
