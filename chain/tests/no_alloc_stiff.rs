//! Proof that the stiff methods' steps on the chain's equations (ROS34PW2 with the structured Jacobian,
//! generalized-α with the structured tangent) perform no heap allocation: a run's allocations do not
//! depend on its number of steps (a counting allocator).
//!
//! A counting `#[global_allocator]` (`testkit::CountingAllocator`) counts the allocations on this thread. One `#[test]`
//! in this binary. Each method runs the two-link arm (8 modes, both joints prescribed) and the elbow-roll
//! arm (free joints, torque drives) with a single output time at the end, once to 0.2 s and once to
//! 0.4 s: the second takes about twice the steps, and must allocate exactly as often (the set-up, the
//! integrator's start and the one output allocate; the steps nothing). (Drake's `LimitMalloc`, RBD.jl's
//! `@ballocated`.)

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Simulation, SimulationOptions};

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
use testkit::count;

fn model(file: &str, modes: usize) -> ChainModel {
    let text = std::fs::read_to_string(testkit::robots::robot_path(file)).expect("shipped robot");
    let text = text
        .replace("modes=\"4\"", &format!("modes=\"{modes}\""))
        .replace("modes=\"2\"", &format!("modes=\"{modes}\""));
    let robot = chain::from_str(&text).expect("robot loads");
    ChainModel::new(&robot, [0.0, 0.0, 0.0]).expect("model builds")
}

#[test]
fn stiff_steps_allocate_nothing() {
    // The counter works: a Vec allocates once.
    assert_eq!(count(|| vec![1u8; 16]), 1);
    let two_link = model("two_link_arm.urdf", 8);
    let elbow = model("elbow_roll_arm.urdf", 4);
    let methods = [
        Method::rosenbrock_w(1e-6, 1e-8),
        Method::generalized_alpha(1e-3, 0.8),
    ];
    for method in methods {
        for (name, m) in [("two-link", &two_link), ("elbow-roll", &elbow)] {
            let run = |t_end: f64| {
                let mut sim = Simulation::new(m);
                if name == "two-link" {
                    let cyc = |a| Drive::Prescribed(Profile::cycloidal(a, 0.4).expect("profile"));
                    sim.drive("shoulder", cyc(0.5)).expect("joint");
                    sim.drive("elbow", cyc(0.3)).expect("joint");
                } else {
                    sim.drive("shoulder_pitch", Drive::Torque(0.5.into()))
                        .expect("joint");
                }
                let o = SimulationOptions::new(t_end)
                    .method(method.clone())
                    .output(OutputTimes::Times(vec![t_end]));
                let mut steps = 0;
                let allocations = count(|| {
                    let run = sim.run(&o).expect("the run finishes");
                    steps = run.stats.accepted_steps;
                    drop(run);
                });
                (allocations, steps)
            };
            let (short, long) = (run(0.2), run(0.4));
            assert!(
                long.1 > short.1 + 10,
                "{name}, {method:?}: steps {short:?} {long:?}"
            );
            assert_eq!(
                short.0, long.0,
                "{name}, {method:?}: {} allocations in {} steps, {} in {}",
                short.0, short.1, long.0, long.1
            );
        }
    }
}
