//! Timings of the hub-link algorithms: `mass_matrix`, `bias_forces` and `forward_dynamics`, for 2, 4 and 8
//! modes per plane, in `f64` and in `DualSVec64<N>` with N = 2·nq + 1 (every state and the torque seeded, so
//! one dual evaluation of forward dynamics yields its whole Jacobian ∂ẍ/∂[x, ẋ, T]).
//!
//! The model is the paper's rig with a tip payload, hub offset h = 0.05 m, hub inertia J_h = 0.05 kg·m²,
//! roll misalignment ζ_L = 0.26 rad, 1 % modal damping, hub friction and gravity, at a nonzero state. The
//! workspace is built outside the timed loop. Goal: forward dynamics of the rig model (hub + 2 + 2
//! modes) in f64 ≤ 0.5 µs.
//!
//! Run with `cargo bench -p flexlink --bench hub_dynamics`.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, criterion_group, criterion_main};
use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping, Scalar,
    bias_forces, forward_dynamics, mass_matrix,
};
use nalgebra::Vector3;
use num_dual::DualSVec64;
use std::hint::black_box;
use std::time::Duration;

/// The benchmark rig with `n` modes per plane.
fn rig(n: usize) -> HubLink {
    let params = LinkParams::paper_rig()
        .with_modes(n, n)
        .with_hub_offset(0.05)
        .with_payload(0.1, 2e-5)
        .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01));
    let link = FlexibleLink::new(params).expect("valid rig parameters");
    let hub = HubParams {
        inertia: 0.05,
        viscous_friction: 0.01,
        coulomb_friction: 0.02,
        coulomb_velocity: 0.05,
        roll: 0.26,
        tilt: 0.02,
        ..HubParams::default()
    };
    HubLink::new(link, hub).expect("valid hub parameters")
}

/// A nonzero, deterministic state [x, ẋ] (rad, m; rad/s, m/s), decreasing with mode number, and a torque.
fn state(model: &HubLink) -> (Vec<f64>, Vec<f64>, f64) {
    let nq = model.nq();
    let x = (0..nq)
        .map(|i| {
            if i == 0 {
                0.3
            } else {
                0.01 * (1.7 * i as f64).sin() / i as f64
            }
        })
        .collect();
    let xd = (0..nq)
        .map(|i| {
            if i == 0 {
                0.8
            } else {
                0.05 * (2.3 * i as f64).cos() / i as f64
            }
        })
        .collect();
    (x, xd, 0.4)
}

/// The state lifted to `S` by `lift(value, seed index)`, seeds 0..nq for x, nq..2nq for ẋ and 2nq for T;
/// the input carries a small base acceleration and tip loads (constants, not seeded).
fn lifted_state<S: Scalar>(
    model: &HubLink,
    lift: impl Fn(f64, usize) -> S,
) -> (Vec<S>, Vec<S>, HubInput<S>) {
    let nq = model.nq();
    let (x, xd, torque) = state(model);
    let x = x.iter().enumerate().map(|(i, v)| lift(*v, i)).collect();
    let xd = xd
        .iter()
        .enumerate()
        .map(|(i, v)| lift(*v, nq + i))
        .collect();
    let c = |v: f64| S::from(v);
    let input = HubInput {
        torque: lift(torque, 2 * nq),
        base_acceleration: Vector3::new(c(0.1), c(-0.2), c(0.05)),
        tip_force: Vector3::new(c(0.5), c(0.1), c(-0.1)),
        tip_moment: Vector3::new(c(0.0), c(0.01), c(0.02)),
    };
    (x, xd, input)
}

/// The algorithms benchmarked, one criterion group each.
#[derive(Clone, Copy)]
enum Algorithm {
    MassMatrix,
    BiasForces,
    ForwardDynamics,
}

impl Algorithm {
    fn name(self) -> &'static str {
        match self {
            Algorithm::MassMatrix => "mass_matrix",
            Algorithm::BiasForces => "bias_forces",
            Algorithm::ForwardDynamics => "forward_dynamics",
        }
    }
}

/// One algorithm on one scalar type and model size; the workspace is built outside the timed loop.
fn bench_one<S: Scalar>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    algorithm: Algorithm,
    label: &str,
    n: usize,
    lift: impl Fn(f64, usize) -> S,
) {
    let model = rig(n);
    let mut ws = HubWorkspace::<S>::new(&model);
    let (x, xd, input) = lifted_state(&model, lift);
    let id = BenchmarkId::new(label, n);
    match algorithm {
        Algorithm::MassMatrix => group.bench_function(id, |b| {
            b.iter(|| mass_matrix(black_box(&model), &mut ws, black_box(&x))[(0, 0)].clone())
        }),
        Algorithm::BiasForces => group.bench_function(id, |b| {
            b.iter(|| {
                bias_forces(
                    black_box(&model),
                    &mut ws,
                    black_box(&x),
                    black_box(&xd),
                    black_box(&input),
                )[0]
                .clone()
            })
        }),
        Algorithm::ForwardDynamics => group.bench_function(id, |b| {
            b.iter(|| {
                forward_dynamics(
                    black_box(&model),
                    &mut ws,
                    black_box(&x),
                    black_box(&xd),
                    black_box(&input),
                )[0]
                .clone()
            })
        }),
    };
}

/// `DualSVec64<N>` with seed `i` set, for N = 2·nq + 1.
fn seeded<const N: usize>(v: f64, i: usize) -> DualSVec64<N> {
    DualSVec64::<N>::from_re(v).derivative(i)
}

fn hub_dynamics(c: &mut Criterion) {
    for algorithm in [
        Algorithm::MassMatrix,
        Algorithm::BiasForces,
        Algorithm::ForwardDynamics,
    ] {
        let mut group = c.benchmark_group(algorithm.name());
        group
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(2));
        for n in [2, 4, 8] {
            bench_one(&mut group, algorithm, "f64", n, |v, _| v);
        }
        // N = 2·nq + 1 with nq = 1 + 2n.
        bench_one(&mut group, algorithm, "dual", 2, seeded::<11>);
        bench_one(&mut group, algorithm, "dual", 4, seeded::<19>);
        bench_one(&mut group, algorithm, "dual", 8, seeded::<35>);
        group.finish();
    }
}

criterion_group!(benches, hub_dynamics);
criterion_main!(benches);
