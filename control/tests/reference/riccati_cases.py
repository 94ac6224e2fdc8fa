#!/usr/bin/env python3
"""Reference numbers for control/tests/control.rs: Riccati, LQR, Kalman, expm and ZOH cases.

Writes riccati_cases.rs (beside this file) with the matrices and the reference results as Rust consts.
Run from anywhere (needs numpy, scipy, control and, for the SLICOT references, slycot):

    pip install numpy scipy control slycot mpmath
    python3 control/tests/reference/riccati_cases.py

Two independent references per Riccati case:
  * scipy: scipy.linalg.solve_continuous_are / solve_discrete_are (a balanced Schur / QZ method on the
    Hamiltonian or symplectic pencil, scipy's own implementation), with K formed here as
    R^-1 (B^T X + N^T) (continuous) or (R + B^T X B)^-1 (B^T X A + N^T) (discrete);
  * control: python-control's lqr / dlqr / dlqe with method='slycot', i.e. SLICOT's SB02MD (no cross term)
    or SG02AD (with cross term), whose gains are formed by python-control.
For the matrix exponential, scipy.linalg.expm and mpmath.expm at 60 significant digits (rounded to f64: the
exact value to within half an ulp per entry).
Equations (the conventions of control):
  continuous  A^T X + X A - (X B + N) R^-1 (B^T X + N^T) + Q = 0
  discrete    A^T X A - X - (A^T X B + N) (R + B^T X B)^-1 (B^T X A + N^T) + Q = 0
  Kalman      P = A P A^T - A P C^T (C P C^T + Rn)^-1 C P A^T + Qn,  L = A P C^T (C P C^T + Rn)^-1
All matrices are written row-major.
"""
import datetime
import os
import platform

import numpy as np
import scipy
import scipy.linalg as sla
import control
import mpmath
import slycot

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "riccati_cases.rs")


# ---------------------------------------------------------------------------------------------------------
# Systems
# ---------------------------------------------------------------------------------------------------------

def hub_two_modes(integral=True):
    """A hub with a flexible link, two mass-normalised bending modes, viscous hub friction.

    Coordinates (theta, q1, q2); M = [[J, c1, c2], [c1, 1, 0], [c2, 0, 1]] (the hub-link coupling c of
    docs/model.md §4), K = diag(0, w1^2, w2^2), D = diag(b, 2 z1 w1, 2 z2 w2), torque on the hub row.
    State x = [theta, q1, q2, theta', q1', q2'] and, with `integral`, z' = y_tip = theta + 1.8 q1 - 0.9 q2.
    """
    J, c1, c2 = 0.1, 0.15, -0.05
    w1, w2 = 2 * np.pi * 3.0, 2 * np.pi * 17.0
    z1, z2 = 0.005, 0.01
    b_hub = 0.01
    M = np.array([[J, c1, c2], [c1, 1.0, 0.0], [c2, 0.0, 1.0]])
    K = np.diag([0.0, w1**2, w2**2])
    D = np.diag([b_hub, 2 * z1 * w1, 2 * z2 * w2])
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-Minv @ K, -Minv @ D]])
    B = np.vstack([np.zeros((3, 1)), Minv @ np.array([[1.0], [0.0], [0.0]])])
    if integral:
        ytip = np.array([[1.0, 1.8, -0.9, 0.0, 0.0, 0.0]])
        A = np.block([[A, np.zeros((6, 1))], [ytip, np.zeros((1, 1))]])
        B = np.vstack([B, np.zeros((1, 1))])
    return A, B


def zoh(A, B, T):
    n, m = B.shape
    blk = np.zeros((n + m, n + m))
    blk[:n, :n] = A
    blk[:n, n:] = B
    E = sla.expm(blk * T)
    return E[:n, :n], E[:n, n:], blk * T, E


def psd_blocks(rng, n, m, ridge):
    """Q, N, R from W = F F^T + ridge on R, so that [[Q, N], [N^T, R]] >= 0 and R > 0."""
    F = rng.standard_normal((n + m, n + m))
    W = F @ F.T
    Q = W[:n, :n]
    N = W[:n, n:]
    R = W[n:, n:] + ridge * np.eye(m)
    return Q, N, R


# ---------------------------------------------------------------------------------------------------------
# Riccati cases
# ---------------------------------------------------------------------------------------------------------

riccati = []


def add_riccati(name, desc, discrete, A, B, Q, R, N=None):
    A, B, Q, R = (np.atleast_2d(np.asarray(v, dtype=float)) for v in (A, B, Q, R))
    n, m = B.shape
    Nz = np.zeros((n, m)) if N is None else np.asarray(N, dtype=float)
    if discrete:
        X = sla.solve_discrete_are(A, B, Q, R, s=None if N is None else Nz)
        K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + Nz.T)
        if N is None:
            Kc, Xc, _ = control.dlqr(A, B, Q, R, method="slycot")
        else:
            Kc, Xc, _ = control.dlqr(A, B, Q, R, Nz, method="slycot")
        res = A.T @ X @ A - X - (A.T @ X @ B + Nz) @ K + Q
    else:
        X = sla.solve_continuous_are(A, B, Q, R, s=None if N is None else Nz)
        K = np.linalg.solve(R, B.T @ X + Nz.T)
        if N is None:
            Kc, Xc, _ = control.lqr(A, B, Q, R, method="slycot")
        else:
            Kc, Xc, _ = control.lqr(A, B, Q, R, Nz, method="slycot")
        res = A.T @ X + X @ A - (X @ B + Nz) @ K + Q
    eig = np.linalg.eigvals(A - B @ K)
    stable = np.all(np.abs(eig) < 1) if discrete else np.all(eig.real < 0)
    assert stable, name
    assert np.allclose(X, Xc, rtol=1e-6, atol=1e-9 * np.abs(X).max()), name
    riccati.append(dict(name=name, desc=desc, discrete=discrete, A=A, B=B, Q=Q, R=R, N=N,
                        X=X, K=K, Xc=np.asarray(Xc), Kc=np.asarray(Kc),
                        cond=np.linalg.cond(X), res=np.linalg.norm(res) / (np.linalg.norm(Q) + np.linalg.norm(X))))


# 1. Hub + two lightly damped modes + integral of the tip angle (7 states, one torque).
A1, B1 = hub_two_modes(integral=True)
Q1 = np.diag([100.0, 10.0, 10.0, 1.0, 0.1, 0.1, 400.0])
R1 = np.array([[0.01]])
add_riccati("hub_two_modes_integral",
            "hub + 2 flexible modes (3 Hz, 17 Hz; zeta 0.005, 0.01) + integral of the tip angle, continuous",
            False, A1, B1, Q1, R1)

# 2. The same plant by ZOH at 1 ms; the continuous weights times T (Q T, R T).
T = 1e-3
Phi1, Gam1, blk1, Eblk1 = zoh(A1, B1, T)
add_riccati("hub_two_modes_integral_zoh_1ms",
            "case 1 discretised by ZOH at T = 1 ms (scipy expm); weights Q T, R T; poles close to z = 1",
            True, Phi1, Gam1, Q1 * T, R1 * T)

# 3. Ill-conditioned: time scales 1e-3 .. 1e3 s^-1, weights over 8 decades, two inputs of unequal cost.
A3 = np.array([[-1e-3, 1.0, 0.0, 0.0],
               [0.0, -1e-2, 1e2, 0.0],
               [0.0, 0.0, -10.0, 1e3],
               [0.0, 0.0, 0.0, -1e3]])
B3 = np.array([[0.0, 0.0], [1e-2, 0.0], [0.0, 0.0], [0.0, 1e3]])
Q3 = np.diag([1e4, 1.0, 1e-2, 1e-4])
R3 = np.diag([1e-4, 1e2])
add_riccati("ill_conditioned",
            "time scales 1e-3..1e3, weights over 8 decades, input costs 1e-4 and 1e2; continuous",
            False, A3, B3, Q3, R3)

# 4. Cross term N, random (seeded) unstable A.
rng = np.random.default_rng(20260101)
A4 = rng.standard_normal((4, 4))
B4 = rng.standard_normal((4, 2))
Q4, N4, R4 = psd_blocks(rng, 4, 2, 0.5)
add_riccati("cross_term", "random 4-state, 2-input with cross term N ([[Q, N], [N^T, R]] >= 0); continuous",
            False, A4, B4, Q4, R4, N4)

# 5. Unstable MIMO with a rank-deficient Q = C^T C (detectable), 5 states, 2 inputs.
A5 = rng.standard_normal((5, 5)) + 0.5 * np.eye(5)
B5 = rng.standard_normal((5, 2))
C5 = rng.standard_normal((2, 5))
add_riccati("unstable_rank2_q", "random unstable 5-state, 2-input, Q = C^T C of rank 2, R = diag(1, 0.5); continuous",
            False, A5, B5, C5.T @ C5, np.diag([1.0, 0.5]))

# 6. Discrete with cross term, spectral radius 1.3.
A6 = rng.standard_normal((4, 4))
A6 *= 1.3 / max(abs(np.linalg.eigvals(A6)))
B6 = rng.standard_normal((4, 2))
Q6, N6, R6 = psd_blocks(rng, 4, 2, 0.5)
add_riccati("discrete_cross_term", "random 4-state, 2-input, spectral radius 1.3, cross term N; discrete",
            True, A6, B6, Q6, R6, N6)

# 7. Discrete with a singular A (a methods that inverts A would fail), one unstable pole 1.2.
A7 = np.array([[1.2, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
B7 = np.array([[0.0], [0.0], [1.0]])
add_riccati("discrete_singular_a", "singular A with eigenvalues 1.2, 0, 0 (Jordan block at 0); discrete",
            True, A7, B7, np.eye(3), np.array([[1.0]]))

# 8. Double-integrator-like case with large weights (a cheap-control regime, continuous).
A8 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
B8 = np.array([[0.0], [0.0], [1.0]])
add_riccati("triple_integrator_cheap_control", "triple integrator, Q = diag(1e6, 1, 1), R = 1e-6; continuous",
            False, A8, B8, np.diag([1e6, 1.0, 1.0]), np.array([[1e-6]]))

# 9. Stiff and badly scaled: a 1.6 kHz mode (A entries 1 and 1e8) and a weak input (1e-6).
add_riccati("stiff_badly_scaled", "x'' = -1e8 x - 100 x' + 1e-6 u (w = 1e4 rad/s), Q = I, R = 1; continuous",
            False, np.array([[0.0, 1.0], [-1e8, -1e2]]), np.array([[0.0], [1e-6]]), np.eye(2), np.eye(1))

# 10. Q = 0 with unstable poles 1 +- 5i: (Q, A) is not detectable; the optimum mirrors the poles to -1 +- 5i.
add_riccati("unstable_q_zero", "A with poles 1 +- 5i, Q = 0 (not detectable: closed loop -1 +- 5i); continuous",
            False, np.array([[1.0, 5.0], [-5.0, 1.0]]), np.array([[0.0], [1.0]]), np.zeros((2, 2)), np.eye(1))

# 11. Discrete with an unobservable unstable mode (z = 1.2, Q e1 = 0): reflected to 1/1.2.
add_riccati("discrete_unobservable_unstable",
            "upper triangular A, eigenvalues 1.2, 0.5, -0.4; Q = diag(0, 1, 1) does not see z = 1.2; discrete",
            True, np.array([[1.2, 0.3, 0.0], [0.0, 0.5, 0.2], [0.0, 0.0, -0.4]]),
            np.array([[1.0, 0.0], [0.5, 1.0], [0.0, 1.0]]), np.diag([0.0, 1.0, 1.0]), np.diag([1.0, 2.0]))

# ---------------------------------------------------------------------------------------------------------
# Kalman case: the 6-state plant (no integral) by ZOH at 1 ms, hub angle and a strain output.
# ---------------------------------------------------------------------------------------------------------
A6p, B6p = hub_two_modes(integral=False)
PhiK, GamK, _, _ = zoh(A6p, B6p, T)
CK = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0],      # encoder: hub angle
               [0.0, 3.0, -7.5, 0.0, 0.0, 0.0]])    # root strain ~ curvature at the clamp
QnK = GamK @ np.array([[0.1**2]]) @ GamK.T + 1e-10 * np.eye(6)   # torque disturbance + small modal noise
RnK = np.diag([1e-8, 1e-6])
Lc, Pc, Ec = control.dlqe(PhiK, np.eye(6), CK, QnK, RnK, method="slycot")
Ps = sla.solve_discrete_are(PhiK.T, CK.T, QnK, RnK)
Ls = PhiK @ Ps @ CK.T @ np.linalg.inv(CK @ Ps @ CK.T + RnK)
Ms = Ps @ CK.T @ np.linalg.inv(CK @ Ps @ CK.T + RnK)
assert np.all(abs(np.linalg.eigvals(PhiK - Ls @ CK)) < 1)
kalman = dict(name="hub_two_modes_zoh_1ms_kalman",
              desc="6-state hub + 2 modes by ZOH at 1 ms; outputs hub angle and root strain",
              A=PhiK, C=CK, Qn=QnK, Rn=RnK, Ls=Ls, Ms=Ms, Ps=Ps, Lc=np.asarray(Lc), Pc=np.asarray(Pc))

# ---------------------------------------------------------------------------------------------------------
# expm and ZOH cases
# ---------------------------------------------------------------------------------------------------------
expm_cases = []


def add_expm(name, desc, M):
    M = np.asarray(M, dtype=float)
    with mpmath.workdps(60):
        exact = mpmath.expm(mpmath.matrix(M.tolist()))
        exact = np.array([[float(exact[i, j]) for j in range(M.shape[1])] for i in range(M.shape[0])])
    expm_cases.append(dict(name=name, desc=desc, M=M, E=sla.expm(M), Ex=exact))


add_expm("random_6", "6x6 standard normal (seeded)", rng.standard_normal((6, 6)))
add_expm("moler_van_loan", "Moler & Van Loan's [[-49, 24], [-64, 31]] (eigenvalues -1, -17)",
         [[-49.0, 24.0], [-64.0, 31.0]])
add_expm("non_normal_large", "upper triangular, eigenvalues -1..-5, off-diagonal 1e3 (highly non-normal)",
         np.triu(np.full((5, 5), 1e3), 1) - np.diag([1.0, 2.0, 3.0, 4.0, 5.0]))
add_expm("hub_block_1ms", "the ZOH block [[A, B], [0, 0]] T of case 1 at T = 1 ms", blk1)
add_expm("hub_block_1s", "the ZOH block of case 1 at T = 1 s (norm ~ 1e4: many squarings)", zoh(A1, B1, 1.0)[2])
add_expm("nilpotent_4", "strictly upper triangular 4x4 (exact polynomial)",
         np.triu(np.arange(1.0, 17.0).reshape(4, 4), 1))

zoh_cases = [dict(name="hub_two_modes_integral_1ms", A=A1, B=B1, T=T, Phi=Phi1, Gam=Gam1)]

# ---------------------------------------------------------------------------------------------------------
# Writer
# ---------------------------------------------------------------------------------------------------------


def lit(v):
    v = float(v)
    assert np.isfinite(v)
    s = repr(v)
    if "e" not in s and "." not in s:
        s += ".0"
    return s


def arr(M):
    M = np.atleast_2d(np.asarray(M, dtype=float))
    return "&[" + ", ".join(lit(v) for v in M.reshape(-1)) + "]"


versions = (f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"control {control.__version__}, slycot {slycot.__version__}, mpmath {mpmath.__version__}")
lines = []
w = lines.append
w("// @generated by control/tests/reference/riccati_cases.py -- do not edit by hand; rerun the script.")
w(f"// Generated {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC with {versions}.")
w("// References: scipy.linalg.solve_continuous_are / solve_discrete_are / expm, and python-control")
w("// lqr / dlqr / dlqe with method='slycot' (SLICOT SB02MD, SG02AD); mpmath.expm at 60 digits.")
w("// Matrices are row-major.")
w("")
w("/// Interpreter and library versions that produced these numbers.")
w(f'pub const VERSIONS: &str = "{versions}";')
w("")
w("/// One Riccati / LQR case. `n_cross` is the cross weight N (n x m) or `None`.")
w("pub struct RiccatiCase {")
w("    pub name: &'static str,")
w("    pub description: &'static str,")
w("    pub discrete: bool,")
w("    pub n: usize,")
w("    pub m: usize,")
w("    pub a: &'static [f64],")
w("    pub b: &'static [f64],")
w("    pub q: &'static [f64],")
w("    pub r: &'static [f64],")
w("    pub n_cross: Option<&'static [f64]>,")
w("    /// X and K from scipy (K formed from scipy's X).")
w("    pub x_scipy: &'static [f64],")
w("    pub k_scipy: &'static [f64],")
w("    /// X and K from python-control with slycot.")
w("    pub x_control: &'static [f64],")
w("    pub k_control: &'static [f64],")
w("    /// 2-norm condition number of scipy's X.")
w("    pub cond_x: f64,")
w("}")
w("")
w("pub const RICCATI_CASES: &[RiccatiCase] = &[")
for c in riccati:
    n, m = c["B"].shape
    w("    RiccatiCase {")
    w(f'        name: "{c["name"]}",')
    w(f'        description: "{c["desc"]}",')
    w(f'        discrete: {"true" if c["discrete"] else "false"},')
    w(f"        n: {n},")
    w(f"        m: {m},")
    for key, val in (("a", c["A"]), ("b", c["B"]), ("q", c["Q"]), ("r", c["R"])):
        w(f"        {key}: {arr(val)},")
    w(f'        n_cross: {"None" if c["N"] is None else "Some(" + arr(c["N"]) + ")"},')
    for key, val in (("x_scipy", c["X"]), ("k_scipy", c["K"]), ("x_control", c["Xc"]), ("k_control", c["Kc"])):
        w(f"        {key}: {arr(val)},")
    w(f"        cond_x: {lit(c['cond'])},")
    w("    },")
w("];")
w("")
w("/// The steady-state Kalman case (process noise Qn already in state coordinates, G = I).")
w("pub struct KalmanCase {")
w("    pub name: &'static str,")
w("    pub description: &'static str,")
w("    pub n: usize,")
w("    pub p: usize,")
w("    pub a: &'static [f64],")
w("    pub c: &'static [f64],")
w("    pub qn: &'static [f64],")
w("    pub rn: &'static [f64],")
w("    /// Predictor gain L = A P C^T (C P C^T + Rn)^-1, current gain M = P C^T (C P C^T + Rn)^-1 and P (scipy).")
w("    pub l_scipy: &'static [f64],")
w("    pub m_scipy: &'static [f64],")
w("    pub p_scipy: &'static [f64],")
w("    /// L and P from python-control's dlqe (slycot).")
w("    pub l_control: &'static [f64],")
w("    pub p_control: &'static [f64],")
w("}")
w("")
k = kalman
w("pub const KALMAN_CASE: KalmanCase = KalmanCase {")
w(f'    name: "{k["name"]}",')
w(f'    description: "{k["desc"]}",')
w(f"    n: {k['A'].shape[0]},")
w(f"    p: {k['C'].shape[0]},")
for key, val in (("a", k["A"]), ("c", k["C"]), ("qn", k["Qn"]), ("rn", k["Rn"]), ("l_scipy", k["Ls"]),
                 ("m_scipy", k["Ms"]), ("p_scipy", k["Ps"]), ("l_control", k["Lc"]), ("p_control", k["Pc"])):
    w(f"    {key}: {arr(val)},")
w("};")
w("")
w("/// One matrix exponential case: `expm` = scipy.linalg.expm(`m`), `expm_exact` = mpmath.expm at 60 digits")
w("/// rounded to f64; all n x n.")
w("pub struct ExpmCase {")
w("    pub name: &'static str,")
w("    pub description: &'static str,")
w("    pub n: usize,")
w("    pub m: &'static [f64],")
w("    pub expm: &'static [f64],")
w("    pub expm_exact: &'static [f64],")
w("}")
w("")
w("pub const EXPM_CASES: &[ExpmCase] = &[")
for c in expm_cases:
    w("    ExpmCase {")
    w(f'        name: "{c["name"]}",')
    w(f'        description: "{c["desc"]}",')
    w(f"        n: {c['M'].shape[0]},")
    w(f"        m: {arr(c['M'])},")
    w(f"        expm: {arr(c['E'])},")
    w(f"        expm_exact: {arr(c['Ex'])},")
    w("    },")
w("];")
w("")
w("/// One ZOH case: (phi, gamma) from scipy.linalg.expm of [[A, B], [0, 0]] T.")
w("pub struct ZohCase {")
w("    pub name: &'static str,")
w("    pub n: usize,")
w("    pub m: usize,")
w("    pub sample_time: f64,")
w("    pub a: &'static [f64],")
w("    pub b: &'static [f64],")
w("    pub phi: &'static [f64],")
w("    pub gamma: &'static [f64],")
w("}")
w("")
w("pub const ZOH_CASES: &[ZohCase] = &[")
for c in zoh_cases:
    n, m = c["B"].shape
    w("    ZohCase {")
    w(f'        name: "{c["name"]}",')
    w(f"        n: {n},")
    w(f"        m: {m},")
    w(f"        sample_time: {lit(c['T'])},")
    for key, val in (("a", c["A"]), ("b", c["B"]), ("phi", c["Phi"]), ("gamma", c["Gam"])):
        w(f"        {key}: {arr(val)},")
    w("    },")
w("];")

with open(OUT, "w") as f:
    f.write("\n".join(lines) + "\n")

for c in riccati:
    print(f"{c['name']:36s} cond(X) = {c['cond']:.3e}  scipy rel. residual {c['res']:.2e}  "
          f"|X_scipy - X_control|/|X| = {np.linalg.norm(c['X'] - c['Xc']) / np.linalg.norm(c['X']):.2e}")
print("kalman |L_scipy - L_control|/|L| =", np.linalg.norm(Ls - Lc) / np.linalg.norm(Ls))
for c in expm_cases:
    print(f"expm {c['name']:20s} |scipy - exact|/|exact| = {np.linalg.norm(c['E'] - c['Ex']) / np.linalg.norm(c['Ex']):.2e}")
print("wrote", OUT)
