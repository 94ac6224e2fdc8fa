"""A, B, C, D (and Φ, Γ) equal `flexrobot linearize --json` (reference: the command line's output, the
same library code) on every shipped robot, with the default and with named inputs and outputs, to
1e-12."""

import json

import pytest

import flexrobot
from conftest import ROBOTS, assert_close, cli_json, state


def fmt(v) -> str:
    return ",".join(repr(float(x)) for x in v)


def compare(lin, ref) -> None:
    assert lin.states == ref["states"]
    assert lin.inputs == ref["inputs"]
    assert lin.outputs == ref["outputs"]
    for name in ["A", "B", "C", "D"]:
        assert_close(getattr(lin, name), ref[name], what=name)
    assert_close(lin.x0, ref["x0"], what="x0")
    assert_close(lin.u0, ref["u0"], what="u0")
    assert_close(lin.y0, ref["y0"], what="y0")
    assert_close(lin.xdot0, ref["xdot0"], what="xdot0")


def test_default_linearization_matches_the_command_line(shipped):
    robot = flexrobot.load(shipped)
    q = state(robot.coordinates, 11)
    ref = cli_json("linearize", str(shipped), "--q", fmt(q), "--dt", "0.005")
    lin = robot.linearize(q=q, dt=0.005)
    compare(lin, ref)
    assert lin.dt == ref["dt"]
    assert_close(lin.Phi, ref["Phi"], what="Phi")
    assert_close(lin.Gamma, ref["Gamma"], what="Gamma")


def test_named_inputs_outputs_and_operating_point(tmp_path):
    path = ROBOTS / "paper_rig_roll0.urdf"
    outputs = "q:motor,qd:motor,theta_e:beam,sg_w1,sg_w2"
    at = {"q": {"motor": 0.2}, "qd": {"motor": 0.5}}
    state_file = tmp_path / "at.json"
    state_file.write_text(json.dumps(at))
    ref = cli_json(
        "linearize", str(path), "--at", str(state_file), "--outputs", outputs, "--inputs", "u:motor",
        "--gravity", "off",
    )
    lin = flexrobot.load(path).linearize(at, outputs=outputs.split(","), inputs=["u:motor"], gravity=False)
    compare(lin, ref)


def test_from_equilibrium_matches_the_command_line():
    path = ROBOTS / "paper_rig_roll15.urdf"
    ref = cli_json("linearize", str(path), "--from-equilibrium")
    lin = flexrobot.load(path).linearize(from_equilibrium=True)
    compare(lin, ref)
    # Reference: at the static equilibrium f(x0, u0) is below the command line's equilibrium tolerance.
    assert ref["equilibrium"]["is_equilibrium"]
    assert max(abs(lin.xdot0)) <= ref["equilibrium"]["tolerance"]


def test_a_wrong_input_name_is_a_value_error():
    robot = flexrobot.load(ROBOTS / "paper_rig_roll0.urdf")
    with pytest.raises(ValueError):
        robot.linearize(inputs=["tau:nonexistent"])
