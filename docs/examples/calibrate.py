"""Calibrate a recording from Python (docs/PYTHON.md).

    PYTHONPATH=build/python python3 docs/examples/calibrate.py datasets/sim-eye-in-hand
"""
import sys

import numpy as np

import handeye

ds = handeye.load_dataset(sys.argv[1] if len(sys.argv) > 1 else "datasets/sim-eye-in-hand")
print(f"{ds.dir}: {ds.setup}, {len(ds.ids)} samples with a target pose")

# The convention check of `handeye check`: does the data fit the declared robot pose reading?
print("convention check:", handeye.check(ds)["verdict"])

# The loaded dataset, as `handeye calibrate --method reprojection` (images) or closed-loop would:
# any method of handeye.methods().
r = handeye.calibrate(ds, "park")
print(r, "camera mount (4x4, metres):", np.array2string(r.camera_mount, precision=6), sep="\n")

# The same from numpy arrays: base_from_flange and cam_from_target, n x 4 x 4, metres.
r2 = handeye.calibrate(ds.robot_poses, ds.target_poses, method="park", setup=ds.setup, ids=ds.ids)
assert np.array_equal(r.camera_mount, r2.camera_mount)

# A method with an uncertainty, and the error a bad input raises.
c = handeye.calibrate(ds, "closed-loop")
print(f"closed-loop: 1-sigma {c.rotation_sigma_deg:.4f} deg, {1000 * c.translation_sigma_m:.3f} mm")
try:
    handeye.calibrate(ds.robot_poses[:3], ds.target_poses)
except handeye.Error as e:
    print("handeye.Error:", e)
