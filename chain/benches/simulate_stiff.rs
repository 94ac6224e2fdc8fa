//! Benchmarks of the stiff methods with the structured Jacobian (`Method::rosenbrock_w`, ROS34PW2, and
//! `Method::generalized_alpha`) on two flexible arms, RODAS4 and EXPRB43 beside them on the elbow-roll arm,
//! at settings that keep the tip deflections within 2 % of a converged run (`examples/stiff_methods.rs`
//! measures the integration errors; BENCHMARKS.md, "Stiff integration", gives both):
//!
//! * `elbow_roll_1.5s`: `robots/elbow_roll_arm.urdf` as shipped (2 clamped-tip-mass modes per plane) on
//!   the README's manoeuvre: base yaw to 0.5 rad and shoulder pitch to 0.8 rad cycloidal in 1 s, the other
//!   joints held, gravity off, 1.5 s; ROS34PW2 at rtol 1e-3 (atol 1e-5; what `--method auto` picks at
//!   the README's tolerance) and 1e-4, RODAS4 and EXPRB43 at rtol 1e-3, generalized-α at h = 2 and
//!   4 ms, ρ∞ = 0.8;
//! * `two_link_3s_16modes`: `robots/two_link_arm.urdf` with 16 clamped-free modes per plane, shoulder cycloidal
//!   to 1.2 rad in 1.6 s and elbow to 0.8 rad in 0.8 s, gravity off, 3 s; ROS34PW2 at rtol 1e-4 and
//!   generalized-α at h = 5 ms.
//!
//! The real-time factor is the simulated time over the median wall time. Output every 5 ms.

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Simulation, SimulationOptions};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn model(file: &str, modes: Option<usize>) -> ChainModel {
    let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(path).expect("shipped robot");
    if let Some(n) = modes {
        text = text.replace(
            r#"modes="2" basis="clamped-tip-mass""#,
            &format!(r#"modes="{n}" basis="clamped-free""#),
        );
        assert!(
            text.contains(&format!("modes=\"{n}\"")),
            "{file}: no modes set"
        );
    }
    let robot = chain::from_str(&text).expect("robot loads");
    ChainModel::new(&robot, [0.0, 0.0, 0.0]).expect("model builds")
}

fn run(
    m: &ChainModel,
    motion: &[(&str, f64, f64)],
    t_end: f64,
    method: &Method,
) -> chain::Trajectory {
    let mut sim = Simulation::new(m);
    for &(joint, angle, duration) in motion {
        let p = if duration > 0.0 {
            Profile::cycloidal(angle, duration)
        } else {
            Profile::constant(0.0)
        };
        sim.drive(joint, Drive::Prescribed(p.expect("profile")))
            .expect("joint");
    }
    let o = SimulationOptions::new(t_end)
        .method(method.clone())
        .output(OutputTimes::Even(0.005));
    sim.run(&o).expect("the run finishes")
}

fn bench(c: &mut Criterion) {
    let elbow = model("elbow_roll_arm.urdf", None);
    let elbow_motion = [
        ("base_yaw", 0.5, 1.0),
        ("shoulder_pitch", 0.8, 1.0),
        ("elbow_pitch", 0.0, 0.0),
        ("elbow_roll", 0.0, 0.0),
        ("wrist_pitch", 0.0, 0.0),
    ];
    let two_link = model("two_link_arm.urdf", Some(16));
    let two_link_motion = [("shoulder", 1.2, 1.6), ("elbow", 0.8, 0.8)];
    let cases = [
        (
            "elbow_roll_1.5s",
            &elbow,
            &elbow_motion[..],
            1.5,
            vec![
                ("ros34pw2_rtol1e-4", Method::rosenbrock_w(1e-4, 1e-6)),
                ("ros34pw2_rtol1e-3", Method::rosenbrock_w(1e-3, 1e-5)),
                ("rodas4_rtol1e-3", Method::rodas(1e-3, 1e-5)),
                ("exprb43_rtol1e-3", Method::exponential(1e-3, 1e-5)),
                ("galpha_h2ms", Method::generalized_alpha(2e-3, 0.8)),
                ("galpha_h4ms", Method::generalized_alpha(4e-3, 0.8)),
            ],
        ),
        (
            "two_link_3s_16modes",
            &two_link,
            &two_link_motion[..],
            3.0,
            vec![
                ("ros34pw2_rtol1e-4", Method::rosenbrock_w(1e-4, 1e-6)),
                ("galpha_h5ms", Method::generalized_alpha(5e-3, 0.8)),
            ],
        ),
    ];
    for (group, m, motion, t_end, methods) in cases {
        let mut g = c.benchmark_group(group);
        g.sample_size(10).measurement_time(Duration::from_secs(10));
        for (name, method) in methods {
            let r = run(m, motion, t_end, &method);
            println!(
                "{group}/{name}: {} steps ({} rejected), {} evaluations",
                r.stats.accepted_steps, r.stats.rejected_steps, r.stats.evaluations
            );
            g.bench_function(name, |b| {
                b.iter(|| black_box(run(m, motion, t_end, &method)))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
