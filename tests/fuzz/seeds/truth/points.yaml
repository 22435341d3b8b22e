setup: eye-to-hand
base_from_cam:
  translation_m: [0.6, 0.1, 0.9]
  quaternion_xyzw: [0, 0, 0, 1]
flange_from_target:
  translation_m: [-0.1, 0.05, 0.02]
  rotation_vector_rad: [3.14159, 0, 0]
points_in_base:
  - {id: 0, position_m: [0.01, 0.02, 0.03]}
  - {id: 1, position_m: [0.02, 0.02, 0.03]}
