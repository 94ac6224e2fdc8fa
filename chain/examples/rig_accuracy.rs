//! Accuracy against cost on the simulation benchmark's manoeuvres (`benches/simulate.rs`): for
//! each method and tolerance, the steps, right-hand-side evaluations, median wall time of 5 runs and the
//! largest tip-deflection error over the 101 output samples against DOP853 at rtol 1e-12, atol 1e-14.
//!
//! `cargo run --release -p flexrobot-chain --example rig_accuracy [-- ARGS]`, ARGS any of the methods
//! `DOP853`, `RODAS4`, `EXPRB43`, `RK4`, the manoeuvres `spin_up`, `torque_step` (the benchmark's) and `voltage_step`
//! (the DC motor fed 1 V for 1 s, its current a state), default all; and `equilibrium` to start from the
//! static equilibrium under gravity instead of the benchmark's undeflected beam.

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Signal, Simulation};
use chain::{SimulationOptions, Trajectory, from_file};
use std::time::Instant;

const T_END: f64 = 10.0;

fn rig() -> ChainModel {
    let path = format!(
        "{}/../robots/paper_rig_roll15.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let robot = from_file(&path).expect("shipped robot loads");
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds")
}

fn run_from(model: &ChainModel, name: &str, method: Method, q0: Option<&[f64]>) -> Trajectory {
    let mut sim = Simulation::new(model);
    let drive = match name {
        "spin_up" => Drive::Prescribed(Profile::spin_up(1.0, 2.0).expect("valid profile")),
        "torque_step" => Drive::Torque(Signal::function(|t| if t < 1.0 { 0.2 } else { 0.0 })),
        // Not a benchmark manoeuvre: the DC motor fed 1 V for 1 s; its current is a state (L/R ≈ 0.27 ms).
        _ => Drive::Voltage(Signal::function(|t| if t < 1.0 { 1.0 } else { 0.0 })),
    };
    sim.drive("motor", drive).expect("the rig has a motor");
    let mut o = SimulationOptions::new(T_END)
        .output(OutputTimes::Even(0.1))
        .method(method);
    if let Some(q0) = q0 {
        o = o.initial_state(q0.to_vec(), vec![0.0; q0.len()]);
    }
    sim.run(&o).expect("the run finishes")
}

fn max_error(a: &Trajectory, b: &Trajectory) -> f64 {
    a.tip_deflections
        .iter()
        .zip(&b.tip_deflections)
        .flat_map(|(x, y)| {
            x.iter()
                .zip(y)
                .flat_map(|(p, q)| [(p[0] - q[0]).abs(), (p[1] - q[1]).abs()])
        })
        .fold(0.0, f64::max)
}

fn main() {
    let model = rig();
    // Arguments: methods and/or manoeuvres to run (default all).
    let filter: Vec<String> = std::env::args().skip(1).collect();
    let wanted = |s: &str, all: &[&str]| {
        let named: Vec<&String> = filter
            .iter()
            .filter(|f| all.contains(&f.as_str()))
            .collect();
        named.is_empty() || named.iter().any(|f| *f == s)
    };
    let methods = ["DOP853", "RODAS4", "EXPRB43", "RK4"];
    let manoeuvres = ["spin_up", "torque_step", "voltage_step"];
    // "equilibrium": not the benchmark: the same manoeuvres started from the static equilibrium under
    // gravity instead of the undeflected beam, so that the release does not set every mode ringing.
    let q0 = filter.iter().any(|f| f == "equilibrium").then(|| {
        chain::static_equilibrium(
            &model,
            &vec![0.0; model.nq()],
            &chain::EquilibriumOptions::default(),
        )
        .expect("the rig hangs in a stable equilibrium")
        .q
    });
    if let Some(q0) = &q0 {
        println!("from the static equilibrium q0 = {q0:?}");
    }
    let q0 = q0.as_deref();
    println!(
        "manoeuvre    method  rtol    steps  rejected  RHS evals  wall (ms)  x real time  max tip error (m)"
    );
    for name in manoeuvres {
        if !wanted(name, &manoeuvres) {
            continue;
        }
        let reference = run_from(&model, name, Method::dop853(1e-12, 1e-14), q0);
        for (label, make) in [
            ("DOP853", Method::dop853 as fn(f64, f64) -> Method),
            ("RODAS4", Method::rodas as fn(f64, f64) -> Method),
            ("EXPRB43", Method::exponential as fn(f64, f64) -> Method),
        ] {
            if !wanted(label, &methods) {
                continue;
            }
            for rtol in [1e-4, 1e-6, 1e-8] {
                let method = make(rtol, rtol * 1e-2);
                row(
                    &model,
                    (name, q0),
                    label,
                    &format!("{rtol:.0e}"),
                    method,
                    &reference,
                );
            }
        }
        // Fixed-step RK4 near its stability limit h·ω_max ≈ 2.8 (ω_max = 2π·143.2 Hz): h ≈ 3.1 ms.
        if wanted("RK4", &methods) {
            for h in [1e-3, 2e-3, 3e-3] {
                row(
                    &model,
                    (name, q0),
                    "RK4   ",
                    &format!("h={h}"),
                    Method::rk4(h),
                    &reference,
                );
            }
        }
    }
}

/// Runs one configuration five times and prints its row (median wall time).
fn row(
    model: &ChainModel,
    (name, q0): (&str, Option<&[f64]>),
    label: &str,
    setting: &str,
    method: Method,
    reference: &Trajectory,
) {
    let mut times = Vec::new();
    let mut tr = None;
    for _ in 0..5 {
        let start = Instant::now();
        let r = run_from(model, name, method.clone(), q0);
        times.push(start.elapsed().as_secs_f64());
        tr = Some(r);
    }
    times.sort_by(f64::total_cmp);
    let median = times[2];
    let tr = tr.expect("five runs");
    println!(
        "{name:<12} {label}  {setting:<6}  {:>6}  {:>8}  {:>9}  {:>9.2}  {:>11.0}  {:.2e}",
        tr.stats.accepted_steps,
        tr.stats.rejected_steps,
        tr.stats.evaluations,
        median * 1e3,
        T_END / median,
        max_error(&tr, reference)
    );
}
