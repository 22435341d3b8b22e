# Ground truth of a simulated dataset (docs/FORMATS.md). Metres, radians.
setup: eye-in-hand
description: "made by: handeye simulate --out sim-eye-in-hand --seed 1 --samples 20 --setup eye-in-hand --noise-px 0.3 --robot-noise-deg 0.01 --robot-noise-mm 0.1"
flange_from_cam:
  translation_m: [0.03, -0.05, 0.04]
  rotation_vector_rad: [0.10964620307583048, 0.027432437416541226, 1.5716032870318566]
  quaternion_xyzw: [0.049325275616132355, 0.012340714939826922, 0.7069990853988242, 0.7053843046066397]
base_from_target:
  translation_m: [0.5, 0, 0]
  rotation_vector_rad: [3.0938648020614243, 0.5455318392676837, 3.340419103960686e-17]
  quaternion_xyzw: [0.9848077530122081, 0.1736481776669304, 1.063288424787886e-17, 6.030208312509492e-17]
