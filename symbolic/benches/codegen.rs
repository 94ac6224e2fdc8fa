//! Generated code against the generic f64 path: forward dynamics q̈ = M⁻¹(τ − h) of the paper's rig and the
//! elbow-roll arm, and the mass matrix and bias separately.
//!
//! The generated sources are checked in (`benches/generated/`, kept current by `tests/bench_sources.rs`)
//! and compiled into this benchmark. Run: `cargo bench -p flexrobot-symbolic --bench codegen`.

use chain::{ChainModel, ChainWorkspace};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[allow(clippy::all, unused_parens)]
mod paper_rig_roll15 {
    include!("generated/paper_rig_roll15.rs");
}
#[allow(clippy::all, unused_parens)]
mod elbow_roll_arm {
    include!("generated/elbow_roll_arm.rs");
}

fn model(stem: &str) -> ChainModel {
    let robot = testkit::robots::load(&format!("{stem}.urdf"), chain::from_file);
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap()
}

/// A fixed, generic state: joint angles and rates of order one, deflections of millimetres.
fn state(nq: usize, is_joint: &[bool]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = testkit::SplitMix(42);
    let (q, qd) = testkit::random_state(&mut rng, is_joint);
    let tau = (0..nq).map(|_| rng.symmetric(1.0)).collect();
    (q, qd, tau)
}

macro_rules! robot_bench {
    ($c:expr, $stem:literal, $m:ident) => {{
        let model = model($stem);
        let nq = model.nq();
        assert_eq!(nq, $m::NQ);
        let is_joint: Vec<bool> = (0..nq)
            .map(|i| model.bodies().iter().any(|b| b.coordinate == Some(i)))
            .collect();
        let (q, qd, tau) = state(nq, &is_joint);
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let qa: [f64; $m::NQ] = q.clone().try_into().unwrap();
        let qda: [f64; $m::NQ] = qd.clone().try_into().unwrap();
        let taua: [f64; $m::NQ] = tau.clone().try_into().unwrap();
        // The generated code computes what the generic code computes: two solves with M agree within
        // cond(M)·10³ε (below 1e-7 here; `tests/generated_code.rs` checks the backward error to 1e-12).
        let mut out = [0.0; $m::NQ];
        $m::forward_dynamics(&qa, &qda, &taua, &mut out);
        let generic = chain::forward_dynamics(&model, &mut ws, &q, &qd, &tau)
            .unwrap()
            .clone();
        let scale = generic.amax();
        assert!(
            out.iter()
                .zip(generic.iter())
                .all(|(a, b)| (a - b).abs() <= 1e-7 * scale)
        );

        let mut g = $c.benchmark_group(concat!("forward_dynamics/", $stem));
        g.bench_function("generic_f64", |b| {
            b.iter(|| {
                chain::forward_dynamics(
                    &model,
                    &mut ws,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                )
                .unwrap()[0]
            })
        });
        g.bench_function("generated", |b| {
            b.iter(|| {
                $m::forward_dynamics(black_box(&qa), black_box(&qda), black_box(&taua), &mut out);
                out[0]
            })
        });
        g.finish();
        let mut g = $c.benchmark_group(concat!("mass_matrix/", $stem));
        g.bench_function("generic_f64", |b| {
            b.iter(|| chain::mass_matrix(&model, &mut ws, black_box(&q))[(0, 0)])
        });
        let mut m = [0.0; $m::NQ * $m::NQ];
        g.bench_function("generated", |b| {
            b.iter(|| {
                $m::mass_matrix(black_box(&qa), &mut m);
                m[0]
            })
        });
        g.finish();
        let mut g = $c.benchmark_group(concat!("bias/", $stem));
        g.bench_function("generic_f64", |b| {
            b.iter(|| chain::bias_forces(&model, &mut ws, black_box(&q), black_box(&qd))[0])
        });
        let mut h = [0.0; $m::NQ];
        g.bench_function("generated", |b| {
            b.iter(|| {
                $m::bias(black_box(&qa), black_box(&qda), &mut h);
                h[0]
            })
        });
        g.finish();
    }};
}

fn benches(c: &mut Criterion) {
    robot_bench!(c, "paper_rig_roll15", paper_rig_roll15);
    robot_bench!(c, "elbow_roll_arm", elbow_roll_arm);
}

criterion_group!(codegen, benches);
criterion_main!(codegen);
