//! Repeated calls of the symbolic entry points leave no memory behind and cost the same each time.
//!
//! Reference: the workspace's counting global allocator (`testkit::CountingAllocator`). A call (build the robot's
//! equations, print them, generate Rust and C, count sizes, drop the robot) must return the thread's live
//! heap bytes to what they were before it, exactly, and allocate the same number of bytes as the call
//! before it: an expression store that outlived the call, or a pass whose work grew with everything built
//! before it, would show as growth of either figure.

mod common;

use common::*;
#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

use symbolic::{Lang, Style, SymbolicRobot, equations, robot_module, robot_sizes};
use testkit::{allocated_bytes, live_bytes};

/// One call of every entry point on a robot; returns what it produced (kept out of the measurement by
/// comparing only its length).
fn call(robot: &chain::RobotDescription, keep: &[String]) -> usize {
    let sym = SymbolicRobot::with_parameters(robot, [0.0, 0.0, -9.81], keep).unwrap();
    let eq = equations(&sym, Style::Latex { digits: 5 });
    let rust = robot_module(&sym, Lang::Rust, "robot");
    let c = robot_module(&sym, Lang::C, "robot");
    let sizes = robot_sizes(&sym);
    eq.rows.len() + eq.temporaries.len() + rust.source.len() + c.source.len() + sizes.len()
}

#[test]
fn repeated_calls_leave_no_memory_and_cost_the_same() {
    // The rig prints expanded polynomials, the arm shared temporaries; the rig with E kept runs the
    // interpolation and its check.
    let rig = chain::from_file(robot("paper_rig_roll15")).unwrap();
    let arm = chain::from_file(robot("elbow_roll_arm")).unwrap();
    let cases: [(&str, &chain::RobotDescription, Vec<String>); 3] = [
        ("paper_rig_roll15", &rig, vec![]),
        ("elbow_roll_arm", &arm, vec![]),
        ("paper_rig_roll15 --keep E", &rig, vec!["E".into()]),
    ];
    let mut report = Vec::new();
    for (name, robot, keep) in &cases {
        // A first call lets the thread's lazily allocated state settle (the context stack's buffer).
        let out = call(robot, keep);
        let mut allocated = Vec::new();
        for _ in 0..4 {
            let (live0, total0) = (live_bytes(), allocated_bytes());
            assert_eq!(call(robot, keep), out);
            let left = live_bytes() - live0;
            assert_eq!(left, 0, "{name}: a call left {left} bytes behind");
            allocated.push(allocated_bytes() - total0);
        }
        assert!(
            allocated.iter().all(|&a| a == allocated[0]),
            "{name}: bytes allocated per call changed: {allocated:?}"
        );
        report.push(format!("{name}: {} bytes allocated per call", allocated[0]));
    }
    println!("{}", report.join("\n"));
}

/// Reference: hash-consing makes a repeated print of the same equations find the nodes it built the first
/// time, so the robot's context stops growing after the first call.
#[test]
fn repeated_prints_of_one_robot_reuse_its_nodes() {
    let sym = SymbolicRobot::new(&model(&robot("elbow_roll_arm")));
    let built = sym.context().len();
    let first = equations(&sym, Style::Text);
    let after_first = sym.context().len();
    assert!(
        after_first > built,
        "the printed rows and temporaries are nodes of the robot's context"
    );
    for _ in 0..3 {
        assert_eq!(equations(&sym, Style::Text), first);
        let _ = robot_module(&sym, Lang::C, "robot");
        assert_eq!(sym.context().len(), after_first);
    }
}
