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
robot, target = ds.robot_poses, ds.target_poses
r2 = handeye.calibrate(robot, target, method="park", setup=ds.setup, ids=ds.ids)
assert np.array_equal(r.camera_mount, r2.camera_mount)

# The check on arrays: the robot poses are declared 4x4 row-major base_from_flange in metres.
print("check on arrays:", handeye.check(robot, target, setup=ds.setup)["verdict"])
inverted = handeye.check(np.linalg.inv(robot), target, setup=ds.setup)
print("inverted robot poses:", inverted["verdict"], "; fix:", inverted["fix"].splitlines()[1].strip())

# A fixed-point method on arrays: the points of every sample (k x 3, camera frame, metres) and
# their ids, here the board corners the loaded dataset gives the point methods.
fp = ds.fixed_points
c = handeye.calibrate(fp["robot_poses"], points=fp["points"], point_ids=fp["point_ids"], method="closed-loop",
                      setup=ds.setup, ids=fp["ids"], focal_px=fp["focal_px"])
print(f"closed-loop: 1-sigma {c.rotation_sigma_deg:.4f} deg, {1000 * c.translation_sigma_m:.3f} mm")
assert np.array_equal(c.camera_mount, handeye.calibrate(ds, "closed-loop").camera_mount)

# The error a bad input raises.
try:
    handeye.calibrate(robot[:3], target)
except handeye.Error as e:
    print("handeye.Error:", e)
