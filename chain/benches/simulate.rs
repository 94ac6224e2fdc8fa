//! Simulation benchmarks (speed goal "10 s of the rig ≥ 1000× faster than real time"): 10 s of the
//! paper rig (`robots/paper_rig_roll15.urdf`) in two manoeuvres, with the default adaptive DOP853
//! tolerances (rtol 1e-8, atol 1e-10):
//!
//! * `spin_up`: the Kane-Ryan-Banerjee spin-up prescribed on the motor joint, 0 → 1 rad/s in 2 s, then
//!   constant rate (the free coordinates are the four modal ones);
//! * `torque_step`: a torque-driven step, 0.2 N·m on the motor joint for 1 s, then 0 (the hub slews and
//!   is stopped by its viscous and Coulomb friction; five free coordinates).
//!
//! The real-time factor is 10 s over the median wall time. Before timing, each run prints its step and
//! right-hand-side evaluation counts and the final tip deflection (the accuracy reference for comparisons).
//!
//! The group `rig_10s_methods` times the same manoeuvres with the other methods: EXPRB43, the exponential
//! Rosenbrock method for long runs of lightly damped links (`Method::exponential`), at rtol 1e-6 and
//! 1e-8 (atol 100× smaller); RODAS4 at rtol 1e-6, atol 1e-8 (`Method::rodas`); and fixed-step RK4 at
//! h = 3 ms, just inside its stability limit h·ω_max ≈ 2.8 for the 143.2 Hz mode. Their accuracy is in
//! `examples/rig_accuracy.rs` (the largest tip-deflection error against DOP853 at rtol 1e-12) and
//! `chain/tests/simulate_methods.rs`.
//!
//! The group `rig_state_jacobian` times, at one state of each manoeuvre (t = 1.5 s, a deflected, moving
//! beam), one evaluation of the state equations (`derivative`), the exact state Jacobian (`jacobian`: one
//! such evaluation plus the jet pass of the inverse dynamics and the solves) and, for comparison, the
//! forward-difference Jacobian (`forward_differences`: n + 1 evaluations).
//! (jacobian − derivative)/derivative is one Jacobian's cost in evaluations (`RunStats::jacobians`
//! counts them apart).

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Signal, Simulation};
use chain::{SimulationOptions, from_file};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use std::hint::black_box;
use std::time::Duration;

const T_END: f64 = 10.0;

fn rig() -> ChainModel {
    let path = testkit::robots::robot_path("paper_rig_roll15.urdf");
    let robot = from_file(&path).expect("shipped robot loads");
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds")
}

fn drive(name: &str) -> Drive {
    match name {
        "spin_up" => Drive::Prescribed(Profile::spin_up(1.0, 2.0).expect("valid profile")),
        _ => Drive::Torque(Signal::function(|t| if t < 1.0 { 0.2 } else { 0.0 })),
    }
}

fn run(model: &ChainModel, name: &str) -> chain::Trajectory {
    // Default method and tolerances; 101 output samples (the default), as a user would run it.
    run_with(model, name, SimulationOptions::new(T_END).method)
}

fn run_with(model: &ChainModel, name: &str, method: Method) -> chain::Trajectory {
    let mut sim = Simulation::new(model);
    sim.drive("motor", drive(name))
        .expect("the rig has a motor");
    let options = SimulationOptions::new(T_END)
        .output(OutputTimes::Even(0.1))
        .method(method);
    sim.run(&options).expect("the run finishes")
}

fn bench(c: &mut Criterion) {
    let model = rig();
    let mut g = c.benchmark_group("rig_10s");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for name in ["spin_up", "torque_step"] {
        let tr = run(&model, name);
        let last = tr.tip_deflections.last().expect("samples")[0];
        eprintln!(
            "rig {name}: {} accepted steps, {} rejected, {} RHS evaluations; tip deflection at {T_END} s: \
             w = {:.9e} m, v = {:.9e} m (rtol 1e-8, atol 1e-10)",
            tr.stats.accepted_steps,
            tr.stats.rejected_steps,
            tr.stats.evaluations,
            last[0],
            last[1]
        );
        g.bench_function(name, |b| {
            b.iter(|| black_box(run(&model, black_box(name)).stats.evaluations))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("rig_10s_methods");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for name in ["spin_up", "torque_step"] {
        for (label, method) in [
            ("exprb43_rtol1e-6", Method::exponential(1e-6, 1e-8)),
            ("exprb43_rtol1e-8", Method::exponential(1e-8, 1e-10)),
            ("rodas4_rtol1e-6", Method::rodas(1e-6, 1e-8)),
            ("rk4_h3ms", Method::rk4(3e-3)),
        ] {
            let stats = run_with(&model, name, method.clone()).stats;
            eprintln!(
                "rig {name} {label}: {} accepted steps, {} rejected, {} RHS evaluations",
                stats.accepted_steps, stats.rejected_steps, stats.evaluations
            );
            g.bench_function(format!("{name}/{label}"), |b| {
                b.iter(|| {
                    black_box(
                        run_with(&model, black_box(name), method.clone())
                            .stats
                            .evaluations,
                    )
                })
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("rig_state_jacobian");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for name in ["spin_up", "torque_step"] {
        let mut sim = Simulation::new(&model);
        sim.drive("motor", drive(name))
            .expect("the rig has a motor");
        let f = sim
            .state_function(&SimulationOptions::new(T_END))
            .expect("valid options");
        let n = f.state_names().len();
        // A deflected, moving state: modal coordinates of a few mm, rates of a few cm/s.
        let y: Vec<f64> = (0..n)
            .map(|k| 2e-3 * (1.0 + k as f64).sin() + if k == 0 { 0.7 } else { 0.0 })
            .collect();
        let t = 1.5;
        let mut dy = vec![0.0; n];
        g.bench_function(format!("{name}/derivative"), |b| {
            b.iter(|| {
                f.derivative(t, black_box(&y), &mut dy).expect("evaluates");
                black_box(dy[n - 1])
            })
        });
        let mut j = DMatrix::zeros(n, n);
        g.bench_function(format!("{name}/jacobian"), |b| {
            b.iter(|| {
                f.jacobian(t, black_box(&y), &mut j).expect("evaluates");
                black_box(j[(n - 1, 0)])
            })
        });
        let (mut yp, mut f0, mut fp) = (y.clone(), vec![0.0; n], vec![0.0; n]);
        g.bench_function(format!("{name}/forward_differences"), |b| {
            b.iter(|| {
                f.derivative(t, black_box(&y), &mut f0).expect("evaluates");
                for c in 0..n {
                    let h = f64::EPSILON.sqrt() * y[c].abs().max(1.0);
                    yp[c] = y[c] + h;
                    f.derivative(t, &yp, &mut fp).expect("evaluates");
                    yp[c] = y[c];
                    for r in 0..n {
                        j[(r, c)] = (fp[r] - f0[r]) / h;
                    }
                }
                black_box(j[(n - 1, 0)])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
