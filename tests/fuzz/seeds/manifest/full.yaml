name: example
description: every key of docs/FORMATS.md
target: {type: chessboard, inner_corners: [9, 6], square_size_mm: 26.2}
setup: eye-to-hand
robot_poses: {translation_unit: mm, euler: zyx}
points: {unit: mm}
camera: camera.xml
