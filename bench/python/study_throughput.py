"""Samples per second of flexrobot.sweep: one process on one thread, the same process on one thread per
core, and a local Dask cluster of two worker processes, side by side in one run on one machine.

Each configuration runs the same seeded study (the paper rig, two parameters, a 2 s maneuver) in
interleaved rounds; the figure is the median over the rounds. The cluster is started once, outside the
timing (its start-up is reported separately), so its figure is the steady rate a long study sees.

    python bench/python/study_throughput.py [--samples 24] [--rounds 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import flexrobot

RIG = Path(__file__).resolve().parents[2] / "robots" / "paper_rig_roll0.urdf"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=24)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    study = dict(
        params=["zeta_L=-0.1:0.1", "payload=0:0.2"], samples=a.samples, seed=1,
        prescribe={"motor": "cycloidal:0.3,1"}, t_end=2.0, metrics=["peak_error", "residual_error"],
    )
    from distributed import Client, LocalCluster

    started = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    start_up = time.perf_counter() - started
    configs = {
        "1 process, 1 thread": dict(workers=1),
        "1 process, 2 threads": dict(workers=2),
        "Dask, 2 local workers": dict(scheduler=client),
    }
    rates: dict[str, list[float]] = {k: [] for k in configs}
    reference = None
    try:
        for _ in range(a.rounds):
            for name, how in configs.items():
                t = time.perf_counter()
                r = flexrobot.sweep(RIG, **study, **how)
                rates[name].append(a.samples / (time.perf_counter() - t))
                reference = reference or r.csv
                assert r.csv == reference, f"{name}: other samples"
    finally:
        client.close()
        cluster.close()
    base = statistics.median(rates["1 process, 1 thread"])
    print(f"{a.samples} samples x {a.rounds} rounds; cluster start-up {start_up:.2f} s")
    print(f"{'configuration':24} {'samples/s (median)':>20} {'min':>8} {'max':>8} {'ratio':>7}")
    for name, rs in rates.items():
        m = statistics.median(rs)
        print(f"{name:24} {m:20.2f} {min(rs):8.2f} {max(rs):8.2f} {m / base:7.2f}")


if __name__ == "__main__":
    main()
