//! Proof that the chain's dynamics hot path performs no heap allocation once the workspace is built (a
//! counting allocator).
//!
//! A counting `#[global_allocator]` (`testkit::CountingAllocator`) wraps `System` and counts allocations made on this
//! thread while counting is on. One `#[test]` in this binary. Every robot in `robots/`, f64 and
//! `DualSVec64<3>`, after one warm-up call; the composite-inertia mass matrix (root and body frames) and the
//! forward dynamics that reuses the Newton-Euler pass's kinematics are included, and the analytical
//! inverse-dynamics derivatives of the all-rigid robots (the UR5), and the simulator's state equations and
//! exact state Jacobian (`StateFunction`, the jet pass included) for torque, voltage and prescribed
//! drives. (Drake's `LimitMalloc`, RBD.jl's `@ballocated`.)

use chain::position_kinematics;
use chain::{
    ChainModel, ChainWorkspace, Drive, Profile, RneaDerivativesWorkspace, Signal, Simulation,
    SimulationOptions, bias_forces, forward_dynamics, forward_kinematics, from_file,
    inverse_dynamics, inverse_dynamics_derivatives, kinetic_energy, mass_matrix,
    mass_matrix_body_frames, potential_energy,
};
use flexlink::Scalar;
use nalgebra::DMatrix;
use num_dual::DualSVec64;

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
use testkit::count;

fn check<S: Scalar>(file: &str, model: &ChainModel) {
    let n = model.nq();
    let q: Vec<S> = (0..n).map(|i| S::from(1e-3 * (i as f64 + 1.0))).collect();
    let qd: Vec<S> = (0..n).map(|i| S::from(0.1 - 0.01 * i as f64)).collect();
    let mut ws = ChainWorkspace::<S>::new(model);
    let run = |ws: &mut ChainWorkspace<S>| {
        forward_kinematics(model, ws, &q, &qd, &qd);
        position_kinematics(model, ws, &q);
        let _ = inverse_dynamics(model, ws, &q, &qd, &qd);
        let _ = mass_matrix(model, ws, &q);
        let _ = mass_matrix_body_frames(model, ws, &q);
        let _ = bias_forces(model, ws, &q, &qd);
        let _ = forward_dynamics(model, ws, &q, &qd, &qd).unwrap();
        let _ = kinetic_energy(model, ws, &q, &qd);
        let _ = potential_energy(model, ws, &q);
    };
    run(&mut ws); // warm-up
    let allocations = count(|| run(&mut ws));
    assert_eq!(
        allocations, 0,
        "{file}: {allocations} heap allocations in the dynamics"
    );
}

#[test]
fn chain_dynamics_performs_no_heap_allocation() {
    // The counter works: a Vec allocates once.
    assert_eq!(count(|| vec![1u8; 16]), 1);
    let mut rigid = 0;
    for file in [
        "paper_rig_roll15.urdf",
        "rotating_beam.urdf",
        "elbow_roll_arm.urdf",
        "ur5.urdf",
    ] {
        let path = testkit::robots::robot_path(file);
        let model = ChainModel::new(&from_file(&path).unwrap(), [0.0, 0.0, -9.81]).unwrap();
        check::<f64>(file, &model);
        check::<DualSVec64<3>>(file, &model);
        if let Ok(ws) = RneaDerivativesWorkspace::new(&model) {
            check_derivatives(file, &model, ws);
            rigid += 1;
        }
    }
    assert_eq!(rigid, 1, "the UR5 is the all-rigid robot");
    for (file, joint, drive) in [
        (
            "paper_rig_roll15.urdf",
            "motor",
            Drive::Torque(Signal::function(f64::sin)),
        ),
        ("paper_rig_roll15.urdf", "motor", Drive::Voltage(1.0.into())),
        (
            "paper_rig_roll15.urdf",
            "motor",
            Drive::Prescribed(Profile::spin_up(1.0, 2.0).unwrap()),
        ),
        ("elbow_roll_arm.urdf", "base_yaw", Drive::Torque(0.3.into())),
    ] {
        check_state_function(file, joint, drive);
    }
}

/// The simulator's state equations and exact Jacobian (`chain::StateFunction`).
fn check_state_function(file: &str, joint: &str, drive: Drive) {
    let path = testkit::robots::robot_path(file);
    let robot = from_file(&path).unwrap();
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(joint, drive).unwrap();
    let f = sim.state_function(&SimulationOptions::new(1.0)).unwrap();
    let n = f.state_names().len();
    let y: Vec<f64> = (0..n).map(|k| 1e-3 * (k as f64 + 1.0).sin()).collect();
    let (mut dy, mut j) = (vec![0.0; n], DMatrix::zeros(n, n));
    let mut run = || {
        f.derivative(0.5, &y, &mut dy).unwrap();
        f.jacobian(0.5, &y, &mut j).unwrap();
    };
    run(); // warm-up
    let allocations = count(run);
    assert_eq!(
        allocations, 0,
        "{file} ({joint}): {allocations} heap allocations in the state equations or their Jacobian"
    );
}

/// The analytical derivatives of all-rigid models (`chain::inverse_dynamics_derivatives`, f64).
fn check_derivatives(file: &str, model: &ChainModel, mut ws: RneaDerivativesWorkspace) {
    let n = model.nq();
    let q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 + 1.0)).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.1 - 0.05 * i as f64).collect();
    let (mut dq, mut dqd) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    let mut run = || inverse_dynamics_derivatives(model, &mut ws, &q, &qd, &qd, &mut dq, &mut dqd);
    run().unwrap(); // warm-up
    let allocations = count(|| run().unwrap());
    assert_eq!(
        allocations, 0,
        "{file}: {allocations} heap allocations in the inverse-dynamics derivatives"
    );
}
