//! The simulator's implicit and exponential methods on the paper rig: the accuracy of RODAS4 and EXPRB43
//! converges with the tolerance against a tight DOP853 run, with the step counts that make EXPRB43 the
//! method for lightly damped flexible links (the methods themselves are tested on closed forms in
//! `ode/tests/`).

use chain::{ChainModel, Drive, Method, OutputTimes, Profile, Simulation, SimulationOptions};

fn rig_spin_up(method: Method) -> chain::Trajectory {
    let path = testkit::robots::robot_path("paper_rig_roll15.urdf");
    let robot = chain::from_file(path).expect("shipped robot loads");
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds");
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Prescribed(Profile::spin_up(1.0, 2.0).expect("profile")),
    )
    .expect("the rig has a motor");
    sim.run(
        &SimulationOptions::new(1.0)
            .output(OutputTimes::Even(0.05))
            .method(method),
    )
    .expect("the run finishes")
}

#[test]
fn rig_accuracy_converges_with_the_tolerance() {
    // Reference: DOP853 at rtol 1e-12 (the simulator's default method, order 8). The benchmark's spin-up
    // for 1 s, with gravity (the beam is released undeflected, so all four modes ring). RODAS4's largest
    // tip-deflection error at the 21 dense-output samples must fall with the tolerance, at least 10× per
    // 100× (fourth order: about 100× per 100×), and stay within rtol × 0.1 m (the deflections' scale).
    let reference = rig_spin_up(Method::dop853(1e-12, 1e-14));
    let mut previous = f64::INFINITY;
    for rtol in [1e-4, 1e-6, 1e-8] {
        let run = rig_spin_up(Method::rodas(rtol, rtol * 1e-2));
        let err = run
            .tip_deflections
            .iter()
            .zip(&reference.tip_deflections)
            .flat_map(|(a, b)| [(a[0][0] - b[0][0]).abs(), (a[0][1] - b[0][1]).abs()])
            .fold(0.0, f64::max);
        assert!(err < 0.1 * rtol, "rtol {rtol}: error {err} m");
        assert!(
            err < previous / 10.0,
            "rtol {rtol}: error {err} m, previous {previous} m"
        );
        previous = err;
    }
}

fn rig() -> (chain::RobotDescription, ChainModel) {
    let path = testkit::robots::robot_path("paper_rig_roll15.urdf");
    let robot = chain::from_file(&path).expect("shipped robot loads");
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model builds");
    (robot, model)
}

#[test]
fn rig_spin_up_converges_with_the_tolerance_in_few_steps() {
    // Reference: DOP853 at rtol 1e-12 (an order-8 method at a tolerance four decades tighter). The
    // benchmark's spin-up (benches/simulate.rs): 10 s, the beam released undeflected under gravity, so its
    // 22.85 Hz and 143 Hz modes ring throughout. The tip deflection error must fall with the tolerance,
    // and the accepted steps stay in the hundreds where DOP853 takes thousands (its stability limit
    // h·ω ≲ 3.6 alone asks for ≥ 2,500 steps).
    let (_, model) = rig();
    let run = |method: Method| {
        let mut sim = Simulation::new(&model);
        sim.drive(
            "motor",
            Drive::Prescribed(Profile::spin_up(1.0, 2.0).expect("profile")),
        )
        .expect("motor");
        sim.run(
            &SimulationOptions::new(10.0)
                .output(OutputTimes::Even(0.1))
                .method(method),
        )
        .expect("run")
    };
    let reference = run(Method::dop853(1e-12, 1e-14));
    let error = |tr: &chain::Trajectory| {
        tr.tip_deflections
            .iter()
            .zip(&reference.tip_deflections)
            .map(|(a, b)| (a[0][0] - b[0][0]).abs().max((a[0][1] - b[0][1]).abs()))
            .fold(0.0, f64::max)
    };
    let mut errors = Vec::new();
    for rtol in [1e-4, 1e-6, 1e-8] {
        let tr = run(Method::exponential(rtol, rtol * 1e-2));
        let e = error(&tr);
        // The global error over 228 periods of the 22.85 Hz mode, within 100·rtol of the deflection's
        // millimetre scale (measured: 8e-7, 3e-9 to 1e-8, 4e-10 to 7e-10 m; the step sequence, and with
        // it the error at one tolerance, shifts by a few times with round-off-level changes).
        assert!(e < 100.0 * rtol * 1e-3, "rtol {rtol}: tip error {e:e} m");
        assert!(
            tr.stats.accepted_steps < 600,
            "rtol {rtol}: {} steps",
            tr.stats.accepted_steps
        );
        errors.push(e);
    }
    // Convergence: the error falls with each tightening, by over 100× across the four decades.
    assert!(
        errors[1] < errors[0] && errors[2] < errors[1] && errors[2] < errors[0] / 100.0,
        "errors {errors:?}"
    );
}
