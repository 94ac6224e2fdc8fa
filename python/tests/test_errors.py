"""Bad input raises the typed exceptions with the command line's messages and places (reference: the
messages `flexrobot check` and `flexrobot simulate` print for the same input); wrong array shapes raise
ValueError naming the argument and the expected length; a controller's own exception propagates as
itself."""

import json
import re
import subprocess

import numpy as np
import pytest

import flexrobot
from conftest import ROBOTS, cli_path

RIG = ROBOTS / "paper_rig_roll0.urdf"


def cli_error(*args: str) -> str:
    done = subprocess.run([str(cli_path()), *args], capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    return done.stderr.strip().removeprefix("error: ")


@pytest.mark.parametrize(
    "old,new",
    [
        ('length="1.2"', 'length="long"'),  # an invalid value of <flex:beam>
        ('<flex:beam length="1.2"', '<flex:beam lenght="1.2"'),  # an unknown attribute
        ('<link name="beam">', '<link name="beam"><flex:bogus/>'),  # an unknown flex element
    ],
)
def test_a_bad_file_raises_load_error_with_line_and_element(tmp_path, old, new):
    text = RIG.read_text()
    assert old in text
    bad = tmp_path / "bad.urdf"
    bad.write_text(text.replace(old, new, 1))
    expected = cli_error("check", str(bad))
    with pytest.raises(flexrobot.LoadError) as caught:
        flexrobot.load(bad)
    e = caught.value
    assert isinstance(e, ValueError)
    assert str(e) == expected
    line = int(re.search(r"line (\d+)", expected).group(1))
    assert e.line == line
    assert e.element is not None and e.element in expected


def test_a_missing_file_raises_load_error_without_a_line(tmp_path):
    with pytest.raises(flexrobot.LoadError) as caught:
        flexrobot.load(tmp_path / "absent.urdf")
    assert caught.value.line is None
    assert "absent.urdf" in str(caught.value)


@pytest.mark.parametrize("method", ["mass_matrix", "bias", "inverse_dynamics", "forward_dynamics"])
def test_wrong_shapes_name_the_argument_and_the_length(method):
    robot = flexrobot.load(RIG)
    n = len(robot.coordinates)
    args = {"mass_matrix": 1, "bias": 2, "inverse_dynamics": 3, "forward_dynamics": 3}[method]
    good = [np.zeros(n)] * args
    for i in range(args):
        bad = list(good)
        bad[i] = np.zeros(n + 1)
        with pytest.raises(ValueError, match=rf"has shape \({n + 1},\), expected length {n}"):
            getattr(robot, method)(*bad)
    with pytest.raises(ValueError, match=rf"`q` has shape \(1, {n}\), expected length {n}"):
        getattr(robot, method)(np.zeros((1, n)), *good[1:])
    with pytest.raises(ValueError, match="not finite"):
        getattr(robot, method)(np.full(n, np.nan), *good[1:])


def test_simulate_input_errors_carry_the_command_lines_message():
    robot = flexrobot.load(RIG)
    expected = cli_error("simulate", str(RIG), "--t-end", "1", "--prescribe", "elbow=step:1")
    with pytest.raises(ValueError) as caught:
        robot.simulate(1.0, prescribe={"elbow": "step:1"})
    # The command line names its option (`--prescribe elbow=step:1: ...`), the package its argument.
    assert str(caught.value) == 'prescribe["elbow"]: ' + expected.split(": ", 1)[1]
    with pytest.raises(ValueError, match="cycloidal"):
        robot.simulate(1.0, prescribe={"motor": "cycloidal:1"})
    with pytest.raises(ValueError, match="fixed step"):
        robot.simulate(1.0, method="galpha")
    with pytest.raises(ValueError, match="q0"):
        robot.simulate(1.0, q0=[0.0])
    with pytest.raises(ValueError, match="t_end"):
        robot.simulate(-1.0)
    with pytest.raises(ValueError, match="q0: `motor` = 0.5 for the prescribed joint `motor`, whose profile starts at 0"):
        robot.simulate(1.0, prescribe={"motor": "cycloidal:1,1"}, q0=[0.5] + [0.0] * (len(robot.coordinates) - 1))


def test_a_run_that_stops_raises_simulation_error_with_its_time():
    robot = flexrobot.load(RIG)
    with pytest.raises(flexrobot.SimulationError) as caught:
        robot.simulate(1.0, prescribe={"motor": "cycloidal:3,0.2"}, deflection_limit=1e-6)
    e = caught.value
    assert isinstance(e, RuntimeError)
    assert e.time is not None and 0 < e.time < 1.0
    assert "tip deflection of `beam`" in str(e)


def test_a_non_finite_controller_output_names_its_time_and_joint():
    robot = flexrobot.load(RIG)
    with pytest.raises(flexrobot.SimulationError) as caught:
        robot.simulate(0.1, controller=lambda t, q, qd: [np.nan], controlled=["motor"], sample_time=0.01)
    assert caught.value.time == 0.0
    assert caught.value.coordinate == "motor"


class Boom(Exception):
    pass


def test_a_controllers_exception_propagates_as_itself():
    robot = flexrobot.load(RIG)
    calls = []

    def law(t, q, qd):
        calls.append(t)
        if t > 0.02:
            raise Boom(f"at {t}")
        return [0.0]

    with pytest.raises(Boom):
        robot.simulate(0.1, controller=law, controlled=["motor"], sample_time=0.01)
    assert len(calls) == 4, "no call after the one that raised"


def test_a_controller_with_the_wrong_output_count_is_a_value_error():
    robot = flexrobot.load(RIG)
    with pytest.raises(ValueError, match="controller"):
        robot.simulate(0.1, controller=lambda t, q, qd: [0.0, 1.0], controlled=["motor"], sample_time=0.01)
    with pytest.raises(TypeError):
        robot.simulate(0.1, controller=lambda t, q, qd: object(), controlled=["motor"], sample_time=0.01)


@pytest.mark.parametrize(
    "at",
    [
        {"q": {"shoulder": 0.1}, "bogus": 1},  # an unknown member
        {"qd": [1]},  # a member that is not a map
        {"q": {"shoulder": "x"}},  # an entry that is not a number
        {"q": {"shouldr": 0.1}},  # a coordinate the robot lacks
    ],
)
def test_a_bad_at_state_is_a_value_error_with_the_command_line_s_message(tmp_path, at):
    # Reference: the message `flexrobot linearize --at STATE.json` prints for the same state, with `at:`
    # where it names the file.
    robot = ROBOTS / "two_link_arm.urdf"
    state_file = tmp_path / "at.json"
    state_file.write_text(json.dumps(at))
    expected = cli_error("linearize", str(robot), "--at", str(state_file))
    expected = expected.replace(f"{state_file}: ", "at: ")
    with pytest.raises(ValueError) as caught:
        flexrobot.load(robot).linearize(at)
    assert str(caught.value) == expected
    with pytest.raises(ValueError) as caught:
        flexrobot.load(robot).modes(at)
    assert str(caught.value) == expected
