"""Frequencies, damping ratios, eigenvalues and shapes equal `flexrobot modes --json` (reference: the
command line's output, the same library code) on every shipped robot, to 1e-12."""

import numpy as np

import flexrobot
from conftest import ROBOTS, assert_close, cli_json


def compare(m, ref) -> None:
    assert m.coordinates == ref["coordinates"]
    assert m.method == ref["method"]
    modes = ref["modes"]
    assert len(m) == len(modes)
    assert_close(m.frequency_hz, [x["frequency_hz"] for x in modes], what="f")
    assert_close(m.damped_frequency_hz, [x["damped_frequency_hz"] for x in modes], what="f_d")
    assert_close(m.damping_ratio, [x["damping_ratio"] for x in modes], what="zeta")
    ev = np.array([x["eigenvalue"] for x in modes], dtype=float).reshape(len(modes), 2)
    n = len(ref["coordinates"])
    assert_close(m.eigenvalues.real, ev[:, 0], what="Re λ")
    assert_close(m.eigenvalues.imag, ev[:, 1], what="Im λ")
    shapes = [np.array([x["shape"][part] for x in modes], dtype=float).reshape(len(modes), n) for part in ["re", "im"]]
    assert_close(m.shapes.real, shapes[0], what="Re shape")
    assert_close(m.shapes.imag, shapes[1], what="Im shape")
    assert [g for g, _ in m.dominant] == [x["dominant"]["group"] for x in modes]


def test_modes_match_the_command_line(shipped):
    compare(flexrobot.load(shipped).modes(), cli_json("modes", str(shipped)))


def test_spinning_free_general_modes_match_the_command_line():
    path = ROBOTS / "rotating_beam.urdf"
    robot = flexrobot.load(path)
    joint = "hub_joint"
    ref = cli_json("modes", str(path), "--spin", f"{joint}=4", "--eigen", "general", "--gravity", "off")
    compare(robot.modes(spin=[(joint, 4.0)], eigen="general", gravity=False), ref)
