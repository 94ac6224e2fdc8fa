"""Robot.simulate's columns equal the CSV of `flexrobot simulate --out` (reference: the command line's
output, the same library code) for each kind of drive and integrator, to 1e-12."""

import numpy as np
import pytest

import flexrobot
from conftest import ROBOTS, assert_close, cli_csv, run_cli

# (robot, command-line options, the same run's keyword arguments)
RUNS = [
    (
        "paper_rig_roll15.urdf",
        ["--t-end", "1", "--prescribe", "motor=cycloidal:1.5708,1", "--dt-out", "0.01"],
        dict(t_end=1.0, prescribe={"motor": "cycloidal:1.5708,1"}, dt_out=0.01),
    ),
    (
        "two_link_arm.urdf",
        ["--t-end", "0.5", "--gravity", "off", "--torque", "shoulder=const:0.1", "--method", "galpha",
         "--fixed-step", "2e-3", "--rho-inf", "0.8"],
        dict(t_end=0.5, gravity=False, torque={"shoulder": 0.1}, method="galpha", fixed_step=2e-3, rho_inf=0.8),
    ),
    (
        "paper_rig_roll0.urdf",
        ["--t-end", "0.2", "--voltage", "motor=step:2", "--fixed-step", "1e-4"],
        dict(t_end=0.2, voltage={"motor": "step:2"}, fixed_step=1e-4),
    ),
    (
        "rotating_beam.urdf",
        ["--t-end", "2", "--prescribe", "hub_joint=spinup:6,1.5", "--gravity", "off", "--dt-out", "0.05",
         "--method", "auto", "--rtol", "1e-6", "--atol", "1e-8"],
        dict(t_end=2.0, prescribe={"hub_joint": "spinup:6,1.5"}, gravity=False, dt_out=0.05, method="auto",
             rtol=1e-6, atol=1e-8),
    ),
    (
        "elbow_roll_arm.urdf",
        ["--t-end", "0.3", "--prescribe", "shoulder_pitch=quintic:0.3,0.3", "--from-equilibrium",
         "--end-point", "payload", "--method", "rosw", "--rtol", "1e-6", "--atol", "1e-9"],
        dict(t_end=0.3, prescribe={"shoulder_pitch": "quintic:0.3,0.3"}, from_equilibrium=True,
             end_point="payload", method="rosw", rtol=1e-6, atol=1e-9),
    ),
]


@pytest.mark.parametrize("robot_file,cli,kwargs", RUNS, ids=[r[0] for r in RUNS])
def test_simulate_matches_the_command_line_csv(tmp_path, robot_file, cli, kwargs):
    path = ROBOTS / robot_file
    out = tmp_path / "run.csv"
    run_cli("simulate", str(path), *cli, "--out", str(out))
    ref = cli_csv(out)
    tr = flexrobot.load(path).simulate(**kwargs)
    assert tr.columns == list(ref), "the CSV's columns, in order"
    assert len(tr) == len(ref["t"])
    for name, column in ref.items():
        assert_close(tr[name], column, what=name)


def test_to_pandas_has_the_csv_columns():
    pandas = pytest.importorskip("pandas")
    tr = flexrobot.load(ROBOTS / "paper_rig_roll0.urdf").simulate(0.05, prescribe={"motor": "step:0.1"})
    df = tr.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == tr.columns
    np.testing.assert_array_equal(df["tip_w:beam"].to_numpy(), tr["tip_w:beam"])
    assert tr.to_numpy().shape == (len(tr), len(tr.columns))


def test_an_unknown_column_is_a_key_error():
    tr = flexrobot.load(ROBOTS / "paper_rig_roll0.urdf").simulate(0.01)
    with pytest.raises(KeyError, match="tip_w:beam"):
        tr["tip_w:nothing"]
