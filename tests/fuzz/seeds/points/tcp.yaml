p_in_flange_m: [0.01, 0.02, 0.15]
p_in_base_m: [0.5, 0.0, 0.02]
rms_m: 0.0001
