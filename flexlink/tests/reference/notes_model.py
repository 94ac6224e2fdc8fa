#!/usr/bin/env python3
"""Reference numbers for flexlink/tests/cross_check.rs and conservation.rs, from a Python model of one link.

Writes notes_model.rs (beside this file) with the values as Rust consts. Run from anywhere:

    python3 flexlink/tests/reference/notes_model.py

The model pieces (gammaL, sigma, phi, gl_nodes and class Link) are a Python implementation of the
single-link Lagrangian of docs/model.md §4, written independently of the Rust code and taken over unchanged
from a reference script outside this repository.
Additions, in the sections marked `[ref]`:
  * no new physics: Link has no gravity, no damping and no payload rotary inertia, so neither have the
    reference cases;
  * that script's `cascade()` is generalised to `prescribed()`: the linear cascade exactly as there
    (q'' = b alpha theta'' - W q, no theta_dot^2 terms), or the nonlinear prescribed-hub dynamics from the
    modal rows of Link.M / Link.hvec; integrated with tight tolerances and with the extrema located by
    velocity-zero events on the DOP853 dense output (the original takes the largest output sample of RK45 at
    rtol 1e-9, max_step 1e-3, which is low by 4e-6 relative for q1 and 1.4e-5 for p1).
"""
import datetime
import os
import platform
import subprocess
import sys

import numpy as np
import scipy
from numpy.polynomial.legendre import leggauss
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# ------------------------------------------------------------------ the one-link model (taken over unchanged)
def gammaL(n):
    """roots of 1 + cos(g) cosh(g) = 0, one in each ((j-1) pi, j pi)"""
    f = lambda g: np.cos(g) + 1.0 / np.cosh(g)
    return np.array([brentq(f, (j - 1) * np.pi + 1e-12, j * np.pi, xtol=1e-15) for j in range(1, n + 1)])

def sigma(gl):
    return (np.cosh(gl) + np.cos(gl)) / (np.sinh(gl) + np.sin(gl))

def phi(j, x, L, d=0):
    """d-th derivative of clamped-free mode j (1-based), normalised phi_j(L)=(-1)^(j+1).
    Written with exponentials so that it is stable for high modes."""
    gl = gammaL(j)[-1]; g = gl / L; s = sigma(gl); y = g * x
    one_minus_s = (np.sin(gl) - np.cos(gl) - np.exp(-gl)) / (np.sinh(gl) + np.sin(gl))
    ep = one_minus_s * np.exp(y); em = (1 + s) * np.exp(-y)
    hyp = [0.5 * (ep + em), 0.5 * (ep - em)]          # cosh y - s sinh y ,  sinh y - s cosh y
    ck = [np.cos(y) - s * np.sin(y), -np.sin(y) - s * np.cos(y), -np.cos(y) + s * np.sin(y), np.sin(y) + s * np.cos(y)]
    Phi_d = hyp[d % 2] - ck[d % 4]
    return 0.5 * g**d * Phi_d

def gl_nodes(L, n=200):
    t, w = leggauss(n); return 0.5 * L * (t + 1), 0.5 * L * w

class Link:
    def __init__(s, L=1.2, b=0.04, t=0.002, E=70e9, rho=2700., mp=0.0, h=0.0, Jh=0.05, zetaL=0.0, nm=2):
        s.L, s.mp, s.h, s.Jh, s.n = L, mp, h, Jh, nm
        s.rhoA = rho * b * t; s.EIz = E * b * t**3 / 12; s.EIy = E * t * b**3 / 12
        s.a, s.bA = np.sin(zetaL), np.cos(zetaL)
        gl = gammaL(nm); s.g = gl / L; s.sig = sigma(gl)
        s.sg = np.array([(-1) ** (j + 1) for j in range(1, nm + 1)], float)
        s.mu = s.rhoA * L / 4
        x, w = gl_nodes(L, 120)
        Pm = np.array([phi(j, x, L) for j in range(1, nm + 1)]); Pd = np.array([phi(j, x, L, 1) for j in range(1, nm + 1)])
        s.Mqq = s.mu * np.eye(nm) + mp * np.outer(s.sg, s.sg)                 # mu (I+G)
        s.c = s.rhoA * (h * s.sig / s.g + 1 / s.g**2) + mp * (h + L) * s.sg  # int m (h+x) phi = -mu alpha
        s.e = s.rhoA * s.sig / s.g + mp * s.sg                               # int m phi      =  mu d1
        f = 0.5 * s.rhoA * ((h + L)**2 - (h + x)**2) + mp * (h + L)
        s.Kc = (Pd * w * f) @ Pd.T                                           # int f phi'phi' = -mu K
        s.J0 = s.rhoA * ((h + L)**3 - h**3) / 3 + mp * (h + L)**2
        s.Kw = s.mu * np.diag(s.EIz / s.rhoA * s.g**4); s.Kv = s.mu * np.diag(s.EIy / s.rhoA * s.g**4)
        s.x, s.w, s.Pm, s.Pd = x, w, Pm, Pd
    def J(s, q, p):
        y = s.bA * q - s.a * p
        return s.Jh + s.J0 + y @ s.Mqq @ y - q @ s.Kc @ q - p @ s.Kc @ p
    def M(s, q, p):
        n = s.n; M = np.zeros((2 * n + 1, 2 * n + 1))
        M[0, 0] = s.J(q, p); M[0, 1:n+1] = M[1:n+1, 0] = s.bA * s.c; M[0, n+1:] = M[n+1:, 0] = -s.a * s.c
        M[1:n+1, 1:n+1] = s.Mqq; M[n+1:, n+1:] = s.Mqq
        return M
    def hvec(s, q, p, th_d, qd, pd):
        y = s.bA * q - s.a * p; yd = s.bA * qd - s.a * pd
        hth = 2 * th_d * (y @ s.Mqq @ yd - q @ s.Kc @ qd - p @ s.Kc @ pd)
        hq = -th_d**2 * (s.bA * s.Mqq @ y - s.Kc @ q) + s.Kw @ q
        hp = -th_d**2 * (-s.a * s.Mqq @ y - s.Kc @ p) + s.Kv @ p
        return np.concatenate(([hth], hq, hp))
    def rhs(s, t, X, Text=lambda t, X: 0.0):
        n = s.n; q, p = X[1:n+1], X[n+1:2*n+1]; V = X[2*n+1:]
        acc = np.linalg.solve(s.M(q, p), np.r_[Text(t, X), np.zeros(2 * n)] - s.hvec(q, p, V[0], V[1:n+1], V[n+1:]))
        return np.concatenate((V, acc))
    def energy(s, X):
        n = s.n; q, p = X[1:n+1], X[n+1:2*n+1]; V = X[2*n+1:]
        return 0.5 * V @ s.M(q, p) @ V + 0.5 * q @ s.Kw @ q + 0.5 * p @ s.Kv @ p
    def p_theta(s, X):
        n = s.n; return (s.M(X[1:n+1], X[n+1:2*n+1]) @ X[2*n+1:])[0]

# ------------------------------------------------------------------ [ref] prescribed hub motion (from `cascade`)
def prescribed(zeta, nonlinear, T=3.0, Tm=1.0, amp=0.3):
    """Rig (nm=2, m_p=0, h=0), cycloidal rest-to-rest `amp` rad in `Tm` s, no damping, no gravity.
    Returns (max|q1|, max|p1|) over [0, T]. nonlinear=False is the original script's `cascade` (eq. 23 with
    theta'' as input and no theta_dot^2 terms); nonlinear=True uses the modal rows of the full model,
    M[m,0] theta'' + M[m,m] x_m'' + h_m(x, x') = 0, with the prescribed theta, theta_dot (theta_dot^2 terms kept)."""
    lkk = Link(zetaL=np.radians(zeta), nm=2)
    A = -lkk.c / lkk.mu; Wq_ = np.diag(lkk.Kw) / lkk.mu; Wp_ = np.diag(lkk.Kv) / lkk.mu
    w = 2 * np.pi / Tm
    def th(t):
        return (amp * (t / Tm - np.sin(w * t) / (2 * np.pi)), amp / Tm * (1 - np.cos(w * t)), amp * w / Tm * np.sin(w * t)) if t < Tm else (amp, 0.0, 0.0)
    def f(t, y):
        q, p, qd, pd = y[0:2], y[2:4], y[4:6], y[6:8]
        _, thd, thdd = th(t)
        if not nonlinear:
            return np.r_[qd, pd, lkk.bA * A * thdd - Wq_ * q, -lkk.a * A * thdd - Wp_ * p]
        M = lkk.M(q, p); h = lkk.hvec(q, p, thd, qd, pd)
        acc = np.linalg.solve(M[1:, 1:], -M[1:, 0] * thdd - h[1:])
        return np.r_[qd, pd, acc]
    ev_q = lambda t, y: y[4]
    ev_p = lambda t, y: y[6]
    y0 = np.zeros(8); mq = mp = 0.0
    for (t0, t1) in ((0.0, Tm), (Tm, T)):   # theta''' jumps at Tm: restart there
        s = solve_ivp(f, (t0, t1), y0, method="DOP853", rtol=1e-13, atol=1e-18, events=(ev_q, ev_p))
        assert s.success, s.message
        mq = max(mq, np.abs(s.y[0]).max(), *(abs(yy[0]) for yy in s.y_events[0]))
        mp = max(mp, np.abs(s.y[2]).max(), *(abs(yy[2]) for yy in s.y_events[1]))
        y0 = s.y[:, -1]
    return mq, mp

# ------------------------------------------------------------------ [ref] reference cases
deg = np.pi / 180
CASES = [
    # name, Link kwargs, list of (x, xd, torque)
    ("rig_2modes", dict(L=1.2, b=0.04, t=0.002, E=70e9, rho=2700., mp=0.0, h=0.0, Jh=0.05, zetaL=0.0, nm=2),
     [([0.1, 0.03, -0.004, 0.0, 0.0], [1.5, 0.2, -0.05, 0.0, 0.0], 0.4),
      ([-0.7, -0.012, 0.002, 0.0005, -0.0001], [-2.0, -0.1, 0.3, 0.02, 0.01], -1.1)]),
    ("rig_payload_h_15deg_3modes", dict(L=1.2, b=0.04, t=0.002, E=70e9, rho=2700., mp=0.1, h=0.05, Jh=0.05,
                                        zetaL=15 * deg, nm=3),
     [([0.0, 0.02, -0.003, 0.001, 0.002, 0.0, 0.0], [3.0, 0.0, 0.1, 0.0, 0.0, 0.05, 0.0], 0.0),
      ([1.3, -0.015, 0.004, -0.0008, 0.0012, -0.0003, 0.0001], [-1.2, 0.25, -0.4, 0.3, -0.02, 0.04, -0.06], 0.8)]),
    ("steel_short_payload_m35deg_3modes", dict(L=0.6, b=0.025, t=0.004, E=200e9, rho=7850., mp=0.5, h=0.08,
                                               Jh=0.01, zetaL=-35 * deg, nm=3),
     [([0.4, 0.004, -0.0006, 0.0002, -0.0009, 0.0003, -0.00005], [4.0, -0.05, 0.08, -0.1, 0.03, -0.02, 0.01], 2.5),
      ([-2.0, -0.002, 0.0011, -0.0003, 0.0015, 0.0, 0.0002], [0.5, 0.3, -0.2, 0.05, -0.07, 0.11, 0.0], -0.3)]),
    ("long_square_heavy_80deg_2modes", dict(L=2.5, b=0.02, t=0.02, E=70e9, rho=2700., mp=1.2, h=0.3, Jh=0.5,
                                            zetaL=80 * deg, nm=2),
     [([0.25, 0.02, -0.003, -0.015, 0.002], [2.2, -0.3, 0.1, 0.25, -0.05], 5.0),
      ([3.0, -0.01, 0.001, 0.02, -0.004], [-0.8, 0.05, -0.2, -0.1, 0.3], -2.0)]),
]

def rust_f(v):
    r = repr(float(v))
    return r if ("e" in r or "." in r) else r + ".0"

def rust_arr(a):
    return "&[" + ", ".join(rust_f(v) for v in np.ravel(a)) + "]"

def rust_matrix(a, indent):
    """Row-major slice, one matrix row per line."""
    pad = " " * (indent + 4)
    rows = [pad + ", ".join(rust_f(v) for v in r) + "," for r in np.atleast_2d(a)]
    return "&[\n" + "\n".join(rows) + "\n" + " " * indent + "]"

def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "notes_model.rs")
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    versions = f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}"
    lines = []
    w = lines.append
    w("// @generated by flexlink/tests/reference/notes_model.py -- do not edit by hand; rerun the script.")
    w(f"// Generated {now} with {versions}.")
    w("// Source model: class Link (and `cascade`) of the script, the single-link Lagrangian of docs/model.md")
    w("// §4 (M, h of M(x)x'' + h = Q) and §5.6 (cycloidal illustration). No gravity, no damping,")
    w("// no payload rotary inertia (the Python model has none). K_c by 120-point Gauss-Legendre quadrature.")
    w("// Matrices are row-major. x = [theta_b, q1..qn, p1..pn], xd its rate, accel = x'' from Link.rhs with")
    w("// T_ext = torque.")
    w("")
    w(f"/// Interpreter and library versions that produced these numbers.")
    w(f"pub const PYTHON_VERSIONS: &str = \"{versions}\";")
    w("")
    w("/// One state of one parameter set, with the Python model's M(x), h(x, xd) and x''.")
    w("pub struct RefState {")
    w("    pub x: &'static [f64],")
    w("    pub xd: &'static [f64],")
    w("    pub torque: f64,")
    w("    /// M(x), row-major, (2n+1) x (2n+1).")
    w("    pub mass: &'static [f64],")
    w("    /// h(x, xd) (Coriolis/centrifugal + elastic; no damping, no gravity).")
    w("    pub bias: &'static [f64],")
    w("    /// x'' = M^-1 ([torque, 0...] - h).")
    w("    pub accel: &'static [f64],")
    w("    /// T + V with V the strain energy (Link.energy) and p_theta (Link.p_theta).")
    w("    pub energy: f64,")
    w("    pub p_theta: f64,")
    w("}")
    w("")
    w("/// One parameter set of the Python Link class (rectangular section b x t, t along y3 = in-plane at zeta_L = 0).")
    w("pub struct RefCase {")
    w("    pub name: &'static str,")
    w("    /// Length L (m), section width b along z3 (m), thickness t along y3 (m).")
    w("    pub length: f64,")
    w("    pub width_z: f64,")
    w("    pub thickness_y: f64,")
    w("    pub youngs_modulus: f64,")
    w("    pub density: f64,")
    w("    pub payload_mass: f64,")
    w("    pub hub_offset: f64,")
    w("    pub hub_inertia: f64,")
    w("    /// zeta_L (rad).")
    w("    pub roll: f64,")
    w("    pub modes: usize,")
    w("    pub states: &'static [RefState],")
    w("}")
    w("")
    w("#[rustfmt::skip]")
    w("pub const CASES: &[RefCase] = &[")
    for name, kw, states in CASES:
        lk = Link(**kw)
        w("    RefCase {")
        w(f"        name: \"{name}\",")
        w(f"        length: {rust_f(kw['L'])},")
        w(f"        width_z: {rust_f(kw['b'])},")
        w(f"        thickness_y: {rust_f(kw['t'])},")
        w(f"        youngs_modulus: {rust_f(kw['E'])},")
        w(f"        density: {rust_f(kw['rho'])},")
        w(f"        payload_mass: {rust_f(kw['mp'])},")
        w(f"        hub_offset: {rust_f(kw['h'])},")
        w(f"        hub_inertia: {rust_f(kw['Jh'])},")
        w(f"        roll: {rust_f(kw['zetaL'])},")
        w(f"        modes: {kw['nm']},")
        w("        states: &[")
        n = kw["nm"]
        for x, xd, tq in states:
            x = np.array(x, float); xd = np.array(xd, float)
            assert len(x) == 2 * n + 1 and len(xd) == 2 * n + 1
            q, p = x[1:n+1], x[n+1:]
            M = lk.M(q, p)
            h = lk.hvec(q, p, xd[0], xd[1:n+1], xd[n+1:])
            X = np.r_[x, xd]
            acc = lk.rhs(0.0, X, Text=lambda t, X, tq=tq: tq)[2*n+1:]
            w("            RefState {")
            w(f"                x: {rust_arr(x)},")
            w(f"                xd: {rust_arr(xd)},")
            w(f"                torque: {rust_f(tq)},")
            w(f"                mass: {rust_matrix(M, 16)},")
            w(f"                bias: {rust_arr(h)},")
            w(f"                accel: {rust_arr(acc)},")
            w(f"                energy: {rust_f(lk.energy(X))},")
            w(f"                p_theta: {rust_f(lk.p_theta(X))},")
            w("            },")
        w("        ],")
        w("    },")
    w("];")
    w("")
    w("/// docs/model.md §5.6 illustration: rig (2 modes per plane, m_p = 0, h = 0), cycloidal rest-to-rest 0.3 rad in")
    w("/// 1 s, no damping, no gravity, over 3 s. [zeta_L (rad), max|q1| (m), max|p1| (m)].")
    w("/// LINEAR: the script's `cascade` (no theta_dot^2 terms); NONLINEAR: the full model's modal rows with")
    w("/// the prescribed hub motion. DOP853 rtol 1e-13, atol 1e-18; extrema by velocity-zero events.")
    for label, nl in (("CYCLOIDAL_LINEAR", False), ("CYCLOIDAL_NONLINEAR", True)):
        rows = []
        for zeta in (0.0, 15.0):
            mq, mpv = prescribed(zeta, nl)
            rows.append(f"[{rust_f(zeta * deg)}, {rust_f(mq)}, {rust_f(mpv)}]")
            print(f"{label}: zeta_L={zeta:4.1f} deg: max|q1| = {mq:.12e} m, max|p1| = {mpv:.12e} m")
        w("#[rustfmt::skip]")
        w(f"pub const {label}: [[f64; 3]; 2] = [{', '.join(rows)}];")
    with open(out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    try:  # keep the file rustfmt-clean (the data items are #[rustfmt::skip])
        subprocess.run(["rustfmt", "--edition", "2024", out], check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"note: rustfmt not run ({e})")
    print(f"wrote {out} ({versions})")

if __name__ == "__main__":
    main()
