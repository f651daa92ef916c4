"""Concentric-tube robots: every Robot method against `microkin ctr … --json` on the
bundled fixtures, array shapes and dtypes, and the parallel batch."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import microkin
from conftest import assert_same, cli_json, fixture

THREE = fixture("ctr-three-tube.ron")
LOADED = fixture("ctr-loaded.ron")
SNAPPING = fixture("ctr-snapping.ron")


@pytest.mark.parametrize("name", ["ctr-three-tube.ron", "ctr-two-tube.ron", "ctr-snapping.ron"])
@pytest.mark.parametrize("model", ["bending", "torsion"])
def test_shape_matches_cli(name, model):
    robot = microkin.Robot.from_ron(fixture(name))
    shape = robot.shape(model=model)
    assert_same(shape.to_dict(), cli_json("ctr", "shape", fixture(name), "--model", model))


def test_loaded_shape_matches_cli():
    robot = microkin.Robot.from_ron(LOADED)
    load = {"tip_force": [0.05, 0, 0], "gravity": [0, -9.81, 0]}
    shape = robot.shape(model="loaded", load=load)
    cli = cli_json("ctr", "shape", LOADED, "--model", "loaded", "--tip-force", "0.05,0,0",
                   "--gravity", "0,-9.81,0")
    assert_same(shape.to_dict(), cli)
    assert shape.compliance.shape == (6, 6) and shape.compliance.dtype == np.float64
    assert shape.unloaded_backbone.shape == shape.backbone.shape


def test_shape_arrays_and_samples():
    robot = microkin.Robot.from_ron(THREE)
    shape = robot.shape(samples=7)
    n_sections = len(shape.sections)
    assert shape.backbone.shape == (1 + 7 * n_sections, 3)
    assert shape.backbone.dtype == np.float64
    assert shape.arc_length.shape == (1 + 7 * n_sections,)
    assert shape.backbone_frames.shape == (1 + 7 * n_sections, 4, 4)
    assert shape.tip.shape == (3,) and shape.tip_rotation.shape == (3, 3)
    np.testing.assert_array_equal(shape.tip_frame[:3, 3], shape.tip)
    np.testing.assert_array_equal(shape.tip_frame[:3, :3], shape.tip_rotation)
    # The backbone is a separate integration of the profile: its end agrees to ~1e-10 m.
    np.testing.assert_allclose(shape.backbone[-1], shape.tip, rtol=0, atol=1e-9)
    assert shape.twist.shape == (3,) and shape.tip_angles.shape == (3,)
    assert isinstance(shape.equilibria, int) and shape.stability > 0
    assert_same(shape.to_dict(), cli_json("ctr", "shape", THREE, "--samples", "7"))


def test_robot_from_dicts_equals_file():
    robot = microkin.Robot.from_ron(THREE)
    same = microkin.Robot(tubes=robot.tube_dicts, rotations=[0.0, 2.0, 4.0],
                          translations=[-0.05, -0.07, -0.09])
    assert len(same) == 3
    a, b = robot.shape().to_dict(), same.shape().to_dict()
    np.testing.assert_array_equal(a["backbone"], b["backbone"])
    np.testing.assert_array_equal(a["tip"]["rotation"], b["tip"]["rotation"])


def test_shape_at_other_actuation_equals_cli_batch_row():
    robot = microkin.Robot.from_ron(THREE)
    rows = np.loadtxt(fixture("ctr-three-tube-actuations.csv"), delimiter=",", skiprows=1)
    shape = robot.shape(rows[5, :3], rows[5, 3:])
    cli = cli_json("ctr", "shape", THREE, "--actuations", fixture("ctr-three-tube-actuations.csv"))
    np.testing.assert_allclose(shape.tip, cli["results"][5]["tip"]["position"], rtol=0, atol=1e-9)


@pytest.mark.parametrize("model", ["bending", "torsion"])
def test_batch_matches_cli_actuations(model):
    robot = microkin.Robot.from_ron(THREE)
    path = fixture("ctr-three-tube-actuations.csv")
    rows = np.loadtxt(path, delimiter=",", skiprows=1)
    batch = robot.shapes(rows[:, :3], rows[:, 3:], model=model)
    cli = cli_json("ctr", "shape", THREE, "--actuations", path, "--model", model)
    assert len(batch) == len(rows) == len(cli["results"])
    assert batch.tip.shape == (len(rows), 3) and batch.tip.dtype == np.float64
    assert batch.tip_rotation.shape == (len(rows), 3, 3)
    python = {"model": batch.model, "results": [
        {"tip": {"position": batch.tip[k], "rotation": batch.tip_rotation[k]},
         **({} if batch.stability is None else
            {"stability": batch.stability[k], "equilibria": int(batch.equilibria[k]),
             "rule": batch.rule[k]})}
        for k in range(len(rows))]}
    cli.pop("rules", None)  # the per-rule counts of the run
    assert_same(python, cli)
    if model == "bending":
        assert batch.stability is None and batch.equilibria is None
    else:
        assert batch.stability.dtype == np.float64 and batch.equilibria.dtype == np.int64


def test_batch_of_10000_equals_single_calls():
    """10 000 torsion shapes in one parallel call (runs warm-started where the design test
    says the equilibrium is unique) against 10 000 single calls (each a full equilibrium
    search), the single calls spread over two Python threads (shape() releases the GIL).

    The two-tube fixture: snap-free (λ < λ*), so rows are warm-started and the comparison
    is warm start against full search (ctr-three-tube.ron is not snap-free since main's
    pair-test fix, so its rows all get the full search)."""
    robot = microkin.Robot.from_ron(fixture("ctr-two-tube.ron"))
    assert robot.stability()["snap_free"]
    rng = np.random.default_rng(16)
    n = 10_000
    rotations = rng.uniform(0.0, 2 * np.pi, size=(n, 2))
    translations = np.array([-0.02, -0.025])
    batch = robot.shapes(rotations, translations)
    assert batch.tip.shape == (n, 3) and batch.stability.shape == (n,)
    with ThreadPoolExecutor(2) as pool:
        singles = list(pool.map(lambda r: robot.shape(r, translations, samples=1), rotations,
                                chunksize=256))
    tips = np.array([s.tip for s in singles])
    rotation = np.array([s.tip_rotation for s in singles])
    stability = np.array([s.stability for s in singles])
    # The same equilibrium, to the solvers' tolerance (measured: 7e-12 m, S to 5e-10).
    np.testing.assert_allclose(batch.tip, tips, rtol=0, atol=1e-10)
    np.testing.assert_allclose(batch.tip_rotation, rotation, rtol=0, atol=1e-8)
    np.testing.assert_allclose(batch.stability, stability, rtol=1e-7)
    assert np.all(np.array([s.equilibria for s in singles]) == 1)


def test_batch_broadcasts_one_row():
    robot = microkin.Robot.from_ron(THREE)
    batch = robot.shapes([[0.0, 2.0, 4.0]] * 3, [-0.05, -0.07, -0.09])
    np.testing.assert_allclose(batch.tip, np.tile(robot.shape().tip, (3, 1)), atol=1e-9)


@pytest.mark.parametrize("model", ["bending", "torsion"])
def test_jacobian_matches_cli(model):
    robot = microkin.Robot.from_ron(THREE)
    j = robot.jacobian(model=model)
    assert j["jacobian"].shape == (6, 6) and j["precurvature_jacobian"].shape == (6, 3)
    assert_same(j, cli_json("ctr", "jacobian", THREE, "--model", model))


def test_stability_matches_cli(tmp_path):
    robot = microkin.Robot.from_ron(SNAPPING)
    analysis = robot.stability(sweep=360)
    csv = tmp_path / "sweep.csv"
    cli = cli_json("ctr", "stability", SNAPPING, "--sweep-csv", str(csv))
    curve = analysis.pop("curve")
    assert curve.ndim == 2 and curve.shape[1] == 3 and curve.shape[0] == analysis["sweep"]["points"]
    assert_same(analysis, cli)
    assert_same(curve, np.loadtxt(csv, delimiter=",", skiprows=1).tolist())
    assert_same(microkin.Robot.from_ron(THREE).stability(), cli_json("ctr", "stability", THREE))


def test_ik_matches_cli():
    robot = microkin.Robot.from_ron(THREE)
    target = robot.shape(model="bending", rotations=[0.3, 2.2, 3.5]).tip
    result = robot.ik(target, model="bending")
    text = ",".join(repr(float(v)) for v in target)
    assert_same(result, cli_json("ctr", "ik", THREE, "--target", text, "--model", "bending"))
    assert result["reached"] and result["residual"] < 1e-6


def test_workspace_matches_cli():
    robot = microkin.Robot.from_ron(THREE)
    ws = robot.workspace(2000)
    cli = cli_json("ctr", "workspace", THREE, "--samples", "2000")
    cli.pop("resolution")
    cloud = {k: ws.pop(k) for k in ("tips", "depths", "rotations", "translations")}
    assert_same(ws, cli)
    assert cloud["tips"].shape == (2000, 3) and cloud["rotations"].shape == (2000, 3)
    assert np.all(cloud["tips"].min(axis=0) >= np.array([cli["extent"][a][0] for a in "xyz"]))
