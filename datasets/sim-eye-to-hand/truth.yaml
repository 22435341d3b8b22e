# Ground truth of a simulated dataset (docs/FORMATS.md). Metres, radians.
setup: eye-to-hand
description: "made by: handeye simulate --out sim-eye-to-hand --seed 2 --samples 20 --setup eye-to-hand --noise-px 0.3 --robot-noise-deg 0.01 --robot-noise-mm 0.1"
base_from_cam:
  translation_m: [0.6, 0.1, 0.9]
  rotation_vector_rad: [2.130158154521608, -2.130158154521608, -0.18636469003794415]
  quaternion_xyzw: [0.7044160264027587, -0.7044160264027587, -0.061628416716219325, 0.061628416716219325]
flange_from_target:
  translation_m: [-0.1, 0.05, 0.02]
  rotation_vector_rad: [3.139678880228219, 0.10964000245455825, 6.7135139032241356e-18]
  quaternion_xyzw: [0.9993908270190958, 0.03489949670250097, 2.136977846428571e-18, 6.119503887030807e-17]
