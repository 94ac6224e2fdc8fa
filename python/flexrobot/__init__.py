"""flexrobot: modelling, simulation and linearization of robots with flexible links.

The names mirror the command line's: ``flexrobot.load(path)`` reads a robot file as ``flexrobot check``
does, and the methods of the returned :class:`Robot` correspond to its subcommands.
"""

from ._core import LoadError, Robot, SimulationError, __version__, load
from .study import CompareResult, StudyResult, compare, sweep

__all__ = [
    "CompareResult",
    "LoadError",
    "Robot",
    "SimulationError",
    "StudyResult",
    "__version__",
    "compare",
    "load",
    "sweep",
]
