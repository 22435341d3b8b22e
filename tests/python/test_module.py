"""The Python module `handeye` (tools/python, docs/PYTHON.md) against the command: on both bundled
datasets every method gives, from the loaded dataset and (target-pose methods) from the numpy
arrays, exactly the numbers `handeye calibrate --method M` writes to result.json (the module and
the command run the same library calls; result.json's numbers read back to the same doubles); the
convention check gives the record of `handeye check`'s check.json; bad input (a robot pose reading
the data contradict among it) raises handeye.Error with the message the command prints after
"handeye calibrate: "."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import handeye
from command_support import DATASETS, SETUPS, assert_same, command, command_results, stderr_message


def runnable_methods():
    # The grid methods need a planned motion set, which random stations never fit (`--method all`
    # leaves them out).
    return [m["name"] for m in handeye.methods() if not m["needs_plan"]]


@pytest.fixture(scope="module")
def command_records(tmp_path_factory):
    """result.json of every runnable method on each bundled dataset, one command run per setup
    for the module's tests."""
    cache = {}

    def records(setup):
        if setup not in cache:
            out = tmp_path_factory.mktemp("command-" + setup) / "out"
            cache[setup] = command_results(os.path.join(DATASETS, "sim-" + setup), runnable_methods(), out)
        return cache[setup]
    return records


@pytest.mark.parametrize("setup", SETUPS)
def test_dataset_results_equal_the_command(setup, command_records):
    path = os.path.join(DATASETS, "sim-" + setup)
    ds = handeye.load_dataset(path)
    assert ds.setup == setup
    methods = runnable_methods()
    records = command_records(setup)
    ran = 0
    for m in methods:
        if records[m]["status"] == "not-run":
            # The command records why (reprojection: these datasets have no images); the module raises it.
            with pytest.raises(handeye.Error) as e:
                handeye.calibrate(ds, m)
            assert str(e.value) == "no method can run on this dataset: " + records[m]["message"][len("not run: "):]
            continue
        assert_same(handeye.calibrate(ds, m), records[m], setup)
        ran += 1
    assert ran >= 10


@pytest.mark.parametrize("setup", SETUPS)
def test_array_results_equal_the_command(setup, command_records):
    path = os.path.join(DATASETS, "sim-" + setup)
    ds = handeye.load_dataset(path)
    assert ds.robot_poses.shape == (len(ds.ids), 4, 4)
    assert ds.target_poses.shape == ds.robot_poses.shape
    pose_methods = [m["name"] for m in handeye.methods() if m["input"] == "target poses" and not m["needs_plan"]]
    records = command_records(setup)
    assert set(pose_methods) <= set(records)
    for m in pose_methods:
        r = handeye.calibrate(ds.robot_poses, ds.target_poses, method=m, setup=setup, ids=ds.ids)
        assert_same(r, records[m], setup)


def test_methods_are_the_commands():
    run = command("methods")
    assert run.returncode == 0
    listed = [line for line in run.stdout.splitlines() if line and not line.startswith(" ")]
    assert [m["name"] for m in handeye.methods()] == listed


def test_bad_input_raises_the_commands_message(tmp_path):
    missing = str(tmp_path / "missing")
    with pytest.raises(handeye.Error) as e:
        handeye.load_dataset(missing)
    assert str(e.value) == stderr_message(["calibrate", "--dataset", missing, "--out", str(tmp_path / "o")])
    ds = handeye.load_dataset(os.path.join(DATASETS, "sim-eye-in-hand"))
    with pytest.raises(handeye.Error, match="unknown method 'nope'"):
        handeye.calibrate(ds, "nope")
    assert issubclass(handeye.Error, ValueError)


@pytest.mark.parametrize("setup", SETUPS)
def test_check_equals_the_command(setup, tmp_path):
    path = os.path.join(DATASETS, "sim-" + setup)
    run = command("check", "--dataset", path, "--out", str(tmp_path / "check"))
    assert run.returncode == 0, run.stderr
    with open(tmp_path / "check" / "check.json") as f:
        record = json.load(f)
    record.pop("predicted_sigma")  # the planner's part of check.json, not the convention check
    result = handeye.check(handeye.load_dataset(path))
    assert result["verdict"] == "consistent"
    assert result == record


def inconsistent_dataset(tmp_path):
    # The bundled recording with its robot poses declared inverted: the check contradicts it.
    path = tmp_path / "inverted"
    shutil.copytree(os.path.join(DATASETS, "sim-eye-in-hand"), path, ignore=shutil.ignore_patterns("expected"))
    with open(path / "dataset.yaml", "a") as f:
        f.write("robot_poses:\n  direction: flange_from_base\n")
    return str(path)


def test_a_contradicted_reading_raises_the_commands_message(tmp_path):
    path = inconsistent_dataset(tmp_path)
    expected = stderr_message(["calibrate", "--dataset", path, "--method", "park", "--out", str(tmp_path / "o")])
    assert "stopped before solving" in expected
    ds = handeye.load_dataset(path)
    with pytest.raises(handeye.Error) as e:
        handeye.calibrate(ds, "park")
    # The command's message, with its --no-check spelled as the module's argument.
    # (stderr_message strips the line end the table ends with)
    assert str(e.value).strip() == expected.replace("--no-check", "check=False")
    assert handeye.check(ds)["verdict"] == "inconsistent"
    # As --no-check: the contradicted reading is solved as declared.
    run = command("calibrate", "--dataset", path, "--method", "park", "--no-check", "--out", str(tmp_path / "n"))
    assert run.returncode == 0, run.stderr
    with open(tmp_path / "n" / "park" / "result.json") as f:
        assert_same(handeye.calibrate(ds, "park", check=False), json.load(f), "eye-in-hand")


def test_example_script_runs():
    example = os.path.join(os.path.dirname(DATASETS), "docs", "examples", "calibrate.py")
    run = subprocess.run([sys.executable, example, os.path.join(DATASETS, "sim-eye-in-hand")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "convention check: consistent" in run.stdout
    assert "check on arrays: consistent" in run.stdout
    assert "inverted robot poses: inconsistent ; fix: robot_poses = np.linalg.inv(robot_poses)" in run.stdout
    assert "handeye.Error: robot_poses has 3 poses and target_poses" in run.stdout
