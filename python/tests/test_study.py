"""flexrobot.sweep and flexrobot.compare against the command line and against themselves.

References: the CLI's `flexrobot sweep` and `flexrobot compare` (their --out CSV and --json output with
the same arguments) are the peer; the in-process study with the same seed is the peer of the
distributed one; an uninterrupted run is the peer of an interrupted and resumed one.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import flexrobot

REPO = Path(__file__).resolve().parents[2]
RIG = REPO / "robots" / "paper_rig_roll0.urdf"

# A small study of the paper rig: two parameters, a short maneuver, three metrics (a modal one).
STUDY = dict(
    params=["zeta_L=-0.1:0.1", "payload=0:0.2"],
    samples=6,
    seed=3,
    prescribe={"motor": "cycloidal:0.3,0.3"},
    t_end=0.5,
    metrics=["peak_error", "residual_error", "f1"],
)
CLI_ARGS = [
    "--param", "zeta_L=-0.1:0.1", "--param", "payload=0:0.2", "--samples", "6", "--seed", "3",
    "--prescribe", "motor=cycloidal:0.3,0.3", "--t-end", "0.5",
    "--metric", "peak_error", "--metric", "residual_error", "--metric", "f1",
]


def cli() -> str:
    """The release build of the command line beside this package's build."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    exe = target / "release" / "flexrobot"
    if not exe.exists():
        found = shutil.which("flexrobot")
        assert found, f"the flexrobot command line is needed: build it (cargo build --release), not at {exe}"
        return found
    return str(exe)


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([cli(), *args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def in_process(tmp_path_factory):
    return flexrobot.sweep(RIG, out=tmp_path_factory.mktemp("ip") / "study.csv", **STUDY)


@pytest.fixture(scope="module")
def cli_outputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    r = run_cli("sweep", str(RIG), *CLI_ARGS, "--out", str(d / "out.csv"), "--json-file", str(d / "out.json"))
    assert r.returncode == 0, r.stderr
    return (d / "out.csv").read_text(), json.loads((d / "out.json").read_text())


def test_in_process_study_is_the_clis(in_process, cli_outputs):
    """Peer: `flexrobot sweep` with the same arguments, its --out CSV and --json-file, exactly."""
    csv, js = cli_outputs
    assert in_process.complete and in_process.evaluated == 6
    assert in_process.csv == csv
    assert in_process.json == js
    assert in_process.worst == js["worst"]
    # The table holds the CLI's numbers, bit for bit, in sampling order.
    for k, sample in enumerate(js["samples"]):
        assert in_process.columns["index"][k] == k
        assert [in_process.columns[p][k] for p in in_process.parameters] == sample["values"]
        assert [in_process.columns[m][k] for m in in_process.metrics] == sample["metrics"]


def test_local_cluster_of_two_workers_gives_the_in_process_samples(in_process, cli_outputs, tmp_path):
    """Peers: the in-process study with the same seed, and the CLI's sweep (CSV and JSON), exactly."""
    r = flexrobot.sweep(RIG, out=tmp_path / "d.csv", scheduler="local", workers=2, batch_size=2, **STUDY)
    assert r.complete and r.evaluated == 6
    assert r.csv == in_process.csv == cli_outputs[0]
    assert r.json == cli_outputs[1]
    for name, column in in_process.columns.items():
        assert list(r.columns[name]) == list(column), name


def test_stopped_study_resumes_without_recomputing(in_process, tmp_path):
    """Peer: the uninterrupted run. A study stopped after 4 samples keeps them; the same call computes
    only the other 2 (counted by the extension's evaluation counter) and gives the same result."""
    out = tmp_path / "s.csv"
    before = flexrobot._core.study_evaluations()
    part = flexrobot.sweep(RIG, out=out, max_samples=4, workers=1, **STUDY)
    assert not part.complete and part.evaluated == 4 and part.csv is None
    assert flexrobot._core.study_evaluations() - before == 4
    lines = out.read_text().splitlines()
    assert len(lines) == 3 + 4
    rest = flexrobot.sweep(RIG, out=out, **STUDY)
    assert rest.evaluated == 2
    assert flexrobot._core.study_evaluations() - before == 6
    assert rest.csv == in_process.csv
    indices = [int(line.split(",")[0]) for line in out.read_text().splitlines()[3:]]
    assert sorted(indices) == list(range(6))


def test_killed_study_resumes_and_the_cli_can_finish_it(in_process, cli_outputs, tmp_path):
    """A driver killed (SIGKILL) mid-way leaves whole lines; the resumed file has every sample once
    and equals the uninterrupted run (peer: the in-process study and the CLI's)."""
    out = tmp_path / "k.csv"
    study = dict(STUDY, samples=40)
    script = (
        "import flexrobot, sys\n"
        f"flexrobot.sweep({str(RIG)!r}, out={str(out)!r}, workers=1, batch_size=1, **{study!r})\n"
    )
    child = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if out.exists() and len(out.read_text().splitlines()) >= 3 + 5:
                break
            assert child.poll() is None, "the study ended before it could be killed"
            time.sleep(0.02)
        child.send_signal(signal.SIGKILL)
    finally:
        child.wait(timeout=30)
    kept = len(out.read_text().splitlines()) - 3
    assert 5 <= kept < 40
    resumed = flexrobot.sweep(RIG, out=out, **study)
    assert resumed.evaluated == 40 - kept
    whole = flexrobot.sweep(RIG, **study)
    assert resumed.csv == whole.csv
    indices = [int(line.split(",")[0]) for line in out.read_text().splitlines()[3:]]
    assert sorted(indices) == list(range(40))
    # The file is the CLI's journal: `flexrobot sweep --resume` takes all of it and computes nothing.
    args = [a if a != "6" else "40" for a in CLI_ARGS]
    journal = out.read_text()
    r = run_cli("sweep", str(RIG), *args, "--resume", str(out), "--json-file", str(tmp_path / "k.json"))
    assert r.returncode == 0, r.stderr
    assert out.read_text() == journal
    assert json.loads((tmp_path / "k.json").read_text()) == resumed.json


@pytest.mark.parametrize(
    "params",
    [["zeta_X=-0.1:0.1"], ["zeta_L"], ["zeta_L=0.1:-0.1"], ["zeta_L=a:b"]],
)
def test_bad_parameter_specs_raise_the_clis_message(params):
    """Peer: the CLI's message for the same --param (after its `error: `)."""
    r = run_cli("sweep", str(RIG), *sum((["--param", p] for p in params), []), "--samples", "4",
                "--prescribe", "motor=cycloidal:0.3,0.3", "--t-end", "0.5", "--metric", "peak_error")
    assert r.returncode == 2
    message = r.stderr.strip().splitlines()[-1].removeprefix("error: ")
    with pytest.raises(ValueError) as e:
        flexrobot.sweep(RIG, params, samples=4, prescribe={"motor": "cycloidal:0.3,0.3"}, t_end=0.5,
                        metrics=["peak_error"])
    assert str(e.value) == message


def test_bad_maneuver_and_metric_raise_the_clis_message():
    """Peer: the CLI's messages for a profile and a metric that do not parse."""
    for option, py in [
        (["--prescribe", "motor=cycloid:0.3,0.3", "--metric", "peak_error"],
         dict(prescribe={"motor": "cycloid:0.3,0.3"}, metrics=["peak_error"])),
        (["--prescribe", "motor=cycloidal:0.3,0.3", "--metric", "peak_eror"],
         dict(prescribe={"motor": "cycloidal:0.3,0.3"}, metrics=["peak_eror"])),
    ]:
        r = run_cli("sweep", str(RIG), "--param", "zeta_L=-0.1:0.1", "--t-end", "0.5", *option)
        assert r.returncode == 2
        with pytest.raises(ValueError) as e:
            flexrobot.sweep(RIG, ["zeta_L=-0.1:0.1"], t_end=0.5, **py)
        assert str(e.value) == r.stderr.strip().splitlines()[-1].removeprefix("error: ")


def test_unreachable_scheduler_fails_clearly_in_bounded_time():
    """Nothing listens on the port: a ConnectionError naming the address within the timeout (+ slack)."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    started = time.monotonic()
    with pytest.raises(ConnectionError, match=f"scheduler {address}: not reachable within 2.0 s"):
        flexrobot.sweep(RIG, scheduler=address, connect_timeout=2.0, **STUDY)
    assert time.monotonic() - started < 15


def test_another_studys_file_is_refused(tmp_path):
    """A file written by another study (another seed) is not taken: the CLI's journal message."""
    out = tmp_path / "o.csv"
    flexrobot.sweep(RIG, out=out, max_samples=1, **STUDY)
    with pytest.raises(ValueError, match="journal line 2: not the journal of this study"):
        flexrobot.sweep(RIG, out=out, **dict(STUDY, seed=4))


def test_compare_is_the_clis():
    """Peer: `flexrobot compare` with the same arguments, its table and its --json, exactly."""
    robots = [REPO / "robots" / "conventional_wrist_arm.urdf", REPO / "robots" / "elbow_roll_arm.urdf"]
    common = ["--prescribe", "base_yaw=cycloidal:1,0.3", "--t-end", "0.4", "--gravity", "off"]
    table = run_cli("compare", *map(str, robots), *common)
    js = run_cli("compare", *map(str, robots), *common, "--json")
    assert table.returncode == 0 and js.returncode == 0, table.stderr
    c = flexrobot.compare([str(r) for r in robots], prescribe={"base_yaw": "cycloidal:1,0.3"}, t_end=0.4,
                          gravity="off")
    assert c.text == table.stdout
    assert c.json == json.loads(js.stdout)


def test_parquet_holds_the_table(in_process, tmp_path):
    """Peer: the result's own columns, read back from the Parquet file (pyarrow), exactly."""
    import pyarrow.parquet

    in_process.to_parquet(tmp_path / "t.parquet")
    back = pyarrow.parquet.read_table(tmp_path / "t.parquet").to_pydict()
    assert list(back) == list(in_process.columns)
    for name, column in in_process.columns.items():
        assert back[name] == list(column), name
