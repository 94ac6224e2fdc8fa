//! Linearization benchmarks (issue 5, item 7): the full continuous [A B] with joint-torque inputs of the
//! elbow-roll arm (13 coordinates, 26 states) and of the rigid UR5 (6 joints, 12 states), at a general
//! non-equilibrium state, with the scratch and dual workspaces reused (built on the first call).
//! Goals: elbow-roll arm ≤ 100 µs; UR5 ≥ 20× faster than Drake's Linearize (0.5-0.8 ms) and within 3× of
//! Pinocchio's analytical ABA derivatives (≈ 5.5 µs).

use chain::{ChainModel, Input, Linearization, OperatingPoint, from_file};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("linearize");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, file) in [
        ("elbow_roll_arm", "elbow_roll_arm.urdf"),
        ("ur5", "ur5.urdf"),
    ] {
        let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
        let robot = from_file(&path).expect("shipped robot loads");
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds");
        let mut lin = Linearization::new(&robot, &model).expect("set-up");
        let inputs: Vec<Input> = lin
            .joint_names()
            .iter()
            .map(|j| Input::JointTorque(j.to_string()))
            .collect();
        lin.inputs(&inputs).expect("inputs");
        let n = model.nq();
        let mut op = OperatingPoint::rest(&model);
        for i in 0..n {
            let modal = model.coordinate_names[i].contains('.');
            op.q[i] = (0.3 + 0.01 * i as f64) * if modal { 1e-3 } else { 1.0 };
            op.qd[i] = 0.2 - 0.03 * i as f64;
        }
        g.bench_function(format!("{name}/AB"), |b| {
            b.iter(|| black_box(lin.linearize(black_box(&op)).expect("linearizes").a[(0, 0)]))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
