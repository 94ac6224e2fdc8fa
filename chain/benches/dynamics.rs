//! Chain dynamics benchmarks: inverse dynamics, mass matrix and forward dynamics for the rig, the
//! elbow-roll arm and the rigid UR5, in f64; and the rig's forward dynamics in
//! `DualSVec64<11>` (2·nq + 1 directions: the linearisation's one-pass Jacobian).

use chain::{
    ChainModel, ChainWorkspace, forward_dynamics, from_file, inverse_dynamics, mass_matrix,
};
use criterion::{Criterion, criterion_group, criterion_main};
use num_dual::{Derivative, DualSVec64};
use std::hint::black_box;
use std::time::Duration;

fn model(file: &str) -> ChainModel {
    let path = testkit::robots::robot_path(file);
    ChainModel::new(
        &from_file(&path).expect("shipped robot loads"),
        [0.0, 0.0, -9.81],
    )
    .expect("model builds")
}

fn bench(c: &mut Criterion) {
    for (name, file) in [
        ("rig", "paper_rig_roll15.urdf"),
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
        ("ur5", "ur5.urdf"),
    ] {
        let m = model(file);
        let n = m.nq();
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let v = 0.3 + 0.01 * i as f64;
                if m.coordinate_names()[i].contains('.') {
                    v * 1e-3
                } else {
                    v
                }
            })
            .collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.2 - 0.03 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.5 - 0.07 * i as f64).collect();
        let mut ws = ChainWorkspace::<f64>::new(&m);
        let mut g = c.benchmark_group(name);
        g.warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(2));
        g.bench_function("inverse_dynamics", |b| {
            b.iter(|| black_box(inverse_dynamics(&m, &mut ws, black_box(&q), &qd, &qdd)[0]))
        });
        g.bench_function("mass_matrix", |b| {
            b.iter(|| black_box(mass_matrix(&m, &mut ws, black_box(&q))[(0, 0)]))
        });
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                black_box(forward_dynamics(&m, &mut ws, black_box(&q), &qd, &qdd).unwrap()[0])
            })
        });
        if name == "rig" {
            // Seeds e_j on q, q̇ and the motor torque: 2·nq + 1 = 11 directions.
            const ND: usize = 11;
            assert_eq!(2 * n + 1, ND, "the rig has nq = 5");
            let seed = |x: f64, j: usize| {
                DualSVec64::<ND>::new(x, Derivative::some(nalgebra::SVector::ith(j, 1.0)))
            };
            let qx: Vec<_> = (0..n).map(|i| seed(q[i], i)).collect();
            let qdx: Vec<_> = (0..n).map(|i| seed(qd[i], n + i)).collect();
            let mut taux: Vec<_> = (0..n).map(|i| DualSVec64::<ND>::from(qdd[i])).collect();
            taux[0] = seed(qdd[0], 2 * n);
            let mut wsx = ChainWorkspace::<DualSVec64<ND>>::new(&m);
            g.bench_function("forward_dynamics_dual11", |b| {
                b.iter(|| {
                    black_box(
                        forward_dynamics(&m, &mut wsx, black_box(&qx), &qdx, &taux).unwrap()[0].re,
                    )
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
