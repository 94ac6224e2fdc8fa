"""M(q), h(q, q̇), inverse and forward dynamics equal `flexrobot dynamics --json` (reference: the command
line's output, the same library code) on every shipped robot, to 1e-12."""

import numpy as np

import flexrobot
from conftest import ROBOTS, assert_close, cli_json, state


def fmt(v) -> str:
    return ",".join(repr(float(x)) for x in v)


def test_dynamics_match_the_command_line(shipped):
    robot = flexrobot.load(shipped)
    names = robot.coordinates
    q, qd, qdd = state(names, 1), state(names, 2), state(names, 3)
    ref = cli_json("dynamics", str(shipped), "--q", fmt(q), "--qd", fmt(qd), "--qdd", fmt(qdd))
    assert ref["coordinates"] == names
    assert_close(robot.mass_matrix(q), ref["mass_matrix"], what="M")
    assert_close(robot.bias(q, qd), ref["bias"], what="h")
    assert_close(robot.inverse_dynamics(q, qd, qdd), ref["tau"], what="tau")


def test_forward_dynamics_match_the_command_line(shipped):
    robot = flexrobot.load(shipped)
    names = robot.coordinates
    q, qd = state(names, 4), state(names, 5)
    tau = np.zeros(len(names))
    tau[[i for i, n in enumerate(names) if "." not in n]] = 0.3
    ref = cli_json("dynamics", str(shipped), "--q", fmt(q), "--qd", fmt(qd), "--tau", fmt(tau), "--gravity", "off")
    assert_close(robot.bias(q, qd, gravity=False), ref["bias"], what="h")
    assert_close(robot.forward_dynamics(q, qd, tau, gravity=False), ref["qdd"], what="qdd")


def test_inverse_undoes_forward():
    """τ = M q̈ + h (docs/model.md, the equations of motion): the forward dynamics of the inverse
    dynamics' τ gives back q̈."""
    robot = flexrobot.load(ROBOTS / "two_link_arm.urdf")
    names = robot.coordinates
    q, qd, qdd = state(names, 6), state(names, 7), state(names, 8)
    tau = robot.inverse_dynamics(q, qd, qdd)
    assert_close(robot.forward_dynamics(q, qd, tau), qdd, tol=1e-9, what="qdd")

