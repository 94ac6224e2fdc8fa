"""Convergence of the beam bases with the number of shapes on the shipped multi-link arms (the table of
docs/model.md §3.8, "Bases on multi-link arms").

    python3 bench/compare/bases_convergence.py --flexrobot target/release/flexrobot [--arm two_link|elbow_roll]

For each basis (clamped-free or clamped-tip-mass) and correction set (none, tip, joints) and each number of
normal modes per plane, `flexrobot simulate` runs a copy of the robot file with those attributes on every
<flex:beam> (RODAS4, rtol 1e-8, atol 1e-10). The error of a run is, over the tip deflections tip_w:LINK and
tip_v:LINK of every flexible link, the largest max_t |y - y_ref| / max_t |y_ref| (quantities whose peak is
below 1e-9 m are skipped); y_ref is the run with --ref-modes shapes of --ref-basis (default clamped-free) plus
--ref-corrections (default joints). --undamped sets every <flex:damping> ratio to 0: the ratios act at each
basis's own frequencies, so damped runs of two bases converge to two answers, undamped ones to one. For the
two-link arm the converged run is also compared with Exudyn's converged histories
(bench/compare/results/two_link_exudyn_reference.csv, planar ANCF cables). Standard library only.

Manoeuvres (gravity off):
  two_link   robots/two_link_arm.urdf, shoulder = cycloidal:1.2,1.6, elbow = cycloidal:0.8,0.8, 3 s.
  elbow_roll robots/elbow_roll_arm.urdf, base_yaw = cycloidal:0.5,1, shoulder_pitch = cycloidal:0.8,1, the
             other joints held at 0, 1.5 s.
"""

import argparse
import csv
import json
import re
import subprocess
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent

ARMS = {
    "two_link": {
        "robot": REPO / "robots" / "two_link_arm.urdf",
        "prescribe": ["shoulder=cycloidal:1.2,1.6", "elbow=cycloidal:0.8,0.8"],
        "t_end": 3.0,
        "exudyn": "planar",
    },
    "elbow_roll": {
        "robot": REPO / "robots" / "elbow_roll_arm.urdf",
        "prescribe": ["base_yaw=cycloidal:0.5,1", "shoulder_pitch=cycloidal:0.8,1", "elbow_pitch=const:0",
                      "elbow_roll=const:0", "wrist_pitch=const:0"],
        "t_end": 1.5,
        "exudyn": None,
    },
}
BASES = [("clamped-free", "none"), ("clamped-free", "tip"), ("clamped-free", "joints"),
         ("clamped-tip-mass", "none"), ("clamped-tip-mass", "tip")]
DT_OUT = 0.005


def set_beam_attributes(text, attrs):
    """`text` with every <flex:beam ...> carrying the attributes `attrs` (a dict), replacing existing ones."""
    def edit(m):
        tag = m.group(0)
        for name, value in attrs.items():
            if re.search(rf'\s{name}="[^"]*"', tag):
                tag = re.sub(rf'(\s{name}=)"[^"]*"', rf'\1"{value}"', tag)
            else:
                tag = tag.replace("<flex:beam", f'<flex:beam {name}="{value}"', 1)
        return tag
    return re.sub(r"<flex:beam\b[^>]*>", edit, text)


def read_csv(path, columns=None):
    with open(path) as f:
        rows = [r for r in f if not r.startswith("#")]
    reader = csv.DictReader(rows)
    out = {}
    for r in reader:
        for k, v in r.items():
            if columns is None or k in columns:
                out.setdefault(k, []).append(float(v))
    return out


def undamped(text):
    """`text` with every <flex:damping> ratio set to 0."""
    return re.sub(r"<flex:damping\b[^>]*/>", '<flex:damping w="0" v="0"/>', text)


def run(exe, arm, attrs, workdir, tag, damping=True):
    a = ARMS[arm]
    urdf = Path(workdir) / f"{arm}_{tag}.urdf"
    text = set_beam_attributes(a["robot"].read_text(), attrs)
    urdf.write_text(text if damping else undamped(text))
    out = urdf.with_suffix(".csv")
    args = [exe, "simulate", str(urdf), "--t-end", str(a["t_end"]), "--gravity", "off", "--method", "rodas",
            "--rtol", "1e-8", "--atol", "1e-10", "--dt-out", str(DT_OUT), "--quiet", "--out", str(out)]
    for p in a["prescribe"]:
        args += ["--prescribe", p]
    proc = subprocess.run(args, capture_output=True, text=True)
    if proc.returncode != 0:
        return None, proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else f"exit {proc.returncode}"
    h = read_csv(out)
    return {k: v for k, v in h.items() if k == "t" or k.startswith("tip_w:") or k.startswith("tip_v:")}, None


def interp(t, tr, yr):
    out, j = [], 0
    for x in t:
        while j + 1 < len(tr) - 1 and tr[j + 1] < x:
            j += 1
        x0, x1 = tr[j], tr[j + 1]
        w = 0.0 if x1 == x0 else (x - x0) / (x1 - x0)
        out.append(yr[j] + w * (yr[j + 1] - yr[j]))
    return out


def error(h, ref):
    worst = {}
    for q, yr in ref.items():
        if q == "t" or q not in h:
            continue
        peak = max(abs(y) for y in yr)
        if peak < 1e-9:
            continue
        yi = interp(h["t"], ref["t"], yr)
        worst[q] = max(abs(a - b) for a, b in zip(h[q], yi)) / peak
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexrobot", default=str(REPO / "target" / "release" / "flexrobot"))
    ap.add_argument("--arm", default="two_link", choices=sorted(ARMS))
    ap.add_argument("--modes", default="1,2,4,8")
    ap.add_argument("--ref-modes", type=int, default=24)
    ap.add_argument("--ref-basis", default="clamped-free", choices=["clamped-free", "clamped-tip-mass"])
    ap.add_argument("--ref-corrections", default="joints", choices=["none", "tip", "joints"])
    ap.add_argument("--undamped", action="store_true", help="set every damping ratio to 0")
    ap.add_argument("--out", help="write the table as JSON here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as wd:
        ref, err = run(args.flexrobot, args.arm, {"modes": args.ref_modes, "basis": args.ref_basis,
                                                  "corrections": args.ref_corrections}, wd, "ref",
                       not args.undamped)
        if ref is None:
            raise SystemExit(f"reference run failed: {err}")
        table = {"arm": args.arm, "ref_modes": args.ref_modes, "ref_basis": args.ref_basis,
                 "ref_corrections": args.ref_corrections, "undamped": args.undamped, "rows": []}
        exu = ARMS[args.arm]["exudyn"]
        if exu:
            e = read_csv(HERE / "results" / "two_link_exudyn_reference.csv")
            exref = {"t": e["t"]}
            exref.update({k.split("/", 1)[1]: v for k, v in e.items() if k.startswith(exu + "/tip_")})
            table["reference_vs_exudyn"] = error(ref, exref)
            print("reference vs exudyn:", json.dumps(table["reference_vs_exudyn"]))
        for basis, corr in BASES:
            for m in [int(x) for x in args.modes.split(",")]:
                h, err = run(args.flexrobot, args.arm, {"modes": m, "basis": basis, "corrections": corr}, wd,
                             f"{basis}_{corr}_{m}", not args.undamped)
                row = {"basis": basis, "corrections": corr, "modes": m}
                if h is None:
                    row["refused"] = err
                else:
                    row["error"] = error(h, ref)
                    row["max"] = max(row["error"].values())
                    if exu:
                        row["vs_exudyn"] = max(error(h, exref).values())
                table["rows"].append(row)
                print(json.dumps(row))
    if args.out:
        Path(args.out).write_text(json.dumps(table, indent=1) + "\n")


if __name__ == "__main__":
    main()
