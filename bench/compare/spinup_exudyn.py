#!/usr/bin/env python3
"""Flexible, side by side: the Kane-Ryan-Banerjee spin-up beam in flexrobot and in Exudyn.

    bench/compare/run.sh                      # the documented way
    python bench/compare/spinup_exudyn.py --flexrobot target/release/flexrobot --omega 6 \
        --out bench/compare/results/spinup.json

The benchmark (T. R. Kane, R. R. Ryan, A. K. Banerjee, J. Guidance 10(2), 1987; robots/rotating_beam.urdf):
a uniform cantilever, L = 10 m, rho*A = 1.2 kg/m, EI = 1.4e4 N m^2 (EA = 2.8e7 N), clamped on the axis of a hub
whose angle is prescribed, theta(t) = (w_s/T)[t^2/2 + (T/2pi)^2 (cos(2pi t/T) - 1)] for t < T and
w_s (t - T/2) after (KRB eq. (57); chain::Profile::spin_up), T = 15 s, no gravity, run to 20 s. Compared: the tip
deflection w(L, t) in the rotating hub frame (along the hub's y axis), sampled every 0.05 s.

flexrobot: `flexrobot simulate` on a copy of the URDF with 2, 4 or 8 assumed modes per plane (DOP853 at the
given tolerances). Exudyn: ObjectANCFCable2D elements (absolute nodal coordinates, fully nonlinear, axially
extensible) in the plane; the hub is a RigidBody2D whose x, y are held and whose angle follows theta(t) through a
CoordinateConstraint with a Python offset user function; the first cable element is clamped to the hub by a
GenericJoint (x, y and the rotation about z). Generalized-alpha (spectral radius 0.9), fixed step h, Newton
absolute tolerance 1e-5 N (Exudyn's default 1e-10 is below the round-off of the axial forces, EA = 2.8e7 N, and
the step-size control then shrinks the steps tenfold), sparse solver; w = -sin(theta) x_tip + cos(theta) y_tip.

Accuracy and cost: each library is refined until its own tip history converges; the error of a run is
max_t |w(t) - w_ref(t)| / max_t |w_ref(t)| against that library's finest run. "Matched accuracy" takes, for each
library, the cheapest run whose error is <= --match (default 1e-3); the wall-time ratio is Exudyn's over ours.
The two converged histories are also compared with each other (the model difference: ANCF's axial
extensibility and full nonlinearity against assumed modes with foreshortening). Two wall times per run, median
(min, max) of --repeat runs (runs over 5 s once): `total` is flexrobot's whole `flexrobot simulate` process (start,
URDF load, model build, integration, CSV write) and Exudyn's model build + Assemble + SolveDynamic in this
process; `solve` is the integration alone (flexrobot's `simulated ... in X s`, printed to 10 ms; Exudyn's
SolveDynamic). The ratio at matched accuracy uses `total` (it resolves the short runs), with `solve` beside it.
"""

import argparse
import json
import platform
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
URDF = REPO / "robots" / "rotating_beam.urdf"
L, RHO_A, EI, EA = 10.0, 1.2, 1.4e4, 2.8e7
HUB_MASS, HUB_IZZ = 0.5, 6.25e-4
T_SPIN, T_END, DT_OUT = 15.0, 20.0, 0.05


def theta(t, omega):
    if t < T_SPIN:
        return omega / T_SPIN * (t * t / 2 + (T_SPIN / (2 * np.pi)) ** 2 * (np.cos(2 * np.pi * t / T_SPIN) - 1))
    return omega * (t - T_SPIN / 2)


def exudyn_run(omega, elements, h):
    import exudyn as exu
    from exudyn.itemInterface import (CoordinateConstraint, GenericJoint, MarkerBodyRigid, MarkerNodeCoordinate,
                                      NodePointGround, NodePoint2DSlope1, NodeRigidBody2D, ObjectANCFCable2D,
                                      ObjectGround, ObjectRigidBody2D, SensorNode)

    t_build = time.perf_counter()
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.AddObject(ObjectGround())
    n_hub = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0]))
    hub = mbs.AddObject(ObjectRigidBody2D(physicsMass=HUB_MASS, physicsInertia=HUB_IZZ, nodeNumber=n_hub))
    m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    for k in range(3):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n_hub, coordinate=k))
        if k < 2:
            mbs.AddObject(CoordinateConstraint(markerNumbers=[m_ground, m]))
        else:
            mbs.AddObject(CoordinateConstraint(markerNumbers=[m_ground, m],
                                               offsetUserFunction=lambda mbs, t, i, off: theta(t, omega)))
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[L * i / elements, 0, 1, 0]))
             for i in range(elements + 1)]
    cables = [mbs.AddObject(ObjectANCFCable2D(length=L / elements, massPerLength=RHO_A, bendingStiffness=EI,
                                              axialStiffness=EA, nodeNumbers=[nodes[i], nodes[i + 1]]))
              for i in range(elements)]
    m_hub = mbs.AddMarker(MarkerBodyRigid(bodyNumber=hub, localPosition=[0, 0, 0]))
    m_root = mbs.AddMarker(MarkerBodyRigid(bodyNumber=cables[0], localPosition=[0, 0, 0]))
    mbs.AddObject(GenericJoint(markerNumbers=[m_hub, m_root], constrainedAxes=[1, 1, 0, 0, 0, 1]))
    s_tip = mbs.AddSensor(SensorNode(nodeNumber=nodes[-1], storeInternal=True,
                                     outputVariableType=exu.OutputVariableType.Position))
    s_hub = mbs.AddSensor(SensorNode(nodeNumber=n_hub, storeInternal=True,
                                     outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = T_END
    ti.numberOfSteps = int(round(T_END / h))
    ti.verboseMode = 0
    ti.adaptiveStep = False
    ti.generalizedAlpha.spectralRadius = 0.9
    ti.newton.absoluteTolerance = 1e-5
    ss.linearSolverType = exu.LinearSolverType.EigenSparse
    ss.solutionSettings.sensorsWritePeriod = DT_OUT
    ss.solutionSettings.writeSolutionToFile = False
    t0 = time.perf_counter()
    mbs.SolveDynamic(ss)
    wall = time.perf_counter() - t0
    total = time.perf_counter() - t_build
    tip, hubc = mbs.GetSensorStoredData(s_tip), mbs.GetSensorStoredData(s_hub)
    th = hubc[:, 3]
    w = -np.sin(th) * tip[:, 1] + np.cos(th) * tip[:, 2]
    return tip[:, 0], w, wall, total


def ours_run(exe, omega, modes, rtol, atol, workdir):
    urdf = Path(workdir) / f"rotating_beam_{modes}.urdf"
    urdf.write_text(re.sub(r'modes="\d+"', f'modes="{modes}"', URDF.read_text()))
    csv = Path(workdir) / f"spinup_{modes}.csv"
    args = [exe, "simulate", str(urdf), "--t-end", str(T_END), "--prescribe", f"hub_joint=spinup:{omega},{T_SPIN}",
            "--gravity", "off", "--dt-out", str(DT_OUT), "--rtol", str(rtol), "--atol", str(atol), "--out", str(csv)]
    t0 = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    process = time.perf_counter() - t0
    m = re.search(r"in ([0-9.]+) s: \d+ samples, (\d+) steps \((\d+) rejected\), (\d+) evaluations", out)
    rows = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    return rows["t"], rows["tip_w:beam"], float(m.group(1)), process, int(m.group(2)), int(m.group(4))


def history_error(t, w, t_ref, w_ref):
    wr = np.interp(t, t_ref, w_ref)
    return float(np.abs(w - wr).max() / np.abs(w_ref).max())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexrobot", default=str(REPO / "target" / "release" / "flexrobot"))
    ap.add_argument("--omega", type=float, default=6.0)
    ap.add_argument("--out", default=str(HERE / "results" / "spinup.json"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--match", type=float, default=1e-3)
    ap.add_argument("--smoke", action="store_true", help="coarse runs only (a quick check that both sides run)")
    args = ap.parse_args()
    import exudyn

    if args.smoke:
        exu_grid, ours_grid = [(2, 0.01), (4, 0.01)], [(2, 1e-6, 1e-8), (4, 1e-8, 1e-10)]
    else:
        exu_grid = [(2, 0.01), (4, 0.01), (8, 0.01), (8, 0.005), (8, 0.0025), (16, 0.0025), (16, 0.00125)]
        ours_grid = [(2, 1e-6, 1e-8), (4, 1e-6, 1e-8), (4, 1e-8, 1e-10), (8, 1e-10, 1e-12)]
    # Interleaved rounds (every configuration once per round, both libraries) so that a change of the machine's
    # load hits both sides alike; a configuration whose first run takes over 5 s runs once.
    configs = [("exudyn", f"exudyn elements={ne} h={h}", (ne, h)) for ne, h in exu_grid] + \
              [("flexrobot", f"flexrobot modes={m} rtol={rt:g}", (m, rt, at)) for m, rt, at in ours_grid]
    samples = {key: [] for _, key, _ in configs}  # (solve, total) per run
    hist, extra, failed = {}, {}, []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeat):
            for lib, key, c in configs:
                if key in failed or (r > 0 and samples[key][0][0] > 5.0):
                    continue
                if lib == "exudyn":
                    try:
                        t, w, solve, total = exudyn_run(args.omega, *c)
                    except exudyn.SolverError as e:  # recorded, not fatal: a coarse setting may not converge
                        failed.append(key)
                        extra[key] = str(e)
                        print(f"{key:36s} failed: {e}", flush=True)
                        continue
                else:
                    t, w, solve, total, steps, evals = ours_run(args.flexrobot, args.omega, *c, tmp)
                    extra[key] = {"modes": c[0], "rtol": c[1], "atol": c[2], "steps": steps, "evaluations": evals}
                samples[key].append((solve, total))
                hist[key] = (t, w)
                print(f"round {r + 1}: {key:36s} solve {solve:8.3f} s, total {total:8.3f} s", flush=True)
    runs = {"exudyn": [], "flexrobot": []}  # each ordered coarse to fine; the last is the reference
    for lib, key, c in configs:
        if key in failed:
            runs.setdefault("exudyn_failed", []).append({"key": key, "error": extra[key]})
            continue
        t, w = hist[key]
        solve, total = np.array(samples[key]).T
        row = {"key": key, "wall_s": float(np.median(solve)), "wall_min_s": float(solve.min()),
               "wall_max_s": float(solve.max()), "total_s": float(np.median(total)),
               "total_min_s": float(total.min()), "total_max_s": float(total.max()), "repeats": len(solve),
               "peak_w": float(w[np.abs(w).argmax()]), "t_peak": float(t[np.abs(w).argmax()]),
               "w_at_7_5": float(np.interp(7.5, t, w))}
        row.update({"elements": c[0], "h": c[1]} if lib == "exudyn" else extra[key])
        runs[lib].append(row)

    ref = {lib: runs[lib][-1]["key"] for lib in ("exudyn", "flexrobot")}  # the finest run of each library
    for lib in ref:
        tr, wr = hist[ref[lib]]
        for r in runs[lib]:
            r["error_vs_own_finest"] = history_error(*hist[r["key"]], tr, wr)
    te, we = hist[ref["exudyn"]]
    for r in runs["flexrobot"]:
        r["error_vs_exudyn_finest"] = history_error(*hist[r["key"]], te, we)
    to, wo = hist[ref["flexrobot"]]
    converged_gap = history_error(to, wo, te, we)
    t_after = to >= 17.0
    matched = {}
    for lib in ref:
        ok = [r for r in runs[lib][:-1] if r["error_vs_own_finest"] <= args.match]
        matched[lib] = min(ok, key=lambda r: r["wall_s"])["key"] if ok else None
    ratio = None
    if matched["exudyn"] and matched["flexrobot"]:
        e = next(r for r in runs["exudyn"] if r["key"] == matched["exudyn"])
        o = next(r for r in runs["flexrobot"] if r["key"] == matched["flexrobot"])
        ratio = {"total": e["total_s"] / o["total_s"], "total_low": e["total_min_s"] / o["total_max_s"],
                 "total_high": e["total_max_s"] / o["total_min_s"], "solve": e["wall_s"] / o["wall_s"],
                 "solve_low": e["wall_min_s"] / o["wall_max_s"], "solve_high": e["wall_max_s"] / o["wall_min_s"]}
    out = {
        "generator": "bench/compare/spinup_exudyn.py",
        "benchmark": {"omega_s": args.omega, "T_s": T_SPIN, "t_end": T_END, "dt_out": DT_OUT, "L": L, "rhoA": RHO_A,
                      "EI": EI, "EA": EA, "robot": "robots/rotating_beam.urdf"},
        "versions": {"exudyn": exudyn.__version__, "numpy": np.__version__, "python": platform.python_version()},
        "runs": runs,
        "finest": ref,
        "converged_gap_flexrobot_vs_exudyn": converged_gap,
        "converged_gap_note": "max_t |w_ours - w_exudyn| / max|w_exudyn|, finest runs of each",
        "max_abs_w_after_17s": {"flexrobot": float(np.abs(wo[t_after]).max()),
                                "exudyn": float(np.abs(we[te >= 17.0]).max())},
        "match_tolerance": args.match,
        "matched": matched,
        "wall_ratio_exudyn_over_flexrobot_at_match": ratio,
        "load_average": Path("/proc/loadavg").read_text().split()[:3],
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps({k: out[k] for k in ("finest", "converged_gap_flexrobot_vs_exudyn", "matched",
                                          "wall_ratio_exudyn_over_flexrobot_at_match", "max_abs_w_after_17s")},
                     indent=1))


if __name__ == "__main__":
    main()
