//! Simulation benchmarks (issue 4, speed goal "10 s of the rig ≥ 1000× faster than real time"): 10 s of the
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

use chain::{ChainModel, Drive, OutputTimes, Profile, RobotDescription, Signal, Simulation};
use chain::{SimulationOptions, from_file};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

const T_END: f64 = 10.0;

fn rig() -> (RobotDescription, ChainModel) {
    let path = format!(
        "{}/../robots/paper_rig_roll15.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let robot = from_file(&path).expect("shipped robot loads");
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds");
    (robot, model)
}

fn drive(name: &str) -> Drive {
    match name {
        "spin_up" => Drive::Prescribed(Profile::spin_up(1.0, 2.0).expect("valid profile")),
        _ => Drive::Torque(Signal::function(|t| if t < 1.0 { 0.2 } else { 0.0 })),
    }
}

fn run(robot: &RobotDescription, model: &ChainModel, name: &str) -> chain::Trajectory {
    let mut sim = Simulation::new(robot, model).expect("simulation sets up");
    sim.drive("motor", drive(name))
        .expect("the rig has a motor");
    // Default method and tolerances; 101 output samples (the default), as a user would run it.
    sim.run(&SimulationOptions::new(T_END).output(OutputTimes::Even(0.1)))
        .expect("the run finishes")
}

fn bench(c: &mut Criterion) {
    let (robot, model) = rig();
    let mut g = c.benchmark_group("rig_10s");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for name in ["spin_up", "torque_step"] {
        let tr = run(&robot, &model, name);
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
            b.iter(|| black_box(run(&robot, &model, black_box(name)).stats.evaluations))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
