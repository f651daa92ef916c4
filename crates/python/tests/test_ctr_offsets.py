"""Actuator offsets: a robot file's `rotation_offsets` and `translation_offsets` are added
to every commanded actuation a Robot method takes and subtracted from every actuation it
returns, as `microkin ctr …` does. Checked against the release binary on the calibrated
truth fixture (nonzero offsets), against the same tubes without offsets at the actuation
shifted by hand, and on a file whose offsets are written as zeros."""

import numpy as np
import pytest

import microkin
from conftest import assert_same, cli_json, fixture

TRUTH = fixture("ctr-calib-truth.ron")
THREE = fixture("ctr-three-tube.ron")


def plain(robot):
    """The robot's tubes without offsets (a robot built from tube dicts)."""
    return microkin.Robot(robot.tube_dicts)


def true_actuation(robot, rotations, translations):
    """The commanded actuation shifted by hand: the robot's offsets added."""
    return (np.asarray(rotations) + robot.rotation_offsets,
            np.asarray(translations) + robot.translation_offsets)


def csv_text(rows):
    header = ",".join([f"rotation_{i}" for i in range(3)] + [f"translation_{i}" for i in range(3)])
    return header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"


def test_the_robot_keeps_the_files_commanded_actuation_and_offsets():
    robot = microkin.Robot.from_ron(TRUTH)
    np.testing.assert_array_equal(robot.rotations, [0.0, 2.0, 4.0])
    np.testing.assert_array_equal(robot.translations, [-0.05, -0.07, -0.09])
    np.testing.assert_array_equal(robot.rotation_offsets, [0.054361, 0.036546, -0.019819])
    np.testing.assert_array_equal(robot.translation_offsets, [-0.0010797, -0.0006594, 0.0016075])
    free = plain(robot)
    assert np.all(free.rotation_offsets == 0.0) and np.all(free.translation_offsets == 0.0)


@pytest.mark.parametrize("model", ["bending", "torsion"])
def test_shape_adds_the_offsets_as_the_cli_does(model):
    robot = microkin.Robot.from_ron(TRUTH)
    shape = robot.shape(model=model)
    assert_same(shape.to_dict(), cli_json("ctr", "shape", TRUTH, "--model", model))
    # The same tubes without offsets, at the commanded actuation plus the offsets.
    by_hand = plain(robot).shape(*true_actuation(robot, robot.rotations, robot.translations),
                                 model=model)
    np.testing.assert_array_equal(shape.tip, by_hand.tip)
    np.testing.assert_array_equal(shape.backbone, by_hand.backbone)
    # The offsets matter: without them the tip is millimetres away.
    unshifted = plain(robot).shape(robot.rotations, robot.translations, model=model)
    assert np.linalg.norm(unshifted.tip - shape.tip) > 1e-3


def test_given_actuations_and_batches_add_the_offsets(tmp_path):
    robot = microkin.Robot.from_ron(TRUTH)
    rows = np.loadtxt(fixture("ctr-calib-measurements.csv"), delimiter=",", skiprows=1)[:6, :6]
    path = tmp_path / "commanded.csv"
    path.write_text(csv_text(rows))
    cli = cli_json("ctr", "shape", TRUTH, "--actuations", str(path), "--model", "bending")
    cli_tips = np.array([r["tip"]["position"] for r in cli["results"]])
    batch = robot.shapes(rows[:, :3], rows[:, 3:], model="bending")
    assert_same(batch.tip, cli_tips.tolist())
    for k, row in enumerate(rows):
        single = robot.shape(row[:3], row[3:], model="bending")
        by_hand = plain(robot).shape(*true_actuation(robot, row[:3], row[3:]), model="bending")
        np.testing.assert_array_equal(single.tip, by_hand.tip)
        np.testing.assert_allclose(single.tip, cli_tips[k], rtol=0, atol=1e-12)


@pytest.mark.parametrize("model", ["bending", "torsion"])
def test_ik_returns_the_actuation_to_command(model):
    robot = microkin.Robot.from_ron(TRUTH)
    target = robot.shape(rotations=[0.3, 2.2, 3.5], model=model).tip
    result = robot.ik(target, model=model)
    text = ",".join(repr(float(v)) for v in target)
    assert_same(result, cli_json("ctr", "ik", TRUTH, "--target", text, "--model", model))
    assert result["reached"]
    commanded = (result["rotations"], result["translations"])
    # The returned actuation plus the offsets puts the offset-free tubes' tip on the target.
    tip = plain(robot).shape(*true_actuation(robot, *commanded), model=model).tip
    assert np.linalg.norm(tip - target) < 1e-6
    # ... and so does commanding it to the robot (which adds the offsets itself).
    assert np.linalg.norm(robot.shape(*commanded, model=model).tip - target) < 1e-6


def test_ik_along_targets_returns_the_actuations_to_command():
    robot = microkin.Robot.from_ron(TRUTH)
    targets = np.array([robot.shape(rotations=[0.3, 2.2, a], model="bending").tip
                        for a in (3.3, 3.5, 3.7)])
    result = robot.ik(targets, model="bending")
    assert result["reached"] == 3
    for row, target in zip(result["results"], targets):
        true = true_actuation(robot, row["rotations"], row["translations"])
        tip = plain(robot).shape(*true, model="bending").tip
        assert np.linalg.norm(tip - target) < 1e-6


def test_workspace_reports_the_commanded_actuation_of_each_sample():
    robot = microkin.Robot.from_ron(TRUTH)
    ws = robot.workspace(500, fixed_translations=True)
    cli = cli_json("ctr", "workspace", TRUTH, "--samples", "500", "--fixed-translations")
    cli.pop("resolution")
    cloud = {k: ws.pop(k) for k in ("tips", "depths", "rotations", "translations")}
    assert_same(ws, cli)
    # The translations held are the file's true ones, reported as commanded.
    np.testing.assert_allclose(cloud["translations"], np.tile(robot.translations, (500, 1)),
                               rtol=0, atol=1e-15)
    free = plain(robot)
    for k in range(0, 500, 50):
        true = true_actuation(robot, cloud["rotations"][k], cloud["translations"][k])
        tip = free.shape(*true, model="bending").tip
        np.testing.assert_allclose(tip, cloud["tips"][k], rtol=0, atol=1e-12)


def exactly_equal(a, b, path=""):
    """`a` and `b` (dicts, lists, arrays, numbers) hold the same values, bit for bit."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for key in a:
            exactly_equal(a[key], b[key], f"{path}.{key}")
    elif isinstance(a, (list, tuple)) and a and isinstance(a[0], dict):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b)):
            exactly_equal(x, y, f"{path}[{k}]")
    else:
        assert np.array_equal(np.asarray(a), np.asarray(b)), f"{path}: {a} != {b}"


def test_zero_offsets_change_nothing(tmp_path):
    text = open(THREE).read().rstrip()
    assert text.endswith(")")
    zeros = "rotation_offsets: [0.0, 0.0, 0.0], translation_offsets: [0.0, 0.0, 0.0],\n)"
    path = tmp_path / "zero-offsets.ron"
    path.write_text(text[:-1] + zeros)
    robot, zero = microkin.Robot.from_ron(THREE), microkin.Robot.from_ron(str(path))
    exactly_equal(zero.shape().to_dict(), robot.shape().to_dict())
    np.testing.assert_array_equal(zero.shapes([[0.0, 1.0, 2.0]] * 2, zero.translations).tip,
                                  robot.shapes([[0.0, 1.0, 2.0]] * 2, robot.translations).tip)
    target = robot.shape(model="bending", rotations=[0.3, 2.2, 3.5]).tip
    exactly_equal(zero.ik(target, model="bending"), robot.ik(target, model="bending"))
    exactly_equal(zero.workspace(300), robot.workspace(300))
    # And what the CLI prints for the file without offsets, as before.
    cli = cli_json("ctr", "ik", THREE, "--target", ",".join(repr(float(v)) for v in target),
                   "--model", "bending")
    assert_same(zero.ik(target, model="bending"), cli)
