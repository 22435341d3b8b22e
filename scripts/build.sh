#!/usr/bin/env bash
# Configures and builds handeye in ./build (Release, Ninja). Warnings in our own code are errors:
# the project promises none. Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHANDEYE_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
