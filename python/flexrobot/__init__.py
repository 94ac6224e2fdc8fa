"""flexrobot: modelling, simulation and linearization of robots with flexible links.

The names mirror the command line's: ``flexrobot.load(path)`` reads a robot file as ``flexrobot check``
does, and the methods of the returned :class:`Robot` correspond to its subcommands (``simulate``,
``linearize``, ``modes``, ``dynamics``). Every call runs the same library code as the command line, so the
numbers are the same. See docs/python.md.
"""

from ._core import __version__
from ._core import DeflectionRangeWarning, LoadError, SimulationError
from ._core import Robot, load
from ._core import RunWarning, Trajectory
from ._core import LinearModel, lqr
from ._core import Modes
from ._core import PaperServo, paper
from .study import CompareResult, StudyResult, compare, sweep

__all__ = [
    "CompareResult",
    "DeflectionRangeWarning",
    "LinearModel",
    "LoadError",
    "Modes",
    "PaperServo",
    "Robot",
    "RunWarning",
    "SimulationError",
    "StudyResult",
    "Trajectory",
    "__version__",
    "compare",
    "load",
    "lqr",
    "paper",
    "sweep",
]
