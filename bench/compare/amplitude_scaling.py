"""How the gap between flexrobot and Exudyn grows with the size of the motion, on the planar two-link arm.

The model of docs/model.md keeps the energies to second order in the deflection (§2.2, §2.7): its equations
are exact to first order in the deflection, and what it leaves out (the curvature's and the axial motion's
higher terms, the Coriolis force's effect on the tension) enters the equations at third order. If that is
the whole of the gap to a geometrically exact model, the gap relative to the response grows as the square of
the motion's size. This script measures it: both joint angles of the comparison's manoeuvre scaled by s
(the deflections scale with s), flexrobot converged in shapes and time (8 loaded shapes per plane, RODAS4 at
rtol 1e-7) against Exudyn's ANCF cables converged to 1e-4 (16 elements per link, h = 1 ms; see
two_link_exudyn.py), each tip deflection's largest error over its peak; then the local exponent
log(e₂/e₁)/log(s₂/s₁). Both bending models run: `curvature="linear"` (second order) and `"nonlinear"` (the
curvature and the sections' angles to third order, docs/model.md §2.8), whose remainder is of higher order.

    python bench/compare/amplitude_scaling.py [--flexrobot PATH] [--out results/two_link_amplitude.json]

Versions: exudyn 1.13.6, numpy 2.4.6 (bench/compare/requirements.txt), CPython 3.11 or 3.12.
"""

import argparse
import json
import math
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import two_link_exudyn as tl  # noqa: E402
import two_link_models as models  # noqa: E402

SCALES = (0.1, 0.2, 0.4, 0.7, 1.0, 1.3, 1.6)
#: The two bending models of docs/model.md §2.8 (`<flex:beam curvature>`), each run on the same scales.
CURVATURES = ("linear", "nonlinear")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--flexrobot", default=str(tl.REPO / "target" / "release" / "flexrobot"))
    ap.add_argument("--out", default=str(HERE / "results" / "two_link_amplitude.json"))
    args = ap.parse_args()
    import exudyn

    robot = tl.ROBOTS["planar"]
    arm = models.read_arm(robot)
    quantities = ["tip_w:link1", "tip_w:link2"]
    rows = []
    with tempfile.TemporaryDirectory() as wd:
        for s in SCALES:
            exu = tl.exudyn_fn("planar", arm, tl.S(16, 1e-3), scale=s)()[0]
            peak = {q: float(np.abs(exu[q]).max()) for q in quantities}
            row = {"scale": s, "error": {}, "peak_m": peak}
            for curvature in CURVATURES:
                attrs = [(None, "basis", "clamped-tip-mass"), (None, "curvature", curvature)]
                ours = tl.ours_run(args.flexrobot, robot, 8, "rodas", 1e-7, attrs, wd, scale=s,
                                   tag=f"_{s}_{curvature}")[0]
                row["error"][curvature] = tl.history_error(ours, exu, quantities)
                print(f"s = {s:4.2f}, {curvature:9s}: " + ", ".join(
                    f"{q} {row['error'][curvature][q]:.2e} (peak {peak[q] * 1e3:.1f} mm)" for q in quantities),
                    flush=True)
            rows.append(row)
    for a, b in zip(rows, rows[1:]):
        b["exponent"] = {c: {q: math.log(b["error"][c][q] / a["error"][c][q]) / math.log(b["scale"] / a["scale"])
                             for q in quantities} for c in CURVATURES}
        print(f"s {a['scale']:.1f} -> {b['scale']:.1f}: exponent " + "; ".join(
            f"{c}: " + ", ".join(f"{q} {b['exponent'][c][q]:.2f}" for q in quantities) for c in CURVATURES))
    out = {"robot": str(robot.relative_to(tl.REPO)), "motion": tl.MOTION, "t_end": tl.T_END,
           "flexrobot": "8 clamped-tip-mass shapes per link, rodas rtol 1e-7, curvature linear and nonlinear",
           "exudyn": "planar ANCF cables, 16 elements per link, h = 1 ms", "rows": rows,
           "versions": {"exudyn": exudyn.__version__, "numpy": np.__version__, "python": platform.python_version()}}
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
