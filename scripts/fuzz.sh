#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang in build-fuzz/ and runs them ONE AT A TIME,
# single process, each until FUZZ_RUNS executions or FUZZ_SECONDS seconds, whichever comes first
# (docs/reliability.md records a run). The seed corpus is made here, at run time: the hand-written
# seeds in tests/fuzz/seeds/<target>/ plus small samples copied from ../shared/datasets and the
# bundled datasets (copies live in build-fuzz/corpus, never in the repository).
#   bash scripts/fuzz.sh                 # every target
#   bash scripts/fuzz.sh pose_yaml truth # some targets
# Env: FUZZ_RUNS (default 1000000), FUZZ_SECONDS (default 600), FUZZ_MAX_LEN (largest input,
# bytes; default 1048576), FUZZ_LEN_CONTROL (libFuzzer's -len_control, default 100, its own: the
# length limit grows slowly from small inputs; 0 makes it FUZZ_MAX_LEN from the first input),
# CXX (default clang++-14),
# FUZZ_SKIP_BUILD=1 (run the targets already built in build-fuzz/, e.g. while another target of
# the same build dir is still compiling: two ninja runs in one build dir would collide).
# Exit code: non-zero when any target found a crash, leak or timeout (artifacts in
# build-fuzz/artifacts/<target>/).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
runs=${FUZZ_RUNS:-1000000}
seconds=${FUZZ_SECONDS:-600}
# Inputs up to 1 MiB: long lines, huge numbers and deep nesting are within reach (the limits of the
# readers themselves are 64 KiB to 256 MiB, input_file.h).
max_len=${FUZZ_MAX_LEN:-1048576}
len_control=${FUZZ_LEN_CONTROL:-100}
cxx=${CXX:-clang++-14}
shared="$root/../shared/datasets"

if [ "${FUZZ_SKIP_BUILD:-0}" != 1 ]; then
  # Paths inside the checkout are hashed relative to it, so a clone in another folder (CI's)
  # reuses the objects compiled in this one.
  export CCACHE_BASEDIR="$(pwd)" CCACHE_NOHASHDIR=1
  launcher=()
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g"
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DHANDEYE_FUZZ=ON -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_TOOLS=OFF "${launcher[@]}" >/dev/null
fi

all=(pose_yaml camera_xml camera_yaml manifest truth rwhe_poses board_txt jin3d points result_json yaml_checks text_scan image_header)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${all[@]}"); fi
if [ "${FUZZ_SKIP_BUILD:-0}" != 1 ]; then
  cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
fi

# copy_seeds TARGET FILE...: copies the files that exist and are at most 64 KiB (the inputs the
# fuzzer makes from them grow up to FUZZ_MAX_LEN).
copy_seeds() {
  local t=$1; shift
  local f
  for f in "$@"; do
    if [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 65536 ]; then
      cp "$f" "build-fuzz/corpus/$t/seed-$(echo "$f" | md5sum | cut -c1-12)"
    fi
  done
}

make_corpus() {
  local t=$1
  mkdir -p "build-fuzz/corpus/$t"
  if [ -d "tests/fuzz/seeds/$t" ]; then cp tests/fuzz/seeds/"$t"/* "build-fuzz/corpus/$t/" 2>/dev/null || true; fi
  shopt -s nullglob
  case $t in
    pose_yaml)   copy_seeds "$t" "$shared"/visp-panda-d435-2022/pose_fPe_[1-3].yaml \
                   "$shared"/visp-franka-d435-2025/franka_pose_rPe_[1-3].yaml \
                   datasets/sim-eye-in-hand/pose_cPo_[1-3].yaml ;;
    camera_xml)  copy_seeds "$t" "$shared"/visp-panda-d435-2022/camera.xml \
                   "$shared"/visp-franka-d435-2025/franka_camera.xml datasets/*/camera.xml ;;
    camera_yaml) ;;  # hand-written seeds only (no dataset ships an OpenCV camera YAML)
    manifest)    copy_seeds "$t" datasets/*/dataset.yaml ;;
    truth)       copy_seeds "$t" datasets/*/truth.yaml ;;
    rwhe_poses)  copy_seeds "$t" "$shared"/rwhe-kuka1/RobotPosesVec.txt ;;
    board_txt)   copy_seeds "$t" "$shared"/rwhe-kuka1/squaresize.txt \
                   "$shared"/visp-franka-d435-2025/chessboard-data.txt ;;
    jin3d)       copy_seeds "$t" "$shared"/jin3d-eyeinhand-d415/pointUndistort/[1-3]_undistort.txt \
                   "$shared"/jin3d-eyeinhand-d415/robot/tcp.txt ;;
    points)      ;;  # hand-written seeds only
    result_json) copy_seeds "$t" datasets/sim-eye-in-hand/expected/{visp,closed-loop}.json \
                   datasets/sim-eye-to-hand/expected/visp.json ;;
    yaml_checks) copy_seeds "$t" datasets/*/dataset.yaml datasets/*/truth.yaml datasets/sim-eye-in-hand/pose_cPo_[1-3].yaml ;;
    text_scan)   copy_seeds "$t" "$shared"/rwhe-kuka1/squaresize.txt "$shared"/visp-franka-d435-2025/chessboard-data.txt ;;
    image_header) copy_seeds "$t" "$shared"/visp-panda-d435-2022/image-1.png "$shared"/rwhe-kuka1/01.png ;;
  esac
  shopt -u nullglob
}

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
tmp=$(mktemp -d /dev/shm/handeye-fuzz.XXXXXX 2>/dev/null || mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
for t in "${targets[@]}"; do
  make_corpus "$t"
  mkdir -p "build-fuzz/artifacts/$t"
  echo "fuzz: $t (seeds: $(ls "build-fuzz/corpus/$t" | wc -l), at most $runs runs or $seconds s)"
  start=$(date +%s)
  if TMPDIR="$tmp" "build-fuzz/tests/fuzz/fuzz_$t" -runs="$runs" -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" -len_control="$len_control" -print_final_stats=1 \
      -artifact_prefix="build-fuzz/artifacts/$t/" "build-fuzz/corpus/$t" \
      > "build-fuzz/fuzz_$t.log" 2>&1; then
    status=ok
  else
    status=FAILED; failed=1
  fi
  end=$(date +%s)
  # -a: the log holds the fuzzer's dictionary, raw bytes that make grep call the file binary.
  execs=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/fuzz_$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -aoE '(#[0-9]+\s+DONE|INITED|pulse).*cov: [0-9]+' "build-fuzz/fuzz_$t.log" | tail -1 | grep -oE 'cov: [0-9]+' || echo "cov: ?")
  ft=$(grep -aoE 'ft: [0-9]+' "build-fuzz/fuzz_$t.log" | tail -1 || echo "ft: ?")
  echo "fuzz: $t $status: $execs execs in $((end - start)) s, $cov, $ft, corpus $(ls "build-fuzz/corpus/$t" | wc -l) files (log build-fuzz/fuzz_$t.log)"
done
exit $failed
