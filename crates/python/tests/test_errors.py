"""Bad input raises ValueError with the command line's message (file, line, field);
numerical failures raise microkin.ConvergenceError, a RuntimeError."""

import struct
import zlib

import numpy as np
import pytest

import microkin
from conftest import cli_error, fixture

THREE = fixture("ctr-three-tube.ron")
TUBE = dict(outer_diameter=2.2e-3, inner_diameter=1.9e-3, youngs_modulus=60e9, poisson_ratio=0.33,
            straight_length=0.10, curved_length=0.06, curvature=8.0)


def broken(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


GOOD = open(THREE).read()
BAD_ROBOTS = {
    "empty.ron": "",
    "syntax.ron": "( tubes: [ (outer_diameter: 1e-3 ",
    "unknown-field.ron": GOOD.replace("rotations:", "rotation_angles:"),
    "bore.ron": GOOD.replace("inner_diameter: 1.9e-3", "inner_diameter: 2.5e-3"),
    "translation.ron": GOOD.replace("translations: [-0.05,", "translations: [0.05,"),
    "type.ron": GOOD.replace("curvature: 8.0", "curvature: \"eight\""),
}


@pytest.mark.parametrize("name", sorted(BAD_ROBOTS))
def test_bad_robot_file_raises_the_cli_message(tmp_path, name):
    path = broken(tmp_path, name, BAD_ROBOTS[name])
    with pytest.raises(ValueError) as err:
        microkin.Robot.from_ron(path)
    assert str(err.value) == cli_error("ctr", "shape", path)
    assert str(err.value).startswith(path)


def test_missing_file_raises_the_cli_message(tmp_path):
    path = str(tmp_path / "absent.ron")
    with pytest.raises(ValueError) as err:
        microkin.Robot.from_ron(path)
    assert str(err.value) == cli_error("ctr", "shape", path)


def test_gravity_without_density_is_located_in_the_file():
    robot = microkin.Robot.from_ron(THREE)
    with pytest.raises(ValueError, match=r"ctr-three-tube.ron:\d+:\d+: tubes\[\d\].density") as err:
        robot.shape(model="loaded", load={"gravity": [0, 0, -9.81]})
    assert str(err.value) == cli_error("ctr", "shape", THREE, "--model", "loaded", "--gravity",
                                       "0,0,-9.81")


@pytest.mark.parametrize("tubes, field", [
    ([{**TUBE, "inner_diameter": 3e-3}], "tubes[0].inner_diameter"),
    ([TUBE, {**TUBE, "colour": 1}], "tubes[1].colour"),
    ([{k: v for k, v in TUBE.items() if k != "curvature"}], "tubes[0].curvature"),
    ([{**TUBE, "youngs_modulus": "stiff"}], "tubes[0].youngs_modulus"),
    ([{**TUBE, "youngs_modulus": float("nan")}], "tubes[0].youngs_modulus"),
    ([], "tubes"),
    ("tubes", "tubes"),
])
def test_bad_tube_dicts_name_the_field(tubes, field):
    with pytest.raises(ValueError, match=f"^{field.replace('[', '.').replace(']', '.')}"):
        microkin.Robot(tubes=tubes)


def test_bad_arguments_name_the_argument():
    robot = microkin.Robot.from_ron(THREE)
    cases = [
        (lambda: robot.shape([0.0, 1.0], [-0.05, -0.07, -0.09]), "^rotations: expected 3 numbers"),
        (lambda: robot.shape([0.0, 1.0, float("nan")]), r"^rotations\[2\]"),
        (lambda: robot.shape(translations=[0.01, -0.07, -0.09]), r"^translations\[0\]"),
        (lambda: robot.shape(model="rigid"), "^model: expected"),
        (lambda: robot.shape(load={"tip_force": [1, 0, 0]}), "^load: .*model=\"loaded\""),
        (lambda: robot.shape(model="loaded", load={"tip_force": [1, 0]}), r"^load\[.tip_force.\]"),
        (lambda: robot.shape(model="loaded", load={"tip_force": [np.inf, 0, 0]}), "^tip_force: expected finite"),
        (lambda: robot.shape(samples=0), "^samples"),
        (lambda: robot.shapes(np.zeros((4, 2)), [-0.05, -0.07, -0.09]), r"^rotations: expected an array of shape \(N, 3\), got shape \(4, 2\)"),
        (lambda: robot.shapes(np.zeros((4, 3)), np.zeros((3, 3)) - 0.1), "^translations: expected 4 rows"),
        (lambda: robot.shapes(np.zeros((2, 3)), [[-0.05, -0.07, -0.09], [0.1, -0.07, -0.09]]), r"^row 1: translations\[0\]"),
        (lambda: robot.ik([0.0, 0.0]), r"^target: expected"),
        (lambda: robot.ik([0.0, 0.0, 0.1], direction=[0, 0, 0]), r"^direction\[0\]"),
        (lambda: robot.workspace(0), "^samples"),
        (lambda: robot.workspace(10, sampler="grid"), "^sampler"),
        (lambda: robot.stability(sweep=100), "S-curve of a two-tube robot"),
    ]
    for call, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            call()


def test_bad_hexapod_inputs(tmp_path):
    good = open(fixture("hexapod-h811.ron")).read()
    path = broken(tmp_path, "geometry.ron", good.replace("stroke: (min: -15.0", "stroke: (min: 25.0"))
    with pytest.raises(ValueError) as err:
        microkin.Hexapod.from_ron(path)
    assert str(err.value) == cli_error("hexapod", "ik", path, "--pose", "0,0,0,0,0,0")
    hexapod = microkin.Hexapod.from_ron(fixture("hexapod-h811.ron"))
    with pytest.raises(ValueError, match="^poses: expected an array of shape"):
        hexapod.ik(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"^poses\[1\]: rz"):
        hexapod.ik([[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, np.nan]])
    with pytest.raises(ValueError, match=r"^legs\[1\]: "):
        hexapod.fk([[0] * 6, [0, 0, np.inf, 0, 0, 0]])
    with pytest.raises(ValueError, match="^resolution"):
        hexapod.workspace(resolution=0.1)


def test_bad_measurements_and_points(tmp_path):
    text = open(fixture("hexapod-calib-measurements.csv")).read().splitlines()
    cells = text[3].split(",")
    cells[8] = "abc"
    text[3] = ",".join(cells)
    path = broken(tmp_path, "meas.csv", "\n".join(text) + "\n")
    nominal = microkin.Hexapod.from_ron(fixture("hexapod-calib-nominal.ron"))
    with pytest.raises(ValueError) as err:
        microkin.calibrate(nominal, path)
    message = cli_error("hexapod", "calibrate", fixture("hexapod-calib-nominal.ron"), path)
    assert str(err.value) == message and ":4:" in message
    with pytest.raises(ValueError, match=r"^measurements\[0, 2\]: expected a finite"):
        microkin.validate(nominal, np.array([[0, 0, np.nan] + [0] * 9]))
    with pytest.raises(ValueError, match="^measurements: expected an array of shape"):
        microkin.validate(nominal, np.zeros((5, 11)))
    points = broken(tmp_path, "points.csv", "x,y\n1,2\n3,oops\n")
    with pytest.raises(ValueError) as err:
        microkin.fit_circle(points)
    assert str(err.value) == cli_error("fit", "circle", points)
    with pytest.raises(ValueError, match="^points: 2 points, at least 3"):
        microkin.fit_circle([[0, 0], [1, 1]])
    with pytest.raises(ValueError, match=r"^points\[1\]: expected finite"):
        microkin.fit_circle([[0, 0], [1, np.nan], [2, 0]])
    with pytest.raises(ValueError, match="^method: expected"):
        microkin.fit_circle([[0, 0], [1, 1], [2, 0]], method="least-squares")
    with pytest.raises(ValueError, match="^sections: expected"):
        microkin.fit_arcs([[0, 0], [1, 1], [2, 0]], sections=0)


def png(path, width, height, grey):
    """A flat grey 8-bit RGB PNG."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\x00" + bytes([grey] * 3 * width) for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows))
                     + chunk(b"IEND", b""))
    return str(path)


def test_numerical_failures_raise_convergence_error(tmp_path):
    assert issubclass(microkin.ConvergenceError, RuntimeError)
    h811 = fixture("hexapod-h811.ron")
    with pytest.raises(microkin.ConvergenceError) as err:
        microkin.Hexapod.from_ron(h811).fk([99, 0, 0, 0, 0, 0])
    assert str(err.value) == cli_error("hexapod", "fk", h811, "--legs", "99,0,0,0,0,0", status=1)
    blank = png(tmp_path / "blank.png", 64, 48, 30)
    with pytest.raises(microkin.ConvergenceError) as err:
        microkin.fit_image(blank)
    assert str(err.value) == cli_error("fit", "image", blank, status=1)
    with pytest.raises(ValueError) as err:
        microkin.fit_image(png(tmp_path / "tiny.png", 4, 4, 30))
    assert "at least 8×8" in str(err.value)
