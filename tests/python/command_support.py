"""What the Python tests share: the command run on a dataset, its result.json and its message, and
the comparison of a handeye.Result with a result.json record to the last digit."""
import json
import os
import subprocess

import numpy as np

HANDEYE = os.environ["HANDEYE_BIN"]
DATASETS = os.environ["HANDEYE_BUNDLED_DATASETS"]
SETUPS = ["eye-in-hand", "eye-to-hand"]


def command(*args):
    return subprocess.run([HANDEYE, *args], capture_output=True, text=True)


def command_results(dataset, methods, out):
    run = command("calibrate", "--dataset", dataset, "--out", str(out), "--method", ",".join(methods))
    assert run.returncode == 0, run.stderr
    results = {}
    for m in methods:
        with open(os.path.join(out, m, "result.json")) as f:
            results[m] = json.load(f)
    return results


def mounts(setup):
    return ("flange_from_cam", "base_from_target") if setup == "eye-in-hand" else ("base_from_cam", "flange_from_target")


def assert_same(result, record, setup):
    assert result.method == record["method"]
    assert result.status == record["status"]
    assert result.usable == record["usable"]
    if not record["usable"]:
        return
    camera, target = mounts(setup)
    # Exactly: result.json's numbers read back to the doubles the library computed.
    np.testing.assert_array_equal(result.camera_mount, np.array(record[camera]["matrix"]))
    if target in record:
        np.testing.assert_array_equal(result.target_mount, np.array(record[target]["matrix"]))
    assert result.residual_ids == [r["id"] for r in record["residuals"]]
    np.testing.assert_array_equal(result.residuals,
                                  np.array([[r["rotation_deg"], r["translation_m"]] for r in record["residuals"]]).reshape(-1, 2))
    u = record["uncertainty"]
    assert result.sigma_available == u["available"]
    if u["available"]:
        assert result.rotation_sigma_deg == u["rotation_sigma_deg"]
        assert result.translation_sigma_m * 1000.0 == u["translation_sigma_mm"]  # the command's own product


def stderr_message(args):
    run = command(*args)
    assert run.returncode == 2, run.stdout
    prefix = "handeye calibrate: "
    assert run.stderr.startswith(prefix), run.stderr
    return run.stderr[len(prefix):].strip()
