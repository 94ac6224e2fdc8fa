#!/usr/bin/env python3
"""Rigid limit, side by side: flexrobot, Pinocchio and Drake on robots/ur5.urdf.

    bench/compare/run.sh                      # the documented way (venv, pinned peers, all comparisons)
    python bench/compare/rigid_peers.py --flexrobot target/release/flexrobot --out bench/compare/results/rigid.json

Accuracy: at the ten seeded random states of bench/reference/pinocchio_ur5.json (seed 20240611; q ~ U[-pi, pi],
v, a ~ U[-2, 2], tau ~ U[-20, 20] N m), the inverse dynamics tau(q, v, a), the mass matrix M(q) and the forward
dynamics qdd(q, v, tau) of
  * flexrobot (the `flexrobot dynamics ... --json` command, i.e. chain::{mass_matrix, bias_forces,
    inverse_dynamics, forward_dynamics}),
  * Pinocchio (`pin`: rnea, crba, aba) and
  * Drake (`pydrake`: MultibodyPlant.CalcInverseDynamics with the gravity force element, CalcMassMatrix,
    CalcTimeDerivatives of the continuous plant with the actuation input fixed)
are computed now, in this run, and compared pairwise. The difference of a quantity is
max |x - y| / max(1, max |y|) over its entries and the ten states (the scale is the reference's largest entry).
Joints are matched by name.

[A B]: the linearization of x' = f(x, u), x = (q, v), u = tau, about the same states. Pinocchio's analytical
computeABADerivatives gives A = [[0, I], [ddq/dq, ddq/dv]], B = [[0], [Minv]]; Drake's
systems.primitives.FirstOrderTaylorApproximation (Linearize without the equilibrium check, which the random
states would fail) of the continuous MultibodyPlant, by automatic differentiation, gives its own. The
two are compared here; flexrobot's chain::linearize is compared with both once it exists (the slot
`ours_vs_*_AB` stays null until then).

Timings through the Python bindings (per call, median and interquartile range over batches, best of REPEAT
measurements): Pinocchio's rnea/crba/aba/computeABADerivatives, Drake's CalcInverseDynamics, CalcMassMatrix,
CalcTimeDerivatives and FirstOrderTaylorApproximation, and for scale the per-call cost of a trivial bound call of each library.
Pinocchio's C++ cost without the bindings comes from rnea_timing.cpp (run.sh); Drake has no C++ wheel, so its
figures include the pybind11 overhead, which is stated beside them.
"""

import argparse
import importlib.metadata
import gc
import json
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from pydrake.all import (
    DiagramBuilder,  # noqa: F401 (imported to fail early if pydrake is incomplete)
    FirstOrderTaylorApproximation,
    MultibodyForces,
    MultibodyPlant,
    OutputPortSelection,
    Parser,
)

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
URDF = REPO / "robots" / "ur5.urdf"
REF = REPO / "bench" / "reference" / "pinocchio_ur5.json"
GRAVITY = np.array([0.0, 0.0, -9.81])


def strip_flex(xml: str) -> str:
    """The URDF without the flexrobot extension (`flex:` elements and the namespace declaration)."""
    xml = re.sub(r"<flex:[A-Za-z_][\w.-]*\b[^>]*/>", "", xml)
    prev = None
    while prev != xml:
        prev = xml
        xml = re.sub(r"<(flex:[A-Za-z_][\w.-]*)\b[^>]*>(?:(?!<flex:)[\s\S])*?</\1\s*>", "", xml)
    return re.sub(r'\s+xmlns:flex="[^"]*"', "", xml)


def per_call_ns(fn, batches, calls, repeat):
    """Median and quartiles of the per-call time over `batches` batches of `calls` calls; best of `repeat`."""
    best = None
    for _ in range(repeat):
        for _ in range(max(calls, 50)):
            fn()
        per = np.empty(batches)
        gc.disable()
        try:
            for b in range(batches):
                t0 = time.perf_counter_ns()
                for _ in range(calls):
                    fn()
                per[b] = (time.perf_counter_ns() - t0) / calls
        finally:
            gc.enable()
        q25, med, q75 = np.percentile(per, [25, 50, 75])
        r = {"median_ns": float(med), "q25_ns": float(q25), "q75_ns": float(q75), "min_ns": float(per.min()),
             "batches": batches, "calls_per_batch": calls, "repeats": repeat}
        if best is None or r["median_ns"] < best["median_ns"]:
            best = r
    return best


def rel_diff(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    return float(np.abs(x - y).max() / max(1.0, float(np.abs(y).max())))


class Ours:
    """flexrobot through its `dynamics` command (JSON), coordinates by name."""

    def __init__(self, exe, names):
        self.exe = exe
        zero = self._run(["--json"])
        # p[i] = our index of the peers' coordinate i (they share Pinocchio's order `names`)
        self.p = [zero["coordinates"].index(n) for n in names]

    def _run(self, extra, command="dynamics"):
        args = [self.exe, command, str(URDF)] + extra
        return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)

    def call(self, q, v, flag, x):
        """The command's JSON at (q, v) with --qdd or --tau = x, inputs and outputs in the peers' order."""
        def ours(vec):
            o = np.zeros(len(self.p))
            o[self.p] = vec
            return ",".join(repr(float(e)) for e in o)
        out = self._run(["--q", ours(q), "--qd", ours(v), flag, ours(x), "--json"])
        p = self.p
        return {"tau": np.array(out["tau"])[p], "qdd": np.array(out["qdd"])[p],
                "M": np.array(out["mass_matrix"])[np.ix_(p, p)]}

    def linearization(self, q, v, tau):
        """SLOT for chain::linearize: [A B] at (q, v, tau) in the peers' order, x = (q, v), or None.

        Not on this branch yet. Assumed interface, to adapt when it lands: a `flexrobot linearize ROBOT --q --qd
        --tau --json` command printing "A" (2n x 2n) and "B" (2n x n) in flexrobot's coordinate order. Any
        failure (no such command) gives None, and the report keeps the slot."""
        def ours(vec):
            o = np.zeros(len(self.p))
            o[self.p] = vec
            return ",".join(repr(float(e)) for e in o)
        try:
            out = self._run(["--q", ours(q), "--qd", ours(v), "--tau", ours(tau), "--json"], command="linearize")
            n, p = len(self.p), self.p
            x = p + [n + i for i in p]
            return np.array(out["A"])[np.ix_(x, x)], np.array(out["B"])[np.ix_(x, p)]
        except (subprocess.CalledProcessError, KeyError, ValueError, IndexError):
            return None


class Drake:
    def __init__(self, joint_names):
        self.plant = MultibodyPlant(time_step=0.0)
        Parser(self.plant).AddModelsFromString(strip_flex(URDF.read_text()), "urdf")
        self.plant.WeldFrames(self.plant.world_frame(), self.plant.GetFrameByName("base_link"))
        for n in joint_names:  # the URDF has no <transmission>: an ideal actuator per joint, as in flexrobot
            self.plant.AddJointActuator(f"{n}_actuator", self.plant.GetJointByName(n))
        self.plant.mutable_gravity_field().set_gravity_vector(GRAVITY)
        self.plant.Finalize()
        self.ctx = self.plant.CreateDefaultContext()
        self.forces = MultibodyForces(self.plant)
        self.derivs = self.plant.AllocateTimeDerivatives()
        self.iq = [self.plant.GetJointByName(n).position_start() for n in joint_names]
        self.iv = [self.plant.GetJointByName(n).velocity_start() for n in joint_names]
        self.iu = [int(self.plant.GetJointActuatorByName(f"{n}_actuator").index()) for n in joint_names]
        self.u_port = self.plant.get_actuation_input_port()
        self.nq = self.plant.num_positions()
        self.u_fixed = self.u_port.FixValue(self.ctx, np.zeros(len(joint_names)))

    def set_state(self, q, v):
        qq, vv = np.zeros(self.nq), np.zeros(self.nq)
        qq[self.iq], vv[self.iv] = q, v
        self.plant.SetPositions(self.ctx, qq)
        self.plant.SetVelocities(self.ctx, vv)

    def set_tau(self, tau):
        u = np.zeros(len(self.iu))
        u[self.iu] = tau
        self.u_fixed.GetMutableData().set_value(u)

    def inverse_dynamics(self, a):
        vd = np.zeros(self.nq)
        vd[self.iv] = a
        self.plant.CalcForceElementsContribution(self.ctx, self.forces)
        return self.plant.CalcInverseDynamics(self.ctx, vd, self.forces)[self.iv]

    def mass_matrix(self):
        return self.plant.CalcMassMatrix(self.ctx)[np.ix_(self.iv, self.iv)]

    def forward_dynamics(self):
        self.plant.CalcTimeDerivatives(self.ctx, self.derivs)
        return self.derivs.get_vector().CopyToVector()[self.nq:][self.iv]

    def linearize(self):
        # Linearize refuses a state that is not an equilibrium; FirstOrderTaylorApproximation is the same
        # automatic differentiation of the plant without that check (it also returns f0 = x'(x0, u0)).
        lin = FirstOrderTaylorApproximation(self.plant, self.ctx, input_port_index=self.u_port.get_index(),
                                            output_port_index=OutputPortSelection.kNoOutput)
        n = self.nq
        perm = self.iq + [n + i for i in self.iv]
        return lin.A()[np.ix_(perm, perm)], lin.B()[np.ix_(perm, self.iu)]


def pin_ab(model, data, q, v, tau):
    pin.computeABADerivatives(model, data, q, v, tau)
    n = model.nv
    minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T  # Pinocchio fills the upper triangle of Minv
    a = np.block([[np.zeros((n, n)), np.eye(n)], [data.ddq_dq, data.ddq_dv]])
    b = np.vstack([np.zeros((n, n)), minv])
    return a, b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexrobot", default=str(REPO / "target" / "release" / "flexrobot"))
    ap.add_argument("--out", default=str(HERE / "results" / "rigid.json"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--smoke", action="store_true", help="two states, short timings (for a quick check)")
    args = ap.parse_args()

    ref = json.loads(REF.read_text())
    names = ref["model"]["joint_names"]
    states = ref["states"][: 2 if args.smoke else None]
    model = pin.buildModelFromXML(URDF.read_text())
    model.gravity = pin.Motion(GRAVITY, np.zeros(3))
    data = model.createData()
    assert [model.names[j] for j in range(1, model.njoints)] == names
    drake = Drake(names)
    ours = Ours(args.flexrobot, names)

    worst = {k: 0.0 for k in ("ours_vs_pinocchio_tau", "ours_vs_pinocchio_M", "ours_vs_pinocchio_qdd",
                              "ours_vs_drake_tau", "ours_vs_drake_M", "ours_vs_drake_qdd",
                              "drake_vs_pinocchio_tau", "drake_vs_pinocchio_M", "drake_vs_pinocchio_qdd",
                              "drake_vs_pinocchio_A", "drake_vs_pinocchio_B")}
    for s in states:
        q, v, a, tau_in = (np.array(s[k]) for k in ("q", "v", "a", "aba_tau_in"))
        # flexrobot
        o = ours.call(q, v, "--qdd", a)
        o_tau, o_m = o["tau"], o["M"]
        o_qdd = ours.call(q, v, "--tau", tau_in)["qdd"]
        # Pinocchio
        p_tau = pin.rnea(model, data, q, v, a).copy()
        p_m = pin.crba(model, data, q).copy()
        p_m = np.triu(p_m) + np.triu(p_m, 1).T
        p_qdd = pin.aba(model, data, q, v, tau_in).copy()
        p_a, p_b = pin_ab(model, data, q, v, tau_in)
        # Drake
        drake.set_state(q, v)
        drake.set_tau(tau_in)
        d_tau, d_m, d_qdd = drake.inverse_dynamics(a), drake.mass_matrix(), drake.forward_dynamics()
        d_a, d_b = drake.linearize()
        o_ab = ours.linearization(q, v, tau_in)
        if o_ab is not None:
            for key, ref_ab in (("ours_vs_pinocchio_AB", (p_a, p_b)), ("ours_vs_drake_AB", (d_a, d_b))):
                worst[key] = max(worst.get(key, 0.0), rel_diff(o_ab[0], ref_ab[0]), rel_diff(o_ab[1], ref_ab[1]))
        for key, x, y in (("ours_vs_pinocchio_tau", o_tau, p_tau), ("ours_vs_pinocchio_M", o_m, p_m),
                          ("ours_vs_pinocchio_qdd", o_qdd, p_qdd), ("ours_vs_drake_tau", o_tau, d_tau),
                          ("ours_vs_drake_M", o_m, d_m), ("ours_vs_drake_qdd", o_qdd, d_qdd),
                          ("drake_vs_pinocchio_tau", d_tau, p_tau), ("drake_vs_pinocchio_M", d_m, p_m),
                          ("drake_vs_pinocchio_qdd", d_qdd, p_qdd), ("drake_vs_pinocchio_A", d_a, p_a),
                          ("drake_vs_pinocchio_B", d_b, p_b)):
            worst[key] = max(worst[key], rel_diff(x, y))
    accuracy = dict({"ours_vs_pinocchio_AB": None, "ours_vs_drake_AB": None}, **worst,
                    AB_note="slot: flexrobot's [A B] (Ours.linearization) is filled once chain::linearize and a "
                            "command for it exist; null until then",
                    states=len(states), metric="max |x - y| / max(1, max |y|) over entries and states")

    # timings at the first state (Python bindings)
    s = states[0]
    q, v, a, tau = (np.array(s[k]) for k in ("q", "v", "a", "aba_tau_in"))
    drake.set_state(q, v)
    drake.set_tau(tau)
    b, c = (20, 200) if args.smoke else (200, 500)
    bl, cl = (5, 5) if args.smoke else (30, 10)  # Linearize costs milliseconds
    rnea, crba, aba, abad = pin.rnea, pin.crba, pin.aba, pin.computeABADerivatives
    plant, ctx = drake.plant, drake.ctx
    x_full = plant.GetPositionsAndVelocities(ctx).copy()
    set_x = lambda: plant.SetPositionsAndVelocities(ctx, x_full)  # noqa: E731
    timings = {
        "pinocchio_py": {
            "overhead computeTotalMass(model)": per_call_ns(lambda: pin.computeTotalMass(model), b, c, args.repeat),
            "inverse_dynamics rnea": per_call_ns(lambda: rnea(model, data, q, v, a), b, c, args.repeat),
            "mass_matrix crba": per_call_ns(lambda: crba(model, data, q), b, c, args.repeat),
            "forward_dynamics aba": per_call_ns(lambda: aba(model, data, q, v, tau), b, c, args.repeat),
            "AB computeABADerivatives": per_call_ns(lambda: abad(model, data, q, v, tau), b, c, args.repeat),
        },
        # Drake caches kinematics and derivatives in the context: each timed call first sets the state
        # (SetPositionsAndVelocities, which invalidates the caches), and that setter alone is the first row.
        "drake_py": {
            "overhead plant.num_positions()": per_call_ns(lambda: plant.num_positions(), b, c, args.repeat),
            "overhead SetPositionsAndVelocities (in every row below)": per_call_ns(
                lambda: set_x(), b, c, args.repeat),
            "inverse_dynamics CalcInverseDynamics (+ gravity)": per_call_ns(
                lambda: (set_x(), drake.inverse_dynamics(a)), b, c // 5, args.repeat),
            "mass_matrix CalcMassMatrix": per_call_ns(
                lambda: (set_x(), plant.CalcMassMatrix(ctx)), b, c // 5, args.repeat),
            "forward_dynamics CalcTimeDerivatives": per_call_ns(
                lambda: (set_x(), plant.CalcTimeDerivatives(ctx, drake.derivs)), b, c // 5, args.repeat),
            "AB FirstOrderTaylorApproximation": per_call_ns(lambda: (set_x(), drake.linearize()), bl, cl, args.repeat),
        },
    }
    out = {
        "generator": "bench/compare/rigid_peers.py",
        "robot": "robots/ur5.urdf",
        "versions": {"pin": pin.__version__, "drake": importlib.metadata.version("drake"), "numpy": np.__version__, "python": platform.python_version()},
        "accuracy": accuracy,
        "timings_python_bindings": timings,
        "timing_state": "the first reference state (index 0)",
        "load_average": Path("/proc/loadavg").read_text().split()[:3],
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(accuracy, indent=1))
    for lib, rows in timings.items():
        for k, r in rows.items():
            print(f"{lib:14s} {k:50s} {r['median_ns'] / 1e3:10.2f} us [{r['q25_ns'] / 1e3:.2f}, {r['q75_ns'] / 1e3:.2f}]")


if __name__ == "__main__":
    sys.exit(main())
