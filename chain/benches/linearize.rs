//! Linearization benchmarks: the full continuous [A B] with joint-torque inputs of the
//! elbow-roll arm (13 coordinates, 26 states) and of the rigid UR5 (6 joints, 12 states), at a general
//! non-equilibrium state, with the scratch and dual workspaces reused (built on the first call).
//! Goals: elbow-roll arm ≤ 100 µs; UR5 ≥ 20× faster than Drake's Linearize (0.5-0.8 ms) and within 3× of
//! Pinocchio's analytical ABA derivatives (≈ 5.5 µs).
//!
//! For the UR5 (all rigid) `ur5/AB` takes the analytical inverse-dynamics derivatives
//! (`chain::inverse_dynamics_derivatives`, the default), `ur5/AB_dual` the dual pass that flexible models take;
//! the group `rnea_derivatives` times the analytical ∂τ/∂q, ∂τ/∂q̇ alone.
//!
//! The group `inverse_dynamics` times one inverse-dynamics evaluation in f64, on [`Jet<16>`] and on
//! num-dual's `DualSVec64<16>` (16 derivative directions), side by side: the reason for the hand-written
//! jet type (see `chain/src/autodiff/jet.rs`). Measured figures are in `BENCHMARKS.md`.

use chain::{
    ChainModel, ChainWorkspace, Jet, RneaDerivativesWorkspace, from_file, inverse_dynamics,
    inverse_dynamics_derivatives,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use nalgebra::SVector;
use num_dual::{Derivative, DualSVec64};
use std::hint::black_box;
use std::time::Duration;

mod common;
use common::{state, torque_linearization};

fn setup(file: &str) -> (chain::RobotDescription, ChainModel) {
    let path = testkit::robots::robot_path(file);
    let robot = from_file(&path).expect("shipped robot loads");
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds");
    (robot, model)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("linearize");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, file) in [
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
        ("ur5", "ur5.urdf"),
    ] {
        let (_, model) = setup(file);
        let mut lin = torque_linearization(&model);
        let op = state(&model);
        g.bench_function(format!("{name}/AB"), |b| {
            b.iter(|| black_box(lin.linearize(black_box(&op)).expect("linearizes").a[(0, 0)]))
        });
        if name == "ur5" {
            // The same [A B] by the dual pass that flexible models take, side by side.
            lin.analytical_rigid_derivatives(false);
            g.bench_function(format!("{name}/AB_dual"), |b| {
                b.iter(|| black_box(lin.linearize(black_box(&op)).expect("linearizes").a[(0, 0)]))
            });
            lin.analytical_rigid_derivatives(true);
        }
    }
    g.finish();
    // The analytical ∂τ/∂q, ∂τ/∂q̇ alone (all-rigid models: the UR5).
    let mut g = c.benchmark_group("rnea_derivatives");
    g.warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    {
        let (_, m) = setup("ur5.urdf");
        let op = state(&m);
        let n = m.nq();
        let mut ws = RneaDerivativesWorkspace::new(&m).expect("the UR5 is rigid");
        let (mut dq, mut dqd) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        g.bench_function("ur5/f64", |b| {
            b.iter(|| {
                inverse_dynamics_derivatives(
                    &m,
                    &mut ws,
                    black_box(&op.q),
                    &op.qd,
                    &op.qd,
                    &mut dq,
                    &mut dqd,
                )
                .expect("sizes match");
                black_box(dq[(0, 0)] + dqd[(0, 0)])
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("inverse_dynamics");
    g.warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for (name, file) in [
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
        ("ur5", "ur5.urdf"),
    ] {
        let (_, m) = setup(file);
        let op = state(&m);
        let n = m.nq();
        let mut ws = ChainWorkspace::<f64>::new(&m);
        g.bench_function(format!("{name}/f64"), |b| {
            b.iter(|| black_box(inverse_dynamics(&m, &mut ws, black_box(&op.q), &op.qd, &op.qd)[0]))
        });
        let qj: Vec<Jet<16>> = (0..n).map(|i| Jet::seeded(op.q[i], i)).collect();
        let qdj: Vec<Jet<16>> = (0..n).map(|i| Jet::seeded(op.qd[i], n + i)).collect();
        let mut wj = ChainWorkspace::<Jet<16>>::new(&m);
        g.bench_function(format!("{name}/jet16"), |b| {
            b.iter(|| black_box(inverse_dynamics(&m, &mut wj, black_box(&qj), &qdj, &qdj)[0].re))
        });
        let seed = |v: f64, k: usize| {
            let mut e = SVector::<f64, 16>::zeros();
            if k < 16 {
                e[k] = 1.0;
            }
            DualSVec64::<16>::new(v, Derivative::some(e))
        };
        let qd_: Vec<DualSVec64<16>> = (0..n).map(|i| seed(op.q[i], i)).collect();
        let qdd_: Vec<DualSVec64<16>> = (0..n).map(|i| seed(op.qd[i], n + i)).collect();
        let mut wd = ChainWorkspace::<DualSVec64<16>>::new(&m);
        g.bench_function(format!("{name}/dualsvec16"), |b| {
            b.iter(|| black_box(inverse_dynamics(&m, &mut wd, black_box(&qd_), &qdd_, &qdd_)[0].re))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
