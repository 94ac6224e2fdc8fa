"""Shared fixtures: the shipped robots and the release command line, whose output the package must match.

The command line is `target/release/flexrobot` of this checkout (built by .ci/run), or FLEXROBOT_CLI.
"""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
ROBOTS = REPO / "robots"
SHIPPED = sorted(p.name for p in ROBOTS.glob("*.urdf"))


def cli_path() -> pathlib.Path:
    """The flexrobot binary the tests compare with."""
    given = os.environ.get("FLEXROBOT_CLI")
    path = pathlib.Path(given) if given else REPO / "target" / "release" / "flexrobot"
    if not path.is_file():
        pytest.fail(f"no flexrobot binary at {path}: run `cargo build --release -p flexrobot` or set FLEXROBOT_CLI")
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Runs the command line, failing the test on a non-zero exit."""
    done = subprocess.run([str(cli_path()), "--quiet", *args], capture_output=True, text=True, cwd=REPO)
    if done.returncode != 0:
        pytest.fail(f"flexrobot {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done


def cli_json(*args: str) -> dict:
    """The JSON a command prints with --json."""
    return json.loads(run_cli(*args, "--json").stdout)


def cli_csv(path: pathlib.Path) -> dict[str, np.ndarray]:
    """A CSV the command line wrote, by column."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return {name: body[:, i] for i, name in enumerate(header)}


def assert_close(actual, expected, tol: float = 1e-12, what: str = "") -> None:
    """|actual − expected| ≤ tol · max(1, max |expected|), entrywise (the CLI's and the package's numbers
    come from the same code, so only the text round trip of the JSON or CSV could part them)."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} != {expected.shape}"
    scale = max(1.0, float(np.max(np.abs(expected)))) if expected.size else 1.0
    err = float(np.max(np.abs(actual - expected))) if expected.size else 0.0
    assert err <= tol * scale, f"{what}: max error {err:.3e} > {tol:.0e} × {scale:.3e}"


def state(names: list[str], seed: int, scale: float = 0.1) -> np.ndarray:
    """A reproducible state vector (joint angles of order `scale`, modal coordinates 100× smaller)."""
    rng = np.random.default_rng(seed)
    v = rng.uniform(-scale, scale, len(names))
    modal = np.array(["." in n for n in names])
    v[modal] *= 0.01
    return v


@pytest.fixture(params=SHIPPED)
def shipped(request) -> pathlib.Path:
    """Each shipped robot file."""
    return ROBOTS / request.param
