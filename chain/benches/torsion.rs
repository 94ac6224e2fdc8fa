//! What the twist costs: forward dynamics and the continuous [A B] (joint-torque inputs) of the paper's rig
//! and of the elbow-roll arm, each with 0, 1 and 2 twist modes per beam (the shipped files with `modes_t`
//! and G = 26 GPa written into every beam), side by side in one run. The goal: the twist costs at most its
//! share of coordinates (the time ratio to the torsion-free model at most the ratio of the coordinate
//! counts, for forward dynamics that of nq, for [A B] that of the states). Figures in `BENCHMARKS.md`.

use chain::{ChainModel, ChainWorkspace, forward_dynamics, from_str};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

mod common;
use common::{state, torque_linearization};

/// The shipped robot `file` with `modes_t` twist modes on every beam.
fn twisting(file: &str, modes_t: usize) -> ChainModel {
    let text = testkit::robots::robot_text(file);
    let text = if modes_t == 0 {
        text
    } else {
        text.replace("<flex:beam ", &format!("<flex:beam modes_t=\"{modes_t}\" "))
            .replace(
                "<flex:material youngs_modulus=\"70e9\" density=\"2700\"/>",
                "<flex:material youngs_modulus=\"70e9\" density=\"2700\" shear_modulus=\"26e9\"/>",
            )
    };
    let robot = from_str(&text).expect("the twisting variant loads");
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("torsion");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, file) in [
        ("rig", "paper_rig_roll15.urdf"),
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
    ] {
        for modes_t in [0, 1, 2] {
            let m = twisting(file, modes_t);
            let n = m.nq();
            let op = state(&m);
            let qdd: Vec<f64> = (0..n).map(|i| 0.5 - 0.07 * i as f64).collect();
            let mut ws = ChainWorkspace::<f64>::new(&m);
            g.bench_function(
                format!("{name}/t{modes_t}/forward_dynamics (nq {n})"),
                |b| {
                    b.iter(|| {
                        black_box(
                            forward_dynamics(&m, &mut ws, black_box(&op.q), &op.qd, &qdd).unwrap()
                                [0],
                        )
                    })
                },
            );
            let mut lin = torque_linearization(&m);
            g.bench_function(format!("{name}/t{modes_t}/AB (states {})", 2 * n), |b| {
                b.iter(|| black_box(lin.linearize(black_box(&op)).expect("linearizes").a[(0, 0)]))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
