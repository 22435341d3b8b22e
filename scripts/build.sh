#!/usr/bin/env bash
# Configures and builds handeye in ./build (Release, Ninja). Warnings in our own code are errors:
# the project promises none. Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache only speeds up rebuilds; the build is the same without it.
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHANDEYE_WARNINGS_AS_ERRORS=ON "${launcher[@]}" "$@" >/dev/null
cmake --build build -j"$(nproc)"
