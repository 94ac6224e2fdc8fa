#!/usr/bin/env python3
"""Flexible, side by side: the two-link arm of robots/two_link_arm.urdf (planar) and two_link_arm_roll30.urdf
(link 2 rolled 30 deg, bending in both planes) in flexrobot and in Exudyn.

    bench/compare/run.sh                      # the documented way
    python bench/compare/two_link_exudyn.py --flexrobot target/release/flexrobot \
        --out bench/compare/results/two_link.json
    python bench/compare/two_link_exudyn.py --no-exudyn      # flexrobot only, against the committed Exudyn
                                                             # reference
    python bench/compare/two_link_exudyn.py --series "NAME|basis=clamped-free|modes=2,4|ref-modes=16|grid=rosw:1e-3"
    python bench/compare/two_link_exudyn.py --twist --twist-refine   # the twist study only (below)

The manoeuvre: both joints prescribed, shoulder = cycloidal:1.2,1.6 and elbow = cycloidal:0.8,0.8 (flexrobot's
profiles), gravity off, 3 s; the tips bend by up to 11 % (link 1) and 4 % (link 2) of their lengths. Compared,
sampled every 5 ms: each link's tip deflection in its clamp frame (`tip_w:LINK`, in the rolled variant also
`tip_v:LINK`) and the world position of link 2's tip (`ee_x`, `ee_y`, `ee_z`), defined alike in both codes
(two_link_models.py's doc). Error of a run, per quantity: max_t |y(t) - y_ref(t)| / max_t |y_ref(t)| (the
reference interpolated to the run's samples), against (i) the same library's finest run and (ii) Exudyn's
finest run; a run's `error` is the largest over the quantities.

flexrobot: `flexrobot simulate` on a copy of the robot file with `modes` set on every flex:beam (and the
variant's attributes, VARIANT_ATTRS: on the planar variant `modes_v="0"`, the planar model Exudyn's cables
solve; and any `--beam-attr [LINK:]NAME=VALUE`), in series (--series; DEFAULT_SERIES: the loaded basis `clamped-tip-mass`, the
robot files' default, and `clamped-free`, each named explicitly so that the tables do not depend on the files'
pins): each series has its beam attributes, its modes x method x rtol grid (atol = rtol/100) and its own finest
run (its ref-modes, RODAS4 at rtol 1e-8), against which its runs' errors are taken; the series' finest runs are
also compared with each other. All runs of all series and of Exudyn are timed in the same interleaved rounds.
Exudyn (two_link_models.py): planar ANCF cables, and for the rolled variant geometrically exact 3-D beams
(torsion-rigid, GJ x 1000, against flexrobot's links without twist), generalized-alpha (rho_inf = 0.9) at a
fixed step, sparse solver, Newton absolute tolerance 1e-5 (the default 1e-10 lies below the round-off of the
axial forces, EA = E A of the bars; the step control then cuts the step below 1e-5 s);
refined in elements and step until the tip histories converge. "Exudyn at its defaults": 8 elements per link,
SimulationSettings() as constructed (numberOfSteps 100, i.e. h = 0.03 s for 3 s, adaptive step, dense solver,
modified Newton, rho_inf = 0.9) but for endTime, the sensor output and that one Newton tolerance; also with
h = 1e-3 (a user's usual first step); the run at literally every default is timed over its first --literal-t s.

Checks (not in the tables; flexrobot's runs with the first series): EA / 10 and, for the rolled arm, GJ = the
bars' own torsion stiffness against the torsion-rigid model; the spatial model at roll 0 against the planar one;
for both variants a small motion (both angles x 0.1, deflections x 0.1, so that the beam's geometric
nonlinearity drops out) against Exudyn's at that motion (the planar finest; for the rolled arm 32 elements,
h = 2.5 ms), at --small-modes and ref-modes, and with a truncation error proportional to 1/N extrapolated away,
beside the same for the full motion; the natural frequencies at rest (joints held) of flexrobot's basis against
the planar elements.

The twist study (--twist, alone): the rolled arm with twisting links (`modes_t` = 0, 1, 2, 4 on both links,
`poisson` = two_link_models.POISSON on their material: the G of Exudyn's section; the first series' ref-modes
loaded bending modes, RODAS4 at rtol 1e-8) against Exudyn with the bars' own GJ (32 elements, h = 2.5 ms;
--twist-refine adds 64 elements at h = 1.25 and 0.625 ms, the last the reference) and the torsion-rigid pair,
at the full motion and at the small one; it writes results/two_link_twist.json and Exudyn's histories with GJ to
results/two_link_twist_exudyn_reference.csv (the reference of tests/cli_torsion_exudyn.rs). A beam attribute
`material.NAME=VALUE` (--beam-attr, --series) sets NAME on the beam's <flex:material>.

Wall times, median (min, max) of --repeat runs (a configuration whose first run takes over 5 s runs once),
in interleaved rounds: `total` is flexrobot's whole `flexrobot simulate` process (start, URDF load, model
build, integration, CSV write) and Exudyn's model build + Assemble + SolveDynamic in this process; `solve` is
the integration alone (flexrobot's `simulated ... in X s`; Exudyn's SolveDynamic); `cpu` is the CPU time of
the same span as `total` (less sensitive to a shared machine's load). Matched accuracy, per series: for each
tolerance, the cheapest run (median total) of each library within it of its own finest run (the finest
excluded), and of each within it of Exudyn's finest; and Exudyn at its defaults against the cheapest flexrobot
run within 5e-2 of Exudyn's finest. Ratios are Exudyn / flexrobot: the medians', and the range the repeats'
extremes allow. Exudyn's runs are not cached: each is run in this process, --repeat times unless its first run
takes over 5 s.
"""

import argparse
import io
import json
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE))
import two_link_models as models  # noqa: E402

ROBOTS = {"planar": REPO / "robots" / "two_link_arm.urdf", "roll30": REPO / "robots" / "two_link_arm_roll30.urdf"}
# flexrobot's beam attributes per variant, before --beam-attr and the series': the planar variant keeps only the
# in-plane shapes (modes_v = 0), the model of Exudyn's planar cables, which have no out-of-plane field (the
# robot file's out-of-plane shapes stay exactly zero on this motion but cost every evaluation; the shipped
# file's cost is two_link_matched.py's); the rolled variant bends in both planes, in both codes.
VARIANT_ATTRS = {"planar": ["modes_v=0"], "roll30": []}
MOTION = ((1.2, 1.6), (0.8, 0.8))  # (angle rad, duration s) of the shoulder and the elbow
T_END, DT_OUT, SMALL = 3.0, 0.005, 0.1
TOLERANCES = (1e-2, 5e-2)
QUANTITIES = {"planar": ["tip_w:link1", "tip_w:link2", "ee_x", "ee_y"],
              "roll30": ["tip_w:link1", "tip_v:link1", "tip_w:link2", "tip_v:link2", "ee_x", "ee_y", "ee_z"]}
S = models.Settings
# Exudyn refinement, coarse to fine; the last entry is the converged reference.
EXUDYN_GRID = {"planar": [S(2, 5e-3), S(4, 1e-2), S(4, 5e-3), S(4, 2.5e-3), S(8, 5e-3), S(8, 2.5e-3), S(8, 1e-3),
                          S(16, 2.5e-3), S(16, 1e-3), S(32, 1e-3), S(32, 5e-4)],
               "roll30": [S(4, 5e-3), S(8, 5e-3), S(8, 2.5e-3), S(16, 2.5e-3), S(32, 2.5e-3), S(32, 1.25e-3),
                          S(64, 1.25e-3)]}
EXUDYN_DEFAULTS = {"planar": [S(8, defaults=True), S(8, 1e-3, defaults=True)], "roll30": []}
# flexrobot's series (--series): the loaded basis (the robot files' default) and the clamped-free one
DEFAULT_SERIES = ["loaded|basis=clamped-tip-mass|modes=1,2,4,8|ref-modes=12|"
                  "grid=dop853:1e-5 rodas:1e-3,1e-4,1e-6 rosw:1e-3,1e-4,1e-6 auto:1e-3,1e-4,1e-6",
                  "clamped-free|basis=clamped-free|modes=1,2,4,8,16|ref-modes=32|grid=rodas:1e-3,1e-4 rosw:1e-3,1e-4"]
SMOKE_GRID = {"planar": [S(2, 1e-2), S(4, 1e-2)], "roll30": [S(2, 1e-2), S(4, 1e-2)]}


def motion(scale=1.0):
    return tuple((a * scale, d) for a, d in MOTION)


def history_error(run, ref, quantities):
    """Per quantity, max_t |y - y_ref| / max |y_ref| with the reference interpolated to the run's samples."""
    out = {}
    for q in quantities:
        yr = np.interp(run["t"], ref["t"], ref[q])
        out[q] = float(np.abs(run[q] - yr).max() / np.abs(ref[q]).max())
    return out


# ------------------------------------------------------------------------------------------------- flexrobot

def parse_grid(text):
    """`METHOD:RTOL,RTOL METHOD:RTOL ...` -> [(method, [rtol, ...]), ...]."""
    return [(g.split(":")[0], [float(x) for x in g.split(":")[1].split(",")]) for g in text.split()]


def parse_series(text, args):
    """--series NAME|modes=1,2|ref-modes=16|grid=rodas:1e-3 rosw:1e-4|basis=clamped-tip-mass (module doc)."""
    name, *fields = text.split("|")
    if not re.fullmatch(r"[\w.-]+", name):
        raise SystemExit(f"--series {text!r}: the name {name!r} must be a word")
    sr = {"name": name, "spec": [], "modes": args.modes, "grid": args.grid, "ref_modes": args.ref_modes}
    for f in fields:
        key, _, value = f.partition("=")
        if key == "modes":
            sr["modes"] = [int(x) for x in value.split(",")]
        elif key == "ref-modes":
            sr["ref_modes"] = int(value)
        elif key == "grid":
            sr["grid"] = parse_grid(value)
        else:
            sr["spec"].append(f)
    sr["attrs"] = parse_beam_attrs(sr["spec"])
    return sr


def parse_beam_attrs(items):
    out = []
    for item in items:
        m = re.fullmatch(r"(?:([A-Za-z_][\w-]*):)?([A-Za-z_][\w.-]*)=(.*)", item)
        if not m:
            raise SystemExit(f"--beam-attr {item!r}: expected [LINK:]NAME=VALUE")
        out.append((m.group(1), m.group(2), m.group(3)))
    return out


def ours_run(exe, robot, modes, method, rtol, attrs, workdir, t_end=T_END, scale=1.0, tag="", columns=True,
             pipe=False):
    """One `flexrobot simulate` run, its CSV holding only the compared columns (`--columns`: t and the
    robot's QUANTITIES, what Exudyn's sensors record), so that the rows skip what nothing reads;
    `columns=False`: every column (for a binary without the option). `pipe=True`: the CSV comes back on a
    pipe (`--out -`, the summary on stderr) instead of a file, as Exudyn's sensors come back in memory."""
    variant = next(v for v, r in ROBOTS.items() if Path(r).resolve() == Path(robot).resolve())
    text = models.set_beam_attributes(Path(robot).read_text(), [(None, "modes", str(modes))] + attrs)
    urdf = Path(workdir) / f"{Path(robot).stem}_{modes}{tag}.urdf"
    urdf.write_text(text)
    csv = urdf.with_suffix(".csv")
    (a1, d1), (a2, d2) = motion(scale)
    args = [exe, "simulate", str(urdf), "--t-end", str(t_end), "--prescribe", f"shoulder=cycloidal:{a1:.17g},{d1}",
            "--prescribe", f"elbow=cycloidal:{a2:.17g},{d2}", "--gravity", "off", "--method", method,
            "--rtol", f"{rtol:g}", "--atol", f"{rtol * 1e-2:g}", "--dt-out", str(DT_OUT), "--quiet", "--out", "-" if pipe else str(csv)]
    if columns:
        args += ["--columns", ",".join(["t"] + QUANTITIES[variant])]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(args, capture_output=True, text=True)
    total = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: exit {proc.returncode}: {proc.stderr.strip()}")
    summary = proc.stderr if pipe else proc.stdout
    m = re.search(r"in ([0-9.]+) s: \d+ samples, (\d+) steps \((\d+) rejected\), (\d+) evaluations", summary)
    rows = np.genfromtxt(io.StringIO(proc.stdout) if pipe else csv, delimiter=",", names=True, deletechars="")
    hist = {k: rows[k] for k in rows.dtype.names}
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    stats = {"steps": int(m.group(2)), "rejected": int(m.group(3)), "evaluations": int(m.group(4))}
    return hist, float(m.group(1)), total, cpu, stats


def ours_modes(exe, robot, modes, attrs, workdir, count):
    """flexrobot's natural frequencies at rest, joints held (`flexrobot modes`): the lowest `count` w modes."""
    urdf = Path(workdir) / f"{Path(robot).stem}_{modes}_modes.urdf"
    urdf.write_text(models.set_beam_attributes(Path(robot).read_text(), [(None, "modes", str(modes))] + attrs))
    proc = subprocess.run([exe, "modes", str(urdf), "--gravity", "off", "--json"], capture_output=True, text=True)
    if proc.returncode != 0:
        raise subprocess.CalledProcessError(proc.returncode, proc.args, proc.stdout, proc.stderr)
    out = proc.stdout
    data = json.loads(out)
    return [m["frequency_hz"] for m in data["modes"] if m["dominant"]["plane"] == "w"][:count]


# ------------------------------------------------------------------------------------------------- the study

class Timer:
    """Interleaved rounds: every configuration once per round, so that a change of load hits all alike."""

    def __init__(self, repeat):
        self.repeat, self.samples, self.hist, self.extra, self.failed = repeat, {}, {}, {}, {}

    def run(self, configs):
        for r in range(self.repeat):
            for key, fn in configs:
                if key in self.failed or (r > 0 and self.samples[key][0][1] > 5.0):
                    continue
                try:
                    hist, solve, total, cpu, stats = fn()
                except Exception as e:  # recorded, not fatal: a coarse setting may not converge
                    self.failed[key] = f"{type(e).__name__}: {e}"
                    print(f"{key:60s} failed: {e}", flush=True)
                    continue
                self.samples.setdefault(key, []).append((solve, total, cpu))
                self.hist[key], self.extra[key] = hist, stats
                print(f"round {r + 1}: {key:60s} solve {solve:8.3f} s, total {total:8.3f} s, cpu {cpu:8.3f} s",
                      flush=True)

    def row(self, key, **settings):
        solve, total, cpu = np.array(self.samples[key]).T
        med = lambda x: {"median": float(np.median(x)), "min": float(x.min()), "max": float(x.max())}
        return {"key": key, **settings, "solve_s": med(solve), "total_s": med(total), "cpu_s": med(cpu),
                "repeats": len(solve), "stats": self.extra[key]}


def exudyn_fn(variant, arm, s, scale=1.0, roll=None, t_end=T_END):
    def fn():
        if variant == "planar":
            hist, (solve, cpu, total, stats) = models.planar(arm, s, motion(scale), t_end, DT_OUT)
        else:
            hist, (solve, cpu, total, stats) = models.spatial(arm, s, motion(scale), t_end, DT_OUT, roll)
        return hist, solve, total, cpu, stats
    return fn


def exudyn_settings(s):
    return {"elements": s.elements, "h": s.h, "ea_factor": s.ea_factor, "gj_factor": s.gj_factor,
            "newton_abs_tol": s.newton_abs_tol, "defaults": s.defaults}


def series_key(sr, modes, method, rtol):
    return f"flexrobot {sr['name']} modes={modes} {method} rtol={rtol:g}"


def add_errors(r, h, own, exu_ref, quantities):
    """A run's peaks and its errors against its own library's finest run and against Exudyn's finest."""
    r["peak"] = {q: float(h[q][np.abs(h[q]).argmax()]) for q in quantities}
    r["error_vs_own_finest"] = history_error(h, own, quantities)
    r["error_vs_exudyn_finest"] = history_error(h, exu_ref, quantities)
    r["error"] = max(r["error_vs_own_finest"].values())
    r["error_exudyn"] = max(r["error_vs_exudyn_finest"].values())


def study_variant(variant, args, attrs, workdir, ref_csv):
    robot, quantities = ROBOTS[variant], QUANTITIES[variant]
    arm = models.read_arm(robot)
    model = "planar" if variant == "planar" else "spatial"
    smoke = args.smoke
    t_end = 0.5 if smoke else T_END
    timer = Timer(args.repeat)
    configs, exu_rows = [], []
    if not args.no_exudyn:
        grid = SMOKE_GRID[variant] if smoke else EXUDYN_GRID[variant]
        for s in grid + ([] if smoke else EXUDYN_DEFAULTS[variant]):
            key = models.label(s, model)
            configs.append((key, exudyn_fn(variant, arm, s, t_end=t_end)))
            exu_rows.append((key, s))
    for sr in args.series:
        sr["ref_modes_run"] = 4 if smoke else sr["ref_modes"]
        grid = [(m, meth, rt) for m in sr["modes"] for meth, rtols in sr["grid"] for rt in rtols]
        grid.append((sr["ref_modes_run"], "rodas", 1e-8))
        sr["rows"] = []
        for m, meth, rt in grid:
            key = series_key(sr, m, meth, rt)
            if any(k == key for k, _ in configs):
                continue
            fn = (lambda m=m, meth=meth, rt=rt, at=attrs + sr["attrs"]:
                  ours_run(args.flexrobot, robot, m, meth, rt, at, workdir, t_end, tag=f"_{sr['name']}"))
            configs.append((key, fn))
            sr["rows"].append((key, {"modes": m, "method": meth, "rtol": rt, "atol": rt * 1e-2}))
    timer.run(configs)

    out = {"robot": str(robot.relative_to(REPO)), "model": model, "quantities": quantities, "runs": {}}
    out["runs"]["exudyn"] = [timer.row(k, **exudyn_settings(s)) for k, s in exu_rows if k not in timer.failed]
    out["failed"] = timer.failed
    finest = {}
    if not args.no_exudyn:
        grid_keys = [k for k, s in exu_rows if not s.defaults and k not in timer.failed]
        if not grid_keys:
            raise SystemExit(f"{variant}: every Exudyn run failed: {timer.failed}")
        finest["exudyn"] = grid_keys[-1]
        exu_ref = timer.hist[finest["exudyn"]]
    else:
        exu_ref = read_reference(ref_csv, variant)
        finest["exudyn"] = f"the committed reference ({Path(ref_csv).name})"
    out["finest"] = finest
    for r in out["runs"]["exudyn"]:
        add_errors(r, timer.hist[r["key"]], exu_ref, exu_ref, quantities)
    out["series"] = {}
    for sr in args.series:
        fin = series_key(sr, sr["ref_modes_run"], "rodas", 1e-8)
        if fin in timer.failed:
            raise SystemExit(f"{variant}: flexrobot's finest run of series {sr['name']} failed: {timer.failed[fin]}")
        ours_ref = timer.hist[fin]
        rows = [timer.row(k, **st) for k, st in sr["rows"] if k not in timer.failed]
        for r in rows:
            add_errors(r, timer.hist[r["key"]], ours_ref, exu_ref, quantities)
        se = {"beam_attrs": VARIANT_ATTRS[variant] + args.beam_attr + sr["spec"], "finest": {"flexrobot": fin, "exudyn": finest["exudyn"]},
              "runs": rows, "converged_gap_flexrobot_vs_exudyn": history_error(ours_ref, exu_ref, quantities)}
        se["matched"] = matched({"runs": {"exudyn": out["runs"]["exudyn"], "flexrobot": rows},
                                 "finest": se["finest"]})
        out["series"][sr["name"]] = se
        sr["_reference"] = ours_ref
    # the series' finest runs against each other (each within its own truncation of the converged model)
    names = [sr["name"] for sr in args.series]
    out["finest_between_series"] = {f"{a} vs {b}": history_error(args.series[i]["_reference"],
                                                                 args.series[j]["_reference"], quantities)
                                    for i, a in enumerate(names) for j, b in enumerate(names) if i < j}
    first = args.series[0]
    ours_ref = first["_reference"]
    out["checks_series"] = first["name"]
    if not smoke and not args.no_exudyn and not args.skip_checks:
        out["checks"] = checks(variant, arm, args, attrs + first["attrs"], first, workdir, timer, exu_ref, ours_ref,
                               quantities)
    out["_exudyn_reference_history"] = exu_ref
    return out


def matched(v):
    """Cheapest run per library within each tolerance of its own finest run (finest excluded), the ratio
    Exudyn / flexrobot; the same with both within the tolerance of Exudyn's finest; and the cheapest flexrobot
    run within 5e-2 of Exudyn's finest against Exudyn's defaults."""
    runs = v["runs"]
    fin = v["finest"]
    pick = lambda rows, tol, err="error": min((r for r in rows if r[err] <= tol), key=lambda r: r["total_s"]["median"],
                                              default=None)
    ratio = lambda e, o, k: {"median": e[k]["median"] / o[k]["median"], "low": e[k]["min"] / o[k]["max"],
                             "high": e[k]["max"] / o[k]["min"]}
    out = []
    grid = [r for r in runs["exudyn"] if not r["defaults"] and r["key"] != fin["exudyn"]]
    ours = [r for r in runs["flexrobot"] if r["key"] != fin["flexrobot"]]
    for tol in TOLERANCES:
        e, o = pick(grid, tol), pick(ours, tol)
        out.append({"tolerance": tol, "against": "own finest", "exudyn": e and e["key"],
                    "flexrobot": o and o["key"],
                    "ratio_total": ratio(e, o, "total_s") if e and o else None,
                    "ratio_solve": ratio(e, o, "solve_s") if e and o else None,
                    "ratio_cpu": ratio(e, o, "cpu_s") if e and o else None})
    for tol in TOLERANCES:
        e, o = pick(grid, tol, "error_exudyn"), pick(ours, tol, "error_exudyn")
        out.append({"tolerance": tol, "against": "Exudyn's finest, both", "exudyn": e and e["key"],
                    "flexrobot": o and o["key"],
                    "ratio_total": ratio(e, o, "total_s") if e and o else None,
                    "ratio_solve": ratio(e, o, "solve_s") if e and o else None,
                    "ratio_cpu": ratio(e, o, "cpu_s") if e and o else None})
    o = pick(ours, 5e-2, "error_exudyn")
    for d in (r for r in runs["exudyn"] if r["defaults"]):
        out.append({"tolerance": 5e-2, "against": "Exudyn's finest", "exudyn": d["key"],
                    "exudyn_error_vs_own_finest": d["error"], "flexrobot": o and o["key"],
                    "ratio_total": ratio(d, o, "total_s") if o else None,
                    "ratio_solve": ratio(d, o, "solve_s") if o else None,
                    "ratio_cpu": ratio(d, o, "cpu_s") if o else None})
    return out


def small_motion(variant, arm, args, attrs, tag, workdir, exu_settings, exu_full, known, quantities):
    """The gap to Exudyn (its run at `exu_settings`, `exu_full` that run's full-motion histories) at the full
    motion and at a small one (both angles x SMALL: deflections x SMALL, the beam's geometric nonlinearity
    drops out), for flexrobot at --small-modes and the modes of `known` ({modes: full-motion histories}),
    RODAS4 at rtol 1e-8; and after removing the basis's truncation error as if it fell as 1/N:
    y(inf) ~ (N2 y(N2) - N1 y(N1)) / (N2 - N1)."""
    model = "planar" if variant == "planar" else "spatial"
    exu_small, *_ = exudyn_fn(variant, arm, exu_settings, scale=SMALL)()
    small = {"scale": SMALL, "exudyn": models.label(exu_settings, model), "by_modes": {}, "extrapolated": {}}
    hist = {}
    for m in sorted({*args.small_modes, *known}):
        large = known[m] if m in known else \
            ours_run(args.flexrobot, ROBOTS[variant], m, "rodas", 1e-8, attrs, workdir, tag=tag)[0]
        sm = ours_run(args.flexrobot, ROBOTS[variant], m, "rodas", 1e-8, attrs, workdir, scale=SMALL,
                      tag=tag + "_small")[0]
        hist[m] = (large, sm)
        small["by_modes"][str(m)] = {"gap_full": history_error(large, exu_full, quantities),
                                     "gap_small": history_error(sm, exu_small, quantities)}
        print(f"small motion, modes={m}: {small['by_modes'][str(m)]}", flush=True)
    ms = sorted(hist)
    for n1, n2 in zip(ms, ms[1:]):
        ext = lambda a, b: {"t": a["t"], **{q: (n2 * b[q] - n1 * a[q]) / (n2 - n1) for q in quantities}}
        small["extrapolated"][f"{n1},{n2}"] = {
            "gap_full": history_error(ext(hist[n1][0], hist[n2][0]), exu_full, quantities),
            "gap_small": history_error(ext(hist[n1][1], hist[n2][1]), exu_small, quantities)}
    return small


def checks(variant, arm, args, attrs, series, workdir, timer, exu_ref, ours_ref, quantities):
    """The model checks of the module doc for one variant (single runs), flexrobot's with the first series."""
    ref_modes, tag = series["ref_modes"], f"_{series['name']}"
    out = {}
    if variant == "planar":
        base = S(16, 1e-3)
        h, *_ = exudyn_fn(variant, arm, S(16, 1e-3, ea_factor=0.1))()
        out["ea_over_10"] = {"against": models.label(base, "planar"),
                             "error": history_error(h, timer.hist[models.label(base, "planar")], quantities)}
        ref_s = EXUDYN_GRID["planar"][-1]
        known = {ref_modes: ours_ref}
        out["small_motion"] = small_motion(variant, arm, args, attrs, tag, workdir, ref_s, exu_ref, known,
                                           quantities)
        # natural frequencies at rest, joints held: flexrobot's basis against the finite elements
        count = 4
        freqs = {"exudyn": {str(n): models.planar_frequencies(arm, n, count) for n in (16, 32)}, "flexrobot": {}}
        for m in sorted({*series["modes"], ref_modes, args.freq_modes}):
            try:
                freqs["flexrobot"][str(m)] = ours_modes(args.flexrobot, ROBOTS[variant], m, attrs, workdir, count)
            except subprocess.CalledProcessError as e:
                freqs.setdefault("failed", {})[str(m)] = e.stderr.strip()
        out["frequencies_hz"] = freqs
        STATE["planar_reference"] = exu_ref
    else:
        base = S(32, 2.5e-3)
        h, *_ = exudyn_fn(variant, arm, S(32, 2.5e-3, gj_factor=1.0))()
        # the small motion against the 32-element run (the 64-element one is 3x dearer; they differ by 2e-3)
        out["small_motion"] = small_motion(variant, arm, args, attrs, tag, workdir, base,
                                           timer.hist[models.label(base, "spatial")], {ref_modes: ours_ref},
                                           quantities)
        out["torsion_of_the_bars"] = {
            "against": models.label(base, "spatial"),
            "error": history_error(h, timer.hist[models.label(base, "spatial")], quantities),
            "flexrobot_finest_vs_it": history_error(ours_ref, h, quantities)}
        if "planar_reference" in STATE:
            h0, *_ = exudyn_fn(variant, arm, base, roll=0.0)()
            out["spatial_roll0_vs_planar_finest"] = {
                "run": models.label(base, "spatial") + " roll=0",
                "error": history_error(h0, STATE["planar_reference"], QUANTITIES["planar"])}
    if variant == "planar":  # literally every default: timed over the first --literal-t s, extrapolated
        lit = S(8, defaults=True, newton_abs_tol=None)
        row = {"run": models.label(lit, "planar"), "t_end": args.literal_t}
        try:
            _, solve, total, cpu, stats = exudyn_fn(variant, arm, lit, t_end=args.literal_t)()
            row.update({"solve_s": solve, "cpu_s": cpu, "stats": stats,
                        "extrapolated_solve_s_for_t_end": solve * T_END / args.literal_t})
        except Exception as e:
            row["failed"] = str(e)
        out["literal_defaults"] = row
    return out


STATE = {}

# The twist study (--twist): flexrobot's rolled arm with twisting links against Exudyn with the bars' own GJ.
TWIST_MODES_T = (0, 1, 2, 4)
# Exudyn with the bars' GJ, coarse to fine: the first alone, or all with --twist-refine (the last is the reference)
TWIST_EXUDYN = [S(32, 2.5e-3, gj_factor=1.0), S(64, 1.25e-3, gj_factor=1.0), S(64, 6.25e-4, gj_factor=1.0)]
TWIST_RIGID = S(32, 2.5e-3)  # Exudyn torsion-rigid (GJ x 1000), for the torsion-rigid pair


def twist_attrs(modes_t):
    """Beam attributes of a flexrobot run with `modes_t` twist modes on both links (none for 0: the shipped
    file): the twist's shear modulus from Poisson's ratio, G = E/(2(1 + nu)), the number Exudyn's section uses."""
    if modes_t == 0:
        return []
    return [(None, "modes_t", str(modes_t)), (None, "material.poisson", repr(models.POISSON))]


def twist_study(args, workdir):
    """flexrobot (the loaded basis at the series' finest bending modes, modes_t in TWIST_MODES_T, RODAS4 at
    rtol 1e-8) against Exudyn with the bars' GJ (TWIST_EXUDYN: the first, or all with --twist-refine; the finest
    run is the reference) and against Exudyn torsion-rigid, at the full motion and at the small one; returns
    the results and the Exudyn histories with GJ {label: {scale: history}}."""
    variant, quantities = "roll30", QUANTITIES["roll30"]
    robot, arm = ROBOTS[variant], models.read_arm(ROBOTS[variant])
    modes = args.series[0]["ref_modes"]
    gj_runs = TWIST_EXUDYN if args.twist_refine else TWIST_EXUDYN[:1]
    exu_runs = [TWIST_RIGID] + gj_runs
    exu, ours, timing = {}, {}, {}
    for s in exu_runs:
        key = models.label(s, "spatial")
        for scale in (1.0, SMALL):
            hist, solve, total, cpu, stats = exudyn_fn(variant, arm, s, scale=scale)()
            exu.setdefault(key, {})[scale] = hist
            timing[f"{key} scale={scale:g}"] = {"solve_s": solve, "cpu_s": cpu, "stats": stats}
            print(f"{key} scale={scale:g}: solve {solve:.1f} s", flush=True)
    attrs = [(None, "basis", "clamped-tip-mass")]
    for mt in TWIST_MODES_T:
        for scale in (1.0, SMALL):
            hist, solve, total, cpu, stats = ours_run(args.flexrobot, robot, modes, "rodas", 1e-8,
                                                      attrs + twist_attrs(mt), workdir, scale=scale,
                                                      tag=f"_t{mt}_{scale:g}")
            ours.setdefault(mt, {})[scale] = hist
            timing[f"flexrobot modes={modes} modes_t={mt} scale={scale:g}"] = {"solve_s": solve, "cpu_s": cpu,
                                                                              "stats": stats}
            print(f"flexrobot modes={modes} modes_t={mt} scale={scale:g}: solve {solve:.2f} s", flush=True)
    gj_keys = [models.label(s, "spatial") for s in gj_runs]
    ref = gj_keys[-1]
    rigid = models.label(TWIST_RIGID, "spatial")
    err = lambda run, against: {f"{sc:g}": history_error(run[sc], against[sc], quantities) for sc in (1.0, SMALL)}
    peaks = lambda h: {f"{sc:g}": {q: float(h[sc][q][np.abs(h[sc][q]).argmax()]) for q in quantities}
                       for sc in (1.0, SMALL)}
    out = {"robot": str(robot.relative_to(REPO)), "quantities": quantities, "small_scale": SMALL,
           "flexrobot": {"modes": modes, "basis": "clamped-tip-mass", "method": "rodas", "rtol": 1e-8,
                         "atol": 1e-10, "modes_t": list(TWIST_MODES_T), "poisson": models.POISSON},
           "exudyn_reference": ref, "exudyn_torsion_rigid": rigid,
           "peaks": {ref: peaks(exu[ref]), rigid: peaks(exu[rigid])},
           "exudyn_gj_vs_torsion_rigid": err(exu[ref], exu[rigid]),
           "flexrobot_vs_exudyn_gj": {str(mt): err(ours[mt], exu[ref]) for mt in TWIST_MODES_T},
           "exudyn_gj_vs_reference": {k: err(exu[k], exu[ref]) for k in gj_keys},
           "flexrobot_vs_each_exudyn_gj": {k: {str(mt): err(ours[mt], exu[k]) for mt in TWIST_MODES_T}
                                           for k in gj_keys},
           "flexrobot_rigid_vs_exudyn_rigid": err(ours[0], exu[rigid]),
           "flexrobot_vs_own_finest_twist": {str(mt): err(ours[mt], ours[TWIST_MODES_T[-1]])
                                             for mt in TWIST_MODES_T},
           "timing": timing}
    return out, {k: v for k, v in exu.items() if k != rigid}


def write_twist_reference(path, exu, versions):
    """Exudyn's histories with the bars' GJ: columns eNhHms/SCALE/QUANTITY (N elements per link, step H ms)."""
    t = next(iter(exu.values()))[1.0]["t"]
    header = ["# Exudyn's histories of the rolled two-link arm with the bars' own torsion stiffness GJ",
              "# (bench/compare/two_link_exudyn.py --twist), the reference of flexrobot's twisting links;",
              f"# exudyn {versions['exudyn']}, numpy {versions['numpy']}, Python {versions['python']}.",
              f"# Robot: robots/two_link_arm_roll30.urdf; G = E/(2(1 + {models.POISSON})), J = Roark's rectangle "
              "formula (flexlink::Section::rectangle),",
              "# polar inertia rho (I_y + I_z); ObjectBeamGeometricallyExact, generalized-alpha rho_inf = 0.9, "
              "fixed step, Newton abs. tol. 1e-5.",
              f"# Manoeuvre (scale 1): shoulder=cycloidal:{MOTION[0][0]},{MOTION[0][1]}, elbow=cycloidal:"
              f"{MOTION[1][0]},{MOTION[1][1]}; scale {SMALL:g}: both angles x {SMALL:g}; gravity off, "
              f"t = 0..{T_END} s every {DT_OUT} s.",
              "# Columns eNhHms/SCALE/QUANTITY: N elements per link, fixed step H ms ("
              + ", ".join(models.label(s, "spatial") for s in TWIST_EXUDYN if models.label(s, "spatial") in exu)
              + "; the last is the finest);",
              "# tip_w:LINK, tip_v:LINK = the tip's y, z in the link's clamp frame (m); ee_x, ee_y, ee_z = the "
              "world position of link 2's tip (m)."]
    cols = [("t", t)]
    for s in TWIST_EXUDYN:
        key = models.label(s, "spatial")
        if key not in exu:
            continue
        for scale in (1.0, SMALL):
            h = exu[key][scale]
            for q in QUANTITIES["roll30"]:
                cols.append((f"e{s.elements}h{s.h * 1e3:g}ms/{scale:g}/{q}", np.interp(t, h["t"], h[q])))
    lines = header + [",".join(n for n, _ in cols)]
    lines += [",".join(f"{x:.10g}" for x in row) for row in np.column_stack([c for _, c in cols])]
    Path(path).write_text("\n".join(lines) + "\n")


def read_reference(path, variant):
    lines = [line for line in Path(path).read_text().splitlines() if not line.startswith("#")]
    rows = np.genfromtxt(lines, delimiter=",", names=True, deletechars="")
    out = {"t": rows["t"]}
    for q in QUANTITIES[variant]:
        out[q] = rows[f"{variant}/{q}"]
    return out


def write_reference(path, results, versions):
    cols = [("t", results["planar"]["_exudyn_reference_history"]["t"])]
    header = ["# Exudyn's converged histories of the two-link arm (bench/compare/two_link_exudyn.py), the",
              f"# reference of bench/compare/results/two_link.json; exudyn {versions['exudyn']}, "
              f"numpy {versions['numpy']}, Python {versions['python']}.",
              f"# Manoeuvre: shoulder=cycloidal:{MOTION[0][0]},{MOTION[0][1]}, "
              f"elbow=cycloidal:{MOTION[1][0]},{MOTION[1][1]}, gravity off, t = 0..{T_END} s every {DT_OUT} s.",
              "# Columns VARIANT/QUANTITY: planar = robots/two_link_arm.urdf,",
              "# roll30 = robots/two_link_arm_roll30.urdf;",
              "# tip_w:LINK, tip_v:LINK = the tip's y, z in the link's clamp frame (m), as flexrobot's CSV;",
              "# ee_x, ee_y, ee_z = the world position of link 2's tip (m), as flexrobot's end-effector origin."]
    for variant in ("planar", "roll30"):
        v = results[variant]
        header.append(f"# {variant}: {v['finest']['exudyn']}")
        h = v["_exudyn_reference_history"]
        for q in QUANTITIES[variant]:
            cols.append((f"{variant}/{q}", np.interp(cols[0][1], h["t"], h[q])))
    lines = header + [",".join(n for n, _ in cols)]
    data = np.column_stack([c for _, c in cols])
    lines += [",".join(f"{x:.10g}" for x in row) for row in data]
    Path(path).write_text("\n".join(lines) + "\n")


def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    return {"cpu": cpu, "nproc": os.cpu_count(), "load_average": Path("/proc/loadavg").read_text().split()[:3]}


def strip(v):
    return {k: x for k, x in v.items() if not k.startswith("_")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--flexrobot", default=str(REPO / "target" / "release" / "flexrobot"))
    ap.add_argument("--variants", default="planar,roll30")
    ap.add_argument("--out", default=str(HERE / "results" / "two_link.json"))
    ap.add_argument("--reference", help="the Exudyn reference CSV, written after a full run (default: "
                                        "two_link_exudyn_reference.csv beside --out) and read with --no-exudyn "
                                        "(default: the committed one in bench/compare/results)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--beam-attr", action="append", default=[], metavar="[LINK:]NAME=VALUE",
                    help="set an attribute on the robot files' flex:beam elements (every link, or LINK's) in "
                         "every flexrobot run, e.g. basis=clamped-tip-mass (repeatable)")
    ap.add_argument("--modes", default="1,2,4,8,16")
    ap.add_argument("--grid", default="dop853:1e-5 rodas:1e-3,1e-4,1e-6 exponential:1e-3,1e-4,1e-6",
                    help="flexrobot's methods and their rtols (DOP853's step is set by stability, not by rtol, "
                         "below 1e-4)")
    ap.add_argument("--ref-modes", type=int, default=32, help="flexrobot's finest run (RODAS4, rtol 1e-8)")
    ap.add_argument("--series", action="append", default=[], metavar="NAME|FIELD|...",
                    help="a series of flexrobot runs, each with its own finest run: NAME, then |-separated fields "
                         "modes=LIST, ref-modes=N, grid=GRID (default: --modes, --ref-modes, --grid) and "
                         "[LINK:]ATTR=VALUE beam attributes (added to --beam-attr); repeatable, the first one's "
                         "runs make the checks (default: DEFAULT_SERIES, the loaded and the clamped-free basis)")
    ap.add_argument("--small-modes", default="4,8", help="flexrobot's modes in the small-motion check")
    ap.add_argument("--freq-modes", type=int, default=48,
                    help="the highest shape count of the natural-frequency check")
    ap.add_argument("--literal-t", type=float, default=0.02,
                    help="simulated time of the run at literally all of Exudyn's defaults (it is extrapolated)")
    ap.add_argument("--no-exudyn", action="store_true",
                    help="flexrobot only, against the committed reference CSV (Exudyn need not be installed)")
    ap.add_argument("--skip-checks", action="store_true")
    ap.add_argument("--twist", action="store_true",
                    help="only the twist study (twist_study): writes --out (default results/two_link_twist.json) "
                         "and two_link_twist_exudyn_reference.csv beside it")
    ap.add_argument("--twist-refine", action="store_true",
                    help="the twist study also with Exudyn's refined runs (TWIST_EXUDYN: 64 elements, h/2, h/4)")
    ap.add_argument("--smoke", action="store_true", help="coarse, short runs only (a quick check that both run)")
    args = ap.parse_args()
    args.modes = [int(x) for x in args.modes.split(",")]
    args.grid = parse_grid(args.grid)
    args.small_modes = [int(x) for x in args.small_modes.split(",")]
    args.series = [parse_series(x, args) for x in (args.series or DEFAULT_SERIES)]
    if args.smoke:
        for sr in args.series:
            sr["modes"], sr["grid"] = [1, 2], [(meth, [1e-4]) for meth, _ in sr["grid"]]
    variants = args.variants.split(",")
    attrs = parse_beam_attrs(args.beam_attr)
    default_csv = (HERE / "results" if args.no_exudyn else Path(args.out).parent) / "two_link_exudyn_reference.csv"
    ref_csv = Path(args.reference) if args.reference else default_csv
    versions = {"numpy": np.__version__, "python": platform.python_version()}
    if not args.no_exudyn:
        import exudyn
        versions["exudyn"] = exudyn.__version__
    start = machine()
    if args.twist:
        if args.no_exudyn:
            raise SystemExit("--twist needs Exudyn")
        out_path = Path(args.out if args.out != ap.get_default("out") else HERE / "results" / "two_link_twist.json")
        with tempfile.TemporaryDirectory() as tmp:
            res, exu = twist_study(args, tmp)
        res = {"generator": "bench/compare/two_link_exudyn.py --twist", "versions": versions,
               "machine": {**start, "load_average_end": machine()["load_average"]}, **res}
        out_path.parent.mkdir(parents=True, exist_ok=True)
        out_path.write_text(json.dumps(res, indent=1) + "\n")
        write_twist_reference(out_path.parent / "two_link_twist_exudyn_reference.csv", exu, versions)
        print(json.dumps({k: res[k] for k in res if k.startswith(("exudyn_gj", "flexrobot"))}, indent=1))
        return
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for variant in variants:
            print(f"== {variant}", flush=True)
            results[variant] = study_variant(variant, args, parse_beam_attrs(VARIANT_ATTRS[variant]) + attrs, tmp,
                                             ref_csv)
    arms = {v: models.read_arm(ROBOTS[v]) for v in variants}
    out = {
        "generator": "bench/compare/two_link_exudyn.py",
        "benchmark": {"motion": {"shoulder": f"cycloidal:{MOTION[0][0]},{MOTION[0][1]}",
                                 "elbow": f"cycloidal:{MOTION[1][0]},{MOTION[1][1]}"},
                      "gravity": "off", "t_end": 0.5 if args.smoke else T_END, "dt_out": DT_OUT,
                      "arms": {v: {"robot": str(ROBOTS[v].relative_to(REPO)), **arm_dict(a)} for v, a in arms.items()},
                      "error": "max_t |y - y_ref| / max_t |y_ref| per quantity; a run's error: the largest",
                      "smoke": args.smoke},
        "versions": versions,
        "machine": {**start, "load_average_end": machine()["load_average"]},
        "beam_attrs": args.beam_attr,
        "series": {sr["name"]: {"spec": sr["spec"], "modes": sr["modes"], "ref_modes": sr["ref_modes"],
                                "grid": [[m, r] for m, r in sr["grid"]]} for sr in args.series},
        "variants": {v: strip(r) for v, r in results.items()},
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    if not args.no_exudyn and not args.smoke and set(variants) >= {"planar", "roll30"}:
        write_reference(ref_csv, results, versions)
    for v, r in results.items():
        for name, se in r["series"].items():
            print(f"== {v}, series {name} ({' '.join(se['beam_attrs'])}): finest {se['finest']}")
            print("   converged gap to Exudyn's finest: "
                  + ", ".join(f"{q} {x:.1e}" for q, x in se["converged_gap_flexrobot_vs_exudyn"].items()))
            for m in se["matched"]:
                rt = m["ratio_total"]
                print(f"   tol {m['tolerance']:g} vs {m['against']}: flexrobot {m['flexrobot']}, exudyn {m['exudyn']}: "
                      + (f"Exudyn/flexrobot total {rt['median']:.1f}x [{rt['low']:.1f}, {rt['high']:.1f}]"
                         if rt else "-"))
        for pair, err in r["finest_between_series"].items():
            print(f"== {v}, finest {pair}: " + ", ".join(f"{q} {x:.1e}" for q, x in err.items()))


def arm_dict(a):
    beam = lambda b: {"length": b.length, "EI_z": b.youngs_modulus * b.i_z, "EI_y": b.youngs_modulus * b.i_y,
                      "EA": b.youngs_modulus * b.area, "rhoA": b.rho_a, "torsion_J": b.torsion}
    body = lambda b: {"mass": b.mass, "inertia_xx_yy_zz": list(b.inertia)}
    return {"link1": beam(a.link1), "link2": beam(a.link2), "hub": body(a.hub), "elbow": body(a.elbow),
            "payload": body(a.payload), "link2_roll": a.roll}


if __name__ == "__main__":
    main()
