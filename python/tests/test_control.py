"""An LQR designed with python-control on Robot.linearize(...).to_control() reproduces the gains of
flexrobot's control crate (flexrobot.lqr, the Riccati solvers `flexrobot paper` designs its servo with) on
the paper's rig, continuous and sampled, to 1e-8 (reference: python-control, an independent solver)."""

import numpy as np
import pytest

import flexrobot
from conftest import ROBOTS, assert_close

control = pytest.importorskip("control")

TS = 5e-3  # the paper's sample time (s)


def rig():
    robot = flexrobot.load(ROBOTS / "paper_rig_roll0.urdf")
    return robot.linearize(gravity=False, inputs=["u:motor"], outputs=["q:motor", "theta_e:beam"], dt=TS)


def weights(lin):
    """Bryson's rule: joint angles of order 0.1 rad, modal coordinates 1 mm, rates and currents 1."""

    def scale(state: str) -> float:
        if state.startswith("q:"):
            return 1e-3 if "." in state else 0.1
        return 1.0

    return np.diag([1.0 / scale(n) ** 2 for n in lin.states]), np.eye(len(lin.inputs))


def test_the_state_space_carries_the_names():
    lin = rig()
    sys = lin.to_control()
    np.testing.assert_array_equal(sys.A, lin.A)
    np.testing.assert_array_equal(sys.B, lin.B)
    assert list(sys.state_labels) == lin.states
    assert list(sys.input_labels) == lin.inputs
    sampled = lin.to_control(discrete=True)
    assert sampled.dt == TS
    np.testing.assert_array_equal(sampled.A, lin.Phi)


def test_continuous_lqr_matches_python_control():
    lin = rig()
    q, r = weights(lin)
    k_control, _, _ = control.lqr(lin.to_control(), q, r)
    k, x, eig = flexrobot.lqr(lin.A, lin.B, q, r)
    assert_close(k, k_control, tol=1e-8, what="K")
    assert np.all(eig.real < 0), "the closed loop is stable"


def test_sampled_lqr_matches_python_control():
    lin = rig()
    q, r = weights(lin)
    k_control, _, _ = control.dlqr(lin.to_control(discrete=True), q, r)
    k, _, eig = flexrobot.lqr(lin.Phi, lin.Gamma, q, r, discrete=True)
    assert_close(k, k_control, tol=1e-8, what="K")
    assert np.all(np.abs(eig) < 1), "the closed loop is stable"
