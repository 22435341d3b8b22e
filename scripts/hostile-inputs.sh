#!/usr/bin/env bash
# Runs the handeye binary on hostile inputs, one command at a time under a time limit, in a scratch
# folder (docs/BAD_INPUT.md, "A sweep of hostile inputs"). For every case it records the exit code,
# the time and the first line of stderr, and flags what must never happen: a crash (signal), a hang
# (the time limit), an internal error (exit 1), text from a decoder on stderr beside the message,
# and any change to the input dataset or to the unrelated files in the scratch folder.
#   bash scripts/hostile-inputs.sh [build/tools/handeye]
# Env: HOSTILE_TIMEOUT (seconds per case, default 60). Exit code: 1 when any case was flagged.
set -uo pipefail
cd "$(dirname "$0")/.."
he=$(realpath "${1:-build/tools/handeye}")
limit=${HOSTILE_TIMEOUT:-60}
root=$(mktemp -d /tmp/handeye-hostile.XXXXXX)
trap 'chmod -R u+rwx "$root" 2>/dev/null; rm -rf "$root"' EXIT
cd "$root"

# The inputs: a pose dataset (d0, a user's recording: no handeye marker), a rendered one (i0),
# a fixed-point one (p0), an earlier result (r0) and someone's folder (mine).
"$he" simulate --out d0 --samples 8 --seed 11 > /dev/null && rm d0/.handeye-output
"$he" simulate --out i0 --samples 5 --seed 2 --images --image-scale 0.5 > /dev/null && rm i0/.handeye-output
"$he" simulate --scenario yang2025 --samples 8 --test-samples 0 --out p0 > /dev/null && rm p0/.handeye-output
"$he" calibrate --dataset d0 --method opencv-park --out r0 > /dev/null
mkdir mine && echo "my notes" > mine/notes.txt
# An RWHE-Calib folder: its robot poses and square size (no images: parse errors only).
mkdir rw0 && printf '1 0 0 0.5 0 1 0 0.1 0 0 1 0.4 0 0 0 1\n0 -1 0 0.5 1 0 0 0.2 0 0 1 0.4 0 0 0 1\n1 0 0 0.6 0 0 -1 0.1 0 1 0 0.5 0 0 0 1\n' > rw0/RobotPosesVec.txt && echo 20mm > rw0/squaresize.txt
pose() { printf 'rows: 6\ncols: 1\ndata:\n  - [%s]\n  - [%s]\n  - [%s]\n  - [%s]\n  - [%s]\n  - [%s]\n' "$@"; }
tree_sum() { (cd "$1" && find . -type f -o -type l | LC_ALL=C sort | while read -r f; do
  if [ -L "$f" ]; then echo "$f -> $(readlink "$f")"; else echo "$f $(md5sum < "$f" | cut -c1-32)"; fi; done) | md5sum | cut -c1-32; }
keep_sum=$(tree_sum mine)

n=0; flagged=0
printf '| # | case | exit | s | first line of stderr |\n| --- | --- | --- | --- | --- |\n' > report.md
# run NAME DATASET-TEMPLATE SETUP COMMAND...: copies the template to `case`, runs SETUP in it,
# then the command (DATA stands for the copy, OUT for a fresh output folder name).
run() {
  local name=$1 template=$2 setup=$3; shift 3
  n=$((n + 1))
  rm -rf case out; chmod -R u+rwx case 2>/dev/null; rm -rf case
  [ -n "$template" ] && cp -a "$template" case
  (cd case 2>/dev/null || cd .; eval "$setup") > /dev/null 2>&1
  local before=""; [ -d case ] && before=$(tree_sum case)
  local args=(); for a in "$@"; do a=${a//DATA/case}; args+=("${a//OUT/out}"); done
  local t0; t0=$(date +%s.%N)
  local as=()
  if [[ $name == *"as nobody"* ]] && [ "$(id -u)" -eq 0 ] && command -v setpriv > /dev/null; then
    chmod 777 "$root"; chmod -R a+rX case 2>/dev/null; as=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  fi
  timeout -s KILL "$limit" "${as[@]}" "$he" "${args[@]}" > stdout.txt 2> stderr.txt < /dev/null
  local code=$?
  local dt; dt=$(printf '%.1f' "$(echo "$(date +%s.%N) - $t0" | bc)")
  local first; first=$(head -c 300 stderr.txt | head -1 | tr '|' '/')
  local bad=""
  [ "$code" -ge 124 ] && bad="$bad hang-or-signal"
  [ "$code" -eq 1 ] && bad="$bad internal-error"
  grep -qiE '^libpng|Corrupt JPEG|^\[ *(WARN|ERROR)' stderr.txt && bad="$bad raw-decoder-text"
  [ "$(wc -l < stderr.txt)" -gt 0 ] && [ "$code" -eq 0 ] && grep -q "internal error" stderr.txt && bad="$bad internal-error"
  if [ -n "$before" ]; then chmod -R u+rwx case 2>/dev/null; [ "$(tree_sum case)" != "$before" ] && bad="$bad input-changed"; fi
  [ "$(tree_sum mine)" != "$keep_sum" ] && bad="$bad unrelated-changed"
  [ -n "$bad" ] && flagged=$((flagged + 1))
  printf '| %d | %s | %d%s | %s | %s |\n' "$n" "$name" "$code" "${bad:+ **$bad**}" "$dt" "${first:0:220}" >> report.md
}

cal=(calibrate --dataset DATA --out OUT)
# ---- Where the output goes.
run "out: the dataset" d0 "" calibrate --dataset DATA --out DATA
run "out: the dataset with a trailing slash" d0 "" calibrate --dataset DATA --out DATA/
run "out: the folder holding the dataset (.)" d0 "" calibrate --dataset DATA --out .
run "out: DATA/.." d0 "" calibrate --dataset DATA --out DATA/..
run "out: a folder inside the dataset" d0 "" calibrate --dataset DATA --out DATA/results
run "out: an input file" d0 "" calibrate --dataset DATA --out DATA/pose_fPe_1.yaml
run "out: someone's folder" d0 "" calibrate --dataset DATA --out mine
run "out: someone's folder, --force on a copy" d0 "rm -rf ../mine2; cp -a ../mine ../mine2" calibrate --dataset DATA --out mine2 --force
run "out: an earlier result (replaced)" d0 "rm -rf ../r1; cp -a ../r0 ../r1" calibrate --dataset DATA --method opencv-park --out r1
run "out: an earlier result with a file added" d0 "rm -rf ../r1; cp -a ../r0 ../r1; echo x > ../r1/added.txt" calibrate --dataset DATA --out r1
run "out: an earlier result with summary.txt edited" d0 "rm -rf ../r1; cp -a ../r0 ../r1; echo x >> ../r1/summary.txt" calibrate --dataset DATA --out r1
run "out: empty string" d0 "" calibrate --dataset DATA --out ""
run "out: a 300-byte name" d0 "" calibrate --dataset DATA --out "$(printf 'n%.0s' {1..300})"
run "out: a 5000-byte path" d0 "" calibrate --dataset DATA --out "$(printf 'dd/%.0s' {1..1300})"
run "out: /dev/null" d0 "" calibrate --dataset DATA --out /dev/null
run "out: /tmp" d0 "" calibrate --dataset DATA --out /tmp
run "out: /" d0 "" calibrate --dataset DATA --out /
run "out: \$HOME" d0 "" calibrate --dataset DATA --out "$HOME"
run "out: a symlink to the dataset" d0 "ln -sfn case ../lnk" calibrate --dataset DATA --out lnk
run "out: a symlink loop" d0 "ln -sfn loop ../loop" calibrate --dataset DATA --out loop
run "out: a dangling symlink" d0 "ln -sfn nowhere ../dangling" calibrate --dataset DATA --out dangling
run "out: a FIFO" d0 "rm -f ../fifo_out; mkfifo ../fifo_out" calibrate --dataset DATA --out fifo_out
run "out: an existing file" d0 "echo x > ../file_out" calibrate --dataset DATA --out file_out --force
run "out: below a file" d0 "echo x > ../file_out" calibrate --dataset DATA --out file_out/x
run "out: a link inside the dataset to its parent" d0 "ln -sfn .. up" calibrate --dataset DATA --out DATA/up
run "out: OUT/../case (through a name that does not exist)" d0 "" calibrate --dataset DATA --out OUT/../case
run "out: ./././case" d0 "" calibrate --dataset DATA --out ./././case
run "tcp: out a hard link of an input (--force)" d0 "ln -f pose_fPe_1.yaml ../hl.yaml" tcp --poses DATA --out hl.yaml --force
run "tcp: out /dev/full" d0 "" tcp --poses DATA --out /dev/full --force
run "evaluate: out inside the dataset" d0 "" evaluate --dataset DATA --result r0 --ground-truth-free --out DATA/evaluation.json
run "evaluate: out is the result.json it reads (--force)" d0 "rm -rf ../r1; cp -a ../r0 ../r1" evaluate --dataset DATA --result r1 --ground-truth-free --out r1/opencv-park/result.json --force
run "intrinsics: out the dataset's camera.xml" i0 "" intrinsics --dataset DATA --out DATA/camera.xml
run "compare: out above the dataset" d0 "" compare --dataset DATA --methods opencv-park --no-progress --out DATA/..
run "detect: out the dataset" i0 "" detect --dataset DATA --out DATA
run "plan: out the folder of the start pose" d0 "" plan --method grid --start DATA/pose_fPe_1.yaml --out DATA
run "simulate: out someone's folder" "" "" simulate --out mine
run "repeatability: out someone's folder" "" "" repeatability --runs 2 --out mine
run "check: out the dataset" d0 "" check --dataset DATA --out DATA
run "any argument not UTF-8" d0 "" calibrate --dataset $'case\xff' --out OUT

# ---- Pose files.
run "pose: 0 bytes" d0 ": > pose_fPe_3.yaml" "${cal[@]}"
run "pose: only a comment" d0 "echo '# nothing' > pose_fPe_3.yaml" "${cal[@]}"
run "pose: 4 KiB of random bytes" d0 "head -c 4096 /dev/urandom > pose_fPe_3.yaml" "${cal[@]}"
run "pose: 2 MB" d0 "(cat pose_fPe_3.yaml; head -c 2000000 /dev/zero | tr '\\0' '#') > p && mv p pose_fPe_3.yaml" "${cal[@]}"
run "pose: a FIFO" d0 "rm pose_fPe_3.yaml; mkfifo pose_fPe_3.yaml" "${cal[@]}"
run "pose: -> /dev/zero" d0 "ln -sf /dev/zero pose_fPe_3.yaml" "${cal[@]}"
run "pose: -> /dev/urandom" d0 "ln -sf /dev/urandom pose_cPo_3.yaml" "${cal[@]}"
run "pose: a symlink loop" d0 "ln -sf pose_fPe_3.yaml pose_fPe_3.yaml" "${cal[@]}"
run "pose: a folder" d0 "rm pose_fPe_3.yaml; mkdir pose_fPe_3.yaml" "${cal[@]}"
run "pose: NaN" d0 "$(declare -f pose); pose 0.1 nan 0.5 0 0 0 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: inf" d0 "$(declare -f pose); pose 0.1 .inf 0.5 0 0 0 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: 1e308 translation" d0 "$(declare -f pose); pose 1e308 1e308 1e308 0.1 0.2 0.3 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: 1e300 translation (sample 3)" d0 "$(declare -f pose); pose 1e300 0.2 0.5 0.1 0.2 0.3 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: 1e6 m translation (sample 3)" d0 "$(declare -f pose); pose 1e6 0.2 0.5 0.1 0.2 0.3 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: flange at the base origin" d0 "$(declare -f pose); pose -0 -0 -0 0.1 0.2 0.3 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: one sample in mm" d0 "$(declare -f pose); pose 420 -130 610 0.1 0.2 0.3 > pose_fPe_3.yaml" "${cal[@]}"
run "pose: every robot pose in mm" d0 "for f in pose_fPe_*.yaml; do awk 'NR>=4&&NR<=6{gsub(/[][ -]/,\"\"); printf \"  - [%.6f]\\n\", \$0*1000; next} {print}' \$f > t && mv t \$f; done" "${cal[@]}"
run "pose: rotation vector in degrees" d0 "$(declare -f pose); pose 0.4 0.1 0.5 12 -80 95 > pose_fPe_4.yaml" "${cal[@]}"
run "pose: rotation vector of exactly pi" d0 "$(declare -f pose); pose 0.6 0.1 0.5 3.141592653589793 0 0 > pose_fPe_4.yaml" "${cal[@]}"
run "pose: 7 values" d0 "$(declare -f pose); (pose 0.4 0.1 0.5 0 0 0; echo '  - [1]') > pose_fPe_4.yaml" "${cal[@]}"
run "pose: 5 values" d0 "printf 'data: [1, 2, 3, 4, 5]\\n' > pose_fPe_4.yaml" "${cal[@]}"
run "pose: text for a number" d0 "$(declare -f pose); pose 0.4 abc 0.5 0 0 0 > pose_fPe_4.yaml" "${cal[@]}"
run "pose: hexadecimal float" d0 "$(declare -f pose); pose 0x1p-1 0.1 0.5 0 0 0 > pose_fPe_4.yaml" "${cal[@]}"
run "pose: BOM and CRLF (valid)" d0 "printf '\\xef\\xbb\\xbf' > t; sed 's/\$/\\r/' pose_fPe_4.yaml >> t; mv t pose_fPe_4.yaml" "${cal[@]}"
run "pose: tabs for indentation" d0 "sed 's/^  /\\t/' pose_fPe_4.yaml > t; mv t pose_fPe_4.yaml" "${cal[@]}"
run "pose: data twice" d0 "printf 'data: [0.4, 0.1, 0.5, 0, 0, 0]\\ndata: [9, 9, 9, 0, 0, 0]\\n' > pose_fPe_4.yaml" "${cal[@]}"
run "pose: a second document" d0 "printf -- '---\\ndata: [0.4, 0.1, 0.5, 0, 0, 0]\\n---\\ndata: [9]\\n' > pose_fPe_4.yaml" "${cal[@]}"
run "pose: aliases nine deep (billion laughs)" d0 "(echo 'a0: &a0 [x, x, x, x, x, x, x, x, x, x]'; for i in 1 2 3 4 5 6 7 8 9; do echo \"a\$i: &a\$i [*a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1)), *a\$((i-1))]\"; done; echo 'data: *a9') > pose_fPe_4.yaml" "${cal[@]}"
run "pose: 100000 nested lists" d0 "(printf 'data: '; head -c 100000 /dev/zero | tr '\\0' '['; head -c 100000 /dev/zero | tr '\\0' ']') > pose_fPe_4.yaml" "${cal[@]}"
run "pose: a 100 kB number" d0 "(printf 'data: [0.'; head -c 100000 /dev/zero | tr '\\0' '1'; printf ', 0.1, 0.5, 0, 0, 0]\\n') > pose_fPe_4.yaml" "${cal[@]}"
run "pose: rows 6 cols 2" d0 "sed 's/cols: 1/cols: 2/' pose_fPe_4.yaml > t; mv t pose_fPe_4.yaml" "${cal[@]}"
run "pose: target behind the camera" d0 "$(declare -f pose); pose 0.02 -0.01 -0.45 0.1 3.0 0.2 > pose_cPo_6.yaml" "${cal[@]}"
run "pose: target 1 km away" d0 "$(declare -f pose); pose 0.02 -0.01 1000 0.1 3.0 0.2 > pose_cPo_6.yaml" "${cal[@]}"
run "pose: ids 1 and 01" d0 "cp pose_fPe_1.yaml pose_fPe_01.yaml" "${cal[@]}"
run "pose: a 20-digit id" d0 "cp pose_fPe_1.yaml pose_fPe_99999999999999999999.yaml" "${cal[@]}"
run "pose: look-alike names" d0 "for n in pose_fPe_-7.yaml pose_fPe_7.yml 'pose_fPe_ 7.yaml' pose_fPe_$'\\xd9\\xa7'.yaml pose_fPe_2.yaml~; do cp pose_fPe_2.yaml \"\$n\"; done" "${cal[@]}"
run "pose: 20000 unrelated files" d0 "mkdir -p junk; for i in \$(seq 1 20000); do : > \"junk_\$i.dat\"; done" "${cal[@]}"
run "pose: a target pose without robot pose" d0 "cp pose_cPo_1.yaml pose_cPo_42.yaml" "${cal[@]}"
run "pose: only 2 samples" d0 "rm pose_*_[3-8].yaml" "${cal[@]}"
run "pose: all samples identical" d0 "for i in 2 3 4 5 6 7 8; do cp pose_fPe_1.yaml pose_fPe_\$i.yaml; cp pose_cPo_1.yaml pose_cPo_\$i.yaml; done" "${cal[@]}"
run "pose: permission denied (as nobody)" d0 "chmod 000 pose_fPe_3.yaml" "${cal[@]}"

# ---- dataset.yaml.
run "manifest: 0 bytes (states nothing)" d0 ": > dataset.yaml" "${cal[@]}"
run "manifest: ~ (null)" d0 "echo '~' > dataset.yaml" "${cal[@]}"
run "manifest: random bytes" d0 "head -c 2048 /dev/urandom > dataset.yaml" "${cal[@]}"
run "manifest: an unknown key" d0 "echo 'tagret: {}' >> dataset.yaml" "${cal[@]}"
run "manifest: setup twice" d0 "echo 'setup: eye-to-hand' >> dataset.yaml" "${cal[@]}"
run "manifest: a nested key twice" d0 "printf 'target:\\n  type: chessboard\\n  type: chessboard\\n' > dataset.yaml" "${cal[@]}"
run "manifest: 2 MB" d0 "head -c 2000000 /dev/zero | tr '\\0' '#' >> dataset.yaml" "${cal[@]}"
run "manifest: a FIFO" d0 "rm dataset.yaml; mkfifo dataset.yaml" "${cal[@]}"
run "manifest: a folder" d0 "rm dataset.yaml; mkdir dataset.yaml" "${cal[@]}"
run "manifest: camera /dev/zero" d0 "sed 's|camera: .*|camera: \"/dev/zero\"|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: camera /etc/passwd" d0 "sed 's|camera: .*|camera: \"/etc/passwd\"|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: camera ../../../../etc/hostname.xml" d0 "sed 's|camera: .*|camera: \"../../../../etc/hostname.xml\"|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: inner corners 2x2" d0 "sed 's|inner_corners: .*|inner_corners: [2, 2]|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: inner corners 100000x100000" d0 "sed 's|inner_corners: .*|inner_corners: [100000, 100000]|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: square 1e-300 m" d0 "sed 's|square_size_m: .*|square_size_m: 1e-300|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: square 1e300 m" d0 "sed 's|square_size_m: .*|square_size_m: 1e300|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: square -0.025" d0 "sed 's|square_size_m: .*|square_size_m: -0.025|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: depth scale 0" d0 "echo 'depth: {scale_m_per_unit: 0}' >> dataset.yaml" "${cal[@]}"
run "manifest: files.image outside the folder" d0 "echo 'files: {image: \"../{id}.png\"}' >> dataset.yaml" "${cal[@]}"
run "manifest: eye-to-hand for eye-in-hand data" d0 "sed 's|setup: .*|setup: eye-to-hand|' dataset.yaml > t; mv t dataset.yaml" "${cal[@]}"
run "manifest: robot poses declared mm (they are m)" d0 "printf 'robot_poses:\\n  translation_unit: mm\\n' >> dataset.yaml" "${cal[@]}"
run "manifest: a tab-indented block" d0 "printf 'target:\\n\\ttype: chessboard\\n' > dataset.yaml" "${cal[@]}"
run "manifest: 10000 nested maps" d0 "(printf 'name: '; head -c 10000 /dev/zero | tr '\\0' '{'; head -c 10000 /dev/zero | tr '\\0' '}') > dataset.yaml" "${cal[@]}"

# ---- Camera, truth and board files.
run "camera.xml: 0 bytes" d0 ": > camera.xml" "${cal[@]}"
run "camera.xml: random bytes" d0 "head -c 4096 /dev/urandom > camera.xml" "${cal[@]}"
run "camera.xml: 100000 nested elements" d0 "(head -c 100000 /dev/zero | sed 's/\\x0/<a>/g'; head -c 100000 /dev/zero | sed 's/\\x0/<\\/a>/g') > camera.xml" "${cal[@]}"
run "camera.xml: an entity bomb" d0 "printf '<?xml version=\"1.0\"?>\\n<!DOCTYPE r [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;\">]>\\n<root><camera><name>&b;</name></camera></root>\\n' > camera.xml" "${cal[@]}"
run "camera.xml: px = 0" d0 "sed 's|<px>[^<]*</px>|<px>0</px>|' camera.xml > t; mv t camera.xml" "${cal[@]}"
run "camera.xml: px = nan" d0 "sed 's|<px>[^<]*</px>|<px>nan</px>|' camera.xml > t; mv t camera.xml" "${cal[@]}"
run "camera.xml: px = 1e308" d0 "sed 's|<px>[^<]*</px>|<px>1e308</px>|' camera.xml > t; mv t camera.xml" "${cal[@]}"
run "camera.xml: image 1e9 x 1e9 px" d0 "sed 's|<image_width>[^<]*<|<image_width>999999999<|; s|<image_height>[^<]*<|<image_height>999999999<|' camera.xml > t; mv t camera.xml" "${cal[@]}"
run "camera.xml: a FIFO" d0 "rm camera.xml; mkfifo camera.xml" "${cal[@]}"
run "camera.xml: 5 MB" d0 "(cat camera.xml; head -c 5000000 /dev/zero | tr '\\0' ' ') > t; mv t camera.xml" "${cal[@]}"
run "truth.yaml: random bytes" d0 "head -c 4096 /dev/urandom > truth.yaml" "${cal[@]}"
run "truth.yaml: a key twice" d0 "echo 'setup: eye-in-hand' >> truth.yaml" "${cal[@]}"
run "truth.yaml: rotation vector in degrees" d0 "sed '0,/rotation_vector_rad: .*/s//rotation_vector_rad: [10, 20, 90]/' truth.yaml | grep -v quaternion > t; mv t truth.yaml" "${cal[@]}"
run "truth.yaml: 1e308 translation" d0 "sed '0,/translation_m: .*/s//translation_m: [1e308, 1e308, 1e308]/' truth.yaml > t; mv t truth.yaml" "${cal[@]}"
run "chessboard-data.txt: a 26 kB line" d0 "printf 'Chessboard\\n9 x 6\\nsquare size: %s1 m\\n' \$(head -c 26000 /dev/zero | tr '\\0' '0') > chessboard-data.txt" "${cal[@]}"
run "chessboard-data.txt: 0 x 6" d0 "printf 'Chessboard\\n0 x 6\\nsquare size: 0.025 m\\n' > chessboard-data.txt" "${cal[@]}"
run "chessboard-data.txt: 99999999999 x 6" d0 "printf 'Chessboard\\n99999999999 x 6\\nsquare size: 0.025 m\\n' > chessboard-data.txt" "${cal[@]}"
run "chessboard-data.txt: square 1e400 m" d0 "printf 'Chessboard\\n9 x 6\\nsquare size: 1e400 m\\n' > chessboard-data.txt" "${cal[@]}"
run "squaresize.txt: 26 kB" d0 "head -c 26000 /dev/zero | tr '\\0' '7' > squaresize.txt; echo mm >> squaresize.txt" "${cal[@]}"
run "squaresize.txt: nan mm" d0 "echo 'nan mm' > squaresize.txt" "${cal[@]}"
run "squaresize.txt: -5mm" d0 "echo '-5mm' > squaresize.txt" "${cal[@]}"
run "squaresize.txt: a FIFO" d0 "mkfifo squaresize.txt" "${cal[@]}"

# ---- RWHE pose tables and point files.
rw=(calibrate --dataset DATA --out OUT)
run "rwhe: 15 numbers in a row" rw0 "sed -i '2s/ 1\$//' RobotPosesVec.txt" "${rw[@]}"
run "rwhe: NaN in a row" rw0 "sed -i '2s/0.2/nan/' RobotPosesVec.txt" "${rw[@]}"
run "rwhe: a blank line inside" rw0 "sed -i '2i\\\\' RobotPosesVec.txt" "${rw[@]}"
run "rwhe: not a rotation" rw0 "sed -i '1s/^1 0 0/1.5 0 0/' RobotPosesVec.txt" "${rw[@]}"
run "rwhe: a 1 MB line" rw0 "head -c 1000000 /dev/zero | tr '\\0' '1' >> RobotPosesVec.txt" "${rw[@]}"
run "rwhe: 200000 rows" rw0 "for i in \$(seq 1 200000); do echo '1 0 0 0.5 0 1 0 0.1 0 0 1 0.4 0 0 0 1'; done > RobotPosesVec.txt" "${rw[@]}"
run "rwhe: -> /dev/zero" rw0 "ln -sf /dev/zero RobotPosesVec.txt" "${rw[@]}"
run "points: NaN" p0 "sed -i '2s/ [^ ]*\$/ nan/' points_3.txt" "${cal[@]}"
run "points: 1e6 m away" p0 "sed -i '2s/ [^ ]*\$/ 1e6/' points_3.txt" "${cal[@]}"
run "points: an id twice" p0 "sed -n '2p' points_3.txt >> points_3.txt" "${cal[@]}"
run "points: a fractional id" p0 "sed -i '2s/^[0-9]*/1.5/' points_3.txt" "${cal[@]}"
run "points: 0 bytes" p0 ": > points_3.txt" "${cal[@]}"
run "points: 300000 points" p0 "for i in \$(seq 0 299999); do echo \"\$i 0.01 0.02 0.5\"; done > points_3.txt" "${cal[@]}"
run "points: random bytes" p0 "head -c 8192 /dev/urandom > points_3.txt" "${cal[@]}"
run "points: in mm, declared m" p0 "awk '/^#/{print;next}{printf \"%s %f %f %f\\n\", \$1, \$2*1000, \$3*1000, \$4*1000}' points_3.txt > t; mv t points_3.txt" "${cal[@]}"

# ---- Flags.
run "--square 0" d0 "" "${cal[@]}" --square 0
run "--square 1e-300" d0 "" "${cal[@]}" --square 1e-300
run "--square 1e300" d0 "" "${cal[@]}" --square 1e300
run "--square nan" d0 "" "${cal[@]}" --square nan
run "--square inf" d0 "" "${cal[@]}" --square inf
run "--square -0" d0 "" "${cal[@]}" --square -0
run "--square 26.2 km" d0 "" "${cal[@]}" --square "26.2 km"
run "--square of 30000 characters" d0 "" "${cal[@]}" --square "$(printf '1%.0s' {1..30000})"
run "--board 0x0" d0 "" "${cal[@]}" --board 0x0
run "--board 2x2" d0 "" "${cal[@]}" --board 2x2
run "--board 3x3 (valid)" d0 "" "${cal[@]}" --board 3x3
run "--board 501x3" d0 "" "${cal[@]}" --board 501x3
run "--board 1000000x2" d0 "" "${cal[@]}" --board 1000000x2
run "--board 99999999999x2" d0 "" "${cal[@]}" --board 99999999999x2
run "--board 9x6x2" d0 "" "${cal[@]}" --board 9x6x2
run "--board in Arabic-Indic digits" d0 "" "${cal[@]}" --board $'\xd9\xa9x\xd9\xa6'
run "--board of 30000 characters" d0 "" "${cal[@]}" --board "$(printf '9%.0s' {1..30000})x6"
run "--method empty" d0 "" "${cal[@]}" --method ""
run "--method ,,," d0 "" "${cal[@]}" --method ",,,"
run "--method park,park" d0 "" "${cal[@]}" --method park,park
run "--method of 30000 characters" d0 "" "${cal[@]}" --method "$(printf 'p%.0s' {1..30000})"
run "--pairs nonsense" d0 "" "${cal[@]}" --pairs nonsense
run "--setup eye" d0 "" "${cal[@]}" --setup eye
run "--intrinsics /dev/zero" d0 "" "${cal[@]}" --intrinsics /dev/zero
run "--intrinsics a folder" d0 "" "${cal[@]}" --intrinsics mine
run "--intrinsics a FIFO" d0 "rm -f ../fifo_in.xml; mkfifo ../fifo_in.xml" "${cal[@]}" --intrinsics fifo_in.xml
run "--intrinsics missing" d0 "" "${cal[@]}" --intrinsics nope.xml
run "--intrinsics 0 bytes" d0 ": > ../empty.yaml" "${cal[@]}" --intrinsics empty.yaml
run "--detector x" i0 "" "${cal[@]}" --detector x
run "--depth-sigma-1m -1e308" d0 "" "${cal[@]}" --depth-sigma-1m -1e308
run "--loss-scale nan" d0 "" "${cal[@]}" --method reprojection --loss-scale nan
run "compare --folds 0" d0 "" compare --dataset DATA --methods park --no-progress --folds 0 --out OUT
run "compare --folds 1000000" d0 "" compare --dataset DATA --methods park --no-progress --folds 1000000 --out OUT
run "compare --noise 1,x" "" "" compare --scenario yang2025 --noise 1,x --out OUT
run "compare --trials -1" "" "" compare --scenario yang2025 --trials -1 --out OUT
run "compare --dataset DIR,bord=9x6" d0 "" compare --dataset DATA,bord=9x6 --out OUT
run "simulate --samples 2" "" "" simulate --samples 2 --out OUT
run "simulate --noise-px nan" "" "" simulate --noise-px nan --out OUT
run "simulate --noise-px 1e308" "" "" simulate --noise-px 1e308 --out OUT
run "simulate --outliers 1000000000" "" "" simulate --outliers 1000000000 --out OUT
run "simulate --image-scale 0" "" "" simulate --images --image-scale 0 --out OUT
run "simulate --seed 18446744073709551615" "" "" simulate --samples 4 --seed 18446744073709551615 --out OUT
run "simulate --seed -1" "" "" simulate --samples 4 --seed -1 --out OUT
run "plan --grid-half 1000" d0 "" plan --method grid --start DATA/pose_fPe_1.yaml --grid-half 1000 --out OUT
run "plan --rotation-steps 1000000" d0 "" plan --method grid --start DATA/pose_fPe_1.yaml --rotation-steps 1000000 --out OUT
run "plan --beta-deg nan" d0 "" plan --method grid --start DATA/pose_fPe_1.yaml --beta-deg nan --out OUT
run "plan --start /dev/zero" "" "" plan --method grid --start /dev/zero --out OUT
run "plan --step 1e300" d0 "" plan --method grid --start DATA/pose_fPe_1.yaml --step 1e300 --out OUT
run "tcp: 3 poses" "" "printf '0.5 0 0.4 0 0 0 1\\n0.5 0.1 0.4 0 0 0.1 0.995\\n0.5 0 0.5 0.1 0 0 0.995\\n' > poses3.txt" tcp --poses poses3.txt --out OUT.yaml
run "tcp: a quaternion far from unit" "" "printf '0.5 0 0.4 0 0 0 2\\n0.5 0.1 0.4 0 0 0.1 0.995\\n0.5 0 0.5 0.1 0 0 0.995\\n0.4 0 0.5 0 0.1 0 0.995\\n' > poses4.txt" tcp --poses poses4.txt --out OUT.yaml
run "tcp: --poses /dev/urandom" "" "" tcp --poses /dev/urandom --out OUT.yaml
run "evaluate: --result the dataset" d0 "" evaluate --dataset DATA --result DATA --ground-truth-free
run "evaluate: result.json with NaN" d0 "rm -rf ../r1; cp -a ../r0 ../r1; sed -i '0,/0\\.9/s//NaN/' ../r1/opencv-park/result.json" evaluate --dataset DATA --result r1 --ground-truth-free --out OUT.json
run "evaluate: result.json 0 bytes" d0 "rm -rf ../r1; cp -a ../r0 ../r1; : > ../r1/opencv-park/result.json" evaluate --dataset DATA --result r1 --ground-truth-free --out OUT.json
run "evaluate: --tcp /dev/zero" d0 "" evaluate --dataset DATA --result r0 --tcp /dev/zero --out OUT.json
run "intrinsics: --out cam.txt" i0 "" intrinsics --dataset DATA --out OUT.txt

# ---- Images and depth.
img=(calibrate --dataset DATA --method opencv-park --out OUT)
run "image: 0 bytes" i0 ": > image-2.png" "${img[@]}"
run "image: text named .png" i0 "echo hello > image-2.png" "${img[@]}"
run "image: truncated PNG" i0 "head -c 3000 image-2.png > t; mv t image-2.png" "${img[@]}"
run "image: 1x1 PNG" i0 "printf '\\x89PNG\\r\\n\\x1a\\n\\0\\0\\0\\rIHDR\\0\\0\\0\\x01\\0\\0\\0\\x01\\x08\\0\\0\\0\\0:~\\x9bU\\0\\0\\0\\nIDATx\\x9cc\`\\0\\0\\0\\x02\\0\\x01H\\xaf\\xa4q\\0\\0\\0\\0IEND\\xaeB\`\\x82' > image-2.png" "${img[@]}"
run "image: header says 60000x60000" i0 "printf '\\x00\\x00\\xea\\x60\\x00\\x00\\xea\\x60' | dd of=image-2.png bs=1 seek=16 conv=notrunc" "${img[@]}"
run "image: PGM header 100000x100000" i0 "rm image-2.png; printf 'P5\\n100000 100000\\n255\\n' > image-2.pgm" "${img[@]}"
run "image: BMP header 50000x50000" i0 "rm image-2.png; printf 'BM\\0\\0\\0\\0\\0\\0\\0\\0\\x36\\0\\0\\0\\x28\\0\\0\\0\\x50\\xc3\\0\\0\\x50\\xc3\\0\\0\\x01\\0\\x18\\0' > image-2.bmp" "${img[@]}"
run "image: a FIFO" i0 "rm image-2.png; mkfifo image-2.png" "${img[@]}"
run "image: -> /dev/zero" i0 "ln -sf /dev/zero image-2.png" "${img[@]}"
run "image: a folder" i0 "rm image-2.png; mkdir image-2.png" "${img[@]}"
run "image: PNG and JPG for one sample" i0 "cp image-2.png image-2.jpg" "${img[@]}"
run "image: a PNG named .jpg (valid)" i0 "mv image-2.png image-2.jpg" "${img[@]}"
run "image: upper-case IMAGE-2.PNG (valid)" i0 "mv image-2.png IMAGE-2.PNG" "${img[@]}"
run "image: PNG chunks whole, pixel data broken" i0 "python3 -c \"
import struct, zlib
b = bytearray(open('image-2.png', 'rb').read()); at = b.find(b'IDAT') - 4; n = struct.unpack('>I', b[at:at+4])[0]
b[at+10:at+8+n] = b'\\\\xa5' * (n - 2); b[at+8+n:at+12+n] = struct.pack('>I', zlib.crc32(bytes(b[at+4:at+8+n])) & 0xffffffff)
open('image-2.png', 'wb').write(b)\"" "${img[@]}"
run "image: without a board" i0 "python3 -c \"
import zlib, struct
def c(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
w, h = 320, 240; raw = b''.join(b'\\\\x00' + b'\\\\x80' * w for _ in range(h))
open('image-2.png', 'wb').write(b'\\\\x89PNG\\\\r\\\\n\\\\x1a\\\\n' + c(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + c(b'IDAT', zlib.compress(raw)) + c(b'IEND', b''))\"" "${img[@]}"
run "image: every image 1x1" i0 "for f in image-*.png; do head -c 67 ../case/image-1.png > /dev/null; done; python3 -c \"
import zlib, struct, glob
def c(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\\\\x89PNG\\\\r\\\\n\\\\x1a\\\\n' + c(b'IHDR', struct.pack('>IIBBBBB', 1, 1, 8, 0, 0, 0, 0)) + c(b'IDAT', zlib.compress(b'\\\\x00\\\\x00')) + c(b'IEND', b'')
[open(f, 'wb').write(png) for f in glob.glob('image-*.png')]\"" "${img[@]}"
run "detect: a truncated PNG" i0 "head -c 3000 image-3.png > t; mv t image-3.png" detect --dataset DATA --out OUT
run "detect: 8-bit depth" i0 "cp image-1.png depth-1.png; echo 'depth: {scale_m_per_unit: 0.001}' >> dataset.yaml" detect --dataset DATA --out OUT
run "detect: depth without a scale" i0 "python3 -c \"
import zlib, struct
def c(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
w, h = 320, 240; raw = b''.join(b'\\\\x00' + b'\\\\x01\\\\xf4' * w for _ in range(h))
open('depth-1.png', 'wb').write(b'\\\\x89PNG\\\\r\\\\n\\\\x1a\\\\n' + c(b'IHDR', struct.pack('>IIBBBBB', w, h, 16, 0, 0, 0, 0)) + c(b'IDAT', zlib.compress(raw)) + c(b'IEND', b''))\"" detect --dataset DATA --out OUT
run "intrinsics: tiny images" i0 "python3 -c \"
import zlib, struct, glob
def c(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\\\\x89PNG\\\\r\\\\n\\\\x1a\\\\n' + c(b'IHDR', struct.pack('>IIBBBBB', 5, 5, 8, 0, 0, 0, 0)) + c(b'IDAT', zlib.compress(b'\\\\x00' * 30)) + c(b'IEND', b'')
[open(f, 'wb').write(png) for f in glob.glob('image-*.png')]\"" intrinsics --dataset DATA --board 9x6 --square 0.025 --out OUT.xml

# ---- Many samples.
run "5000 samples (simulate, then calibrate --method park)" "" "rm -rf big; $he simulate --samples 5000 --seed 3 --out big" calibrate --dataset big --method park --out OUT
run "5000 look-alike names" d0 "for i in \$(seq 1 5000); do : > \"pose_fPe_\$i.yml\"; done" "${cal[@]}"

echo "hostile inputs: $n cases, $flagged flagged (report: $root/report.md)"
cat report.md
[ "$flagged" -eq 0 ]
