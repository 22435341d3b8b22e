"""The Python module against the command on real recordings (../shared/datasets): every method on
a ViSP recording with images (the corner-pixel method reprojection included) and on a depth
camera's point files, from the loaded dataset and from its numpy arrays, gives exactly the numbers
of `handeye calibrate`. Skips when the recordings are missing, fails then when CI=true."""
import json
import os

import pytest

import handeye
from command_support import DATASETS, assert_same, command, command_results

SHARED = os.path.join(os.path.dirname(os.path.abspath(DATASETS)), "..", "shared", "datasets")


def recording(name):
    path = os.path.normpath(os.path.join(SHARED, name))
    if not os.path.isdir(path):
        if os.environ.get("CI") == "true":
            pytest.fail(f"shared dataset {path} is missing and CI=true")
        pytest.skip(f"shared dataset {path} is missing (set CI=true to fail)")
    return path


def runnable_methods():
    return [m["name"] for m in handeye.methods() if not m["needs_plan"]]


def by_input(kind):
    return [m["name"] for m in handeye.methods() if m["input"] == kind and not m["needs_plan"]]


def test_visp_recording_with_images(tmp_path):
    path = recording("visp-panda-d435-2022")
    # Its board (9x6 inner corners of 26.2 mm) is not in its files: the README's flags.
    ds = handeye.load_dataset(path, board="9x6", square_m=0.0262)
    methods = runnable_methods()
    out = tmp_path / "out"
    run = command("calibrate", "--dataset", path, "--board", "9x6", "--square", "0.0262", "--out", str(out),
                  "--method", ",".join(methods))
    assert run.returncode == 0, run.stderr
    records = {}
    for m in methods:
        with open(out / m / "result.json") as f:
            records[m] = json.load(f)
    assert records["reprojection"]["usable"]
    for m in methods:
        assert_same(handeye.calibrate(ds, m), records[m], "eye-in-hand")
    for m in by_input("target poses"):
        assert_same(handeye.calibrate(ds.robot_poses, ds.target_poses, method=m, ids=ds.ids), records[m], "eye-in-hand")
    fp = ds.fixed_points
    for m in by_input("fixed points"):
        assert_same(handeye.calibrate(**fp, method=m), records[m], "eye-in-hand")
    for m in by_input("corner pixels"):
        assert_same(handeye.calibrate(**ds.corner_pixels, method=m), records[m], "eye-in-hand")


def test_depth_camera_point_files(tmp_path):
    path = recording("jin3d-eyeinhand-d415")
    ds = handeye.load_dataset(path)
    fp = ds.fixed_points
    assert "target_poses" not in fp and len(fp["points"]) == 29
    methods = [m for m in by_input("fixed points") if m != "method-a"]  # method-a needs target poses too
    records = command_results(path, methods, tmp_path / "out")
    for m in methods:
        assert records[m]["usable"], records[m]["message"]
        assert_same(handeye.calibrate(ds, m), records[m], "eye-in-hand")
        assert_same(handeye.calibrate(**fp, method=m), records[m], "eye-in-hand")
