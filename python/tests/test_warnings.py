"""Robot.simulate's warnings: a run whose beam tip deflects beyond 5 % of its length (the range the
second-order model was measured over, docs/model.md §6.9) issues one DeflectionRangeWarning naming the
link, and its Trajectory.warnings carries the peak; the reference is the run's own rows (tip_w, tip_v
over the rig's beam length, 1.2 m in robots/paper_rig_roll15.urdf)."""

import warnings

import numpy as np
import pytest

import flexrobot
from conftest import ROBOTS

BEAM_LENGTH = 1.2


def rig_move(angle: float):
    robot = flexrobot.load(str(ROBOTS / "paper_rig_roll15.urdf"))
    return robot.simulate(2.0, prescribe={"motor": f"cycloidal:{angle},1"}, gravity=False, dt_out=0.01)


def test_the_readme_manoeuvre_warns_once_with_its_peak():
    with pytest.warns(flexrobot.DeflectionRangeWarning) as caught:
        tr = rig_move(0.3)
    assert issubclass(flexrobot.DeflectionRangeWarning, UserWarning)
    assert len(caught) == 1
    [w] = tr.warnings
    assert str(caught[0].message) == str(w) == w.message
    assert "`beam`" in w.message and "§6.9" in w.message
    assert (w.kind, w.link, w.limit) == ("deflection_beyond_range", "beam", 0.05)
    rows = np.hypot(tr["tip_w:beam"], tr["tip_v:beam"]) / BEAM_LENGTH
    # The peak is taken at the accepted steps and the rows: at least the rows' largest, and close to it.
    assert rows.max() > 0.1
    assert w.peak >= rows.max()
    assert w.peak <= rows.max() * (1 + 1e-3)
    assert abs(w.time - tr["t"][rows.argmax()]) <= 0.01


def test_a_small_move_warns_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tr = rig_move(0.03)
    assert tr.warnings == []
    assert (np.hypot(tr["tip_w:beam"], tr["tip_v:beam"]) / BEAM_LENGTH).max() < 0.025


def test_a_warning_filter_of_error_raises_it():
    with warnings.catch_warnings():
        warnings.simplefilter("error", flexrobot.DeflectionRangeWarning)
        with pytest.raises(flexrobot.DeflectionRangeWarning, match="`beam`"):
            rig_move(0.3)
