#!/usr/bin/env bash
# Installs the Debian 12 packages handeye needs. Idempotent: packages already present are skipped,
# and apt-get update runs only when something is missing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev        # linear algebra, SVD, umeyama
  libopencv-dev        # chessboard detection, PnP, calibrateCamera, calibrateHandEye baselines
  libvisp-dev          # pose types and files, camera.xml, vpHandEyeCalibration baseline
  libnlopt-cxx-dev     # constrained and robust refinement
  libyaml-cpp-dev      # YAML pose files, manifests, truth files (precise parse errors)
  nlohmann-json3-dev   # result.json
  libcli11-dev         # command-line parsing
  libboost-math-dev    # chi-square quantiles (Boost.Math, header-only)
  libgtest-dev libgmock-dev googletest  # unit tests through ctest
  gnuplot-nox          # the comparison report's plots (SVG terminal)
  chromium chromium-driver  # the report's browser test (headless screenshot)
  libbenchmark-dev     # tools/bench: Google Benchmark suite (docs/benchmarks.md)
  ccache               # faster rebuilds (scripts/build.sh, scripts/sanitize.sh use it when present)
  clang-14 libclang-rt-14-dev  # libFuzzer targets (scripts/fuzz.sh, docs/reliability.md)
  python3 python3-dev pybind11-dev  # tools/python: the Python module (docs/PYTHON.md)
  python3-numpy python3-pytest  # tests/python: the module and the export files, from python
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
