//! Conservation laws and the work-energy balance of the single-link model, by simulation.
//!
//! The equations of motion are the Lagrange equations of the reduced Lagrangian (docs/model.md §4), so the
//! energy E = T + V and, when θ_b is cyclic, the hub angular momentum p_θ = ∂T/∂θ̇ are first integrals
//! (docs/model.md §4.7, §8.8). Any inconsistency between M, h and the energy functions
//! (a wrong sign or factor in a Coriolis, centrifugal, foreshortening or gravity term) shows up as a drift
//! far above the integrator's error. Integration: DOP853 of `differential-equations` 0.7 at
//! rtol = atol = 1e-12.

use std::cell::RefCell;

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};
use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping,
    dissipated_power, forward_dynamics, hub_angular_momentum, inverse_dynamics, kinetic_energy,
    potential_energy, prescribed_hub_dynamics,
};
use nalgebra::Vector3;

// Generated data: angles such as 45° are written out as decimals.
#[allow(dead_code, clippy::approx_constant)]
mod reference {
    include!("reference/lagrange_model.rs");
}

const RTOL: f64 = 1e-12;
const ATOL: f64 = 1e-12;

/// The torque-driven hub link as a first-order ODE, y = [x, ẋ] (+ [W] with `work_integral`), where
/// W' = T(t)θ̇ − dissipated_power is the net power into the system.
struct HubOde<'a, F: Fn(f64) -> f64> {
    model: &'a HubLink,
    ws: RefCell<HubWorkspace<f64>>,
    torque: F,
    work_integral: bool,
}

impl<'a, F: Fn(f64) -> f64> HubOde<'a, F> {
    fn new(model: &'a HubLink, torque: F, work_integral: bool) -> Self {
        Self {
            model,
            ws: RefCell::new(HubWorkspace::new(model)),
            torque,
            work_integral,
        }
    }
}

impl<F: Fn(f64) -> f64> ODE<f64, Vec<f64>> for HubOde<'_, F> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let nq = self.model.nq();
        let (x, xd) = (&y[..nq], &y[nq..2 * nq]);
        let tq = (self.torque)(t);
        let mut ws = self.ws.borrow_mut();
        let xdd = forward_dynamics(self.model, &mut ws, x, xd, &HubInput::torque(tq));
        dydt[..nq].copy_from_slice(xd);
        dydt[nq..2 * nq].copy_from_slice(xdd.as_slice());
        if self.work_integral {
            dydt[2 * nq] = tq * xd[0] - dissipated_power(self.model, xd);
        }
    }
}

/// DOP853 over [0, tf] from y0; returns the accepted steps (t, y).
fn simulate<F: Fn(f64) -> f64>(ode: &HubOde<'_, F>, y0: Vec<f64>, tf: f64) -> Vec<(f64, Vec<f64>)> {
    let method = ExplicitRungeKutta::dop853()
        .rtol(RTOL)
        .atol(ATOL)
        .max_steps(5_000_000);
    let sol = IVP::ode(ode, 0.0, tf, y0)
        .method(method)
        .solve()
        .expect("DOP853 integration failed");
    assert!(
        (sol.t.last().unwrap() - tf).abs() < 1e-12,
        "did not reach tf"
    );
    sol.t.into_iter().zip(sol.y).collect()
}

/// The rig link (docs/model.md §5) with a 0.1 kg tip payload, hub offset h = 0.05 m and three modes per
/// plane, the payload axisymmetric with J_p = 2e-4, J_x = 5e-5 kg·m² (which exercises the (J_x − J_p)s²
/// spin term of J(q, p)).
fn payload_rig(damping: f64) -> FlexibleLink {
    let d = ModalDamping::Uniform(damping);
    FlexibleLink::new(
        LinkParams::paper_rig()
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(0.1, 2e-4, 0.5e-4)
            .with_modes(3, 3)
            .with_damping(d.clone(), d),
    )
    .unwrap()
}

/// Initial state of the free-motion checks: spin 3 rad/s, deflections in both planes and some modal rates.
fn x0_spin_and_deflection() -> Vec<f64> {
    vec![
        0.0, 0.02, -0.003, 0.001, 0.002, 0.0, 0.0, // θ, q1..q3, p1..p3
        3.0, 0.0, 0.1, 0.0, 0.0, 0.05, 0.0, // θ̇, q̇1..q̇3, ṗ1..ṗ3
    ]
}

struct Invariants {
    energy: Vec<f64>,
    kinetic: Vec<f64>,
    momentum: Vec<f64>,
}

fn invariants(model: &HubLink, traj: &[(f64, Vec<f64>)]) -> Invariants {
    let nq = model.nq();
    let mut ws = HubWorkspace::<f64>::new(model);
    let zero = Vector3::zeros();
    let mut inv = Invariants {
        energy: vec![],
        kinetic: vec![],
        momentum: vec![],
    };
    for (_, y) in traj {
        let (x, xd) = (&y[..nq], &y[nq..2 * nq]);
        let t = kinetic_energy(model, &mut ws, x, xd);
        inv.kinetic.push(t);
        inv.energy
            .push(t + potential_energy(model, &mut ws, x, &zero));
        inv.momentum
            .push(hub_angular_momentum(model, &mut ws, x, xd));
    }
    inv
}

/// max_t |f(t) − f(0)| / scale.
fn drift(f: &[f64], scale: f64) -> f64 {
    f.iter().map(|v| (v - f[0]).abs()).fold(0.0, f64::max) / scale
}

fn max_abs(f: &[f64]) -> f64 {
    f.iter().fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn free_motion_without_gravity_conserves_energy_and_hub_momentum() {
    // Reference: docs/model.md §4.7, §8.8 (with T_ext = 0 and no damping, E = T + V is conserved; p_θ is
    // conserved, θ_b is cyclic).
    let model = HubLink::new(
        payload_rig(0.0),
        HubParams {
            inertia: 0.05,
            roll: 15f64.to_radians(),
            gravity: [0.0, 0.0, 0.0],
            ..HubParams::default()
        },
    )
    .unwrap();
    let ode = HubOde::new(&model, |_| 0.0, false);
    let traj = simulate(&ode, x0_spin_and_deflection(), 10.0);
    let inv = invariants(&model, &traj);
    let e_drift = drift(&inv.energy, inv.energy[0].abs());
    let p_drift = drift(&inv.momentum, inv.momentum[0].abs());
    // E is dominated by the hub's spin; report the drift relative to the energy exchanged between the
    // hub and the modes, max T − min T, too.
    let exchanged =
        max_abs(&inv.kinetic) - inv.kinetic.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "no gravity, 10 s, {} steps: rel. drift E {e_drift:.2e} (vs. exchanged energy {:.2e}), p_θ {p_drift:.2e}",
        traj.len(),
        drift(&inv.energy, exchanged)
    );
    assert!(e_drift <= 1e-8, "energy drift {e_drift:.2e}");
    assert!(p_drift <= 1e-8, "momentum drift {p_drift:.2e}");
    // The motion is not trivial: the deflections exchange energy with the hub.
    assert!(drift(&inv.kinetic, inv.kinetic[0]) > 1e-4);
}

#[test]
fn free_motion_with_gravity_conserves_energy_and_along_a_vertical_axis_momentum() {
    // Reference: docs/model.md §4.7, §8.8 (E conserved for a fixed base; p_θ conserved only if ζ_A = 0 or no
    // gravity: ∂V/∂θ_b = −n·∫m r × g vanishes for ζ_A = 0 and a fixed base).
    for tilt in [0.3, 0.0] {
        let model = HubLink::new(
            payload_rig(0.0),
            HubParams {
                inertia: 0.05,
                roll: 15f64.to_radians(),
                tilt,
                gravity: [0.0, 0.0, -9.81],
                ..HubParams::default()
            },
        )
        .unwrap();
        let ode = HubOde::new(&model, |_| 0.0, false);
        let traj = simulate(&ode, x0_spin_and_deflection(), 10.0);
        let inv = invariants(&model, &traj);
        // V has an arbitrary origin; measure E against the kinetic energy, which is what is exchanged.
        let scale = inv.energy[0].abs().max(max_abs(&inv.kinetic));
        let e_drift = drift(&inv.energy, scale);
        let p_drift = drift(&inv.momentum, inv.momentum[0].abs());
        println!(
            "gravity, ζ_A = {tilt}, 10 s, {} steps: rel. drift E {e_drift:.2e}, p_θ {p_drift:.2e}",
            traj.len()
        );
        assert!(e_drift <= 1e-8, "ζ_A = {tilt}: energy drift {e_drift:.2e}");
        if tilt == 0.0 {
            assert!(p_drift <= 1e-8, "ζ_A = 0: momentum drift {p_drift:.2e}");
        } else {
            // The gravity moment about the tilted axis changes p_θ at order one.
            assert!(
                p_drift > 1e-2,
                "ζ_A = {tilt}: p_θ should vary, drift {p_drift:.2e}"
            );
        }
    }
}

#[test]
fn work_energy_balance_with_torque_damping_and_friction() {
    // Reference: docs/model.md §8.8, dE/dt = T_ext θ̇ − (dissipation), with the dissipation
    // q̇ᵀD_w q̇ + ṗᵀD_v ṗ + B_hθ̇² + T_c θ̇ tanh(θ̇/ω_c) of flexlink::dissipated_power; gravity with a tilted
    // axis and a fixed base is a time-independent potential, so it is inside E.
    let model = HubLink::new(
        payload_rig(0.02),
        HubParams {
            inertia: 0.05,
            viscous_friction: 0.02,
            coulomb_friction: 0.01,
            coulomb_velocity: 0.05,
            roll: 15f64.to_radians(),
            tilt: 0.3,
            gravity: [0.0, 0.0, -9.81],
        },
    )
    .unwrap();
    let torque = |t: f64| 0.4 * (std::f64::consts::TAU * 0.5 * t).sin() + 0.1 * (19.0 * t).cos();
    let ode = HubOde::new(&model, torque, true);
    let nq = model.nq();
    let mut y0 = x0_spin_and_deflection();
    y0.push(0.0);
    let traj = simulate(&ode, y0, 10.0);
    let inv = invariants(&model, &traj);
    let work: Vec<f64> = traj.iter().map(|(_, y)| y[2 * nq]).collect();
    let scale = inv.energy[0]
        .abs()
        .max(max_abs(&inv.kinetic))
        .max(max_abs(&work));
    let err = inv
        .energy
        .iter()
        .zip(&work)
        .map(|(e, w)| (e - inv.energy[0] - w).abs())
        .fold(0.0, f64::max)
        / scale;
    println!(
        "torque + damping + friction, 10 s, {} steps: |E − E0 − ∫(Tθ̇ − P)| / scale {err:.2e} (scale {scale:.3} J, ΔE up to {:.3} J)",
        traj.len(),
        drift(&inv.energy, 1.0)
    );
    assert!(err <= 1e-8, "work-energy balance error {err:.2e}");
    // Both the input and the dissipation do work of order one relative to E.
    assert!(drift(&inv.energy, scale) > 1e-2);
}

// ------------------------------------------------------------------ prescribed hub motion (§5)

/// Cycloidal rest-to-rest move of `AMP` rad in `TM` s: (θ, θ̇, θ̈) at t (docs/model.md §5.6 illustration).
const AMP: f64 = 0.3;
const TM: f64 = 1.0;
fn cycloidal(t: f64) -> (f64, f64, f64) {
    let w = std::f64::consts::TAU / TM;
    if t < TM {
        (
            AMP * (t / TM - (w * t).sin() / std::f64::consts::TAU),
            AMP / TM * (1.0 - (w * t).cos()),
            AMP * w / TM * (w * t).sin(),
        )
    } else {
        (AMP, 0.0, 0.0)
    }
}

/// The modal coordinates under the prescribed hub motion: y = [q, p, q̇, ṗ]. With `linear` the hub rate
/// is passed as zero, which removes every θ̇² term from the modal rows and leaves exactly the paper's
/// linear cascade (eq. 23 with θ̈ as input): M_qq q̈ + K_w q = −b c θ̈ (no gravity, no damping).
struct PrescribedOde<'a> {
    model: &'a HubLink,
    ws: RefCell<HubWorkspace<f64>>,
    linear: bool,
}

impl PrescribedOde<'_> {
    /// (x, ẋ, θ̈) for the model at time t and modal state y.
    fn state(&self, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        let m = y.len() / 2;
        let (th, thd, thdd) = cycloidal(t);
        let thd = if self.linear { 0.0 } else { thd };
        let x: Vec<f64> = std::iter::once(th).chain(y[..m].iter().copied()).collect();
        let xd: Vec<f64> = std::iter::once(thd).chain(y[m..].iter().copied()).collect();
        (x, xd, thdd)
    }
    /// Modal accelerations and the driving torque at (t, y).
    fn eval(&self, t: f64, y: &[f64]) -> (Vec<f64>, f64) {
        let (x, xd, thdd) = self.state(t, y);
        let mut ws = self.ws.borrow_mut();
        let (xdd, torque) =
            prescribed_hub_dynamics(self.model, &mut ws, &x, &xd, &thdd, &HubInput::zero());
        (xdd.as_slice()[1..].to_vec(), torque)
    }
}

impl ODE<f64, Vec<f64>> for PrescribedOde<'_> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let m = y.len() / 2;
        let (acc, _) = self.eval(t, y);
        dydt[..m].copy_from_slice(&y[m..]);
        dydt[m..].copy_from_slice(&acc);
    }
}

/// Largest step: keeps the extremum refinement below 1e-10 (see `max_abs_refined`).
const H_MAX: f64 = 1e-4;

/// Simulates [0, 3] s in two pieces (θ⃛ jumps at t = TM) and returns the steps (t, y).
fn simulate_prescribed(ode: &PrescribedOde<'_>) -> Vec<(f64, Vec<f64>)> {
    let m = 2 * (ode.model.nq() - 1);
    let mut y0 = vec![0.0; m];
    let mut out: Vec<(f64, Vec<f64>)> = vec![];
    for (t0, t1) in [(0.0, TM), (TM, 3.0)] {
        let method = ExplicitRungeKutta::dop853()
            .rtol(RTOL)
            .atol(1e-16)
            .h_max(H_MAX)
            .max_steps(1_000_000);
        let sol = IVP::ode(ode, t0, t1, y0.clone())
            .method(method)
            .solve()
            .expect("DOP853 integration failed");
        y0 = sol.y.last().unwrap().clone();
        out.extend(sol.t.into_iter().zip(sol.y));
    }
    out
}

/// max_t |y_k(t)| over the trajectory, with each extremum located between steps: where the rate y_{k+m}
/// changes sign, a Newton step from the nearer step point, y* = y − ẏ²/(2ÿ). For y = A cos ω(t − t*) the
/// error of that step is A(ωδ)⁴/8 with δ ≤ H_MAX/2: 3e-10 relative for p1 (ω_v1 = 143.6 rad/s).
fn max_abs_refined(ode: &PrescribedOde<'_>, traj: &[(f64, Vec<f64>)], k: usize) -> f64 {
    let m = traj[0].1.len() / 2;
    let mut best = traj.iter().fold(0.0f64, |b, (_, y)| b.max(y[k].abs()));
    for w in traj.windows(2) {
        let ((t0, y0), (t1, y1)) = (&w[0], &w[1]);
        if y0[k + m] * y1[k + m] < 0.0 {
            let (t, y) = if y0[k + m].abs() < y1[k + m].abs() {
                (*t0, y0)
            } else {
                (*t1, y1)
            };
            let (acc, _) = ode.eval(t, y);
            let peak = y[k] - y[k + m].powi(2) / (2.0 * acc[k]);
            best = best.max(peak.abs());
        }
    }
    best
}

#[test]
fn cycloidal_move_of_the_rig_illustration() {
    // Reference: docs/model.md §5.6 illustration (prescribed cycloidal move of 0.3 rad in 1 s, no damping:
    // max|q1| = 0.16 m, max|p1| = 0 at 0° and 3.4e−5 m at 15°), recomputed by lagrange_model.py from its
    // own Lagrange equations: the modal rows with θ̇ passed as zero (CYCLOIDAL_LINEAR, the linear cascade)
    // and in full (CYCLOIDAL_NONLINEAR), scipy DOP853 at rtol 1e-13, extrema by events where q̇1, ṗ1
    // change sign.
    //
    // Tolerances. Both sides integrate to ~1e-12 relative and locate the extrema to ≤ 3e-10, so 1e-8 is
    // an honest bound for the comparison with the reference numbers. The nonlinear model differs from the
    // linear cascade by the θ̇² terms of the modal rows, −θ̇²[(I+G)(b²q − ab p) + Kq] in eq. (23):
    // * in-plane, the net stiffness change (K_S,1 − b²)θ̇² (K_S,1 = 1.19, Southwell) relative to ω_w1² is
    //   at most 0.26·θ̇²_max/ω_w1² = 0.26·0.36/51.5 = 0.18%; bounded here by θ̇²_max/ω_w1² = 0.70%;
    // * out-of-plane, θ̇²/ω_v1² ≈ 2e-5 is negligible, but the centrifugal cross term θ̇²ab·q drives p
    //   quasi-statically next to the −aα₁θ̈ drive; their ratio is at most θ̇²_max·max|q1|/(|α₁|·θ̈_max) =
    //   0.36·0.16/(1.365·1.885) = 2.2%, the bound used for p1.
    // Observed (see --nocapture): −0.03% on q1 and +0.17% on p1 at 15°.
    let lin_ref = reference::CYCLOIDAL_LINEAR;
    let nl_ref = reference::CYCLOIDAL_NONLINEAR;
    let w_w1 = 2.0 * std::f64::consts::PI * 1.1420; // rig ω_w1 (docs/model.md §5), rad/s
    let thd_max = 2.0 * AMP / TM;
    let thdd_max = AMP * std::f64::consts::TAU / (TM * TM);
    for (row, zeta_deg) in [0.0f64, 15.0].iter().enumerate() {
        let roll = zeta_deg.to_radians();
        assert_eq!(roll, lin_ref[row][0]);
        let model = HubLink::new(
            FlexibleLink::new(LinkParams::paper_rig()).unwrap(),
            HubParams {
                inertia: 0.05,
                roll,
                gravity: [0.0, 0.0, 0.0],
                ..HubParams::default()
            },
        )
        .unwrap();
        let alpha1 = model.link().constants().w.alpha()[0];
        let mut maxima = vec![];
        for linear in [true, false] {
            let ode = PrescribedOde {
                model: &model,
                ws: RefCell::new(HubWorkspace::new(&model)),
                linear,
            };
            let traj = simulate_prescribed(&ode);
            // y = [q1, q2, p1, p2, q̇1, q̇2, ṗ1, ṗ2]
            let mq1 = max_abs_refined(&ode, &traj, 0);
            let mp1 = max_abs_refined(&ode, &traj, 2);
            let r = if linear { lin_ref[row] } else { nl_ref[row] };
            let eq = (mq1 - r[1]).abs() / r[1];
            println!(
                "ζ_L = {zeta_deg}°, {}: max|q1| = {mq1:.10e} m (reference {:.10e}, rel. {eq:.1e}), \
                 max|p1| = {mp1:.10e} m (reference {:.10e})",
                if linear {
                    "linear cascade"
                } else {
                    "nonlinear"
                },
                r[1],
                r[2]
            );
            assert!(eq <= 1e-8, "max|q1| differs from the reference by {eq:.1e}");
            if r[2] == 0.0 {
                // ζ_L = 0: p is not driven at all (a = 0 removes the θ̈ drive and the θ̇² coupling).
                assert_eq!(mp1, 0.0, "p1 must stay exactly zero at ζ_L = 0");
            } else {
                let ep = (mp1 - r[2]).abs() / r[2];
                println!("    max|p1| rel. {ep:.1e}");
                assert!(ep <= 1e-8, "max|p1| differs from the reference by {ep:.1e}");
            }
            // The rounded figures of docs/model.md §5.6.
            assert!((mq1 - 0.16).abs() < 0.005, "max|q1| = {mq1} vs 0.16 m");
            if row == 1 {
                assert!(
                    (mp1 - 3.4e-5).abs() < 0.05e-5,
                    "max|p1| = {mp1} vs 3.4e-5 m"
                );
            }
            // The prescribed torque is the inverse dynamics' hub torque, and the modal rows are satisfied.
            let mut ws = HubWorkspace::<f64>::new(&model);
            let (mut worst_torque, mut worst_modal, mut max_torque) = (0.0f64, 0.0f64, 0.0f64);
            for (t, y) in traj.iter().step_by(97) {
                let (x, xd, thdd) = ode.state(*t, y);
                let (acc, torque) = ode.eval(*t, y);
                let xdd: Vec<f64> = std::iter::once(thdd).chain(acc).collect();
                let tau =
                    inverse_dynamics(&model, &mut ws, &x, &xd, &xdd, &HubInput::zero()).clone();
                // Each row against the size of its terms, Σ_k|M_ik ẍ_k| + |h_i|.
                let row_scale = |i: usize| {
                    (0..model.nq())
                        .map(|k| (ws.mass[(i, k)] * xdd[k]).abs())
                        .sum::<f64>()
                        + ws.bias[i].abs()
                };
                // 0/0 at rest (t = 0) counts as exact.
                let rel = |d: f64, scale: f64| if d == 0.0 { 0.0 } else { d / scale };
                let e0 = rel((tau[0] - torque).abs(), row_scale(0));
                assert!(
                    e0 <= 1e-12,
                    "t = {t}: torque {torque} vs inverse dynamics {} ({e0:.1e})",
                    tau[0]
                );
                worst_torque = worst_torque.max(e0);
                max_torque = max_torque.max(torque.abs());
                for i in 1..model.nq() {
                    let e = rel(tau[i].abs(), row_scale(i));
                    assert!(e <= 1e-12, "t = {t}: modal residual {} in row {i}", tau[i]);
                    worst_modal = worst_modal.max(e);
                }
            }
            println!(
                "    driving torque (max {max_torque:.3} N·m) vs inverse dynamics: {worst_torque:.1e}; \
                 modal residuals {worst_modal:.1e}"
            );
            maxima.push((mq1, mp1));
        }
        // Nonlinear minus linear: the θ̇² terms (bounds derived above); they must also be present.
        let (lin, nl) = (maxima[0], maxima[1]);
        let dq = (nl.0 - lin.0) / lin.0;
        println!("ζ_L = {zeta_deg}°: nonlinear − linear: q1 {dq:+.2e}");
        assert!(dq.abs() <= (thd_max / w_w1).powi(2), "q1: {dq:.2e}");
        assert!(dq.abs() > 1e-5, "the θ̇² terms must change q1 ({dq:.2e})");
        if row == 1 {
            let dp = (nl.1 - lin.1) / lin.1;
            println!("ζ_L = {zeta_deg}°: nonlinear − linear: p1 {dp:+.2e}");
            let bound = thd_max.powi(2) * lin.0 / (alpha1.abs() * thdd_max);
            assert!(dp.abs() <= bound, "p1: {dp:.2e} > {bound:.2e}");
            assert!(dp.abs() > 1e-5, "the θ̇² terms must change p1 ({dp:.2e})");
        }
    }
}
