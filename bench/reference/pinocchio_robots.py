#!/usr/bin/env python3
"""Rigid-limit reference values of every shipped robot (robots/*.urdf), computed with Pinocchio.

Run from anywhere (paths are resolved relative to this file):

    pip install pin==4.1.0 numpy==2.4.6
    python3 bench/reference/pinocchio_robots.py

Writes bench/reference/pinocchio_robots.json. Pinocchio reads each file as a standard URDF tool does: it
ignores the flex: elements, so it sees the rigid robot whose links carry the standard <inertial>s, which
for a flexible link is the whole link's rigid limit (docs/urdf-extension.md). The consumer,
chain/tests/rigid_limit_robots.rs, compares flexrobot's rigid limit of the same file with these values.

Model: pinocchio.buildModelFromUrdf(path), fixed base (no root joint), gravity [0, 0, -9.81] m/s^2 in the
URDF's root frame. Pinocchio's joint order may differ from flexrobot's: entry i of q, v, a and tau and
row/column i of M belong to joint_names[i] (every joint here has nv = 1; q holds the joint angle or
position, which for a continuous joint Pinocchio stores as its cosine and sine). Matrices are row-major lists
of rows; crba fills the upper triangle only, the lower one is copied from it. Pinocchio ignores joint
friction, damping and rotor inertia (flex:actuator), so the consumer leaves those out of its side.
"""

import hashlib
import json
import platform
from pathlib import Path

import numpy as np
import pinocchio as pin

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
OUT = HERE / "pinocchio_robots.json"

SEED = 20261221          # numpy.random.default_rng(SEED), PCG64, one stream over the robots in name order
N_STATES = 10
Q_RANGE = np.pi          # q ~ U[-pi, pi] (limits are not enforced by the dynamics)
VA_RANGE = 2.0           # v, a ~ U[-2, 2]
GRAVITY = np.array([0.0, 0.0, -9.81])


def mat(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


def vec(v):
    return [float(x) for x in np.asarray(v).ravel()]


def joint_configuration(model, theta):
    """Pinocchio's q for joint angles/positions theta (one per joint, in its order): a continuous joint
    (nq = 2) is stored as [cos, sin]."""
    q = np.zeros(model.nq)
    for j in range(1, model.njoints):
        iq, x = model.idx_qs[j], theta[model.idx_vs[j]]
        if model.nqs[j] == 2:
            q[iq:iq + 2] = [np.cos(x), np.sin(x)]
        else:
            q[iq] = x
    return q


def robot_values(path: Path, rng):
    model = pin.buildModelFromUrdf(str(path))
    model.gravity = pin.Motion(GRAVITY, np.zeros(3))
    data = model.createData()
    assert all(model.nvs[j] == 1 for j in range(1, model.njoints))
    states = []
    for _ in range(N_STATES):
        theta = rng.uniform(-Q_RANGE, Q_RANGE, model.nv)
        v = rng.uniform(-VA_RANGE, VA_RANGE, model.nv)
        a = rng.uniform(-VA_RANGE, VA_RANGE, model.nv)
        q = joint_configuration(model, theta)
        tau = pin.rnea(model, data, q, v, a).copy()
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        states.append({"q": vec(theta), "v": vec(v), "a": vec(a), "rnea_tau": vec(tau), "crba_M": mat(m)})
    return {
        "urdf_path": str(path.relative_to(REPO)),
        "urdf_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
        "joint_names": [model.names[j] for j in range(1, model.njoints)],
        "total_mass_computeTotalMass": float(pin.computeTotalMass(model)),
        "states": states,
    }


def main():
    rng = np.random.default_rng(SEED)
    robots = {p.stem: robot_values(p, rng) for p in sorted((REPO / "robots").glob("*.urdf"))}
    out = {
        "header": {
            "generator": "bench/reference/pinocchio_robots.py",
            "pin_version": pin.__version__,
            "numpy_version": np.__version__,
            "python_version": platform.python_version(),
            "loader": "pinocchio.buildModelFromUrdf(path) - fixed base, no root joint",
            "gravity": vec(GRAVITY),
            "rng": {"generator": "numpy.random.default_rng (PCG64)", "seed": SEED,
                    "draw_order": "robots in name order; per state q, v, a",
                    "q_range": [-Q_RANGE, Q_RANGE], "v_a_range": [-VA_RANGE, VA_RANGE]},
            "units": "SI: rad, rad/s, rad/s^2, N m, kg m^2",
        },
        "robots": robots,
    }
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    for name, r in robots.items():
        print(f"{name}: {len(r['joint_names'])} joints, total mass {r['total_mass_computeTotalMass']:.6f} kg")


if __name__ == "__main__":
    main()
