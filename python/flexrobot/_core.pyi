"""Type stubs of the extension module flexrobot._core (the Rust side of the package)."""

from collections.abc import Callable, Mapping, Sequence
from os import PathLike
from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str

_Vector = npt.ArrayLike
_Profile = str | float

class LoadError(ValueError):
    """A robot file that cannot be read or is not a valid robot; the message is the command line's."""

    line: int | None
    """The line of the file the error names (None where it names none)."""
    element: str | None
    """The element the error names, as written in the file (``flex:beam``, ``joint``, ...)."""
    path: str
    """The file."""

class SimulationError(RuntimeError):
    """A run that could not be completed; the message is the command line's."""

    time: float | None
    """The simulated time where the run stopped (s)."""
    coordinate: str | None
    """The coordinate (or joint) the error names."""

class DeflectionRangeWarning(UserWarning):
    """A flexible link's tip deflected beyond 5 % of its length, the range the second-order model was
    measured over (docs/model.md §6.9); issued once per such link by ``Robot.simulate``."""

class RunWarning:
    """One of ``Trajectory.warnings``: what the run should tell its reader; ``str()`` is the message."""

    @property
    def kind(self) -> str:
        """``"deflection_beyond_range"``."""
    @property
    def link(self) -> str:
        """The flexible link."""
    @property
    def peak(self) -> float:
        """The peak tip deflection |[w(L), v(L)]| / L, a fraction of the link's length."""
    @property
    def time(self) -> float:
        """Time of the peak (s)."""
    @property
    def limit(self) -> float:
        """The measured range it exceeded, a fraction of the length (0.05)."""
    @property
    def message(self) -> str:
        """The command line's message."""

class Trajectory:
    """A run's rows in the columns of ``flexrobot simulate --out``'s CSV."""

    @property
    def columns(self) -> list[str]:
        """The column names, in the CSV's order."""
    @property
    def stats(self) -> dict[str, int]:
        """accepted_steps, rejected_steps, evaluations."""
    @property
    def warnings(self) -> list[RunWarning]:
        """What the run should tell its reader (each also issued as a ``DeflectionRangeWarning``)."""
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        """The column ``name`` (``"t"``, ``"q:motor"``, ``"tip_w:beam"``) as a 1-D array."""
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int:
        """The number of rows."""
    def keys(self) -> list[str]:
        """The column names."""
    def to_numpy(self) -> npt.NDArray[np.float64]:
        """The table, rows x columns."""
    def to_pandas(self) -> Any:
        """A pandas.DataFrame with the CSV's columns (needs pandas)."""

class LinearModel:
    """x' = Ax + Bu, y = Cx + Du about an operating point, with names; Phi, Gamma with ``dt``."""

    @property
    def A(self) -> npt.NDArray[np.float64]: ...
    @property
    def B(self) -> npt.NDArray[np.float64]: ...
    @property
    def C(self) -> npt.NDArray[np.float64]: ...
    @property
    def D(self) -> npt.NDArray[np.float64]: ...
    @property
    def states(self) -> list[str]: ...
    @property
    def inputs(self) -> list[str]: ...
    @property
    def outputs(self) -> list[str]: ...
    @property
    def x0(self) -> npt.NDArray[np.float64]: ...
    @property
    def u0(self) -> npt.NDArray[np.float64]: ...
    @property
    def y0(self) -> npt.NDArray[np.float64]: ...
    @property
    def xdot0(self) -> npt.NDArray[np.float64]:
        """f(x0, u0), zero at an equilibrium."""
    @property
    def dt(self) -> float | None: ...
    @property
    def Phi(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def Gamma(self) -> npt.NDArray[np.float64] | None: ...
    def to_control(self, *, discrete: bool = False) -> Any:
        """A python-control StateSpace (needs control); ``discrete=True`` for (Phi, Gamma, C, D, dt)."""

class Modes:
    """The modes about an operating point, in the order ``flexrobot modes`` lists them."""

    @property
    def robot(self) -> str: ...
    @property
    def coordinates(self) -> list[str]: ...
    @property
    def method(self) -> str: ...
    @property
    def frequency_hz(self) -> npt.NDArray[np.float64]: ...
    @property
    def damped_frequency_hz(self) -> npt.NDArray[np.float64]: ...
    @property
    def damping_ratio(self) -> npt.NDArray[np.float64]: ...
    @property
    def rigid_body(self) -> list[bool]: ...
    @property
    def eigenvalues(self) -> npt.NDArray[np.complex128]: ...
    @property
    def shapes(self) -> npt.NDArray[np.complex128]:
        """Modes x coordinates."""
    @property
    def energy(self) -> list[dict[str, float]]: ...
    @property
    def dominant(self) -> list[tuple[str, float]]: ...
    def __len__(self) -> int: ...

class Robot:
    """A robot read from an extended URDF file."""

    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def coordinates(self) -> list[str]:
        """The generalised coordinates, in the order of every vector."""
    @property
    def joints(self) -> list[str]: ...
    @property
    def links(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    def info(self) -> dict[str, Any]:
        """The data ``flexrobot info --json`` prints."""
    def mass_matrix(self, q: _Vector) -> npt.NDArray[np.float64]:
        """M(q), nq x nq."""
    def bias(self, q: _Vector, qd: _Vector, *, gravity: bool = True) -> npt.NDArray[np.float64]:
        """h(q, qd), length nq."""
    def inverse_dynamics(
        self, q: _Vector, qd: _Vector, qdd: _Vector, *, gravity: bool = True
    ) -> npt.NDArray[np.float64]:
        """tau = M(q) qdd + h(q, qd)."""
    def forward_dynamics(
        self, q: _Vector, qd: _Vector, tau: _Vector, *, gravity: bool = True
    ) -> npt.NDArray[np.float64]:
        """qdd = M(q)^-1 (tau - h(q, qd))."""
    def simulate(
        self,
        t_end: float,
        *,
        prescribe: Mapping[str, _Profile] | None = None,
        torque: Mapping[str, _Profile] | None = None,
        voltage: Mapping[str, _Profile] | None = None,
        gravity: bool = True,
        method: str | None = None,
        rtol: float = 1e-8,
        atol: float = 1e-10,
        fixed_step: float | None = None,
        rho_inf: float = ...,
        dt_out: float | None = None,
        q0: _Vector | None = None,
        qd0: _Vector | None = None,
        from_equilibrium: bool = False,
        end_point: str | None = None,
        deflection_limit: float | None = 1.0,
        controller: Callable[[float, npt.NDArray[np.float64], npt.NDArray[np.float64]], Any]
        | None = None,
        controlled: Sequence[str] | None = None,
        sample_time: float | None = None,
    ) -> Trajectory:
        """A run as ``flexrobot simulate`` makes it."""
    def linearize(
        self,
        at: Mapping[str, Mapping[str, float]] | None = None,
        *,
        q: _Vector | None = None,
        qd: _Vector | None = None,
        tau: _Vector | None = None,
        inputs: Sequence[str] | None = None,
        outputs: Sequence[str] | None = None,
        prescribe: Sequence[str] | None = None,
        end_point: str | None = None,
        gravity: bool = True,
        dt: float | None = None,
        from_equilibrium: bool = False,
    ) -> LinearModel:
        """A, B, C, D as ``flexrobot linearize`` computes them."""
    def modes(
        self,
        at: Mapping[str, Mapping[str, float]] | None = None,
        *,
        q: _Vector | None = None,
        spin: Sequence[tuple[str, float]] | None = None,
        free: Sequence[str] | None = None,
        eigen: str = "auto",
        gravity: bool = True,
        from_equilibrium: bool = False,
    ) -> Modes:
        """The modes as ``flexrobot modes`` computes them."""

def load(path: str | PathLike[str], *, strict: bool = False, joint_dynamics: bool = True) -> Robot:
    """Reads and validates a robot file; raises LoadError."""

def lqr(
    a: npt.ArrayLike, b: npt.ArrayLike, q: npt.ArrayLike, r: npt.ArrayLike, *, discrete: bool = False
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """The LQR gain K (u = -Kx), the Riccati solution X and the closed-loop eigenvalues."""

def paper(out_dir: str | PathLike[str], *, t_end: float = 4.0) -> dict[str, Any]:
    """The paper's Experiments 1 and 2, as ``flexrobot paper --out DIR``."""

class PaperServo:
    """The LQG servo of ``flexrobot paper`` designed on a rig, with the rig's sensors."""

    def __init__(self, robot: Robot) -> None: ...
    @property
    def sample_time(self) -> float: ...
    @property
    def reference(self) -> float: ...
    @property
    def output_interval(self) -> float: ...
    @property
    def joint(self) -> str: ...
    @property
    def regulator_gain(self) -> npt.NDArray[np.float64]: ...
    def measure(self, q: _Vector) -> npt.NDArray[np.float64]:
        """y = [theta_b, eps_1, eps_2] at q."""
    def step(self, r: Sequence[float], y: Sequence[float]) -> npt.NDArray[np.float64]:
        """One sample: the voltage; the servo's state advances."""
    def reset(self) -> None: ...
    def experiment(self, robot: Robot, *, t_end: float = 4.0) -> dict[str, npt.NDArray[np.float64]]:
        """The study's own closed-loop run of robot under this servo."""

# --- design study (python/src/study.rs; the public API is flexrobot.sweep and flexrobot.compare, study.py) ---
class StudyDesign:
    def __init__(self, source: str, name: str, params: list[str], metrics: list[str], sampling: str,
                 count: int, seed: int, maneuver: dict[str, object], strict: bool,
                 joint_dynamics: bool) -> None: ...
    @property
    def sample_count(self) -> int: ...
    @property
    def parameters(self) -> list[str]: ...
    @property
    def metrics(self) -> list[str]: ...
    def sample_values(self) -> list[list[float]]: ...
    def journal_header(self) -> str: ...
    def read_journal(self, text: str) -> tuple[list[int], str]: ...
    def evaluate(self, indices: list[int], threads: int) -> list[str]: ...
    def samples(self, text: str) -> list[tuple[int, list[float], list[float] | None, str | None]]: ...
    def report(self, text: str) -> tuple[str, str]: ...

def study_evaluations() -> int: ...
def compare_designs(designs: list[tuple[str, str]], maneuver: dict[str, object], free: list[str],
                    frequencies: int, strict: bool, joint_dynamics: bool) -> tuple[str, str]: ...
