"""Shared helpers: the repository's fixtures, the release CLI run with ``--json``, and a
recursive comparison of a Python result with the CLI's JSON at 1e-12."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"
SHARED = ROOT.parent / "shared" / "data"
BINARY = pathlib.Path(os.environ.get("MICROKIN_BIN", ROOT / "target" / "release" / "microkin"))


def fixture(name: str) -> str:
    """The path of a bundled fixture, as a string (messages name it as given)."""
    return str(FIXTURES / name)


def run_cli(*args: str, status: int = 0):
    """Runs the release binary; returns its JSON (status 0) or its stderr message."""
    if not BINARY.exists():
        pytest.fail(f"{BINARY} not found: build it with `cargo build --release` (or set MICROKIN_BIN)")
    proc = subprocess.run([str(BINARY), *args], capture_output=True, text=True, check=False)
    assert proc.returncode == status, (proc.returncode, proc.stderr)
    if status == 0:
        return json.loads(proc.stdout)
    message = proc.stderr.strip().splitlines()[-1]
    assert message.startswith("error: ")
    return message[len("error: "):]


def cli_json(*args: str):
    """`microkin ARGS --json`."""
    return run_cli(*args, "--json")


def cli_error(*args: str, status: int = 2) -> str:
    """The message `microkin ARGS` prints after `error: `, checking its exit status."""
    return run_cli(*args, status=status)


def assert_same(python, cli, path: str = "", tol: float = 1e-12, subset: bool = False):
    """`python` (dicts, lists, NumPy arrays, numbers) equals the CLI's JSON value `cli` to
    `tol` relative to max(1, |value|); with `subset`, Python may hold extra keys."""
    if isinstance(cli, dict):
        assert isinstance(python, dict), f"{path}: expected a dict, got {type(python)}"
        missing = set(cli) - set(python)
        assert not missing, f"{path}: keys {missing} missing"
        if not subset:
            extra = set(python) - set(cli)
            assert not extra, f"{path}: extra keys {extra}"
        for key, value in cli.items():
            assert_same(python[key], value, f"{path}.{key}", tol, subset)
    elif isinstance(cli, list) and (not cli or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in np.ravel(np.array(cli, dtype=object)))):
        assert len(python) == len(cli), f"{path}: {len(python)} items, expected {len(cli)}"
        for k, (a, b) in enumerate(zip(python, cli)):
            assert_same(a, b, f"{path}[{k}]", tol, subset)
    elif isinstance(cli, list):
        expected = np.asarray(cli, dtype=float)
        got = np.asarray(python, dtype=float)
        assert got.shape == expected.shape, f"{path}: shape {got.shape}, expected {expected.shape}"
        bound = tol * np.maximum(1.0, np.abs(expected))
        assert np.all(np.abs(got - expected) <= bound), f"{path}: {got} != {expected}"
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert python == cli, f"{path}: {python!r} != {cli!r}"
    else:
        assert isinstance(python, (int, float, np.floating, np.integer)), f"{path}: {python!r}"
        assert abs(python - cli) <= tol * max(1.0, abs(cli)), f"{path}: {python} != {cli}"
