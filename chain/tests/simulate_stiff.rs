//! The simulator's stiff methods with the structured Jacobian ([`Method::RosenbrockW`], ROS34PW2, and
//! [`Method::GeneralizedAlpha`]) on flexible arms: their order, energy behaviour, agreement with RODAS4,
//! drives and controllers, and their typed option errors. (The methods themselves are tested on closed
//! forms in `ode/tests/`; this file tests them on the chain's equations.)

use chain::{
    ChainModel, ChainWorkspace, Controller, Drive, Method, OutputTimes, Profile, Simulation,
    SimulationError, SimulationOption, SimulationOptions, Trajectory, kinetic_energy,
    potential_energy,
};

/// A shipped robot with `modes` shapes per plane; the two-link arm on the clamped-free basis (the step
/// bounds ω_max the tests cite are that basis's).
fn model(file: &str, modes: usize) -> ChainModel {
    let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("shipped robot");
    let text = text
        .replace("modes=\"4\"", &format!("modes=\"{modes}\""))
        .replace(
            r#"modes="2" basis="clamped-tip-mass""#,
            &format!(r#"modes="{modes}" basis="clamped-free""#),
        );
    assert!(
        text.contains(&format!("modes=\"{modes}\"")),
        "{file}: no modes set"
    );
    let robot = chain::from_str(&text).expect("robot loads");
    ChainModel::new(&robot, [0.0, 0.0, 0.0]).expect("model builds")
}

/// The two-link arm's benchmark manoeuvre (both joints prescribed), to `t_end`.
fn two_link(m: &ChainModel, method: Method, t_end: f64) -> Trajectory {
    let mut sim = Simulation::new(m);
    let cyc = |a, d| Drive::Prescribed(Profile::cycloidal(a, d).expect("profile"));
    sim.drive("shoulder", cyc(1.2, 1.6)).expect("joint");
    sim.drive("elbow", cyc(0.8, 0.8)).expect("joint");
    sim.run(
        &SimulationOptions::new(t_end)
            .method(method)
            .output(OutputTimes::Even(t_end / 20.0)),
    )
    .expect("the run finishes")
}

/// max over the outputs and links of |δ − δ_ref| for the tip deflections δ = [w(L), v(L)], over the
/// reference's peak |δ_ref|.
fn tip_error(a: &Trajectory, reference: &Trajectory) -> f64 {
    let mut peak: f64 = 0.0;
    let mut err: f64 = 0.0;
    for (x, r) in a.tip_deflections.iter().zip(&reference.tip_deflections) {
        for (xl, rl) in x.iter().zip(r) {
            peak = peak.max(rl[0].hypot(rl[1]));
            err = err.max((xl[0] - rl[0]).hypot(xl[1] - rl[1]));
        }
    }
    err / peak
}

#[test]
fn generalized_alpha_is_second_order_on_the_two_link_arm() {
    // Chung & Hulbert (1993) and, for nonlinear systems, Arnold & Brüls (2007): second order, the error
    // falls 4× per halving of h. Two-link arm at 2 modes (ω_max ≈ 506 rad/s, ωh ≤ 2 at h = 4 ms), 0.5 s of
    // the benchmark manoeuvre, reference RODAS4 at rtol 1e-11.
    let m = model("two_link_arm.urdf", 2);
    let reference = two_link(&m, Method::rodas(1e-11, 1e-13), 0.5);
    let errors: Vec<f64> = [4e-3, 2e-3, 1e-3]
        .iter()
        .map(|&h| {
            tip_error(
                &two_link(&m, Method::generalized_alpha(h, 0.8), 0.5),
                &reference,
            )
        })
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.0..5.5).contains(&ratio),
            "error ratio per halving {ratio} (errors {errors:?})"
        );
    }
}

#[test]
fn rosenbrock_w_error_is_proportional_to_the_tolerance() {
    // ROS34PW2 (order 3) controls the error of its embedded order-2 solution per step, so h ∝ tol^(1/3)
    // and the global error of the order-3 solution ∝ h³ ∝ tol: tolerance proportionality (Hairer,
    // Nørsett & Wanner I §II.4). The error falls about 10× per 10× in rtol, at least 5×; a method that
    // lost its order with the structured (inexact) Jacobian would fall at most 10^(2/3) ≈ 4.6×.
    let m = model("two_link_arm.urdf", 2);
    let reference = two_link(&m, Method::rodas(1e-11, 1e-13), 0.5);
    let errors: Vec<f64> = [1e-5, 1e-6, 1e-7]
        .iter()
        .map(|&r| {
            tip_error(
                &two_link(&m, Method::rosenbrock_w(r, r * 1e-2), 0.5),
                &reference,
            )
        })
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (5.0..30.0).contains(&ratio),
            "error ratio per 10× in rtol {ratio} (errors {errors:?})"
        );
    }
}

#[test]
fn rosenbrock_w_agrees_with_rodas4_at_tight_tolerance() {
    // Two independent methods on the 8-mode arm (ω_max ≈ 1.3e4 rad/s), 1 s: ROS34PW2 with the structured
    // Jacobian at rtol 1e-8 against RODAS4 with the exact one at rtol 1e-10.
    let m = model("two_link_arm.urdf", 8);
    let reference = two_link(&m, Method::rodas(1e-10, 1e-12), 1.0);
    let run = two_link(&m, Method::rosenbrock_w(1e-8, 1e-10), 1.0);
    let err = tip_error(&run, &reference);
    assert!(err < 1e-5, "ROS34PW2 vs RODAS4: {err:e}");
    let alpha = two_link(&m, Method::generalized_alpha(2.5e-4, 0.8), 1.0);
    let err = tip_error(&alpha, &reference);
    assert!(err < 1e-3, "generalized-α at 0.25 ms vs RODAS4: {err:e}");
}

/// E = T + V along a run at its outputs.
fn energies(m: &ChainModel, run: &Trajectory) -> Vec<f64> {
    let mut ws = ChainWorkspace::<f64>::new(m);
    run.q
        .iter()
        .zip(&run.qd)
        .map(|(q, qd)| kinetic_energy(m, &mut ws, q, qd) + potential_energy(m, &mut ws, q))
        .collect()
}

fn relative_drift(e: &[f64]) -> f64 {
    e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / e[0]
}

#[test]
fn generalized_alpha_without_damping_conserves_a_linear_beams_energy() {
    // The beam of robots/rotating_beam.urdf (undamped) with its hub held and gravity off is linear,
    // M η̈ + K η = 0 with M and K constant, and the structured tangent is its exact Jacobian. Generalized-α
    // with ρ∞ = 1 is then the trapezoidal rule (Newmark β = ¼, γ = ½), which conserves ½η̇ᵀMη̇ + ½ηᵀKη
    // exactly at the steps, whatever ωh (Hughes, The Finite Element Method, §9.3): here to the Newton
    // tolerance, at a step of 20 ms, beyond the period of the upper modes. With ρ∞ = 0.5 the unresolved
    // modes lose energy at every step (the test tells the two apart).
    let m = model("rotating_beam.urdf", 4);
    let run = |rho: f64| {
        let mut sim = Simulation::new(&m);
        let held = Drive::Prescribed(Profile::constant(0.0).expect("profile"));
        sim.drive("hub_joint", held).expect("joint");
        let mut q0 = vec![0.0; m.nq()];
        for (c, x) in q0.iter_mut().enumerate().skip(1) {
            *x = 0.02 / c as f64; // every w and v shape deflected
        }
        let o = SimulationOptions::new(2.0)
            .method(Method::generalized_alpha(0.02, rho))
            .output(OutputTimes::Even(0.02))
            .initial_state(q0, vec![0.0; m.nq()]);
        sim.run(&o).expect("the run finishes")
    };
    let conserved = relative_drift(&energies(&m, &run(1.0)));
    assert!(conserved < 1e-6, "ρ∞ = 1: energy drift {conserved:e}");
    let damped = relative_drift(&energies(&m, &run(0.5)));
    assert!(damped > 1e-3, "ρ∞ = 0.5: energy drift only {damped:e}");
}

#[test]
fn generalized_alpha_energy_drift_on_an_undamped_arm_is_second_order() {
    // The undamped two-link arm (4 modes, gravity off), both joints free and spun up by an initial rate:
    // energy is conserved by the dynamics. Generalized-α with ρ∞ = 1 keeps the drift bounded and O(h²):
    // it falls about 4× per halving (Arnold & Brüls 2007: the global error is second order).
    let m = model("two_link_arm.urdf", 4);
    let run = |h: f64| {
        let mut sim = Simulation::new(&m);
        let mut qd0 = vec![0.0; m.nq()];
        let mut q0 = vec![0.0; m.nq()];
        qd0[0] = 1.0;
        q0[1] = 0.02; // link 1's first w shape deflected: the links exchange energy with the joints
        let o = SimulationOptions::new(1.0)
            .method(Method::generalized_alpha(h, 1.0))
            .output(OutputTimes::Even(0.01))
            .initial_state(q0, qd0);
        relative_drift(&energies(&m, &sim.run(&o).expect("the run finishes")))
    };
    let drifts = [run(2e-3), run(1e-3)];
    assert!(drifts[0] < 1e-2, "drift {drifts:?}");
    let ratio = drifts[0] / drifts[1];
    assert!(
        (3.0..6.0).contains(&ratio),
        "drift ratio {ratio} ({drifts:?})"
    );
}

#[test]
fn controllers_and_torque_drives_work_with_the_stiff_methods() {
    // A proportional law on both joints of the 4-mode arm (torque actuators), sampled every 10 ms, to 0.5 s: the
    // stiff methods restart at each sample like the others, and agree with DOP853 at rtol 1e-10 (an
    // explicit method of order 8, independent of the structured Jacobian).
    let m = model("two_link_arm.urdf", 4);
    let elbow = m
        .coordinate_names()
        .iter()
        .position(|n| n == "elbow")
        .expect("the arm has an elbow");
    let run = |method: Method| {
        let mut sim = Simulation::new(&m);
        sim.controller(Controller::new(
            0.01,
            &["shoulder", "elbow"],
            move |_t, q, _qd| vec![0.5 * (0.3 - q[0]), 0.2 * (0.2 - q[elbow])],
        ))
        .expect("controller");
        let o = SimulationOptions::new(0.5)
            .method(method.clone())
            .output(OutputTimes::Even(0.025));
        sim.run(&o).unwrap_or_else(|e| panic!("{method:?}: {e}"))
    };
    let reference = run(Method::dop853(1e-10, 1e-12));
    let w = run(Method::rosenbrock_w(1e-8, 1e-10));
    assert!(tip_error(&w, &reference) < 1e-5);
    // Generalized-α damps the modes its step does not resolve, and with free joints on light hubs the
    // arm has modes far above the clamped beams' that the samples' torque steps set ringing (its joint
    // angles are still 1 % off at 0.05 ms here). Its handling of a controller is checked apart: a
    // controller holding a constant torque, sampled every 10 ms (the run restarts at each sample), gives
    // the run of the same torque as a drive, up to the restarts' perturbation (each restart sets the
    // acceleration-like variable to q̈), which vanishes with h.
    let constant = |controlled: bool, h: f64| {
        let mut sim = Simulation::new(&m);
        if controlled {
            sim.controller(Controller::new(0.01, &["shoulder"], |_t, _q, _qd| {
                vec![0.05]
            }))
            .expect("controller");
        } else {
            sim.drive("shoulder", Drive::Torque(0.05.into()))
                .expect("joint");
        }
        let o = SimulationOptions::new(0.5)
            .method(Method::generalized_alpha(h, 0.8))
            .output(OutputTimes::Even(0.025));
        sim.run(&o).expect("the run finishes")
    };
    let (a, b) = (constant(true, 2e-4), constant(false, 2e-4));
    let coarse = tip_error(&a, &b);
    let fine = tip_error(&constant(true, 1e-4), &constant(false, 1e-4));
    assert!(
        coarse < 1e-2 && coarse / fine > 2.0,
        "held output vs drive: {coarse:e} at 0.2 ms, {fine:e} at 0.1 ms"
    );
    assert_eq!(reference.times, a.times);
    assert_eq!(a.times, b.times);
}

#[test]
fn bad_options_of_the_stiff_methods_are_typed_errors() {
    let m = model("two_link_arm.urdf", 2);
    let err = |method: Method| {
        Simulation::new(&m)
            .run(&SimulationOptions::new(0.1).method(method))
            .expect_err("refused")
    };
    let option = |e: SimulationError| match e {
        SimulationError::InvalidOption { option, .. } => option,
        other => panic!("not an option error: {other}"),
    };
    assert_eq!(
        option(err(Method::generalized_alpha(1e-3, 1.5))),
        SimulationOption::RhoInfinity
    );
    assert_eq!(
        option(err(Method::generalized_alpha(1e-3, -0.1))),
        SimulationOption::RhoInfinity
    );
    assert_eq!(
        option(err(Method::generalized_alpha(f64::NAN, 0.8))),
        SimulationOption::Step
    );
    assert_eq!(
        option(err(Method::generalized_alpha(0.0, 0.8))),
        SimulationOption::Step
    );
    assert_eq!(
        option(err(Method::rosenbrock_w(0.0, 1e-9))),
        SimulationOption::Rtol
    );
    assert_eq!(
        option(err(Method::rosenbrock_w(1e-6, -1.0))),
        SimulationOption::Atol
    );
    // Generalized-α carries (q, q̇) only: an integrand's state is refused, naming the method.
    let mut sim = Simulation::new(&m);
    sim.integrand(|i| i.qd[0] * i.qd[0]);
    let e = sim
        .run(&SimulationOptions::new(0.1).method(Method::generalized_alpha(1e-3, 0.8)))
        .expect_err("refused");
    assert_eq!(option(e), SimulationOption::Method);
}
