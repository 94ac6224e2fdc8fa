#!/usr/bin/env python3
"""The planar two-link arm's matched run at accuracy 1e-2, whole process, timed alone (BENCHMARKS.md, "The
two-link matched run, whole process: where its time goes"): flexrobot's cheapest run within 1e-2 of its own
finest (series `loaded` of two_link_exudyn.py: basis clamped-tip-mass, 2 modes, RODAS4 at rtol 1e-3) and
Exudyn's cheapest within 1e-2 of its own (planar, 4 elements per link, h = 5 ms), with the comparison
script's own functions and definitions (`total`: flexrobot's whole `simulate` process, Exudyn's model
build + Assemble + SolveDynamic in this process; `cpu`: the CPU time of the same span), all configurations
in turn for --repeat rounds.

    python bench/compare/two_link_matched.py --flexrobot after=target/release/flexrobot \
        --flexrobot before=OLD_BINARY --full before --repeat 30

--flexrobot NAME=BINARY[@METHOD:RTOL] (repeatable): the binaries to time, each with its integrator and
tolerance (default RODAS4 at 1e-3; the comparison's grid holds rodas and rosw at 1e-3, which both stay
within 1e-2 of flexrobot's finest run); --full NAME: run that one with every CSV column
(a binary without --columns); --planar NAME: that one keeps only the arm's in-plane shapes (`modes_v="0"` on
both links: the motion is planar, and Exudyn's planar cables have no out-of-plane field); the others keep only the compared columns (t, tip_w:link1, tip_w:link2, ee_x,
ee_y), as two_link_exudyn.py does. --pipe NAME: that one writes its CSV to a pipe read by this script
(`--out -`) instead of a file it syncs and renames into place, as Exudyn's histories stay in memory (the
same binary may be given twice under two names, once with --pipe). Needs exudyn 1.13.6 and numpy 2.4.6 (requirements.txt), Python 3.11 or
later. Prints median [min, max] of wall and CPU (ms) per configuration and the Exudyn / flexrobot ratios, of
the medians and pair by pair (round by round), and each run's largest error over the compared quantities
against Exudyn's converged histories (results/two_link_exudyn_reference.csv), from its first round.
--exudyn-defaults also times Exudyn at its defaults (8 elements per link, adaptive step).
"""

import argparse
import json
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import two_link_exudyn as study  # noqa: E402
import two_link_models as models  # noqa: E402

VARIANT = "planar"
MODES, METHOD, RTOL = 2, "rodas", 1e-3
ATTRS = [(None, "basis", "clamped-tip-mass")]
EXUDYN = models.Settings(4, 5e-3)
#: Exudyn at its defaults, as the comparison's `defaults` run (two_link_exudyn.py).
EXUDYN_DEFAULTS = models.Settings(8, defaults=True)


def stats(x):
    x = np.asarray(x) * 1e3
    return f"{np.median(x):.1f} [{x.min():.1f}, {x.max():.1f}]"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--flexrobot", action="append", required=True, metavar="NAME=BINARY")
    p.add_argument("--full", action="append", default=[], metavar="NAME")
    p.add_argument("--pipe", action="append", default=[], metavar="NAME",
                   help="that binary's CSV comes back on a pipe (--out -), not in a synced file")
    p.add_argument("--exudyn-defaults", action="store_true",
                   help="also time Exudyn at its defaults (8 elements per link, SimulationSettings() but the "
                        "Newton tolerance), the comparison's `defaults` run")
    p.add_argument("--planar", action="append", default=[], metavar="NAME",
                   help="that binary's arm keeps only its in-plane shapes (modes_v=0 on both links), as Exudyn's "
                        "planar cables have no out-of-plane field")
    p.add_argument("--repeat", type=int, default=30)
    p.add_argument("--json", type=Path, help="write the samples here")
    a = p.parse_args()
    binaries = []
    for f in a.flexrobot:
        name, spec = f.split("=", 1)
        exe, _, run = spec.partition("@")
        method, _, rtol = run.partition(":")
        binaries.append((name, exe, method or METHOD, float(rtol) if rtol else RTOL))
    arm = models.read_arm(study.ROBOTS[VARIANT])
    exudyns = {"exudyn": EXUDYN}
    if a.exudyn_defaults:
        exudyns["exudyn_defaults"] = EXUDYN_DEFAULTS
    runs = {k: study.exudyn_fn(VARIANT, arm, v) for k, v in exudyns.items()}
    samples = {name: {"wall": [], "cpu": []} for name, *_ in binaries}
    samples.update({k: {"wall": [], "cpu": []} for k in exudyns})
    reference = study.read_reference(Path(__file__).resolve().parent / "results" / "two_link_exudyn_reference.csv",
                                     VARIANT)
    quantities = study.QUANTITIES[VARIANT]
    errors = {}
    with tempfile.TemporaryDirectory() as work:
        for _ in range(a.repeat):
            for name, exe, method, rtol in binaries:
                attrs = ATTRS + ([(None, "modes_v", "0")] if name in a.planar else [])
                hist, _, total, cpu, _ = study.ours_run(exe, study.ROBOTS[VARIANT], MODES, method, rtol, attrs,
                                                        work, tag=f"_{name}", columns=name not in a.full,
                                                        pipe=name in a.pipe)
                samples[name]["wall"].append(total)
                samples[name]["cpu"].append(cpu)
                errors.setdefault(name, max(study.history_error(hist, reference, quantities).values()))
            for k, fn in runs.items():
                hist, _, total, cpu, _ = fn()
                samples[k]["wall"].append(total)
                samples[k]["cpu"].append(cpu)
                errors.setdefault(k, max(study.history_error(hist, reference, quantities).values()))
    import exudyn as exu
    print(f"Python {platform.python_version()}, exudyn {exu.__version__}, numpy {np.__version__}, "
          f"{a.repeat} rounds")
    print("| run | wall (ms) | CPU (ms) | error against Exudyn's finest |\n| --- | --- | --- | --- |")
    for name in samples:
        label = models.label(exudyns[name], "planar") if name in exudyns else f"flexrobot, {name}"
        print(f"| {label} | {stats(samples[name]['wall'])} | {stats(samples[name]['cpu'])} | {errors[name]:.1e} |")
    for ek in exudyns:
        e = samples[ek]
        for name, *_ in binaries:
            s = samples[name]
            for k in ("wall", "cpu"):
                pair = np.asarray(e[k]) / np.asarray(s[k])
                print(f"{ek} / flexrobot {name}, {k}: {np.median(e[k]) / np.median(s[k]):.1f}x of the medians, "
                      f"pair by pair {np.median(pair):.1f}x [{pair.min():.1f}, {pair.max():.1f}]")
    if a.json:
        a.json.write_text(json.dumps(samples, indent=1))


if __name__ == "__main__":
    main()
