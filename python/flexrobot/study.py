"""Design studies from Python: ``flexrobot.sweep`` and ``flexrobot.compare``, with the names and option
syntax of ``flexrobot sweep`` and ``flexrobot compare``.

A sweep's samples run in batches: on threads of this process (``scheduler=None``), on a local Dask
cluster with one worker process per core that the call starts and stops (``scheduler="local"``), or on
a running Dask cluster (``scheduler="tcp://host:8786"`` or a ``distributed.Client``). A task carries the
robot file's text and the study's options, so the workers need only the package
(docs/distributed-study.md). Each finished batch is appended to ``out``, the command line's
``--resume`` journal: a study stopped part way keeps what it finished, and the same call (or
``flexrobot sweep ... --resume out``) computes only the rest.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import json

import numpy as np

from . import _core

__all__ = ["CompareResult", "StudyResult", "compare", "sweep"]

Drives = Mapping[str, str] | Iterable[str]

# The studies this process has built, by their spec (each worker builds a study once, not per task).
_DESIGNS: dict[_Spec, Any] = {}


@dataclass(frozen=True)
class _Spec:
    """Everything a worker needs to build the study: small, picklable, and the cache's key."""

    source: str
    name: str
    params: tuple[str, ...]
    metrics: tuple[str, ...]
    sampling: str
    count: int
    seed: int
    maneuver: tuple[tuple[str, Any], ...]
    strict: bool
    joint_dynamics: bool

    def design(self) -> Any:
        d = _DESIGNS.get(self)
        if d is None:
            if len(_DESIGNS) >= 8:
                _DESIGNS.clear()
            d = _core.StudyDesign(
                self.source, self.name, list(self.params), list(self.metrics), self.sampling,
                self.count, self.seed, dict(self.maneuver), self.strict, self.joint_dynamics,
            )
            _DESIGNS[self] = d
        return d


def _evaluate_batch(spec: _Spec, indices: list[int]) -> list[str]:
    """A task: the journal lines of the samples at ``indices`` (one thread: a worker is one core)."""
    return spec.design().evaluate(indices, 1)


@dataclass
class StudyResult:
    """The samples of a sweep and, once every sample is in, its worst cases as the CLI reports them.

    ``columns`` holds numpy arrays: ``index``, one per parameter (its label, SI units), one per metric
    (NaN for a failed sample) and ``error`` (the message, or None). ``table`` is the same as a pandas
    DataFrame when pandas is installed. ``json`` and ``csv`` are the CLI's ``--json-file`` and ``--out``
    of the complete study (None while ``complete`` is false); ``worst`` is the JSON's list of worst
    cases. ``evaluated`` counts the samples this call computed (not those its file already held).
    """

    parameters: list[str]
    metrics: list[str]
    columns: dict[str, np.ndarray]
    complete: bool
    evaluated: int
    total: int
    path: Path | None
    json: dict[str, Any] | None = None
    csv: str | None = None
    worst: list[dict[str, Any]] = field(default_factory=list)

    @property
    def table(self) -> Any:
        try:
            import pandas
        except ImportError:
            return self.columns
        return pandas.DataFrame(self.columns)

    def to_parquet(self, path: str | os.PathLike[str]) -> None:
        """Writes ``columns`` as one Parquet file, whole (pyarrow)."""
        import pyarrow
        import pyarrow.parquet

        table = pyarrow.table({k: list(v) if v.dtype == object else v for k, v in self.columns.items()})
        tmp = Path(f"{os.fspath(path)}.partial")
        pyarrow.parquet.write_table(table, tmp)
        os.replace(tmp, path)

    def __repr__(self) -> str:
        state = "complete" if self.complete else "partial"
        return f"StudyResult({len(self.columns['index'])} of {self.total} samples, {state})"


@dataclass
class CompareResult:
    """``flexrobot compare``'s table (``text``) and its ``--json`` (``json``)."""

    text: str
    json: dict[str, Any]

    def __str__(self) -> str:
        return self.text


def _drives(option: str, drives: Drives | None) -> list[str]:
    """``{joint: profile}`` or ``["JOINT=PROFILE", ...]`` as the CLI's ``--OPTION`` values."""
    if drives is None:
        return []
    if isinstance(drives, str):
        raise TypeError(f"{option}: give a dict {{joint: profile}} or a list of 'JOINT=PROFILE'")
    if isinstance(drives, Mapping):
        return [f"{joint}={profile}" for joint, profile in drives.items()]
    return [str(d) for d in drives]


def _on_off(option: str, value: bool | str) -> bool:
    if isinstance(value, bool):
        return value
    if value in ("on", "off"):
        return value == "on"
    raise ValueError(f"--{option} {value}: expected on or off")


def _maneuver(prescribe, torque, voltage, t_end, residual_from, gravity, rtol, from_equilibrium,
              end_point) -> dict[str, Any]:
    return {
        "prescribe": _drives("prescribe", prescribe),
        "torque": _drives("torque", torque),
        "voltage": _drives("voltage", voltage),
        "t_end": float(t_end),
        "residual_from": None if residual_from is None else float(residual_from),
        "gravity": _on_off("gravity", gravity),
        "rtol": float(rtol),
        "from_equilibrium": bool(from_equilibrium),
        "end_point": end_point,
    }


def _read_robot(path: str | os.PathLike[str], strict: bool) -> str:
    """The file checked as the CLI checks it first (``LoadError``), then its text."""
    _core.load(os.fspath(path), strict=strict)
    return Path(path).read_text(encoding="utf-8")


def _write_whole(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".partial")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


class _Executor:
    """Runs batches of a study: here on threads, or on a Dask cluster (started here or given)."""

    def __init__(self, spec: _Spec, scheduler: Any, workers: int | None, connect_timeout: float):
        self.spec = spec
        self.client = None
        self.cluster = None
        self.own_client = False
        cores = os.cpu_count() or 1
        if scheduler is None:
            self.width = workers or cores
            return
        from distributed import Client, LocalCluster

        if isinstance(scheduler, Client):
            self.client = scheduler
        elif scheduler == "local":
            self.cluster = LocalCluster(
                n_workers=workers or cores, threads_per_worker=1, processes=True,
                dashboard_address=None,
            )
            self.client = Client(self.cluster)
            self.own_client = True
        elif isinstance(scheduler, str):
            try:
                self.client = Client(scheduler, timeout=connect_timeout)
            except (OSError, TimeoutError) as e:
                raise ConnectionError(
                    f"scheduler {scheduler}: not reachable within {connect_timeout} s ({e})"
                ) from None
            self.own_client = True
        else:
            raise TypeError("scheduler: None, 'local', an address 'tcp://HOST:PORT' or a distributed.Client")
        self.width = max(1, sum(self.client.nthreads().values()))

    def run(self, batches: list[list[int]]) -> Iterable[list[str]]:
        """The journal lines of each batch, as the batches finish."""
        if self.client is None:
            design = self.spec.design()
            for batch in batches:
                yield design.evaluate(batch, self.width)
            return
        from distributed import as_completed

        futures = [self.client.submit(_evaluate_batch, self.spec, b, pure=False) for b in batches]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            for f in futures:
                f.cancel()

    def close(self) -> None:
        if self.own_client and self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _batches(indices: list[int], width: int, batch_size: int | None, local: bool) -> list[list[int]]:
    """Batches of sample indices: in-process, one sample per thread and round; on a cluster, about four
    tasks per worker so that the task overhead is amortized and the last tasks stay short."""
    if not indices:
        return []
    size = batch_size or (width if local else max(1, math.ceil(len(indices) / (4 * width))))
    return [indices[k:k + size] for k in range(0, len(indices), size)]


def sweep(
    robot_path: str | os.PathLike[str],
    params: Sequence[str],
    *,
    metrics: Sequence[str],
    t_end: float,
    samples: int | None = None,
    grid: int | None = None,
    monte_carlo: bool = False,
    seed: int = 0,
    prescribe: Drives | None = None,
    torque: Drives | None = None,
    voltage: Drives | None = None,
    residual_from: float | None = None,
    gravity: bool | str = "on",
    rtol: float = 1e-8,
    from_equilibrium: bool = False,
    end_point: str | None = None,
    strict: bool = False,
    joint_dynamics: bool | str = "on",
    out: str | os.PathLike[str] | None = None,
    resume: bool = True,
    scheduler: Any = None,
    workers: int | None = None,
    batch_size: int | None = None,
    max_samples: int | None = None,
    connect_timeout: float = 10.0,
) -> StudyResult:
    """``flexrobot sweep``: a tolerance and worst-case study over parameter intervals.

    ``params`` are ``NAME[@TARGET]=FROM:TO`` and ``metrics`` the CLI's metric names; ``samples`` gives a
    seeded Latin hypercube (32 by default; ``monte_carlo`` for plain Monte Carlo), ``grid`` a full grid
    with that many values per parameter. ``prescribe``/``torque``/``voltage`` are ``{joint: profile}``
    or ``["JOINT=PROFILE"]``. ``out`` is the study's file (the CLI's ``--resume`` journal): each finished
    batch is appended; with ``resume`` the samples already in it are kept and not recomputed, without it
    the file starts over. ``scheduler``: None (threads of this process, ``workers`` of them, default one
    per core), ``"local"`` (a local Dask cluster of ``workers`` processes, default one per core), an
    address ``"tcp://HOST:PORT"`` (``ConnectionError`` if not reachable within ``connect_timeout`` s) or
    a ``distributed.Client``. ``max_samples`` stops after computing that many new samples (the result is
    then partial and the file resumable). Bad input raises ``ValueError`` with the CLI's message.
    """
    if not params:
        raise ValueError("--param: at least one parameter NAME=FROM:TO is required")
    if not metrics:
        raise ValueError("--metric: at least one metric is required")
    if isinstance(params, str) or isinstance(metrics, str):
        raise TypeError("params and metrics are lists of strings")
    if samples is not None and grid is not None:
        raise ValueError("--samples and --grid: give one of them")
    if monte_carlo and samples is None:
        raise ValueError("--monte-carlo needs --samples")
    if max_samples is not None and max_samples < 0:
        raise ValueError(f"max_samples {max_samples}: must not be negative")
    if grid is not None:
        sampling, count = "grid", int(grid)
    else:
        sampling, count = ("mc" if monte_carlo else "lhs"), int(32 if samples is None else samples)
    maneuver = _maneuver(prescribe, torque, voltage, t_end, residual_from, gravity, rtol,
                         from_equilibrium, end_point)
    spec = _Spec(
        source=_read_robot(robot_path, strict), name=os.fspath(robot_path), params=tuple(params),
        metrics=tuple(metrics), sampling=sampling, count=count, seed=int(seed),
        maneuver=tuple(sorted((k, tuple(v) if isinstance(v, list) else v) for k, v in maneuver.items())),
        strict=bool(strict), joint_dynamics=_on_off("joint-dynamics", joint_dynamics),
    )
    design = spec.design()
    path = None if out is None else Path(out)
    text = design.journal_header()
    done: list[int] = []
    if path is not None and resume and path.exists():
        done, text = design.read_journal(path.read_text(encoding="utf-8"))
    if path is not None:
        _write_whole(path, text)
    have = set(done)
    todo = [i for i in range(design.sample_count) if i not in have]
    if max_samples is not None:
        todo = todo[:max_samples]
    parts = [text]
    evaluated = 0
    if todo:
        executor = _Executor(spec, scheduler, workers, connect_timeout)
        try:
            batches = _batches(todo, executor.width, batch_size, executor.client is None)
            with open(path, "a", encoding="utf-8") if path is not None else _NoFile() as journal:
                for lines in executor.run(batches):
                    chunk = "".join(lines)
                    # One write per batch of whole lines: a killed driver leaves whole lines, at most
                    # an incomplete last one, which the next read drops.
                    journal.write(chunk)
                    journal.flush()
                    parts.append(chunk)
                    evaluated += len(lines)
        finally:
            executor.close()
    return _result(design, "".join(parts), evaluated, path)


class _NoFile:
    """The journal of a study without ``out``: kept in memory only."""

    def __enter__(self) -> _NoFile:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def write(self, text: str) -> None:
        return None

    def flush(self) -> None:
        return None


def _result(design: Any, text: str, evaluated: int, path: Path | None) -> StudyResult:
    rows = design.samples(text)
    parameters, metrics = design.parameters, design.metrics
    columns: dict[str, np.ndarray] = {"index": np.array([r[0] for r in rows], dtype=np.int64)}
    values = np.array([r[1] for r in rows], dtype=float).reshape(len(rows), len(parameters))
    for k, p in enumerate(parameters):
        columns[p] = values[:, k]
    nan = [math.nan] * len(metrics)
    figures = np.array([nan if r[2] is None else r[2] for r in rows], dtype=float)
    figures = figures.reshape(len(rows), len(metrics))
    for k, m in enumerate(metrics):
        columns[m] = figures[:, k]
    columns["error"] = np.array([r[3] for r in rows], dtype=object)
    result = StudyResult(
        parameters=parameters, metrics=metrics, columns=columns,
        complete=len(rows) == design.sample_count, evaluated=evaluated, total=design.sample_count,
        path=path,
    )
    if result.complete:
        result.csv, report = design.report(text)
        result.json = json.loads(report)
        result.worst = result.json["worst"]
    return result


def compare(
    robot_paths: Sequence[str | os.PathLike[str]],
    *,
    t_end: float,
    prescribe: Drives | None = None,
    torque: Drives | None = None,
    voltage: Drives | None = None,
    residual_from: float | None = None,
    gravity: bool | str = "on",
    rtol: float = 1e-8,
    from_equilibrium: bool = False,
    end_point: str | None = None,
    free: Sequence[str] = (),
    frequencies: int = 2,
    strict: bool = False,
    joint_dynamics: bool | str = "on",
) -> CompareResult:
    """``flexrobot compare``: one maneuver on several designs (one robot file each), one table: masses,
    first natural frequencies, peak and residual end-point errors per axis, peak joint torques."""
    if isinstance(robot_paths, (str, os.PathLike)) or not robot_paths:
        raise ValueError("robot_paths: give a list of robot files, one per design")
    designs = [(os.fspath(p), _read_robot(p, strict)) for p in robot_paths]
    maneuver = _maneuver(prescribe, torque, voltage, t_end, residual_from, gravity, rtol,
                         from_equilibrium, end_point)
    text, report = _core.compare_designs(
        designs, maneuver, list(free), int(frequencies), bool(strict),
        _on_off("joint-dynamics", joint_dynamics),
    )
    return CompareResult(text=text, json=json.loads(report))
