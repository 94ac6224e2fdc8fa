#!/usr/bin/env python3
"""Reference numbers for flexlink's single-link model, from Lagrange's equations derived by sympy.

Writes `lagrange_model.rs` beside this file, Rust consts that flexlink/tests/cross_check.rs (the basis, M,
h, Q, x'', E, p_theta) and conservation.rs (the cycloidal move) include. The derivation, from the energies
and with its own mode shapes and quadrature, is in lagrange_derivation.py (its docstring says what and
how). Rerun from the repository root, with a virtual environment VENV anywhere outside the repository:

    python3 -m venv VENV
    VENV/bin/pip install sympy==1.14.0 numpy==2.4.6 scipy==1.17.1 mpmath==1.3.0
    VENV/bin/python flexlink/tests/reference/lagrange_model.py          # writes lagrange_model.rs
    VENV/bin/python flexlink/tests/reference/lagrange_model.py --show   # prints L and h for 1 + 1 modes

It takes about two minutes of one core (the sympy derivations for five mode counts, 40-digit quadrature,
four DOP853 runs); the output is deterministic.

The cases below: the four parameter sets of the cross-check before this reference (torque-driven, no
gravity), then gravity about vertical and tilted axes, base acceleration, tip loads, damping, friction,
payload rotary inertia, the tip-mass basis, a general section, no foreshortening and five modes per plane.

The cycloidal move (docs/model.md §5): the rig (2 + 2 modes, J_h = 0.05 kg m^2, no payload, gravity or
damping), the hub prescribed to theta = A(t/T - sin(2 pi t/T)/(2 pi)) for t < T = 1 s, then held at
A = 0.3 rad, over 3 s. The modal rows of the derived equations with theta'' as input, with theta' passed as
zero (the linear cascade M_qq q'' + K q = -c theta'') or in full (NONLINEAR); scipy's DOP853 at rtol 1e-13
on [0, T] and [T, 3] (theta''' jumps at T); the extrema of q1 and p1 located as events where q1', p1'
change sign, on the dense output.
"""

import math
import os
import platform
import sys
import time

import mpmath as mp
import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp

from lagrange_derivation import BASE_A, BASE_V, GAUSS_POINTS, Case, Derivation, ModeBasis, check_gauss_legendre

DEG = math.pi / 180
NO_HUB_EXTRAS = {"tilt": 0.0, "gravity": [0.0, 0.0, 0.0], "viscous": 0.0, "coulomb": 0.0, "coulomb_velocity": 1e-3}
RIG = {"length": 1.2, "youngs_modulus": 70e9, "density": 2700.0, "section": ("rectangle", 0.002, 0.04)}


def plain_state(x, xd, torque):
    return {
        "x": x,
        "xd": xd,
        "torque": torque,
        "base_acceleration": [0.0, 0.0, 0.0],
        "tip_force": [0.0, 0.0, 0.0],
        "tip_moment": [0.0, 0.0, 0.0],
    }


def random_states(seed, nw, nv, count, amp, rate, loads):
    """Seeded states: deflections of `amp` (m) falling like 1/j^2 over the modes, rates of `rate`, and
    (with `loads`) torque, base acceleration and tip loads of order one."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        decay = lambda k: 1.0 / (1 + k) ** 2  # noqa: E731
        defl = [amp * decay(k) * rng.uniform(-1, 1) for k in range(nw)] + [
            0.3 * amp * decay(k) * rng.uniform(-1, 1) for k in range(nv)
        ]
        rates = [rate * 10 * amp * decay(k) * rng.uniform(-1, 1) for k in range(nw)] + [
            rate * 3 * amp * decay(k) * rng.uniform(-1, 1) for k in range(nv)
        ]
        st = plain_state(
            [float(rng.uniform(-math.pi, math.pi))] + defl,
            [float(rng.uniform(-rate, rate))] + rates,
            float(rng.uniform(-2, 2)),
        )
        if loads:
            st["base_acceleration"] = [float(v) for v in rng.uniform(-3, 3, 3)]
            st["tip_force"] = [float(v) for v in rng.uniform(-2, 2, 3)]
            st["tip_moment"] = [0.0] + [float(v) for v in rng.uniform(-0.2, 0.2, 2)]
        out.append(st)
    return out


def case(name, link, hub_offset, payload, modes, hub, states, damping=None, basis="ClampedFree", foreshortening=True):
    nw, nv = modes
    dw, dv = damping or ([0.0] * nw, [0.0] * nv)
    return {
        "name": name,
        **link,
        "hub_offset": hub_offset,
        "payload": payload,
        "modes": modes,
        "basis": basis,
        "foreshortening": foreshortening,
        "damping_w": dw,
        "damping_v": dv,
        "hub": {**NO_HUB_EXTRAS, **hub},
        "states": states,
    }


CASES = [
    # Torque-driven, no gravity, no damping: the parameter sets and states of the cross-check before this
    # reference, with its roll angles, hub offsets and payload masses.
    case(
        "rig_2modes",
        RIG,
        0.0,
        (0.0, 0.0, 0.0),
        (2, 2),
        {"inertia": 0.05, "roll": 0.0},
        [
            plain_state([0.1, 0.03, -0.004, 0.0, 0.0], [1.5, 0.2, -0.05, 0.0, 0.0], 0.4),
            plain_state([-0.7, -0.012, 0.002, 0.0005, -0.0001], [-2.0, -0.1, 0.3, 0.02, 0.01], -1.1),
        ],
    ),
    case(
        "rig_payload_h_15deg_3modes",
        RIG,
        0.05,
        (0.1, 0.0, 0.0),
        (3, 3),
        {"inertia": 0.05, "roll": 15 * DEG},
        [
            plain_state([0.0, 0.02, -0.003, 0.001, 0.002, 0.0, 0.0], [3.0, 0.0, 0.1, 0.0, 0.0, 0.05, 0.0], 0.0),
            plain_state(
                [1.3, -0.015, 0.004, -0.0008, 0.0012, -0.0003, 0.0001], [-1.2, 0.25, -0.4, 0.3, -0.02, 0.04, -0.06], 0.8
            ),
        ],
    ),
    case(
        "steel_short_payload_m35deg_3modes",
        {"length": 0.6, "youngs_modulus": 200e9, "density": 7850.0, "section": ("rectangle", 0.004, 0.025)},
        0.08,
        (0.5, 0.0, 0.0),
        (3, 3),
        {"inertia": 0.01, "roll": -35 * DEG},
        [
            plain_state(
                [0.4, 0.004, -0.0006, 0.0002, -0.0009, 0.0003, -5e-05], [4.0, -0.05, 0.08, -0.1, 0.03, -0.02, 0.01], 2.5
            ),
            plain_state(
                [-2.0, -0.002, 0.0011, -0.0003, 0.0015, 0.0, 0.0002], [0.5, 0.3, -0.2, 0.05, -0.07, 0.11, 0.0], -0.3
            ),
        ],
    ),
    case(
        "long_square_heavy_80deg_2modes",
        {"length": 2.5, "youngs_modulus": 70e9, "density": 2700.0, "section": ("rectangle", 0.02, 0.02)},
        0.3,
        (1.2, 0.0, 0.0),
        (2, 2),
        {"inertia": 0.5, "roll": 80 * DEG},
        [
            plain_state([0.25, 0.02, -0.003, -0.015, 0.002], [2.2, -0.3, 0.1, 0.25, -0.05], 5.0),
            plain_state([3.0, -0.01, 0.001, 0.02, -0.004], [-0.8, 0.05, -0.2, -0.1, 0.3], -2.0),
        ],
    ),
    # Gravity along a vertical axis, an axisymmetric payload with rotary inertia, damping, friction, base
    # acceleration and tip loads; unequal mode counts.
    case(
        "rig_vertical_axis_payload_inertia_damped_3w2v",
        RIG,
        0.04,
        (0.15, 2e-4, 1.5e-4),
        (3, 2),
        {
            "inertia": 0.05,
            "roll": 12 * DEG,
            "gravity": [0.0, 0.0, -9.81],
            "viscous": 0.02,
            "coulomb": 0.05,
            "coulomb_velocity": 0.5,
        },
        random_states(11, 3, 2, 3, 0.02, 3.0, True),
        damping=([0.01, 0.02, 0.015], [0.005, 0.005]),
    ),
    # A tilted actuator axis, the payload in the eigenproblem (tip-mass basis, flexlink's quadrature route).
    case(
        "steel_tilted_axis_tip_mass_basis_2w3v",
        {"length": 0.8, "youngs_modulus": 200e9, "density": 7850.0, "section": ("rectangle", 0.003, 0.03)},
        0.1,
        (0.4, 5e-4, 5e-4),
        (2, 3),
        {"inertia": 0.02, "roll": -20 * DEG, "tilt": 30 * DEG, "gravity": [0.0, 0.0, -9.81]},
        random_states(12, 2, 3, 3, 0.004, 2.0, True),
        basis="ClampedTipMass",
    ),
    # A general section, gravity off the z axis, no foreshortening (the linear-deformation variant).
    case(
        "general_section_no_foreshortening_tilted",
        {"length": 1.0, "youngs_modulus": 70e9, "density": 2700.0, "section": ("general", 2.25e-4, 6e-9, 3.5e-9)},
        0.02,
        (0.2, 0.0, 0.0),
        (2, 2),
        {"inertia": 0.03, "roll": 45 * DEG, "tilt": -40 * DEG, "gravity": [0.3, -0.2, -9.81]},
        random_states(13, 2, 2, 2, 0.01, 2.5, True),
        foreshortening=False,
    ),
    # Five modes per plane: the higher modes' closed forms (lambda_5 = 14.1).
    case(
        "rig_5modes_payload_gravity",
        RIG,
        0.02,
        (0.05, 1e-5, 1e-5),
        (5, 5),
        {"inertia": 0.05, "roll": 5 * DEG, "tilt": 10 * DEG, "gravity": [0.0, 0.0, -9.81]},
        random_states(14, 5, 5, 2, 0.01, 2.0, True),
        damping=([0.01] * 5, [0.02] * 5),
    ),
]

# ---------------------------------------------------------------------------------------------- cycloidal move

AMP, TM, T_END = 0.3, 1.0, 3.0


def cycloid(t):
    w = 2 * math.pi / TM
    if t < TM:
        return (
            AMP * (t / TM - math.sin(w * t) / (2 * math.pi)),
            AMP / TM * (1 - math.cos(w * t)),
            AMP * w / TM * math.sin(w * t),
        )
    return AMP, 0.0, 0.0


def cycloidal_extrema(roll, derivations):
    """[linear, nonlinear] (max|q1|, max|p1|) of the rig under the prescribed cycloidal hub move."""
    spec = case("rig_cycloidal", RIG, 0.0, (0.0, 0.0, 0.0), (2, 2), {"inertia": 0.05, "roll": roll}, [])
    c = Case(spec, derivations)
    der = c.der
    zero = [0.0] * 5
    mass = np.array(mp.matrix(der.f_mass(*c.args(plain_state(zero, zero, 0.0), [0, 0, 0]))).tolist(), dtype=float)
    m_inv = np.linalg.inv(mass[1:, 1:])
    coupling = mass[1:, 0]
    # the modal rows of h with this case's numbers in, as a float function of the state
    values = dict(zip(der.params + der.keys, (sp.Float(v, 20) for v in c.params + c.keys)))
    values.update({s: 0 for s in BASE_V + BASE_A + der.loads})
    modal_bias = sp.lambdify((der.pos, der.vel), [sp.expand(e.xreplace(values)) for e in der.bias[1:]], "math")
    return [integrate_prescribed(modal_bias, m_inv, coupling, nonlinear) for nonlinear in (False, True)]


def integrate_prescribed(modal_bias, m_inv, coupling, nonlinear):
    """Modal rows M_mm x_m'' + h_m = -c theta'' with theta prescribed; theta' passed as zero unless nonlinear."""

    def rhs(t, y):
        th, thd, thdd = cycloid(t)
        hm = np.array(modal_bias([th, *y[:4]], [thd if nonlinear else 0.0, *y[4:]]))
        return np.concatenate([y[4:], m_inv @ (-hm - coupling * thdd)])

    def ev_q(t, y):
        return y[4]

    def ev_p(t, y):
        return y[6]

    y0 = np.zeros(8)
    best_q, best_p = 0.0, 0.0
    for t0, t1 in [(0.0, TM), (TM, T_END)]:
        sol = solve_ivp(
            rhs, (t0, t1), y0, method="DOP853", rtol=1e-13, atol=1e-18, events=(ev_q, ev_p), dense_output=True
        )
        assert sol.success
        best_q = max([best_q, abs(sol.y[0, -1])] + [abs(v) for v in sol.y_events[0][:, 0]])
        best_p = max([best_p, abs(sol.y[2, -1])] + [abs(v) for v in sol.y_events[1][:, 2]])
        y0 = sol.y[:, -1]
    return best_q, best_p


# ---------------------------------------------------------------------------------------------- Rust output


def rs(v):
    v = float(v)
    assert math.isfinite(v)
    return repr(v)


def rs_list(vs):
    return "&[" + ", ".join(rs(v) for v in vs) + "]"


def rs_arr(vs):
    return "[" + ", ".join(rs(v) for v in vs) + "]"


def write_rust(path, cases, results, cycl, versions):
    out = []
    w = out.append
    w("// @generated by flexlink/tests/reference/lagrange_model.py -- do not edit by hand; rerun the script.")
    w(f"// {versions}.")
    w("// Lagrange's equations of the hub link derived by sympy from the energies (docs/model.md §2-§5), spatial")
    w("// integrals by Gauss-Legendre quadrature, evaluated in 40-digit arithmetic and rounded to f64. Matrices are")
    w("// row-major; x = [theta_b, q1..q_nw, p1..p_nv]. What is derived, and how: lagrange_derivation.py's docstring.")
    w("")
    w("/// Interpreter and library versions that produced these numbers.")
    w(f'pub const GENERATOR_VERSIONS: &str = "{versions}";')
    w("")
    w("""/// Cross-section: a solid rectangle (sides along y3 and z3, m) or a general section (m², m⁴).
pub enum RefSection {
    Rectangle { along_y: f64, along_z: f64 },
    General { area: f64, i_y: f64, i_z: f64 },
}

/// The mode basis.
pub enum RefBasis {
    ClampedFree,
    ClampedTipMass,
}

/// One state of one parameter set with its inputs and the derived M(x), h(x, xd), Q(x), x'', E, p_theta.
pub struct RefState {
    pub x: &'static [f64],
    pub xd: &'static [f64],
    /// Actuator torque (N·m).
    pub torque: f64,
    /// Base acceleration in the inertial frame (m/s²).
    pub base_acceleration: [f64; 3],
    /// Tip force and moment in frame 3 (N, N·m); the moment's x component is zero.
    pub tip_force: [f64; 3],
    pub tip_moment: [f64; 3],
    /// M(x), (1 + nw + nv)², row-major.
    pub mass: &'static [f64],
    /// h(x, xd): Coriolis, centrifugal, elastic, damping, friction and (fictive) gravity terms.
    pub bias: &'static [f64],
    /// Q: actuator torque and tip loads.
    pub forces: &'static [f64],
    /// x'' = M⁻¹(Q − h).
    pub accel: &'static [f64],
    /// E = T + V relative to the base, with the gravity g − base acceleration (J).
    pub energy: f64,
    /// p_theta = ∂T/∂theta_b' (kg·m²/s).
    pub p_theta: f64,
}

/// One parameter set (SI units, angles in radians) and the basis the reference computed for it.
pub struct RefCase {
    pub name: &'static str,
    pub length: f64,
    pub youngs_modulus: f64,
    pub density: f64,
    pub section: RefSection,
    pub hub_offset: f64,
    /// Payload mass, transverse and axial rotary inertia.
    pub payload: [f64; 3],
    pub modes_w: usize,
    pub modes_v: usize,
    /// Modal damping ratios per mode.
    pub damping_w: &'static [f64],
    pub damping_v: &'static [f64],
    pub basis: RefBasis,
    pub foreshortening: bool,
    pub hub_inertia: f64,
    pub roll: f64,
    pub tilt: f64,
    pub gravity: [f64; 3],
    pub viscous_friction: f64,
    pub coulomb_friction: f64,
    pub coulomb_velocity: f64,
    /// Roots lambda_j = gamma_j L of the frequency equation, and phi_j(L), phi_j'(L) (1/m).
    pub lambda: &'static [f64],
    pub tip_value: &'static [f64],
    pub tip_slope: &'static [f64],
    pub states: &'static [RefState],
}
""")
    w("#[rustfmt::skip]")
    w("pub const CASES: &[RefCase] = &[")
    for c, res in zip(cases, results):
        d = c.spec
        hub = d["hub"]
        sec = d["section"]
        sec_rs = (
            f"RefSection::Rectangle {{ along_y: {rs(sec[1])}, along_z: {rs(sec[2])} }}"
            if sec[0] == "rectangle"
            else f"RefSection::General {{ area: {rs(sec[1])}, i_y: {rs(sec[2])}, i_z: {rs(sec[3])} }}"
        )
        w("    RefCase {")
        w(f'        name: "{d["name"]}",')
        w(f"        length: {rs(d['length'])},")
        w(f"        youngs_modulus: {rs(d['youngs_modulus'])},")
        w(f"        density: {rs(d['density'])},")
        w(f"        section: {sec_rs},")
        w(f"        hub_offset: {rs(d['hub_offset'])},")
        w(f"        payload: {rs_arr(d['payload'])},")
        w(f"        modes_w: {c.nw},")
        w(f"        modes_v: {c.nv},")
        w(f"        damping_w: {rs_list(d['damping_w'])},")
        w(f"        damping_v: {rs_list(d['damping_v'])},")
        w(f"        basis: RefBasis::{d['basis']},")
        w(f"        foreshortening: {'true' if d['foreshortening'] else 'false'},")
        w(f"        hub_inertia: {rs(hub['inertia'])},")
        w(f"        roll: {rs(hub['roll'])},")
        w(f"        tilt: {rs(hub['tilt'])},")
        w(f"        gravity: {rs_arr(hub['gravity'])},")
        w(f"        viscous_friction: {rs(hub['viscous'])},")
        w(f"        coulomb_friction: {rs(hub['coulomb'])},")
        w(f"        coulomb_velocity: {rs(hub['coulomb_velocity'])},")
        w(f"        lambda: {rs_list(c.basis.lam)},")
        w(f"        tip_value: {rs_list(c.tip_value)},")
        w(f"        tip_slope: {rs_list(c.tip_slope)},")
        w("        states: &[")
        nq = 1 + c.nw + c.nv
        for st, r in zip(d["states"], res):
            w("            RefState {")
            w(f"                x: {rs_list(st['x'])},")
            w(f"                xd: {rs_list(st['xd'])},")
            w(f"                torque: {rs(st['torque'])},")
            w(f"                base_acceleration: {rs_arr(st['base_acceleration'])},")
            w(f"                tip_force: {rs_arr(st['tip_force'])},")
            w(f"                tip_moment: {rs_arr(st['tip_moment'])},")
            w("                mass: &[")
            for i in range(nq):
                w("                    " + ", ".join(rs(v) for v in r["mass"][i * nq : (i + 1) * nq]) + ",")
            w("                ],")
            for k in ("bias", "forces", "accel"):
                w(f"                {k}: {rs_list(r[k])},")
            w(f"                energy: {rs(r['energy'])},")
            w(f"                p_theta: {rs(r['p_theta'])},")
            w("            },")
        w("        ],")
        w("    },")
    w("];")
    w("")
    w("/// The cycloidal move of the rig (docs/model.md §5): 0.3 rad in 1 s, rest to rest, 2 + 2 modes, m_p = 0,")
    w("/// h = 0, J_h = 0.05 kg·m², no damping or gravity, over 3 s. Rows [zeta_L (rad), max|q1| (m), max|p1| (m)].")
    w("/// LINEAR: the modal rows with theta_b' passed as zero; NONLINEAR: the full modal rows. DOP853, rtol 1e-13;")
    w("/// extrema at the sign changes of q1', p1' (events on the dense output).")
    for name, rows in (("CYCLOIDAL_LINEAR", cycl[0]), ("CYCLOIDAL_NONLINEAR", cycl[1])):
        w(f"pub const {name}: [[f64; 3]; 2] = [" + ", ".join(rs_arr(r) for r in rows) + "];")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(out) + "\n")


# ---------------------------------------------------------------------------------------------- main


def show():
    """Prints the derived Lagrangian, Rayleigh function and h for one mode per plane."""
    der = Derivation(1, 1)
    print("x = [theta, q1, p1] = ", der.pos, ", rates", der.vel, ", base velocity", BASE_V, ", acceleration", BASE_A)
    for key, sym in der.link_keys.items():
        print(f"  {sym} = int_0^L {key} dx")
    for key, sym in der.tip_keys.items():
        print(f"  {sym} = ({key}) at x = L")
    print("L =", der.lagrangian)
    print("R =", der.rayleigh)
    for name, h in zip(["theta", "q1", "p1"], der.bias):
        print(f"h_{name} =", h)


def main():
    if "--show" in sys.argv[1:]:
        return show()
    start, cpu = time.perf_counter(), time.process_time()
    check_gauss_legendre(GAUSS_POINTS)
    check_gauss_legendre(12)
    # The clamped-free frequency equation is 1 + cos(lambda) cosh(lambda) = 0 (a classical result, used only
    # as a check of the boundary matrix here).
    free = ModeBasis(4, 1.0)
    for lam in free.lam:
        assert abs(1 + mp.cos(lam) * mp.cosh(lam)) < mp.mpf(10) ** -25 * mp.cosh(lam)
        assert abs(abs(free.value(0, 0, mp.mpf(1))) - 1) < mp.mpf(10) ** -25  # phi(L)^2 = 1 <=> int phi^2 = L/4

    derivations = {}
    cases = [Case(spec, derivations) for spec in CASES]
    finer = Case(CASES[-1], derivations, points=56)
    quad_err = max(abs(a - b) / (1 + abs(b)) for a, b in zip(cases[-1].keys, finer.keys))
    assert quad_err < mp.mpf(10) ** -30, quad_err
    results = [[c.evaluate(st) for st in c.spec["states"]] for c in cases]
    derived = time.perf_counter() - start

    cycl = ([], [])
    for roll in (0.0, 15 * DEG):
        for rows, (mq, mpp) in zip(cycl, cycloidal_extrema(roll, derivations)):
            rows.append([roll, float(mq), float(mpp)])
    versions = (
        f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"sympy {sp.__version__}, mpmath {mp.__version__}"
    )
    here = os.path.dirname(os.path.abspath(__file__))
    write_rust(os.path.join(here, "lagrange_model.rs"), cases, results, cycl, versions)
    sizes = ", ".join(f"{k[0]}+{k[1]} modes: {d.size} terms" for k, d in derivations.items())
    print(f"derivations ({sizes}) and {len(cases)} cases: {derived:.0f} s")
    print(f"quadrature, 40 against 56 points: {float(quad_err):.1e}")
    print(f"cycloidal LINEAR {cycl[0]}")
    print(f"cycloidal NONLINEAR {cycl[1]}")
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    print(f"wrote lagrange_model.rs; {wall:.0f} s ({cpu:.0f} s of CPU)")


if __name__ == "__main__":
    sys.exit(main())
