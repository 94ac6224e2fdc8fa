//! Multi-link dynamics: structure of M, forward ∘ inverse dynamics, and conservation of energy.
//!
//! References: Lagrangian mechanics (M = ∂²T/∂q̇² is symmetric positive definite; with no damping, no
//! torque and a time-invariant potential, E = T + V is conserved), and the identity FD(ID(q̈)) = q̈.

use chain::{
    ChainModel, ChainWorkspace, forward_dynamics, from_file, inverse_dynamics, kinetic_energy,
    mass_matrix, potential_energy,
};
use differential_equations::prelude::*;
use std::cell::RefCell;

const ROBOTS: [&str; 7] = [
    "paper_rig_roll0.urdf",
    "paper_rig_roll15.urdf",
    "rotating_beam.urdf",
    "elbow_roll_arm.urdf",
    "ur5.urdf",
    "two_link_arm.urdf",
    "two_link_arm_roll30.urdf",
];

fn model(file: &str) -> ChainModel {
    let path = testkit::robots::robot_path(file);
    ChainModel::new(&from_file(&path).unwrap(), [0.0, 0.0, -9.81]).unwrap()
}

/// The same robot without any dissipation (modal damping and viscous joint friction set to zero in the
/// description, [`chain::RobotDescription::without_damping`]).
fn conservative(file: &str) -> ChainModel {
    let path = testkit::robots::robot_path(file);
    let robot = from_file(&path).unwrap().without_damping().unwrap();
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap()
}

fn sample(seed: &mut u64, scale: f64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    ((*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
}

/// A random state: joint coordinates O(1), modal coordinates small (≤ 2 mm), as the model assumes.
fn state(m: &ChainModel, seed: &mut u64) -> (Vec<f64>, Vec<f64>) {
    let modal = |name: &str| name.contains(".w") || name.contains(".v");
    let q = m
        .coordinate_names()
        .iter()
        .map(|n| sample(seed, if modal(n) { 2e-3 } else { 1.5 }))
        .collect();
    let qd = m
        .coordinate_names()
        .iter()
        .map(|n| sample(seed, if modal(n) { 2e-2 } else { 1.0 }))
        .collect();
    (q, qd)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_fd_inverts_id() {
    for file in ROBOTS {
        let m = model(file);
        let mut ws = ChainWorkspace::<f64>::new(&m);
        let mut seed = 0x2545f4914f6cdd1du64;
        for _ in 0..10 {
            let (q, qd) = state(&m, &mut seed);
            let mm = mass_matrix(&m, &mut ws, &q).clone();
            let asym = (&mm - mm.transpose()).amax() / mm.amax();
            assert!(asym < 1e-13, "{file}: M asymmetric by {asym:e}");
            assert!(
                mm.clone().cholesky().is_some(),
                "{file}: M not positive definite"
            );
            let qdd: Vec<f64> = (0..m.nq()).map(|_| sample(&mut seed, 2.0)).collect();
            let tau = inverse_dynamics(&m, &mut ws, &q, &qd, &qdd).clone();
            let back = forward_dynamics(&m, &mut ws, &q, &qd, tau.as_slice())
                .unwrap()
                .clone();
            let err = back
                .iter()
                .zip(&qdd)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-8, "{file}: FD(ID(qdd)) − qdd = {err:e}");
        }
    }
}

struct Free<'a> {
    model: &'a ChainModel,
    ws: RefCell<ChainWorkspace<f64>>,
    tau: Vec<f64>,
}

impl ODE<f64, Vec<f64>> for Free<'_> {
    fn diff(&self, _t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let n = self.model.nq();
        let mut ws = self.ws.borrow_mut();
        let acc = forward_dynamics(self.model, &mut ws, &y[..n], &y[n..], &self.tau).unwrap();
        dydt[..n].copy_from_slice(&y[n..]);
        dydt[n..].copy_from_slice(acc.as_slice());
    }
}

#[test]
fn elbow_roll_arm_conserves_energy_in_free_motion_with_gravity() {
    // Relative drift ≤ 1e-6 over 5 s at a tight tolerance, no damping or torque, gravity on.
    let m = conservative("elbow_roll_arm.urdf");
    let mut seed = 7u64;
    let (q0, qd0) = state(&m, &mut seed);
    let drift = energy_drift(&m, q0, qd0, 5.0);
    eprintln!("elbow-roll arm: energy drift {drift:e} over 5 s");
    assert!(drift <= 1e-6, "energy drift {drift:e}");
}

#[test]
fn two_link_arm_with_the_nonlinear_curvature_conserves_energy_at_large_deflection() {
    // The rolled two-link arm ships with curvature="nonlinear" (docs/model.md §2.8: V₄ in the potential,
    // the sections' third-order angles in the mount map). Started with its modes at 4 cm (tip slopes of
    // about 0.1 rad, where those terms matter) in free motion under gravity, E = T + V must be conserved.
    let m = conservative("two_link_arm_roll30.urdf");
    let mut seed = 11u64;
    let (mut q0, qd0) = state(&m, &mut seed);
    for (q, name) in q0.iter_mut().zip(m.coordinate_names()) {
        if name.ends_with(".w1") || name.ends_with(".v1") {
            *q = q.signum() * 0.04;
        }
    }
    let drift = energy_drift(&m, q0, qd0, 2.0);
    eprintln!("two-link arm, rolled: energy drift {drift:e} over 2 s");
    assert!(drift <= 1e-6, "energy drift {drift:e}");
}

/// The largest |E(t) − E(0)| over max |E| of a free, undamped run from (q0, q̇0) to `t_end` (DOP853 at
/// rtol 1e-11), after checking that the motion is not trivial.
fn energy_drift(m: &ChainModel, q0: Vec<f64>, qd0: Vec<f64>, t_end: f64) -> f64 {
    let n = m.nq();
    let y0: Vec<f64> = q0.iter().chain(&qd0).copied().collect();
    let ode = Free {
        model: m,
        ws: RefCell::new(ChainWorkspace::new(m)),
        tau: vec![0.0; n],
    };
    let method = ExplicitRungeKutta::dop853()
        .rtol(1e-11)
        .atol(1e-12)
        .max_steps(10_000_000);
    let sol = IVP::ode(&ode, 0.0, t_end, y0)
        .even(0.05)
        .method(method)
        .solve()
        .unwrap();
    let mut ws = ChainWorkspace::<f64>::new(m);
    let mut energy = |y: &Vec<f64>| {
        kinetic_energy(m, &mut ws, &y[..n], &y[n..]) + potential_energy(m, &mut ws, &y[..n])
    };
    let e0 = energy(&sol.y[0]);
    let scale = sol
        .y
        .iter()
        .map(|y| energy(y).abs())
        .fold(e0.abs(), f64::max);
    let drift = sol
        .y
        .iter()
        .map(|y| (energy(y) - e0).abs())
        .fold(0.0, f64::max)
        / scale;
    // The motion is not trivial: the arm falls under gravity and the beams vibrate.
    let last = sol.y.last().unwrap();
    assert!(
        (last[0] - y0_first(&sol)).abs() + last[n..].iter().map(|v| v.abs()).sum::<f64>() > 0.1
    );
    drift
}

fn y0_first(sol: &Solution<f64, Vec<f64>>) -> f64 {
    sol.y[0][0]
}
