#!/usr/bin/env bash
# Configures and builds handeye in ./build (Release, Ninja). Warnings in our own code are errors:
# the project promises none. Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache only speeds up rebuilds; the build is the same without it.
# Paths inside the checkout are hashed relative to it, so a clone in another folder (CI's)
# reuses the objects compiled in this one.
export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O2, not CMake's Release default -O3: gcc 12 spends twice the CPU time on our Eigen-heavy files at
# -O3 (lib/solvers/src/tcp.cpp: 37 s against 17 s), which is most of a cold build and so of CI.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DHANDEYE_WARNINGS_AS_ERRORS=ON "${launcher[@]}" "$@" >/dev/null
cmake --build build -j"$(nproc)"
