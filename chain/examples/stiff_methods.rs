//! Cost against accuracy of every integration method on two flexible arms at several mode counts.
//!
//! `cargo run --release -p flexrobot-chain --example stiff_methods [-- MODES...]` (default 2 4 8 16)
//!
//! * `robots/elbow_roll_arm.urdf`: base yaw to 0.5 rad and shoulder pitch to 0.8 rad, cycloidal in 1 s,
//!   the other joints held (prescribed at 0), gravity off, 1.5 s;
//! * `robots/two_link_arm.urdf`: shoulder cycloidal to 1.2 rad in 1.6 s, elbow to 0.8 rad in 0.8 s, gravity
//!   off, 3 s.
//!
//! `modes` is set on every flexible beam. Each run's error is max over the 5 ms output grid of
//! |δ(t) − δ_ref(t)| / max_t |δ_ref(t)| for each flexible link's tip deflection δ = [w(L), v(L)], the
//! largest over the links, against RODAS4 at rtol 1e-9 with the same modes (the time-converged run). One
//! run per setting (wall time of `Simulation::run`); DOP853 is skipped where its step bound
//! t_end·ω_max/3.3 (ω_max the highest basis frequency) exceeds 3·10⁴ steps.

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Simulation, SimulationOptions};
use std::time::Instant;

struct Case {
    name: &'static str,
    file: &'static str,
    t_end: f64,
    /// (joint, angle, duration); duration 0: held at 0.
    motion: &'static [(&'static str, f64, f64)],
}

const CASES: [Case; 2] = [
    Case {
        name: "elbow_roll_arm",
        file: "elbow_roll_arm.urdf",
        t_end: 1.5,
        motion: &[
            ("base_yaw", 0.5, 1.0),
            ("shoulder_pitch", 0.8, 1.0),
            ("elbow_pitch", 0.0, 0.0),
            ("elbow_roll", 0.0, 0.0),
            ("wrist_pitch", 0.0, 0.0),
        ],
    },
    Case {
        name: "two_link_arm",
        file: "two_link_arm.urdf",
        t_end: 3.0,
        motion: &[("shoulder", 1.2, 1.6), ("elbow", 0.8, 0.8)],
    },
];

fn with_modes(text: &str, modes: usize) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("modes=\"") {
        out.push_str(&rest[..i + 7]);
        rest = &rest[i + 7..];
        let end = rest.find('"').unwrap_or(0);
        out.push_str(&modes.to_string());
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn model(case: &Case, modes: usize) -> ChainModel {
    let path = format!("{}/../robots/{}", env!("CARGO_MANIFEST_DIR"), case.file);
    let text = std::fs::read_to_string(path).expect("robot file");
    let robot = chain::from_str(&with_modes(&text, modes)).expect("robot");
    ChainModel::new(&robot, [0.0, 0.0, 0.0]).expect("model")
}

/// The highest basis frequency of the flexible links (rad/s).
fn omega_max(m: &ChainModel) -> f64 {
    m.bodies()
        .iter()
        .filter_map(|b| b.flexible.as_ref())
        .flat_map(|f| {
            let mut v = f.basis_frequencies(flexlink::Plane::W);
            v.extend(f.basis_frequencies(flexlink::Plane::V));
            v
        })
        .fold(0.0, f64::max)
}

fn run(case: &Case, m: &ChainModel, method: Method) -> Option<(f64, Vec<Vec<[f64; 2]>>)> {
    let mut sim = Simulation::new(m);
    for &(joint, angle, duration) in case.motion {
        let p = if duration > 0.0 {
            Profile::cycloidal(angle, duration).expect("profile")
        } else {
            Profile::constant(0.0).expect("profile")
        };
        sim.drive(joint, Drive::Prescribed(p)).expect("joint");
    }
    let o = SimulationOptions::new(case.t_end)
        .method(method)
        .output(OutputTimes::Even(0.005));
    let start = Instant::now();
    let r = sim.run(&o);
    let wall = start.elapsed().as_secs_f64();
    match r {
        Ok(t) => Some((wall, t.tip_deflections)),
        Err(e) => {
            println!("    failed: {e}");
            None
        }
    }
}

fn error(a: &[Vec<[f64; 2]>], reference: &[Vec<[f64; 2]>]) -> f64 {
    let links = reference.first().map_or(0, Vec::len);
    (0..links)
        .map(|l| {
            let peak = reference
                .iter()
                .map(|r| r[l][0].hypot(r[l][1]))
                .fold(0.0, f64::max);
            a.iter()
                .zip(reference)
                .map(|(x, r)| (x[l][0] - r[l][0]).hypot(x[l][1] - r[l][1]))
                .fold(0.0, f64::max)
                / peak
        })
        .fold(0.0, f64::max)
}

fn main() {
    let modes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let modes = if modes.is_empty() {
        vec![2, 4, 8, 16]
    } else {
        modes
    };
    println!("| arm | modes | ω_max (rad/s) | method | setting | wall (s) | × real time | error |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for case in &CASES {
        for &n in &modes {
            let m = model(case, n);
            let w = omega_max(&m);
            let Some((_, reference)) = run(case, &m, Method::rodas(1e-9, 1e-11)) else {
                continue;
            };
            let mut settings: Vec<(&str, String, Method)> = Vec::new();
            let bound = case.t_end * w / 3.3;
            if bound < 3e4 {
                for rtol in [1e-5, 1e-8] {
                    let method = Method::dop853(rtol, rtol * 1e-2);
                    settings.push(("DOP853", format!("rtol={rtol:e}"), method));
                }
            } else {
                println!(
                    "| {} | {n} | {w:.3e} | DOP853 | skipped: t_end·ω_max/3.3 = {bound:.1e} steps | | | |",
                    case.name
                );
            }
            for rtol in [1e-3, 1e-4] {
                settings.push((
                    "RODAS4",
                    format!("rtol={rtol:e}"),
                    Method::rodas(rtol, rtol * 1e-2),
                ));
            }
            settings.push((
                "EXPRB43",
                "rtol=1e-3".into(),
                Method::exponential(1e-3, 1e-5),
            ));
            for rtol in [1e-2, 1e-3, 1e-4, 1e-6] {
                let method = Method::rosenbrock_w(rtol, rtol * 1e-2);
                settings.push(("ROS34PW2", format!("rtol={rtol:e}"), method));
            }
            for h in [5e-3, 2e-3, 1e-3] {
                let method = Method::generalized_alpha(h, 0.8);
                settings.push(("gen-α ρ∞=0.8", format!("h={h:e}"), method));
            }
            for (name, setting, method) in settings {
                if let Some((wall, tips)) = run(case, &m, method) {
                    println!(
                        "| {} | {n} | {w:.3e} | {name} | {setting} | {wall:.3} | {:.0} | {:.1e} |",
                        case.name,
                        case.t_end / wall,
                        error(&tips, &reference)
                    );
                }
            }
        }
    }
}
