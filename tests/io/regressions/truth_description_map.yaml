# Ground truth of a simulated dataset (docs/FORMATS.md). Metres,nd
description: #made by: handeye simulate --out sim-eye-to-hand --seed 2 --samples 20 --setup eye-to-hand --noise-px 0.3 --robot-n-0.7044160264027587,ector_rad: [3.139678880228219, 0.10964000245455825, 6.7135139032241356e-18]
  quaternion_xyzw: [0.9993908270190958, 0.03489949670250097, 2.1369.03489949670250097, 2.136977846428571e-18, 6.119503887030807e-17]
