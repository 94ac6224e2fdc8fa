#!/usr/bin/env python3
"""Where the gap between the second-order beam and a geometrically exact one comes from, term by term
(BENCHMARKS.md, "What the second-order model leaves out"): one planar link (L = 1 m, EI = 40 N m^2,
rho A = 0.28929 kg/m, the two-link arm's link 1) on a hub swung through 1.2 rad in 1.6 s (cycloidal), with a
rigid tip body of 2 kg and 0.03 kg m^2, gravity off, to 3 s; the tip deflection reaches 10 % of the length.

* Exudyn: ANCF cables (32 elements, h = 0.5 ms, generalized-alpha rho_inf 0.9), converged to about 3e-6.
* A modal Lagrangian of the same link written here: polynomial Ritz shapes (x/L)^k, k = 2..n+1, turned into
  the normal modes of the linear model; the kinetic energy as the quadratic form of the velocity field
  V = [u_dot - W w, w_dot + W (x + u)], u = -1/2 int w'^2, in zeta = [q_dot; W], with each term beyond the
  second order switchable: AX (the axial inertia u_dot^2), COR (the Coriolis part, W(u w_dot - u_dot w)),
  TIPAX/TIPCOR (the same for the tip body), CURV (the strain energy's 1/2 EI w''^2 w'^2), ASIN (the tip
  body's angle asin w'(L) instead of w'(L)); Lagrange's equations by complex-step derivatives of the mass
  matrix and of the strain energy, integrated by scipy's Radau at rtol 1e-9. "flexlike" (TIPAX, TIPCOR:
  the beam at second order, the tip body exact) is flexrobot's chain model with curvature="linear".

    python bench/compare/one_link_terms.py [--modes 4] [CASE ...]

Prints each case's largest tip-deflection error over the peak against Exudyn. Needs exudyn 1.13.6, numpy
2.4.6 and scipy 1.17.1; a case takes a few minutes.
"""

import argparse
import math
import time

import numpy as np
from numpy.polynomial import polynomial as P
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

L, EI, RHOA, EA = 1.0, 40.0, 0.28929, 70e9 * 8e-3 * 13.392857e-3
MT, JT = 2.0, 0.03
A1, D1 = 1.2, 1.6


def cyc(t, a=A1, d=D1):
    """flexrobot's cycloidal:A,D: angle, rate and acceleration."""
    if t <= 0:
        return 0.0, 0.0, 0.0
    if t >= d:
        return a, 0.0, 0.0
    s = t / d
    w = 2 * math.pi
    return a * (s - math.sin(w * s) / w), a / d * (1 - math.cos(w * s)), a / d ** 2 * w * math.sin(w * s)


def exudyn_run(n=32, h=5e-4, t_end=3.0):
    """The link in Exudyn; returns (t, tip deflection in the hub frame)."""
    import exudyn as exu
    from exudyn.itemInterface import (CoordinateConstraint, GenericJoint, MarkerBodyRigid, MarkerNodeCoordinate,
                                      NodePoint2DSlope1, NodePointGround, NodeRigidBody2D, ObjectANCFCable2D,
                                      ObjectGround, ObjectRigidBody2D, SensorNode)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.AddObject(ObjectGround())
    nh = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0]))
    hub = mbs.AddObject(ObjectRigidBody2D(mass=1.0, inertia=0.01, nodeNumber=nh))
    mg = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    for k in range(3):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nh, coordinate=k))
        off = (lambda mbs, t, i, o: cyc(t)[0]) if k == 2 else 0
        mbs.AddObject(CoordinateConstraint(markerNumbers=[mg, m], offsetUserFunction=off))
    le = L / n
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[le * i, 0, 1, 0])) for i in range(n + 1)]
    els = [mbs.AddObject(ObjectANCFCable2D(length=le, massPerLength=RHOA, bendingStiffness=EI, axialStiffness=EA,
                                           nodeNumbers=[nodes[i], nodes[i + 1]])) for i in range(n)]
    at = lambda b, x: mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[x, 0, 0]))
    ax = [1, 1, 0, 0, 0, 1]
    mbs.AddObject(GenericJoint(markerNumbers=[at(hub, 0), at(els[0], 0)], constrainedAxes=ax))
    nt = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[L, 0, 0]))
    tip = mbs.AddObject(ObjectRigidBody2D(mass=MT, inertia=JT, nodeNumber=nt))
    mbs.AddObject(GenericJoint(markerNumbers=[at(els[-1], le), at(tip, 0)], constrainedAxes=ax))
    sp = mbs.AddSensor(SensorNode(nodeNumber=nodes[-1], storeInternal=True,
                                  outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime, ti.verboseMode, ti.numberOfSteps = t_end, 0, int(round(t_end / h))
    ss.solution.sensors.writePeriod = 0.01
    ss.solution.file.write = False
    ti.newton.absoluteTolerance = 1e-5
    ti.adaptiveStep = False
    ti.generalizedAlpha.spectralRadius = 0.9
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    mbs.SolveDynamic(ss)
    d = mbs.GetSensorStoredData(sp)
    th = np.array([cyc(x)[0] for x in d[:, 0]])
    return d[:, 0], -np.sin(th) * d[:, 1] + np.cos(th) * d[:, 2]


def basis(n, nq=48):
    # polynomial Ritz shapes (x/L)^(k+1), k = 1..n, then mass/stiffness-normalised modes of the linear model
    polys = [np.r_[np.zeros(k + 1), 1.0] for k in range(1, n + 1)]
    xg, wg = np.polynomial.legendre.leggauss(nq); x = 0.5 * L * (xg + 1); wq = 0.5 * L * wg
    ph = np.array([P.polyval(x, c) for c in polys]); d1 = np.array([P.polyval(x, P.polyder(c)) for c in polys])
    d2 = np.array([P.polyval(x, P.polyder(c, 2)) for c in polys])
    S = np.zeros((n, n, nq))
    for i in range(n):
        for j in range(n):
            S[i, j] = P.polyval(x, P.polyint(P.polymul(P.polyder(polys[i]), P.polyder(polys[j]))))
    SL = np.array([[P.polyval(L, P.polyint(P.polymul(P.polyder(polys[i]), P.polyder(polys[j])))) for j in range(n)] for i in range(n)])
    phL = np.array([P.polyval(L, c) for c in polys]); d1L = np.array([P.polyval(L, P.polyder(c)) for c in polys])
    M0 = (ph * wq * RHOA) @ ph.T + MT * np.outer(phL, phL) + JT * np.outer(d1L, d1L)
    K0 = (d2 * wq * EI) @ d2.T
    lam, V = eigh(K0, M0)
    T = lambda a: np.tensordot(V.T, a, axes=(1, 0))
    ph, d1, d2, phL, d1L = T(ph), T(d1), T(d2), V.T @ phL, V.T @ d1L
    S = np.einsum('ai,ijk,jb->abk', V.T, S, V); SL = V.T @ SL @ V
    return dict(x=x, wq=wq, ph=ph, d1=d1, d2=d2, S=S, SL=SL, phL=phL, d1L=d1L, f=np.sqrt(lam) / 2 / np.pi)

def model(B, AX=False, COR=False, U2=False, CURV=False, ASIN=False, TIPAX=None, TIPCOR=None):
    TIPAX = AX if TIPAX is None else TIPAX
    TIPCOR = COR if TIPCOR is None else TIPCOR
    x, wq, ph, d1, d2, S, SL, phL, d1L = (B[k] for k in "x wq ph d1 d2 S SL phL d1L".split())
    n = ph.shape[0]
    def mass(q):
        # point velocity V = [u_dot - W w, w_dot + W (x + u)], zeta = [q_dot; W]
        w = q @ ph; u = -0.5 * np.einsum('i,ijk,j->k', q, S, q); Sq = np.einsum('ijk,j->ik', S, q)
        M = np.zeros((n + 1, n + 1), dtype=complex)
        M[:n, :n] = (ph * wq * RHOA) @ ph.T
        if AX: M[:n, :n] += (Sq * wq * RHOA) @ Sq.T
        cq = (ph * wq * RHOA) @ x
        if COR: cq = cq + (ph * wq * RHOA) @ u + (Sq * wq * RHOA) @ w
        M[:n, n] = M[n, :n] = cq
        tt = np.sum(wq * RHOA * (w**2 + x**2 + 2 * x * u + (u**2 if U2 else 0)))
        # tip point mass
        wL = q @ phL; uL = -0.5 * q @ SL @ q; SqL = SL @ q
        M[:n, :n] += MT * np.outer(phL, phL)
        if TIPAX: M[:n, :n] += MT * np.outer(SqL, SqL)
        cL = MT * phL * L
        if TIPCOR: cL = cL + MT * (phL * uL + SqL * wL)
        M[:n, n] += cL; M[n, :n] += cL
        tt += MT * (wL**2 + L**2 + 2 * L * uL + (uL**2 if U2 else 0))
        # tip rotary inertia: omega = W + d/dt angle(w'_L)
        sL = q @ d1L
        dang = d1L / np.sqrt(1 - sL**2) if ASIN else d1L + 0 * sL
        g = np.r_[dang, 1.0]
        M += JT * np.outer(g, g)
        M[n, n] += tt
        return M
    def pot(q):
        w1 = q @ d1; w2 = q @ d2
        return 0.5 * np.sum(wq * EI * w2**2 * (1 + (w1**2 if CURV else 0)))
    h = 1e-30
    def rhs(t, y):
        q, qd = y[:n], y[n:]
        th, W, Wd = cyc(t)
        z = np.r_[qd, W]
        Mq = mass(q.astype(complex)).real
        dM = []; dV = np.zeros(n)
        for j in range(n):
            qc = q.astype(complex); qc[j] += 1j * h
            dM.append(mass(qc).imag / h); dV[j] = pot(qc).imag / h
        Mdot = sum(dM[j] * qd[j] for j in range(n))
        f = -Mq[:n, n] * Wd - (Mdot @ z)[:n] + 0.5 * np.array([z @ dM[k] @ z for k in range(n)]) - dV
        return np.r_[qd, np.linalg.solve(Mq[:n, :n], f)]
    return rhs, n

def run(n=6, t_end=3.0, **flags):
    B = basis(n)
    rhs, n = model(B, **flags)
    t = np.arange(0, t_end + 1e-9, 0.01)
    sol = solve_ivp(rhs, (0, t_end), np.zeros(2 * n), method='Radau', t_eval=t, rtol=1e-9, atol=1e-12)
    return t, sol.y[:n].T @ B['phL'], B


CASES = {"M2": {}, "flexlike": dict(TIPAX=True, TIPCOR=True),
         "fl_inert": dict(TIPAX=True, TIPCOR=True, AX=True, COR=True),
         "flexcurv": dict(TIPAX=True, TIPCOR=True, CURV=True),
         "fl_asin": dict(TIPAX=True, TIPCOR=True, ASIN=True),
         "all": dict(AX=True, COR=True, U2=True, CURV=True, ASIN=True)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--modes", type=int, default=4)
    ap.add_argument("cases", nargs="*", default=list(CASES))
    a = ap.parse_args()
    te, we = exudyn_run()
    for name in a.cases:
        t0 = time.time()
        t, w, _ = run(a.modes, **CASES[name])
        k = min(len(t), len(te))
        err = np.abs(w[:k] - np.interp(t[:k], te, we)).max() / np.abs(we).max()
        print(f"{name:9s} modes {a.modes}: peak {np.abs(w).max():.6f} m, error against Exudyn {err:.2e} "
              f"({time.time() - t0:.0f} s)", flush=True)


if __name__ == "__main__":
    main()
