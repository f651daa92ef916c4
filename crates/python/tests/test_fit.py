"""Circle, arc-chain and image fits against `microkin fit … --json`: from CSV paths and
from NumPy arrays."""

import numpy as np
import pytest

import microkin
from conftest import SHARED, assert_same, cli_json, fixture

TUBE = fixture("tube-points.csv")
ARC = fixture("arc-points.csv")


def xy(path):
    return np.loadtxt(path, delimiter=",", comments="#", skiprows=2)


@pytest.mark.parametrize("method", ["kasa", "pratt", "taubin", "hyper", "geometric"])
def test_fit_circle_matches_cli(method):
    cli = cli_json("fit", "circle", TUBE, "--method", method)
    assert_same(microkin.fit_circle(TUBE, method=method), cli)
    from_array = microkin.fit_circle(xy(TUBE), method=method)
    assert_same(from_array, cli)


def test_fit_circle_robust_and_scaled():
    cli = cli_json("fit", "circle", ARC, "--robust", "--scale", "0.1", "--flip-y")
    result = microkin.fit_circle(ARC, robust=True, scale=0.1, flip_y=True)
    assert_same(result, cli)
    assert result["outliers"] == cli["outliers"] and len(result["outliers"]) >= 2


def test_fit_circle_in_space(tmp_path):
    t = np.linspace(0.0, 1.2, 30)
    pts = np.column_stack([5 * np.cos(t), 5 * np.sin(t), 0.1 * t])
    path = tmp_path / "space.csv"
    np.savetxt(path, pts, delimiter=",", header="x,y,z", comments="", fmt="%.17g")
    result = microkin.fit_circle(pts)
    assert_same(result, cli_json("fit", "circle", str(path)))
    assert result["normal"].shape == (3,) and result["center"].shape == (3,)


@pytest.mark.parametrize("sections", [None, 1, 2])
def test_fit_arcs_matches_cli(sections):
    args = [] if sections is None else ["--sections", str(sections)]
    cli = cli_json("fit", "arcs", TUBE, *args)
    assert_same(microkin.fit_arcs(TUBE, sections=sections), cli)
    assert_same(microkin.fit_arcs(xy(TUBE), sections=sections), cli)


def test_fit_warning_is_a_python_warning(tmp_path):
    """The command's `warning: …` line (an ill-defined plane) is a UserWarning."""
    t = np.linspace(0.0, 2.0, 30)
    rng = np.random.default_rng(1)
    pts = np.column_stack([np.cos(t), np.sin(t), 0.3 * rng.standard_normal(30)])
    with pytest.warns(UserWarning, match="the plane of the points is ill-defined"):
        microkin.fit_circle(pts)


@pytest.mark.skipif(not (SHARED / "tube-images").exists(), reason="shared real data absent")
def test_fit_image_matches_cli():
    image = str(SHARED / "tube-images" / "tube1.png")
    cli = cli_json("fit", "image", image, "--from", "292,696", "--to", "927,60", "--sections", "2")
    result = microkin.fit_image(image, start=(292, 696), end=(927, 60), sections=2)
    assert_same(result, cli)
    scaled = cli_json("fit", "image", image, "--reference", "588.1,300,817.55,300,5")
    assert_same(microkin.fit_image(image, reference=(588.1, 300, 817.55, 300, 5)), scaled)


def test_fit_arcs_robust_matches_cli():
    cli = cli_json("fit", "arcs", ARC, "--robust", "--scale", "0.1", "--flip-y", "--sections", "2")
    result = microkin.fit_arcs(ARC, sections=2, robust=True, scale=0.1, flip_y=True)
    assert_same(result, cli)
    with pytest.raises(ValueError, match="^min_length"):
        microkin.fit_arcs(ARC, min_length=-1.0)
