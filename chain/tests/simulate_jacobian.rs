//! The simulator's exact state Jacobian ([`StateFunction::jacobian`], the J that RODAS4 and EXPRB43 use)
//! against central differences of the state equations ([`StateFunction::derivative`]) at random states.
//!
//! Reference: the central difference (f(y + h e_c) − f(y − h e_c))/(2h) equals ∂f/∂y_c up to its
//! truncation error h²/6·|∂³f/∂y_c³| and its round-off ε·|f|/h (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., §8.1, eq. 8.7). With h = 1e-6·max(|y_c|, 1), both are far below 1e-6 of the
//! entries' scale here: the truncation is ≈ 1e-12 relative (third derivatives of order one in these
//! units; for the Coulomb law (T_c/ω_c³)·h², with ω_c = 0.3 rad/s in these tests, ≈ 1e-12 T_c too); the
//! round-off ≈ 1e-16·‖f terms‖/1e-6 ≈ 1e-10 of the row's scale (the terms of the q̈ rows, stiffness times
//! deflection, are of the row's largest entry times |y| ≲ 1, amplified by cond(M_FF) ≲ 10³: ≈ 1e-7). So
//! each entry must agree within 1e-6·(|J_rc| + ‖J_r‖_∞): an error in any term of a row that is larger
//! than a millionth of the row's largest entry fails (a missing friction, back-EMF or current term is of
//! order one of its entry).

use chain::{
    ChainModel, Drive, Profile, RobotDescription, Signal, Simulation, SimulationOptions,
    StateFunction, from_file, from_str,
};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

const G: [f64; 3] = [0.0, 0.0, -9.81];
/// A Coulomb velocity scale at which the smooth law's slope is resolved by central differences (the
/// default 1e-3 rad/s has third derivatives ~ T_c/ω_c³ = 5e7·T_c: far steeper than the step).
const OMEGA_C: f64 = 0.3;

fn robot(file: &str) -> RobotDescription {
    from_file(testkit::robots::robot_path(file)).unwrap()
}

/// The rig with its motor's inductance written as `l` in the file.
fn without_inductance(l: f64) -> RobotDescription {
    let text = testkit::robots::robot_text("paper_rig_roll15.urdf");
    assert!(text.contains(r#"inductance="8.2e-5""#));
    chain::from_str(&text.replace(r#"inductance="8.2e-5""#, &format!(r#"inductance="{l}""#)))
        .unwrap()
}

fn options() -> SimulationOptions {
    SimulationOptions::new(3.0).coulomb_velocity(OMEGA_C)
}

/// A state from values in [−1, 1]: joint angles ×π rad, modal coordinates ×0.003 (m), joint rates ×1 rad/s,
/// modal rates ×0.5, currents ×3 A, integrals ×1.
fn state(f: &StateFunction<'_, '_>, joints: &[&str], unit: &[f64]) -> Vec<f64> {
    f.state_names()
        .iter()
        .zip(unit.iter().cycle())
        .map(|(name, u)| {
            let (kind, owner) = name.split_once(':').unwrap();
            let joint = joints.contains(&owner);
            u * match (kind, joint) {
                ("q", true) => std::f64::consts::PI,
                ("q", false) => 0.003,
                ("qd", true) => 1.0,
                ("qd", false) => 0.5,
                ("i", _) => 3.0,
                _ => 1.0,
            }
        })
        .collect()
}

/// The central-difference Jacobian of `f` at (t, y).
fn central_differences(f: &StateFunction<'_, '_>, t: f64, y: &[f64]) -> DMatrix<f64> {
    let n = y.len();
    let mut j = DMatrix::zeros(n, n);
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let mut yp = y.to_vec();
    for c in 0..n {
        let h = 1e-6 * y[c].abs().max(1.0);
        yp[c] = y[c] + h;
        f.derivative(t, &yp, &mut fp).unwrap();
        yp[c] = y[c] - h;
        f.derivative(t, &yp, &mut fm).unwrap();
        yp[c] = y[c];
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// The worst entry error of the exact Jacobian against central differences, relative to
/// |J_rc| + ‖J_r‖_∞ (see the module docs); fails the case beyond 1e-6.
fn check(
    sim: &Simulation<'_>,
    o: &SimulationOptions,
    t: f64,
    unit: &[f64],
) -> Result<f64, TestCaseError> {
    let f = sim.state_function(o).unwrap();
    let y = state(&f, &sim.joint_names(), unit);
    let n = y.len();
    let mut exact = DMatrix::zeros(n, n);
    f.jacobian(t, &y, &mut exact).unwrap();
    let reference = central_differences(&f, t, &y);
    let names = f.state_names();
    let mut worst = 0.0f64;
    for r in 0..n {
        let row = exact.row(r).amax();
        for c in 0..n {
            let e =
                (exact[(r, c)] - reference[(r, c)]).abs() / (exact[(r, c)].abs() + row).max(1e-300);
            prop_assert!(
                e < 1e-6 || exact[(r, c)] == reference[(r, c)],
                "∂f[{}]/∂y[{}]: exact {:e}, central differences {:e} (relative {e:e})",
                names[r],
                names[c],
                exact[(r, c)],
                reference[(r, c)]
            );
            worst = worst.max(e);
        }
    }
    Ok(worst)
}

/// `robot` with the modes per plane of each beam changed to `modes` (more coordinates).
fn with_modes(file: &str, modes: usize) -> RobotDescription {
    let text = std::fs::read_to_string(testkit::robots::robot_path(file)).unwrap();
    from_str(&text.replace("modes=\"2\"", &format!("modes=\"{modes}\""))).unwrap()
}

fn units(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0f64..1.0, n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, ..ProptestConfig::default() })]

    /// The rig (motor hub, beam with 2 + 2 modes) with a torque drive: every coordinate free, the Coulomb
    /// friction on the motor.
    #[test]
    fn rig_torque_drive(unit in units(10), t in 0.0f64..3.0) {
        let robot = robot("paper_rig_roll15.urdf");
        let model = ChainModel::new(&robot, G).unwrap();
        let mut sim = Simulation::new(&model);
        sim.drive("motor", Drive::Torque(Signal::function(|t| 0.2 * t.sin()))).unwrap();
        check(&sim, &options(), t, &unit)?;
    }

    /// The rig with the hub prescribed (`Profile::spin_up(1.0, 2.0)`): the beam's modal coordinates are the
    /// state, the hub's motion enters through q_P, q̇_P, q̈_P at time t.
    #[test]
    fn rig_prescribed_spin_up(unit in units(8), t in 0.0f64..3.0) {
        let robot = robot("paper_rig_roll15.urdf");
        let model = ChainModel::new(&robot, G).unwrap();
        let mut sim = Simulation::new(&model);
        sim.drive("motor", Drive::Prescribed(Profile::spin_up(1.0, 2.0).unwrap())).unwrap();
        check(&sim, &options(), t, &unit)?;
    }

    /// The rig's DC motor fed a voltage, with its inductance (the current a state: back-EMF and
    /// current rows) and with L = 0 (the algebraic current's back-EMF slope −(N k_t)²/R on q̇).
    #[test]
    fn rig_voltage_drive(unit in units(11), t in 0.0f64..3.0) {
        for inductance in [None, Some(0.0)] {
            let robot = match inductance {
                None => robot("paper_rig_roll15.urdf"),
                Some(l) => without_inductance(l),
            };
            let model = ChainModel::new(&robot, G).unwrap();
            let mut sim = Simulation::new(&model);
            sim.drive("motor", Drive::Voltage(Signal::function(|t| 2.0 * t.cos()))).unwrap();
            let f = sim.state_function(&options()).unwrap();
            prop_assert_eq!(f.state_names().len(), if inductance.is_none() { 11 } else { 10 });
            drop(f);
            check(&sim, &options(), t, &unit)?;
        }
    }

    /// The elbow-roll arm (five joints, two beams: 13 coordinates, one pass of 26 directions), free
    /// joints, with the elbow pitch prescribed, and with 4 + 4 modes per beam (21 coordinates, 42
    /// directions: two jet passes, 32 and 12).
    #[test]
    fn elbow_roll_arm(unit in units(42), t in 0.0f64..3.0) {
        let robot = robot("elbow_roll_arm.urdf");
        let model = ChainModel::new(&robot, G).unwrap();
        let mut sim = Simulation::new(&model);
        sim.drive("base_yaw", Drive::Torque(Signal::Constant(0.3))).unwrap();
        check(&sim, &options(), t, &unit)?;
        sim.drive("elbow_pitch", Drive::Prescribed(Profile::cycloidal(0.8, 2.0).unwrap())).unwrap();
        check(&sim, &options(), t, &unit)?;
        let robot = with_modes("elbow_roll_arm.urdf", 4);
        let model = ChainModel::new(&robot, G).unwrap();
        let sim = Simulation::new(&model);
        prop_assert_eq!(sim.state_function(&options()).unwrap().state_names().len(), 42);
        check(&sim, &options(), t, &unit)?;
    }
}

#[test]
fn integrand_rows_by_central_differences() {
    // Reference: central differences as above; the integral rows are central differences too (step
    // ε^(1/3)·max(|y|, 1), error ≈ 1e-10 relative), within 1e-6. The integrands: the motor's input power
    // plus the friction's, (τ + T_f)·θ̇ (through the current and q̇), and q̈₁², quadratic in the whole state
    // through the accelerations (a forward difference's error on it reached 8e-6).
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Voltage(Signal::Constant(1.5)))
        .unwrap();
    sim.integrand(|i| (i.drive[0] + i.friction[0]) * i.qd[0]);
    sim.integrand(|i| i.qdd[1] * i.qdd[1]);
    let unit: Vec<f64> = (0..13).map(|k| ((k as f64) * 0.7).sin()).collect();
    let worst = check(&sim, &options(), 0.4, &unit).unwrap();
    let f = sim.state_function(&options()).unwrap();
    assert_eq!(f.state_names()[11..], ["integral:0", "integral:1"]);
    eprintln!("worst relative entry error {worst:.1e}");
}

#[test]
fn state_function_checks_dimensions() {
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let sim = Simulation::new(&model);
    let f = sim.state_function(&options()).unwrap();
    assert_eq!(f.state_names()[0], "q:motor");
    let mut j = DMatrix::zeros(10, 9);
    assert!(matches!(
        f.jacobian(0.0, &[0.0; 10], &mut j),
        Err(chain::SimulationError::StateDimension {
            what: "Jacobian columns",
            expected: 10,
            given: 9
        })
    ));
    assert!(matches!(
        f.derivative(0.0, &[0.0; 9], &mut [0.0; 10]),
        Err(chain::SimulationError::StateDimension {
            what: "y",
            expected: 10,
            given: 9
        })
    ));
}
