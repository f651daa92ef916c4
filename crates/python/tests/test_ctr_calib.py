"""`Robot.calibrate` against `microkin ctr calibrate --json` on the shipped synthetic set,
on synthetic measurements made here, and on bad input."""

import numpy as np
import pytest

import microkin
from conftest import assert_same, cli_error, cli_json, fixture

ROBOT = fixture("ctr-three-tube.ron")
MEASUREMENTS = fixture("ctr-calib-measurements.csv")


def test_calibrate_matches_cli(tmp_path):
    robot = microkin.Robot.from_ron(ROBOT)
    out = tmp_path / "cal.ron"
    cli = cli_json("ctr", "calibrate", ROBOT, MEASUREMENTS, "--model", "bending", "--robust",
                   "--out", str(out))
    report, calibrated = robot.calibrate(MEASUREMENTS, model="bending", robust=True)
    assert_same(report, cli)
    assert report["model"] == "bending" and report["residuals"].shape == (120,)
    # The calibrated Robot is the file `--out` writes.
    written = microkin.Robot.from_ron(str(out))
    assert_same(calibrated.tube_dicts, written.tube_dicts)
    assert np.array_equal(calibrated.rotations, written.rotations)
    assert np.array_equal(calibrated.translations, written.translations)


def test_synthetic_tips_recover_the_true_tubes():
    nominal = microkin.Robot.from_ron(ROBOT)
    tubes = nominal.tube_dicts
    true_tubes = [dict(t) for t in tubes]
    true_tubes[1]["curvature"] *= 1.06
    true_tubes[2]["curvature"] *= 0.95
    true_tubes[2]["youngs_modulus"] *= 1.08
    truth = microkin.Robot(true_tubes)
    table = np.loadtxt(MEASUREMENTS, delimiter=",", skiprows=1)[:60, :6]
    rng = np.random.default_rng(7)
    sigma = 1e-4
    # The tracker frame: a turn of 0.3 rad about x and a shift.
    c, s = np.cos(0.3), np.sin(0.3)
    turn = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    shift = np.array([0.05, -0.02, 0.3])
    tips = np.array([turn @ truth.shape(r[:3], r[3:], model="bending").tip + shift
                     for r in table]) + rng.normal(0.0, sigma, (len(table), 3))
    measurements = np.hstack([table, tips])
    robot = microkin.Robot(tubes, rotations=table[0, :3], translations=table[0, 3:])
    report, calibrated = robot.calibrate(measurements, model="bending")
    assert report["model"] == "bending"
    assert report["rms"] < 1.25 * sigma * np.sqrt(3)
    values = {p["name"]: p for p in report["parameters"]}
    for i in range(3):
        p = values[f"tubes[{i}].curvature"]
        assert abs(p["value"] - true_tubes[i]["curvature"]) < 3 * p["std"], p
    # Only ratios of the moduli are seen: tube 0's is held, the others are relative to it.
    assert values["tubes[0].youngs_modulus"]["std"] is None
    ratio = values["tubes[2].youngs_modulus"]
    assert abs(ratio["value"] - true_tubes[2]["youngs_modulus"]) < 3 * ratio["std"], ratio
    assert any("youngs_modulus" in d for d in report["unidentifiable"])
    assert isinstance(calibrated, microkin.Robot)
    assert calibrated.tube_dicts[1]["curvature"] == values["tubes[1].curvature"]["value"]
    # The calibrated robot predicts the first tip in the base frame.
    tip = turn.T @ (tips[0] - shift)
    assert np.linalg.norm(calibrated.shape(model="bending").tip - tip) < 2e-3


def test_bad_measurements_raise_value_error_naming_the_row():
    robot = microkin.Robot.from_ron(ROBOT)
    table = np.loadtxt(MEASUREMENTS, delimiter=",", skiprows=1)
    bad = table.copy()
    bad[3, 7] = np.nan
    with pytest.raises(ValueError, match=r"measurements\[3, 7\]: expected a finite number"):
        robot.calibrate(bad)
    with pytest.raises(ValueError, match=r"measurements"):
        robot.calibrate(table[:, :8])
    with pytest.raises(ValueError, match="cannot identify"):
        robot.calibrate(table[:3], model="bending")
    with pytest.raises(ValueError, match="model"):
        robot.calibrate(table, model="quadratic")
    with pytest.raises(ValueError, match="free"):
        robot.calibrate(table, free=["stiffness"])
    # Gravity needs every tube's density; the three-tube fixture gives only the first.
    with pytest.raises(ValueError, match="density"):
        robot.calibrate(table, gravity=[0.0, -9.81, 0.0])
    with pytest.raises(ValueError, match="gravity"):
        robot.calibrate(table, model="bending", gravity=[0.0, -9.81, 0.0])


def test_a_bad_csv_row_raises_the_commands_message(tmp_path):
    lines = open(MEASUREMENTS).read().splitlines()
    cells = lines[5].split(",")
    cells[7] = "nan"
    lines[5] = ",".join(cells)
    path = tmp_path / "nan.csv"
    path.write_text("\n".join(lines) + "\n")
    robot = microkin.Robot.from_ron(ROBOT)
    message = cli_error("ctr", "calibrate", ROBOT, str(path))
    assert "nan.csv:6" in message
    with pytest.raises(ValueError) as err:
        robot.calibrate(str(path))
    assert str(err.value) == message
