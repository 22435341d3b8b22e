"""calibrate() and check() of the Python module on numpy arrays, against the command:
- the point methods on fixed-point arrays (points=, point_ids=, or target= with the target poses)
  give exactly the numbers of `handeye calibrate` on the bundled datasets, and on the same arrays
  written as points_<i>.txt files; the reprojection method on corner-pixel arrays (pixels=,
  camera=, target=) those of the command on rendered images;
- check() on arrays gives the record of `handeye check` on a dataset holding the same numbers (a
  robot_poses table of 4x4 row-major matrices), consistent or not, and calibrate() on arrays stops
  on a contradicted reading with the command's message;
- every bad input raises handeye.Error: with the command's message where the command meets the
  same fault (unknown method, wrong setup, too few samples), else naming the array, the index and
  the sample as the command names the file, the line and the sample."""
import json
import os
import re
import shutil

import numpy as np
import pytest

import handeye
from command_support import DATASETS, SETUPS, assert_same, command, command_results, stderr_message


def bundled(setup):
    return os.path.join(DATASETS, "sim-" + setup)


def point_methods():
    return [m["name"] for m in handeye.methods() if m["input"] == "fixed points" and not m["needs_plan"]]


def copy_dataset(setup, path, keep=None):
    """The bundled recording without its expected results (and only the samples `keep`)."""
    shutil.copytree(bundled(setup), path, ignore=shutil.ignore_patterns("expected"))
    if keep is not None:
        for name in os.listdir(path):
            m = re.fullmatch(r"pose_(?:fPe|cPo)_(\d+)\.yaml", name)
            if m and m.group(1) not in keep:
                os.remove(os.path.join(path, name))
    return str(path)


@pytest.mark.parametrize("setup", SETUPS)
def test_point_arrays_equal_the_command(setup, tmp_path):
    ds = handeye.load_dataset(bundled(setup))
    fp = ds.fixed_points
    assert len(fp["points"]) == len(fp["ids"]) == len(ds.ids) and fp["points"][0].shape == (54, 3)
    assert fp["focal_px"] == 600.0  # camera.xml's fx, which the command gives the noise model
    methods = point_methods()
    assert {"yang2025", "method-b", "method-a", "closed-loop"} <= set(methods)
    records = command_results(bundled(setup), methods, tmp_path / "out")
    for m in methods:
        assert records[m]["usable"], records[m]["message"]
        # The arrays of the loaded dataset: the points, their ids, the robot and target poses.
        assert_same(handeye.calibrate(**fp, method=m, setup=setup), records[m], setup)
        # The target poses and the target model: the points come from the poses as in the command.
        r = handeye.calibrate(ds.robot_poses, ds.target_poses, target=ds.target, method=m, setup=setup,
                              ids=ds.ids, focal_px=fp["focal_px"])
        assert_same(r, records[m], setup)
    # One n x k x 3 array, the ids by default the rows (every corner of the board in every view).
    assert all(np.array_equal(i, np.arange(54)) for i in fp["point_ids"])
    r = handeye.calibrate(fp["robot_poses"], fp["target_poses"], points=np.stack(fp["points"]), method="closed-loop",
                          setup=setup, focal_px=fp["focal_px"])
    assert_same(r, records["closed-loop"], setup)


def test_corner_pixel_arrays_equal_the_command(tmp_path):
    # Rendered images (no bundled dataset has images): the command detects the corners, the module
    # gets the same pixels from the loaded dataset and runs reprojection on them as arrays.
    path = str(tmp_path / "images")
    run = command("simulate", "--out", path, "--samples", "8", "--images", "--seed", "3")
    assert run.returncode == 0, run.stderr
    records = command_results(path, ["reprojection", "closed-loop", "park"], tmp_path / "out")
    ds = handeye.load_dataset(path)
    cp = ds.corner_pixels
    assert len(cp["pixels"]) == 8 and cp["pixels"][0].shape == (54, 2) and "pixel_ids" not in cp
    assert cp["target"] == ds.target and cp["camera"]["fx"] > 0
    assert records["reprojection"]["usable"]
    assert_same(handeye.calibrate(ds, "reprojection"), records["reprojection"], "eye-in-hand")
    assert_same(handeye.calibrate(**cp, method="reprojection"), records["reprojection"], "eye-in-hand")
    # One n x k x 2 array, and the ids spelled out (every point, model order): the same.
    assert_same(handeye.calibrate(**{**cp, "pixels": np.stack(cp["pixels"])}, method="reprojection"), records["reprojection"],
                "eye-in-hand")
    ids = [np.arange(54)] * 8
    assert_same(handeye.calibrate(**cp, pixel_ids=ids, method="reprojection"), records["reprojection"], "eye-in-hand")
    # The camera's fx is the point methods' focal length, as the command takes it.
    fp = ds.fixed_points
    assert fp["focal_px"] == cp["camera"]["fx"]
    assert_same(handeye.calibrate(**fp, method="closed-loop"), records["closed-loop"], "eye-in-hand")
    assert_same(handeye.calibrate(cp["robot_poses"], cp["target_poses"], method="park"), records["park"], "eye-in-hand")
    # Bad corner input: what is missing, the shapes, and the solver's own check of the values.
    robot, target, px, cam = cp["robot_poses"], cp["target_poses"], cp["pixels"], cp["camera"]
    kw = dict(camera=cam, target=cp["target"], method="reprojection")
    raises(r"pixels need target_poses", robot, pixels=px, **kw)
    raises(r"pixels need target=", robot, target, pixels=px, camera=cam, method="reprojection")
    raises(r"pixels need camera=", robot, target, pixels=px, target=cp["target"], method="reprojection")
    raises(r"pixel_ids without pixels", robot, target, pixel_ids=ids, method="reprojection")
    raises(r"^no method can run on this dataset: no corner pixels given \(pixels=, with camera= and target=\)$", robot, target,
           method="reprojection")
    raises(r"pixels has 7 entries for 8 robot poses: one k x 2 array per sample", robot, target, pixels=px[:7], **kw)
    raises(r"pixels\[2\] \(sample 3\): expected a k x 2 array \(u v, pixels\), got shape \(54, 3\)", robot, target,
           pixels=px[:2] + [np.zeros((54, 3))] + px[3:], **kw)
    raises(r"camera: unknown key 'f' \(fx, fy, cx, cy, width, height, distortion\)", robot, target, pixels=px,
           **{**kw, "camera": {**cam, "f": 1.0}})
    raises(r"camera: missing 'cy'", robot, target, pixels=px, **{**kw, "camera": {k: v for k, v in cam.items() if k != "cy"}})
    raises(r"camera\['distortion'\]: expected up to 5 numbers", robot, target, pixels=px,
           **{**kw, "camera": {**cam, "distortion": [0.0] * 6}})
    raises(r"^no method produced a calibration: camera intrinsics: focal lengths must be positive", robot, target, pixels=px,
           **{**kw, "camera": {**cam, "fx": -1.0}})
    bad = [p.copy() for p in px]
    bad[4][10, 1] = np.nan
    raises(r"^no method produced a calibration: sample 5: corner 10 has a non-finite pixel", robot, target, pixels=bad, **kw)
    raises(r"^no method produced a calibration: sample 1: 53 corner pixels for 54 model points", robot, target,
           pixels=[px[0][:53]] + px[1:], **kw)
    twice = [np.arange(54)] * 8
    twice[6] = np.r_[np.arange(53), 3]
    raises(r"^no method produced a calibration: sample 7: point id 3 is not a model point or is given twice", robot, target,
           pixels=px, pixel_ids=twice, **kw)
    raises(r"pixel_ids\[1\]\[0\] \(sample 2\): point id -1.0 is not a non-negative integer", robot, target, pixels=px,
           pixel_ids=[ids[0], np.r_[-1, np.arange(1, 54)]] + ids[2:], **kw)


def write_point_files(path, fp, scale=1.0, edit=None):
    """points_<id>.txt of every sample from the arrays, at full precision (repr reads back exactly);
    `edit(id, rows)` may change a sample's rows."""
    for sid, pts, ids in zip(fp["ids"], fp["points"], fp["point_ids"]):
        rows = [[str(int(i))] + [repr(float(x) * scale) for x in p] for i, p in zip(ids, pts)]
        if edit:
            rows = edit(sid, rows)
        with open(os.path.join(path, f"points_{sid}.txt"), "w") as f:
            f.write("# id X Y Z\n" + "".join(" ".join(r) + "\n" for r in rows))


def point_file_dataset(tmp_path, name="points", **kw):
    """sim-eye-in-hand with its board corners as point files and no target poses: the point methods
    read the files, as on a depth camera's recording."""
    fp = handeye.load_dataset(bundled("eye-in-hand")).fixed_points
    path = copy_dataset("eye-in-hand", tmp_path / name)
    for f in os.listdir(path):
        if f.startswith("pose_cPo_"):
            os.remove(os.path.join(path, f))
    write_point_files(path, fp, **kw)
    return path, fp


def test_point_arrays_equal_the_command_on_point_files(tmp_path):
    path, fp = point_file_dataset(tmp_path)
    methods = [m for m in point_methods() if m != "method-a"]  # method-a needs target poses too
    records = command_results(path, methods, tmp_path / "out")
    arrays = {k: fp[k] for k in ("ids", "robot_poses", "points", "point_ids", "focal_px")}
    for m in methods:
        assert records[m]["usable"], records[m]["message"]
        assert_same(handeye.calibrate(**arrays, method=m), records[m], "eye-in-hand")
    # Without target poses method-a cannot run, and says why as the command does.
    with pytest.raises(handeye.Error) as e:
        handeye.calibrate(**arrays, method="method-a")
    assert "needs target poses (cam_from_target) in every sample besides the points" in str(e.value)


def matrix_table_dataset(setup, path, robot_poses):
    """The bundled recording with its robot poses replaced by a table of 4x4 row-major matrices
    (full precision) and its target poses (theta-u, as written) moved into a table."""
    path = copy_dataset(setup, path)
    target_rows = []
    for name in sorted(os.listdir(path), key=lambda n: int(re.sub(r"\D", "", n) or 0)):
        if re.fullmatch(r"pose_fPe_\d+\.yaml", name):
            os.remove(os.path.join(path, name))
        elif re.fullmatch(r"pose_cPo_\d+\.yaml", name):
            with open(os.path.join(path, name)) as f:
                target_rows.append(" ".join(v.strip() for v in re.findall(r"-\s*\[([^\]]+)\]", f.read())))
            os.remove(os.path.join(path, name))
    with open(os.path.join(path, "robot.txt"), "w") as f:
        f.write("".join(" ".join(repr(float(x)) for x in T.ravel()) + "\n" for T in robot_poses))
    with open(os.path.join(path, "target.txt"), "w") as f:
        f.write("\n".join(target_rows) + "\n")
    with open(os.path.join(path, "dataset.yaml"), "a") as f:
        f.write("robot_poses:\n  table: robot.txt\n  rotation: matrix\n  matrix: 4x4\n  matrix_order: row-major\n"
                "target_poses:\n  table: target.txt\n  rotation: rotation-vector\n")
    return path


def command_check(path, out):
    run = command("check", "--dataset", path, "--out", str(out))
    with open(os.path.join(out, "check.json")) as f:
        record = json.load(f)
    record.pop("predicted_sigma")  # the planner's part of check.json, not the convention check
    return run, record


@pytest.mark.parametrize("setup", SETUPS)
def test_check_on_arrays_equals_the_command(setup, tmp_path):
    ds = handeye.load_dataset(bundled(setup))
    # The target poses read from the table are those of the pose_cPo files (the same values).
    path = matrix_table_dataset(setup, tmp_path / "table", ds.robot_poses)
    np.testing.assert_array_equal(handeye.load_dataset(path).target_poses, ds.target_poses)
    run, record = command_check(path, tmp_path / "check")
    assert run.returncode == 0, run.stderr
    result = handeye.check(ds.robot_poses, ds.target_poses, setup=setup, ids=ds.ids)
    assert result["verdict"] == "consistent"
    assert result["declared"]["source"] == "the robot_poses array"
    record["declared"]["source"] = result["declared"]["source"]
    assert result == record


def test_contradicted_arrays_raise_the_commands_message(tmp_path):
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    inverted = np.linalg.inv(ds.robot_poses)
    path = matrix_table_dataset("eye-in-hand", tmp_path / "inverted", inverted)
    run, record = command_check(path, tmp_path / "check")
    assert run.returncode == 2
    result = handeye.check(inverted, ds.target_poses, ids=ds.ids)
    assert result["verdict"] == "inconsistent"
    assert result["candidates"][0]["candidate"] == "matrix 4x4 row-major, m, inverted"
    # The same record, with the fix said for arrays instead of as dataset.yaml lines.
    assert "robot_poses = np.linalg.inv(robot_poses)" in result["fix"]
    assert "dataset.yaml" in record["fix"]
    source = record["declared"]["source"]
    record["declared"]["source"] = result["declared"]["source"]
    assert {k: v for k, v in result.items() if k != "fix"} == {k: v for k, v in record.items() if k != "fix"}
    # calibrate stops before solving, with the command's table and the array fix in place of its own.
    expected = stderr_message(["calibrate", "--dataset", path, "--method", "park", "--out", str(tmp_path / "o")])
    with pytest.raises(handeye.Error) as e:
        handeye.calibrate(inverted, ds.target_poses, method="park", ids=ds.ids)
    message = str(e.value)
    command_text = expected.replace("--no-check", "check=False").replace(source, "the robot_poses array")
    assert message.startswith(command_text[:command_text.index("write in dataset.yaml")])
    assert message.strip().endswith(result["fix"].strip())
    # check=False: solved as declared, as --no-check does.
    assert handeye.calibrate(inverted, ds.target_poses, method="park", check=False).usable


def test_the_array_fix_is_right():
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    # Transposed and in mm: the fix, run, gives back arrays the check finds consistent.
    wrong = ds.robot_poses.copy()
    wrong[:, :3, 3] *= 1000.0
    wrong = wrong.transpose(0, 2, 1)
    result = handeye.check(wrong, ds.target_poses)
    assert result["verdict"] == "inconsistent"
    assert result["candidates"][0]["candidate"] == "matrix 4x4 column-major, mm"
    code = [line.strip() for line in result["fix"].splitlines() if line.startswith("  robot_poses")]
    scope = {"robot_poses": wrong, "np": np}
    for line in code:
        exec(line, scope)
    np.testing.assert_allclose(scope["robot_poses"], ds.robot_poses, rtol=0, atol=1e-12)
    assert handeye.check(scope["robot_poses"], ds.target_poses)["verdict"] == "consistent"


def test_check_on_point_arrays():
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    fp = ds.fixed_points
    # Without target poses the check rebuilds the camera motion from the points (rigid alignment).
    ok = handeye.check(fp["robot_poses"], points=fp["points"], point_ids=fp["point_ids"], ids=fp["ids"])
    assert ok["verdict"] == "consistent"
    bad = handeye.check(np.linalg.inv(fp["robot_poses"]), points=fp["points"], point_ids=fp["point_ids"])
    assert bad["verdict"] == "inconsistent"
    assert bad["candidates"][0]["candidate"] == "matrix 4x4 row-major, m, inverted"
    # Too few samples to check: not run, with the reason, as check.json records it.
    few = handeye.check(ds.robot_poses[:2], ds.target_poses[:2])
    assert few["ran"] is False and few["not_run"]


def last_line(text):
    return text.strip().splitlines()[-1]


def test_bad_input_raises_the_commands_message(tmp_path):
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    robot, target, fp = ds.robot_poses, ds.target_poses, ds.fixed_points
    out = str(tmp_path / "o")
    # Unknown method: the command's message, without its "(or 'all')" (calibrate() runs one method).
    expected = stderr_message(["calibrate", "--dataset", bundled("eye-in-hand"), "--method", "nope", "--out", out])
    for call in (lambda: handeye.calibrate(robot, target, method="nope"), lambda: handeye.calibrate(ds, "nope")):
        with pytest.raises(handeye.Error) as e:
            call()
        assert str(e.value) == expected.replace(" (or 'all')", "")
    # Wrong setup: the command's message with --setup spelled setup.
    expected = stderr_message(["calibrate", "--dataset", bundled("eye-in-hand"), "--setup", "eye-on-hand", "--out", out])
    for call in (lambda: handeye.calibrate(robot, target, setup="eye-on-hand"),
                 lambda: handeye.check(robot, target, setup="eye-on-hand"),
                 lambda: handeye.load_dataset(bundled("eye-in-hand"), setup="eye-on-hand")):
        with pytest.raises(handeye.Error) as e:
            call()
        assert str(e.value) == expected.replace("--setup", "setup")
    # A board that is none: the command's message with --board spelled board.
    expected = stderr_message(["calibrate", "--dataset", bundled("eye-in-hand"), "--board", "2x6", "--out", out])
    with pytest.raises(handeye.Error) as e:
        handeye.load_dataset(bundled("eye-in-hand"), board="2x6")
    assert str(e.value) == expected.replace("--board", "board")
    # Too few samples, for a pose method and a point method: the command's last line (its head
    # lines describe the dataset, which arrays do not have).
    two = copy_dataset("eye-in-hand", tmp_path / "two", keep={"1", "2"})
    for method, arrays in (("park", dict(target_poses=target[:2])),
                           ("closed-loop", dict(points=fp["points"][:2], point_ids=fp["point_ids"][:2]))):
        expected = stderr_message(["calibrate", "--dataset", two, "--method", method, "--out", out])
        with pytest.raises(handeye.Error) as e:
            handeye.calibrate(robot[:2], **arrays, method=method)
        assert str(e.value) == last_line(expected)
    # A point method without points, a pose method without target poses: what is missing.
    with pytest.raises(handeye.Error, match=r"needs fixed-point observations: no points given \(points=, or target="):
        handeye.calibrate(robot, target, method="closed-loop")
    with pytest.raises(handeye.Error, match=r"needs target poses \(cam_from_target\): no target poses given"):
        handeye.calibrate(robot, points=fp["points"], method="park")


def raises(match, *args, **kwargs):
    with pytest.raises(handeye.Error, match=match):
        handeye.calibrate(*args, **kwargs)


def test_bad_pose_arrays_name_the_array_and_the_sample():
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    robot, target = ds.robot_poses.copy(), ds.target_poses.copy()
    raises(r"robot_poses: expected an n x 4 x 4 array of homogeneous transforms, got shape \(20, 3, 4\)", robot[:, :3, :], target)
    raises(r"target_poses: expected an n x 4 x 4 .* got shape \(4, 4\)", robot, target[0])
    raises(r"robot_poses has 8 poses and target_poses 7: one of each per sample", robot[:8], target[:7])
    raises(r"ids has 3 entries for 20 samples", robot, target, ids=["a", "b", "c"])
    bad = robot.copy()
    bad[2, 0, 1] = np.nan
    raises(r"robot_poses\[2\] \(sample 3\): entry \[0, 1\] is NaN", bad, target)
    bad = target.copy()
    bad[4, 1, 3] = np.inf
    raises(r"target_poses\[4\] \(sample x5\): entry \[1, 3\] is infinite", robot, bad, ids=[f"x{i + 1}" for i in range(20)])
    bad = target.copy()
    bad[3, 3, 0] = 0.5
    raises(r"target_poses\[3\] \(sample 4\): the last row must be 0 0 0 1", robot, bad)
    # A rotation that is not one: the library's input check, as the command reports it (sample 2).
    bad = robot.copy()
    bad[1, :3, :3] *= 1.01
    raises(r"^no method produced a calibration: sample 2: robot pose base_from_flange .*orthonormal", bad, target, method="park")
    raises(r"^no method produced a calibration: sample 2: robot pose", bad, points=ds.fixed_points["points"], method="closed-loop")
    raises(r"focal_px must be positive", robot, target, focal_px=0.0)
    raises(r"target: ", robot, target, target="chessboard:9x", method="closed-loop")


def test_bad_point_arrays_name_the_array_and_the_sample(tmp_path):
    ds = handeye.load_dataset(bundled("eye-in-hand"))
    robot, fp = ds.robot_poses, ds.fixed_points
    pts, ids = [p.copy() for p in fp["points"]], [i.copy() for i in fp["point_ids"]]

    def with_points(k, p=None, i=None):
        pp, ii = list(pts), list(ids)
        if p is not None:
            pp[k] = p
        if i is not None:
            ii[k] = i
        return dict(points=pp, point_ids=ii, method="closed-loop")

    raises(r"points has 19 entries for 20 robot poses: one k x 3 array per sample", robot, points=pts[:19], method="closed-loop")
    raises(r"point_ids has 2 entries for 20 samples", robot, points=pts, point_ids=ids[:2], method="closed-loop")
    raises(r"point_ids without points", robot, point_ids=ids, method="closed-loop")
    raises(r"points\[3\] \(sample 4\): expected a k x 3 array .* got shape \(54, 4\)", robot, **with_points(3, p=np.zeros((54, 4))))
    raises(r"points\[3\] \(sample 4\): no points: a sample needs at least one row x y z", robot, **with_points(3, p=np.zeros((0, 3)), i=np.zeros(0)))
    raises(r"point_ids\[3\] \(sample 4\): expected 54 ids .* got shape \(53,\)", robot, **with_points(3, i=ids[3][:53]))
    p = pts[5].copy()
    p[7, 2] = np.nan
    raises(r"points\[5\] \(sample 6\): entry \[7, 2\] is NaN", robot, **with_points(5, p=p))
    i = ids[5].astype(float)
    i[4] = 2.5
    raises(r"point_ids\[5\]\[4\] \(sample 6\): point id 2.5 is not a non-negative integer", robot, **with_points(5, i=i))
    i = ids[5].copy()
    i[4] = -1
    raises(r"point_ids\[5\]\[4\] \(sample 6\): point id -1 is not a non-negative integer", robot, **with_points(5, i=i))
    i = ids[5].copy()
    i[9] = i[2]
    raises(r"point_ids\[5\]\[9\] \(sample 6\): point id 2 already given in row 2", robot, **with_points(5, i=i))
    # The unit check of points_<i>.txt: the command's sentence, with the array named for the file.
    path, _ = point_file_dataset(tmp_path, "mm", scale=1000.0)
    expected = stderr_message(["calibrate", "--dataset", path, "--method", "closed-loop", "--out", str(tmp_path / "o")])
    assert "points_1.txt (sample 1): line 2: point 0 is 354.2 m from the camera, more than any depth sensor measures (20 m)" in expected
    raises(r"^points\[0\] \(sample 1\): row 0: point 0 is 354.2 m from the camera, more than any depth sensor measures \(20 m\): "
           r"the points are read as m; if they are in mm, divide them by 1000$", robot, points=[p * 1000 for p in pts], method="closed-loop")
    raises(r"points\[0\] \(sample 1\): every point is within 0.\d+ mm of the camera centre, which no depth sensor measures: "
           r"the points are read as m$", robot,
           points=[p / 1000 for p in pts], method="closed-loop")
