"""The export files of `handeye calibrate --export` / `handeye export`, parsed back by python's own
parsers (xml.etree for URDF, ast for the launch file, shlex for the command lines, numpy.loadtxt for
the matrices, json) and rebuilt with URDF's convention written out here: R = Rz(yaw) Ry(pitch)
Rx(roll). Each must give the matrix of result.json to 1e-12, on the bundled datasets (both setups)
and on results whose rotation sits at or next to gimbal lock (pitch = +-90 deg)."""
import ast
import json
import os
import shlex
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

HANDEYE = os.environ["HANDEYE_BIN"]
DATASETS = os.environ["HANDEYE_BUNDLED_DATASETS"]


def rz(a):
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])


def ry(a):
    return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])


def rx(a):
    return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])


def homogeneous(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def from_quaternion(x, y, z, w):
    n = np.sqrt(x * x + y * y + z * z + w * w)  # tf2 normalises
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def from_urdf(path):
    robot = ET.parse(path).getroot()
    joints = robot.findall("joint")
    assert len(joints) == 1 and joints[0].get("type") == "fixed"
    origin = joints[0].find("origin")
    xyz = [float(v) for v in origin.get("xyz").split()]
    roll, pitch, yaw = [float(v) for v in origin.get("rpy").split()]
    parent = joints[0].find("parent").get("link")
    child = joints[0].find("child").get("link")
    return parent, child, homogeneous(rz(yaw) @ ry(pitch) @ rx(roll), xyz)


def from_flags(words):
    """static_transform_publisher's new-style flags, each followed by its value."""
    flags = {words[k]: words[k + 1] for k in range(0, len(words) - 1) if words[k].startswith("--")}
    q = [float(flags[k]) for k in ("--qx", "--qy", "--qz", "--qw")]
    t = [float(flags[k]) for k in ("--x", "--y", "--z")]
    return flags["--frame-id"], flags["--child-frame-id"], homogeneous(from_quaternion(*q), t)


def launch_arguments(path):
    """The `arguments` list of every Node(...) call of the launch file (its syntax tree)."""
    tree = ast.parse(open(path).read())
    lists = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "Node":
            kw = {k.arg: k.value for k in node.keywords}
            assert ast.literal_eval(kw["package"]) == "tf2_ros"
            assert ast.literal_eval(kw["executable"]) == "static_transform_publisher"
            lists.append(ast.literal_eval(kw["arguments"]))
    return lists


def command_lines(path):
    lines = []
    for line in open(path):
        words = shlex.split(line, comments=True)
        if words[:4] == ["ros2", "run", "tf2_ros", "static_transform_publisher"]:
            lines.append([w for w in words[4:] if w != "&"])
    return lines


def result_matrix(result, key):
    return np.array(result[key]["matrix"], dtype=float)


def check_folder(folder, result, setup):
    in_hand = setup == "eye-in-hand"
    keys = ["flange_from_cam", "base_from_target"] if in_hand else ["base_from_cam", "flange_from_target"]
    parents = ["flange", "base"] if in_hand else ["base", "flange"]
    children = ["camera_optical_frame", "calibration_target"]
    expected = [result_matrix(result, k) for k in keys]
    launch = launch_arguments(os.path.join(folder, "static_transforms.launch.py"))
    commands = command_lines(os.path.join(folder, "static_transforms.sh"))
    exported = json.load(open(os.path.join(folder, "transforms.json")))["transforms"]
    assert len(launch) == 2 and len(commands) == 2 and len(exported) == 2
    for k, stem in enumerate(["camera_mount", "target_mount"]):
        parent, child, m = from_urdf(os.path.join(folder, stem + ".urdf"))
        assert (parent, child) == (parents[k], children[k])
        assert np.abs(m - expected[k]).max() < 1e-12
        assert np.abs(np.loadtxt(os.path.join(folder, stem + ".txt")) - expected[k]).max() == 0.0
        for words in (launch[k], commands[k]):
            parent, child, m = from_flags(words)
            assert (parent, child) == (parents[k], children[k])
            assert np.abs(m - expected[k]).max() < 1e-12
        assert np.abs(np.array(exported[k]["matrix"]) - expected[k]).max() == 0.0
        roll, pitch, yaw = exported[k]["urdf_rpy_rad"]
        assert np.abs(rz(yaw) @ ry(pitch) @ rx(roll) - expected[k][:3, :3]).max() < 1e-12


def run(*args):
    done = subprocess.run([HANDEYE, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done


@pytest.mark.parametrize("setup", ["eye-in-hand", "eye-to-hand"])
def test_calibrate_exports_parse_back_to_the_result(tmp_path, setup):
    out = tmp_path / "out"
    run("calibrate", "--dataset", os.path.join(DATASETS, "sim-" + setup), "--out", str(out),
        "--method", "park,opencv-tsai", "--export", "all")
    for method in ("park", "opencv-tsai"):
        result = json.load(open(out / method / "result.json"))
        check_folder(str(out / method), result, setup)


@pytest.fixture(scope="module")
def park_result(tmp_path_factory):
    """park's result folder on the bundled eye-in-hand dataset, calibrated once for the module:
    each test copies it and rewrites its rotations."""
    out = tmp_path_factory.mktemp("park") / "out"
    run("calibrate", "--dataset", os.path.join(DATASETS, "sim-eye-in-hand"), "--out", str(out), "--method", "park")
    return out / "park"


@pytest.mark.parametrize("pitch_offset", [1e-3, 1e-7, 1e-10, 1e-13, 0.0])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_exports_next_to_gimbal_lock(tmp_path, park_result, pitch_offset, sign):
    out = tmp_path / "out"
    shutil.copytree(park_result, out / "park")
    result = json.load(open(out / "park" / "result.json"))
    pitch = sign * (np.pi / 2 - pitch_offset)
    for key, (roll, yaw) in (("flange_from_cam", (0.7, -2.3)), ("base_from_target", (-3.0, 1.2))):
        r = rz(yaw) @ ry(pitch) @ rx(roll)
        u, _, vt = np.linalg.svd(r)  # exactly orthonormal to rounding
        result[key]["matrix"] = homogeneous(u @ vt, result[key]["translation_m"]).tolist()
    with open(out / "park" / "result.json", "w") as f:
        json.dump(result, f)
    run("export", "--result", str(out / "park"), "--out", str(tmp_path / "exported"))
    check_folder(str(tmp_path / "exported"), result, "eye-in-hand")
