"""Hexapods against `microkin hexapod … --json`: the inverse model vectorised over poses,
the direct model (one reading, a batch, every assembly mode), the Jacobian, the
workspace, calibration (a new Hexapod) and validation, from CSV paths and arrays."""

import numpy as np
import pytest

import microkin
from conftest import SHARED, assert_same, cli_json, fixture

H811 = fixture("hexapod-h811.ron")
BORA = fixture("hexapod-bora.ron")
NOMINAL = fixture("hexapod-calib-nominal.ron")
MEASUREMENTS = fixture("hexapod-calib-measurements.csv")


def test_ik_one_pose_matches_cli():
    hexapod = microkin.Hexapod.from_ron(H811)
    result = hexapod.ik([1, 2, 3, 4, 5, 6])
    assert_same(result, cli_json("hexapod", "ik", H811, "--pose", "1,2,3,4,5,6"))
    assert result["legs"].shape == (6,) and result["legs"].dtype == np.float64


def test_ik_vectorised_matches_cli_poses(tmp_path):
    hexapod = microkin.Hexapod.from_ron(BORA)
    rng = np.random.default_rng(3)
    poses = np.column_stack([rng.uniform(-20, 20, (50, 3)), rng.uniform(-8, 8, (50, 3))])
    poses[:, 2] += hexapod.home[2]
    path = tmp_path / "poses.csv"
    np.savetxt(path, poses, delimiter=",", header="tx,ty,tz,rx,ry,rz", comments="", fmt="%.17g")
    cli = cli_json("hexapod", "ik", BORA, "--poses", str(path))
    result = hexapod.ik(poses)
    for key in ("legs", "lengths", "base_joint_angles", "platform_joint_angles"):
        assert result[key].shape == (50, 6) and result[key].dtype == np.float64
        assert_same(result[key], [r[key] for r in cli["results"]])
    assert result["within_limits"].dtype == np.bool_
    assert result["within_limits"].tolist() == [r["within_limits"] for r in cli["results"]]
    assert_same(result["violations"], [r["violations"] for r in cli["results"]])


def test_fk_matches_cli(tmp_path):
    hexapod = microkin.Hexapod.from_ron(H811)
    legs = "2,1,0.5,-1,0,1"
    assert_same(hexapod.fk([2, 1, 0.5, -1, 0, 1]), cli_json("hexapod", "fk", H811, "--legs", legs))
    guessed = hexapod.fk([2, 1, 0.5, -1, 0, 1], guess=[0, 0, 0, 0, 0, 0])
    assert_same(guessed, cli_json("hexapod", "fk", H811, "--legs", legs, "--guess", "0,0,0,0,0,0"))
    every = hexapod.fk_all([2, 1, 0.5, -1, 0, 1])
    cli = cli_json("hexapod", "fk", H811, "--legs", legs, "--all")
    assert every["count"] == cli["count"] and every["poses"].shape == (cli["count"], 6)
    assert_same(every["poses"], [s["pose"] for s in cli["solutions"]])
    assert_same(every["residual"], [s["residual"] for s in cli["solutions"]])
    # A batch of readings: the inverse model of poses, back through the direct model.
    rng = np.random.default_rng(4)
    poses = np.column_stack([rng.uniform(-5, 5, (40, 3)), rng.uniform(-3, 3, (40, 3))])
    readings = hexapod.ik(poses)["legs"]
    path = tmp_path / "readings.csv"
    np.savetxt(path, readings, delimiter=",", header="q1,q2,q3,q4,q5,q6", comments="", fmt="%.17g")
    cli = cli_json("hexapod", "fk", H811, "--legs-file", str(path))
    batch = hexapod.fk(readings)
    assert batch["pose"].shape == (40, 6) and batch["iterations"].dtype == np.int64
    assert_same(batch["pose"], [r["pose"] for r in cli["results"]])
    np.testing.assert_allclose(batch["pose"], poses, atol=1e-9)


def test_jacobian_and_workspace_match_cli():
    hexapod = microkin.Hexapod.from_ron(H811)
    j = hexapod.jacobian([1, 2, 3, 4, 5, 6])
    assert j["jacobian"].shape == (6, 6)
    assert_same(j, cli_json("hexapod", "jacobian", H811, "--pose", "1,2,3,4,5,6"))
    ws = hexapod.workspace(resolution=15.0)
    slices = ws.pop("xy_slice"), ws.pop("xz_slice")
    assert all(s.ndim == 2 and s.shape[1] == 2 for s in slices)
    assert_same(ws, cli_json("hexapod", "workspace", H811, "--resolution", "15"))


@pytest.mark.parametrize("robust", [False, True])
def test_calibrate_matches_cli(tmp_path, robust):
    nominal = microkin.Hexapod.from_ron(NOMINAL)
    out = tmp_path / "cal.ron"
    flags = ["--robust"] if robust else []
    cli = cli_json("hexapod", "calibrate", NOMINAL, MEASUREMENTS, *flags, "--out", str(out))
    report, calibrated = microkin.calibrate(nominal, MEASUREMENTS, robust=robust)
    assert_same(report, cli)
    assert isinstance(calibrated, microkin.Hexapod)
    # The new Hexapod is the geometry `--out` writes.
    assert_same(microkin.validate(calibrated, MEASUREMENTS),
                cli_json("hexapod", "validate", str(out), MEASUREMENTS))
    # Measurements as an (N, 12) array give the same calibration.
    table = np.loadtxt(MEASUREMENTS, delimiter=",", skiprows=1)[:, 1:]
    from_array, _ = microkin.calibrate(nominal, table, robust=robust)
    assert_same(from_array, cli)
    assert len(report["legs"]) == 6 and report["legs"][0]["residuals"].shape == (len(table),)


@pytest.mark.skipif(not (SHARED / "bora-hexapod").exists(), reason="shared real data absent")
def test_calibrate_real_bora_data(tmp_path):
    data = str(SHARED / "bora-hexapod" / "measurements.csv")
    nominal = microkin.Hexapod.from_ron(BORA)
    report, calibrated = microkin.calibrate(nominal, data)
    assert_same(report, cli_json("hexapod", "calibrate", BORA, data, "--robust"))
    assert report["rms_after"] < report["rms_before"]
    assert_same(microkin.validate(nominal, data), cli_json("hexapod", "validate", BORA, data))
