#!/usr/bin/env python3
"""Rigid inverse dynamics of the example-robot-data URDF files computed with Pinocchio, and the load outcome
that docs/urdf-extension.md ("Loading existing URDF files") predicts for each file.

    python3 -m venv .venv && .venv/bin/pip install example-robot-data==6.0.0 pin==4.1.0
    .venv/bin/python bench/reference/pinocchio_corpus.py [ROBOTS_DIR]

ROBOTS_DIR defaults to the installed package's robots/ directory (the wheel installs the files under
site-packages/cmeel.prefix/share/example-robot-data/robots). Writes
bench/reference/pinocchio_corpus.json, read by chain/tests/urdf_corpus.rs.

Per file (path relative to ROBOTS_DIR):
- "refused": the reason the documented rule refuses the file (a <robot> without any <link>), else absent;
- "warnings": what the rule predicts, counted here independently of flexrobot with numpy:
  rigid inertias kept as written / replaced by the nearest physical one / massless with rotary inertia,
  distinct element kinds outside URDF, and a <robot> without a name;
- "joints" (Pinocchio's order, by name; one velocity each) and "states": q, v, a drawn from
  numpy.random.default_rng(SEED) and rounded to 9 significant digits (so both sides read the same
  numbers), and Pinocchio's rnea torque at them, fixed base, gravity [0, 0, -9.81] m/s^2 in the root
  link's frame. Pinocchio ignores <dynamics damping friction>; flexrobot matches it with joint dynamics
  off. Before Pinocchio reads a file, every rigid inertia the rule replaces is replaced here by the same
  rule (implemented here on its own, from its definition), so the torques are those of the model the
  rule describes. A continuous joint's angle q enters Pinocchio as (cos q, sin q).
"""

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

HERE = Path(__file__).resolve().parent
OUT = HERE / "pinocchio_corpus.json"
SEED = 20261221
N_STATES = 3
GRAVITY = np.array([0.0, 0.0, -9.81])

# The URDF specification's children of each standard element; elements elsewhere are outside URDF.
CHILDREN = {
    "robot": {"link", "joint", "material", "transmission", "gazebo", "sensor", "model_state"},
    "link": {"inertial", "visual", "collision"},
    "inertial": {"origin", "mass", "inertia"},
    "visual": {"origin", "geometry", "material"},
    "collision": {"origin", "geometry"},
    "geometry": {"box", "cylinder", "sphere", "mesh"},
    "material": {"color", "texture"},
    "joint": {"origin", "parent", "child", "axis", "calibration", "dynamics", "limit", "mimic",
              "safety_controller"},
}
OPAQUE = {"transmission", "gazebo", "sensor", "model_state"}
KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def tensor(t):
    return np.array([[t[0], t[1], t[2]], [t[1], t[3], t[4]], [t[2], t[4], t[5]]])


def physical(t):
    """Positive principal moments meeting the triangle inequality (to 1e-9 of their sum)."""
    e = np.linalg.eigvalsh(tensor(t))
    tol = 1e-9 * np.abs(e).sum()
    return bool(e.min() > 0 and all(e[i] + e[j] >= e[k] - tol for i, j, k in ((0, 1, 2), (1, 2, 0), (0, 2, 1))))


def semidefinite(t, mass):
    e = np.linalg.eigvalsh(tensor(t))
    return bool(e.min() >= -max(1e-12 * np.abs(e).max(), 1e-12 * mass))


def nearest_physical(t):
    """Sigma = tr(I)/2 - I projected on the PSD cone (negative eigenvalues to 0), mapped back by tr(S) - S."""
    e, v = np.linalg.eigh(tensor(t))
    sigma = np.maximum(0.5 * e.sum() - e, 0.0)
    m = v @ np.diag(sigma.sum() - sigma) @ v.T
    return [m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2]]


def non_standard(root):
    kinds = set()

    def walk(e, parent):
        for c in e:
            if not isinstance(c.tag, str) or c.tag.startswith("{"):
                continue
            if c.tag not in CHILDREN.get(parent, set()):
                kinds.add((parent, c.tag))
            elif not (parent == "robot" and c.tag in OPAQUE):
                walk(c, c.tag)

    walk(root, "robot")
    return len(kinds)


def classify_and_repair(root):
    """Counts of the rule's inertia classes; replaces in `root` the tensors the rule replaces."""
    counts = {"inertia_kept": 0, "inertia_projected": 0, "massless_rotary": 0}
    for link in root.findall("link"):
        if any(isinstance(c.tag, str) and c.tag.endswith("}beam") for c in link):
            continue  # a flexible link: never repaired (none in this corpus)
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass = float(inertial.find("mass").get("value"))
        el = inertial.find("inertia")
        t = [float(el.get(k)) for k in KEYS]
        if mass == 0.0:
            if not any(t):
                continue
            kind = "massless_rotary"
        elif physical(t):
            continue
        else:
            kind = None
        if semidefinite(t, mass):
            counts[kind or "inertia_kept"] += 1
        else:
            counts[kind or "inertia_projected"] += 1
            for k, x in zip(KEYS, nearest_physical(t)):
                el.set(k, repr(float(x)))
    return counts


def round9(x):
    return [float(f"{v:.9g}") for v in x]


def one_file(path, rng):
    root = ET.parse(path).getroot()
    entry = {}
    if root.find("link") is None:
        entry["refused"] = "no <link>"
        return entry
    warnings = classify_and_repair(root)
    warnings["non_standard_kinds"] = non_standard(root)
    warnings["unnamed_robot"] = int(root.get("name") is None)
    entry["warnings"] = warnings
    model = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    model.gravity = pin.Motion(GRAVITY, np.zeros(3))
    data = model.createData()
    joints = [model.joints[j] for j in range(1, model.njoints)]
    assert all(j.nv == 1 for j in joints), "one velocity per joint"
    entry["joints"] = [model.names[j] for j in range(1, model.njoints)]
    states = []
    for _ in range(N_STATES):
        q = round9(rng.uniform(-np.pi, np.pi, model.nv))
        v = round9(rng.uniform(-2.0, 2.0, model.nv))
        a = round9(rng.uniform(-2.0, 2.0, model.nv))
        qp = np.zeros(model.nq)
        for j, angle in zip(joints, q):
            if j.nq == 2:  # continuous: (cos, sin)
                qp[j.idx_q], qp[j.idx_q + 1] = np.cos(angle), np.sin(angle)
            else:
                qp[j.idx_q] = angle
        tau = pin.rnea(model, data, qp, np.array(v), np.array(a))
        states.append({"q": q, "v": v, "a": a, "tau": [float(x) for x in tau]})
    entry["states"] = states
    return entry


def main():
    if len(sys.argv) > 1:
        robots = Path(sys.argv[1])
    else:
        import sysconfig
        robots = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
    rng = np.random.default_rng(SEED)
    files = {}
    for path in sorted(robots.rglob("*.urdf")):
        files[str(path.relative_to(robots))] = one_file(path, rng)
    out = {
        "header": {
            "generator": "bench/reference/pinocchio_corpus.py",
            "corpus": "example-robot-data 6.0.0 (PyPI), every *.urdf under robots/",
            "pin_version": pin.__version__,
            "numpy_version": np.__version__,
            "seed": SEED,
            "gravity": list(GRAVITY),
            "loader": "pinocchio.buildModelFromXML, fixed base, after the rule's inertia repair",
        },
        "files": files,
    }
    OUT.write_text(json.dumps(out, separators=(",", ":")) + "\n")
    refused = sum("refused" in f for f in files.values())
    print(f"wrote {OUT.name}: {len(files)} files, {refused} refused, pin {pin.__version__}")


if __name__ == "__main__":
    main()
