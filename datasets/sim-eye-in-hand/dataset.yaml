# handeye dataset manifest (docs/FORMATS.md)
name: "sim-eye-in-hand"
description: "made by: handeye simulate --out sim-eye-in-hand --seed 1 --samples 20 --setup eye-in-hand --noise-px 0.3 --robot-noise-deg 0.01 --robot-noise-mm 0.1"
target:
  type: chessboard
  inner_corners: [9, 6]
  square_size_m: 0.025
setup: eye-in-hand
camera: "camera.xml"
