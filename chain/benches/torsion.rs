//! What the twist costs: forward dynamics and the continuous [A B] (joint-torque inputs) of the paper's rig
//! and of the elbow-roll arm, each with 0, 1 and 2 twist modes per beam (the shipped files with `modes_t`
//! and G = 26 GPa written into every beam), and, for the cost of a coordinate of another kind, with one
//! more bending shape in w per beam (`w+1`: as many added coordinates as t1), side by side in one run. The
//! goal: the twist costs at most its share of coordinates (the time ratio to the torsion-free model at
//! most the ratio of the coordinate counts, for forward dynamics that of nq, for [A B] that of the
//! states). Figures in `BENCHMARKS.md`.

use chain::{
    ChainModel, ChainWorkspace, SPLIT_TOLERANCE, flexible_inertials, forward_dynamics, from_str,
    link_rigid_limit,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

mod common;
use common::{state, torque_linearization};

/// The shipped robot `file` with `modes_t` twist modes on every beam; each beam link's `<inertial>` (the
/// beam's rigid limit in the shipped files) then takes the sections' polar inertia ρI_pL into its ixx, so
/// that it stays the twisting beam's rigid limit (`docs/urdf-extension.md`).
fn twisting(file: &str, modes_t: usize) -> ChainModel {
    variant(testkit::robots::robot_text(file), modes_t)
}

/// The shipped robot `file` with one more w shape on every beam (each ships with `modes="2"`).
fn one_more_w_shape(file: &str) -> ChainModel {
    let text = testkit::robots::robot_text(file);
    assert!(
        text.contains("modes=\"2\""),
        "{file}: its beams have two shapes"
    );
    variant(text.replace("modes=\"2\"", "modes=\"2\" modes_w=\"3\""), 0)
}

/// `text` with `modes_t` twist modes on every beam, loaded.
fn variant(text: String, modes_t: usize) -> ChainModel {
    let text = if modes_t == 0 {
        text
    } else {
        let text = text
            .replace("<flex:beam ", &format!("<flex:beam modes_t=\"{modes_t}\" "))
            .replace(
                "<flex:material youngs_modulus=\"70e9\" density=\"2700\"/>",
                "<flex:material youngs_modulus=\"70e9\" density=\"2700\" shear_modulus=\"26e9\"/>",
            );
        with_beam_inertials(&text)
    };
    let robot = from_str(&text).expect("the twisting variant loads");
    ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds")
}

/// `text` with the `<inertia>` of every flexible link that is its beam alone rewritten to the beam's
/// rigid limit.
fn with_beam_inertials(text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for l in flexible_inertials(text).expect("the twisting variant parses") {
        let Some(w) = &l.written else { continue };
        let limit = link_rigid_limit(&l.beam, None);
        if (w.mass - limit.mass).abs() > SPLIT_TOLERANCE * w.mass {
            continue; // an attachment: not in the benchmarked files
        }
        let inertia = lines[l.line as usize..]
            .iter_mut()
            .find(|s| s.trim_start().starts_with("<inertia "))
            .expect("an <inertial> has its <inertia>");
        let names = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
        let values: Vec<String> = names
            .iter()
            .zip(limit.inertia)
            .map(|(n, v)| format!("{n}=\"{v:?}\""))
            .collect();
        let indent = &inertia[..inertia.len() - inertia.trim_start().len()];
        *inertia = format!("{indent}<inertia {}/>", values.join(" "));
    }
    lines.join("\n")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("torsion");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, file) in [
        ("rig", "paper_rig_roll15.urdf"),
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
    ] {
        for (label, m) in [
            ("t0", twisting(file, 0)),
            ("t1", twisting(file, 1)),
            ("t2", twisting(file, 2)),
            ("w+1", one_more_w_shape(file)),
        ] {
            let n = m.nq();
            let op = state(&m);
            let qdd: Vec<f64> = (0..n).map(|i| 0.5 - 0.07 * i as f64).collect();
            let mut ws = ChainWorkspace::<f64>::new(&m);
            g.bench_function(format!("{name}/{label}/forward_dynamics (nq {n})"), |b| {
                b.iter(|| {
                    black_box(
                        forward_dynamics(&m, &mut ws, black_box(&op.q), &op.qd, &qdd).unwrap()[0],
                    )
                })
            });
            let mut lin = torque_linearization(&m);
            g.bench_function(format!("{name}/{label}/AB (states {})", 2 * n), |b| {
                b.iter(|| black_box(lin.linearize(black_box(&op)).expect("linearizes").a[(0, 0)]))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
