//! Simulation: prescribed motion against inverse dynamics and against flexlink's prescribed hub,
//! the work-energy balance with a torque input, the Kane-Ryan-Banerjee spin-up, DC motors, a sampled
//! controller, non-finite inputs, and the CSV file. Each test names its reference.

use chain::{
    ChainModel, ChainWorkspace, Controller, Drive, Method, OutputTimes, Profile, RobotDescription,
    Signal, Simulation, SimulationError, SimulationOptions, from_file, from_str, inverse_dynamics,
    kinetic_energy, potential_energy,
};
use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, ModalDamping, prescribed_hub_dynamics,
};
use std::cell::Cell;

const G: [f64; 3] = [0.0, 0.0, -9.81];
const OMEGA_C: f64 = chain::DEFAULT_COULOMB_VELOCITY;

fn robot(file: &str) -> RobotDescription {
    from_file(testkit::robots::robot_path(file)).unwrap()
}

fn tight(t_end: f64, dt: f64) -> SimulationOptions {
    SimulationOptions::new(t_end)
        .method(Method::dop853(1e-11, 1e-13))
        .output(OutputTimes::Even(dt))
}

#[test]
fn prescribed_driving_torque_equals_inverse_dynamics() {
    // Reference: the Lagrange equations M q̈ + h = τ hold row by row along any trajectory, so with q_P
    // prescribed the driving torque is the P row of inverse dynamics, τ_P = ID(q, q̇, q̈)_P (plus the Coulomb
    // friction T_c tanh(q̇_P/ω_c) the actuator must also overcome, which chain's ID does not model), and the
    // free rows of ID vanish (no modal forces): Featherstone, Rigid Body Dynamics Algorithms (2008), §9.2
    // (hybrid dynamics). The accelerations reported are checked against central differences of the
    // dense-output rates.
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let tc = robot.joint("motor").unwrap().coulomb_friction;
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Prescribed(Profile::cycloidal(1.5, 1.0).unwrap()),
    )
    .unwrap();
    let run = sim.run(&tight(1.5, 0.01)).unwrap();
    assert_eq!(run.len(), 151);
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let scale = run
        .driving_torque("motor")
        .unwrap()
        .iter()
        .fold(1.0f64, |m, t| m.max(t.abs()));
    let (mut worst_p, mut worst_f) = (0.0f64, 0.0f64);
    for k in 0..run.len() {
        let tau = inverse_dynamics(&model, &mut ws, &run.q[k], &run.qd[k], &run.qdd[k]).clone();
        let want = tau[0] + tc * (run.qd[k][0] / OMEGA_C).tanh();
        worst_p = worst_p.max((run.joint_torques[k][0] - want).abs() / scale);
        worst_f = worst_f.max(tau.rows(1, 4).amax() / scale);
    }
    eprintln!(
        "prescribed vs ID: driving torque {worst_p:e}, free rows {worst_f:e} (relative to max |τ| = {scale:.4} N·m)"
    );
    assert!(worst_p <= 1e-9, "driving torque vs ID: {worst_p:e}");
    assert!(worst_f <= 1e-9, "free rows of ID: {worst_f:e}");
    // q̈ is the trajectory's acceleration: central differences of q̇ from the dense output.
    let h = 2e-5;
    let centres = [0.23, 0.61, 0.97, 1.31];
    let times: Vec<f64> = centres.iter().flat_map(|&t| [t - h, t, t + h]).collect();
    let fd = sim
        .run(&tight(1.5, 0.01).output(OutputTimes::Times(times)))
        .unwrap();
    for (i, centre) in centres.iter().enumerate() {
        for c in 0..model.nq() {
            let d = (fd.qd[3 * i + 2][c] - fd.qd[3 * i][c]) / (2.0 * h);
            let a = fd.qdd[3 * i + 1][c];
            let s = fd.qdd.iter().map(|r| r[c].abs()).fold(1e-3, f64::max);
            assert!(
                (d - a).abs() <= 1e-3 * s,
                "q̈[{c}] at {centre}: {a} vs FD {d}"
            );
        }
    }
}

#[test]
fn energy_balance_with_a_torque_input() {
    // Reference: the work-energy theorem of a Lagrangian system with Rayleigh dissipation,
    // dE/dt = τ·q̇ − q̇ᵀD q̇ − (Coulomb power), E = T + V; integrated: E(t) − E(0) = ∫(τθ̇ − P_diss) dt. Here the
    // dissipation is computed independently of the simulator and of chain's recursion: modal damping from
    // flexlink's diagonal FlexibleLink::damping_w / damping_v on the modal rates, the joint's viscous friction
    // b θ̇², and its smooth Coulomb friction T_c θ̇ tanh(θ̇/ω_c). Both integrals ride along as extra states.
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let joint = robot.joint("motor").unwrap();
    let (b, tc) = (joint.viscous_friction, joint.coulomb_friction);
    let beam = model.bodies().iter().find(|b| b.name == "beam").unwrap();
    let link = beam.flexible.clone().unwrap();
    let o = beam.modal_offset;
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let torque = |t: f64| 0.1 + 0.3 * (std::f64::consts::TAU * 0.8 * t).sin();
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Torque(Signal::function(torque)))
        .unwrap();
    sim.integrand(move |x| torque(x.t) * x.qd[0]);
    let (dw, dv) = (link.damping_w().clone(), link.damping_v().clone());
    sim.integrand(move |x| {
        let mut p = b * x.qd[0] * x.qd[0] + tc * x.qd[0] * (x.qd[0] / OMEGA_C).tanh();
        for i in 0..nw {
            p += dw[i] * x.qd[o + i] * x.qd[o + i];
        }
        for i in 0..nv {
            p += dv[i] * x.qd[o + nw + i] * x.qd[o + nw + i];
        }
        p
    });
    // DOP853, and EXPRB43 (whose Jacobian rows of the integrals are central differences) at a tolerance as
    // tight.
    for options in [
        tight(2.0, 0.02),
        tight(2.0, 0.02).method(Method::exponential(1e-11, 1e-13)),
    ] {
        energy_balance_holds(&model, &mut sim, &options);
    }
}

/// ΔE = W − D along a run of `sim` (integrals 0 and 1 are the input work and the dissipation).
fn energy_balance_holds(model: &ChainModel, sim: &mut Simulation<'_>, options: &SimulationOptions) {
    let run = sim.run(options).unwrap();
    let mut ws = ChainWorkspace::<f64>::new(model);
    let mut energy = |k: usize| {
        kinetic_energy(model, &mut ws, &run.q[k], &run.qd[k])
            + potential_energy(model, &mut ws, &run.q[k])
    };
    let e0 = energy(0);
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for k in 0..run.len() {
        let [work, dissipated] = [run.integrals[k][0], run.integrals[k][1]];
        let de = energy(k) - e0;
        scale = scale.max(de.abs()).max(work.abs()).max(dissipated.abs());
        worst = worst.max((de - (work - dissipated)).abs());
    }
    let last = &run.integrals[run.len() - 1];
    eprintln!(
        "energy balance over 2 s ({:?}): max |ΔE − (W − D)| = {worst:e} J, relative {:e}; W = {:.6} J, \
         D = {:.6} J, hub at {:.3} rad; {} steps ({} rejected)",
        options.method,
        worst / scale,
        last[0],
        last[1],
        run.q[run.len() - 1][0],
        run.stats.accepted_steps,
        run.stats.rejected_steps
    );
    assert!(last[1] > 1e-4 && last[0].abs() > 1e-2, "non-trivial run");
    assert!(
        worst / scale <= 1e-8,
        "relative energy-balance error {:e}",
        worst / scale
    );
}

/// flexlink's single-link model of a rig file (as `chain_vs_hub.rs`), with the joint's Coulomb friction.
fn hub_link(robot: &RobotDescription) -> HubLink {
    let hub = robot.link("hub").unwrap();
    let motor = robot.joint("motor").unwrap();
    let clamp = robot.joint("clamp").unwrap();
    let beam = robot.link("beam").unwrap().beam().cloned().unwrap();
    let reflected = match motor.actuator {
        Some(chain::Actuator::DcMotor {
            rotor_inertia,
            gear_ratio,
            ..
        }) => gear_ratio * gear_ratio * rotor_inertia,
        _ => 0.0,
    };
    let params = beam
        .link_params()
        .with_hub_offset(clamp.origin.xyz[0])
        .with_damping(
            ModalDamping::PerMode(beam.damping_w.clone()),
            ModalDamping::PerMode(beam.damping_v.clone()),
        );
    let hub_params = HubParams {
        inertia: hub.inertial.unwrap().inertia[5] + reflected,
        viscous_friction: motor.viscous_friction,
        coulomb_friction: motor.coulomb_friction,
        coulomb_velocity: OMEGA_C,
        roll: clamp.origin.rpy[0],
        gravity: G,
        ..HubParams::default()
    };
    HubLink::new(FlexibleLink::new(params).unwrap(), hub_params).unwrap()
}

#[test]
fn prescribed_hub_reproduces_flexlinks_prescribed_hub_dynamics() {
    // Reference: flexlink::prescribed_hub_dynamics (the paper's cascade: θ̈_b given, modal accelerations and
    // hub torque out, from the single-link Lagrangian of docs/model.md §4), evaluated on the simulated
    // states.
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let hub = hub_link(&robot);
    let profile = Profile::quintic(1.2, 0.8).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Prescribed(profile.clone()))
        .unwrap();
    let run = sim.run(&tight(1.2, 0.01)).unwrap();
    let mut hw = HubWorkspace::<f64>::new(&hub);
    let (mut worst_a, mut worst_t) = (0.0f64, 0.0f64);
    let a_scale = run
        .qdd
        .iter()
        .flat_map(|r| r[1..].iter())
        .fold(1e-6, |m: f64, a| m.max(a.abs()));
    let t_scale = run
        .joint_torques
        .iter()
        .fold(1e-6, |m: f64, r| m.max(r[0].abs()));
    for k in 0..run.len() {
        let thdd = profile.acceleration(run.times[k]);
        assert!((run.q[k][0] - profile.position(run.times[k])).abs() < 1e-15);
        let (acc, torque) = prescribed_hub_dynamics(
            &hub,
            &mut hw,
            &run.q[k],
            &run.qd[k],
            &thdd,
            &HubInput::zero(),
        );
        for c in 1..model.nq() {
            worst_a = worst_a.max((acc[c] - run.qdd[k][c]).abs() / a_scale);
        }
        worst_t = worst_t.max((torque - run.joint_torques[k][0]).abs() / t_scale);
    }
    eprintln!(
        "prescribed hub vs flexlink: modal accelerations {worst_a:e} (of {a_scale:.4}), torque {worst_t:e} (of \
         {t_scale:.4} N·m), max tip deflection w {:.3e} m, v {:.3e} m",
        run.tip_deflections
            .iter()
            .fold(0.0f64, |m, d| m.max(d[0][0].abs())),
        run.tip_deflections
            .iter()
            .fold(0.0f64, |m, d| m.max(d[0][1].abs())),
    );
    assert!(worst_a <= 1e-9 && worst_t <= 1e-9);
}

#[test]
fn kane_ryan_banerjee_spin_up() {
    // Reference: T. R. Kane, R. R. Ryan, A. K. Banerjee, "Dynamics of a cantilever beam attached to a moving
    // base", J. Guidance 10(2), 139-151 (1987), Fig. 4 and eq. (57): L = 10 m, EI = 1.4e4 N·m², ρA = 1.2 kg/m,
    // hub spun up to ω_s = 6 rad/s in T = 15 s, no gravity. With the geometric (centrifugal) stiffening the
    // tip deflection stays bounded (a few cm; a model without it diverges above ω ≈ 3.8 rad/s) and returns
    // near zero after the spin-up. Bound: the quasi-static tip deflection of the non-rotating cantilever under
    // the peak inertial load ρA θ̈_max x (Roark, triangular load: 11 q₀L⁴/(120 EI), q₀ = ρA θ̈_max L), which
    // the centrifugal stiffening can only reduce.
    let robot = robot("rotating_beam.urdf");
    let model = ChainModel::new(&robot, [0.0; 3]).unwrap();
    let (omega, duration) = (6.0, 15.0);
    let mut sim = Simulation::new(&model);
    sim.drive(
        "hub_joint",
        Drive::Prescribed(Profile::spin_up(omega, duration).unwrap()),
    )
    .unwrap();
    let calls = Cell::new(0usize);
    sim.on_progress(|f| {
        assert!((0.0..=1.0).contains(&f));
        calls.set(calls.get() + 1);
    });
    let run = sim
        .run(
            &SimulationOptions::new(30.0)
                .method(Method::dop853(1e-9, 1e-12))
                .output(OutputTimes::Even(0.05)),
        )
        .unwrap();
    drop(sim);
    assert!(calls.get() > 10, "progress reported");
    let w: Vec<f64> = run.tip_deflections.iter().map(|d| d[0][0]).collect();
    let v_max = run
        .tip_deflections
        .iter()
        .fold(0.0f64, |m, d| m.max(d[0][1].abs()));
    let during = |lo: f64, hi: f64| {
        run.times
            .iter()
            .zip(&w)
            .filter(move |(t, _)| **t >= lo && **t <= hi)
            .map(|(_, w)| *w)
    };
    let (k_peak, peak) = w
        .iter()
        .enumerate()
        .map(|(k, w)| (k, w.abs()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let after = during(20.0, 30.0).fold(0.0f64, |m, w| m.max(w.abs()));
    let n_after = during(20.0, 30.0).count() as f64;
    let mean_after = during(20.0, 30.0).sum::<f64>() / n_after;
    let w_half = w[(7.5 / 0.05) as usize];
    let (rho_a, ei, l): (f64, f64, f64) = (1.2, 1.4e4, 10.0);
    let static_tip = |alpha: f64| 11.0 * rho_a * alpha * l.powi(5) / (120.0 * ei);
    let static_bound = static_tip(2.0 * omega / duration);
    // Quasi-static estimate along the spin-up: the static tip deflection under ρA θ̈(t) x, reduced by the
    // in-plane centrifugal stiffening of the first mode, ω² = ω₁² + (S − 1)θ̇² with Southwell's coefficient
    // S = 1.193 (uniform cantilever, no hub offset) and the in-plane softening −θ̇².
    let omega1_sq = 1.875104f64.powi(4) * ei / (rho_a * l.powi(4));
    let spin = Profile::spin_up(omega, duration).unwrap();
    let quasi_static = |t: f64| {
        let s = spin.sample(t);
        -static_tip(s.acceleration) * omega1_sq / (omega1_sq + 0.193 * s.velocity * s.velocity)
    };
    let qs_dev = run
        .times
        .iter()
        .zip(&w)
        .filter(|(t, _)| **t >= 2.0 && **t <= 13.0)
        .map(|(t, w)| (w - quasi_static(*t)).abs())
        .fold(0.0f64, f64::max);
    eprintln!(
        "KRB spin-up: peak |w(L)| = {peak:.4} m at t = {:.2} s (w(T/2) = {w_half:.4} m; quasi-static \
         non-rotating bound {static_bound:.4} m; quasi-static estimate at T/2 {:.4} m, max deviation from it \
         over 2-13 s {qs_dev:.2e} m); after spin-up (20-30 s): max |w| = {after:.2e} m, mean \
         {mean_after:.2e} m; max |v(L)| = {v_max:.1e} m; hub rate at 30 s {:.6} rad/s; {} steps ({} rejected), \
         {} evaluations",
        run.times[k_peak],
        quasi_static(7.5),
        run.qd[run.len() - 1][0],
        run.stats.accepted_steps,
        run.stats.rejected_steps,
        run.stats.evaluations
    );
    assert!(
        run.times[k_peak] < duration,
        "the peak is during the spin-up"
    );
    assert!(w_half < 0.0, "the beam lags the accelerating hub");
    assert!(peak > 0.01 && peak < static_bound, "peak {peak}");
    assert!(qs_dev < 0.03 * peak, "quasi-static deviation {qs_dev}");
    assert!(
        after < 0.1 * peak,
        "returns near zero: {after} vs peak {peak}"
    );
    assert!(mean_after.abs() < 0.02 * peak);
    assert!(v_max < 1e-12, "no out-of-plane motion without gravity");
    assert!((run.qd[run.len() - 1][0] - omega).abs() < 1e-12);

    // KRB's "conventional" model, without the foreshortening (geometric stiffening): the in-plane softening
    // −θ̇² wins once θ̇ exceeds ω₁ = 3.8 rad/s and the deflection diverges (KRB 1987, Fig. 4 and §5).
    let linear = robot.without_foreshortening().unwrap();
    let model = ChainModel::new(&linear, [0.0; 3]).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(
        "hub_joint",
        Drive::Prescribed(Profile::spin_up(omega, duration).unwrap()),
    )
    .unwrap();
    let err = sim
        .run(
            &SimulationOptions::new(20.0)
                .method(Method::dop853(1e-9, 1e-12))
                .output(OutputTimes::Even(0.05)),
        )
        .unwrap_err();
    eprintln!("KRB spin-up without foreshortening: {err}");
    match err {
        SimulationError::DeflectionLimit { time, link, .. } => {
            assert_eq!(link, "beam");
            // θ̇ passes ω₁ = 3.80 rad/s at t ≈ 8.5 s, where the quasi-static deflection
            // w_static/(1 − θ̇²/ω₁²) of the unstiffened beam blows up; not before.
            let crossing = (0..2000)
                .map(|k| k as f64 * 0.01)
                .find(|&t| spin.velocity(t).powi(2) > omega1_sq)
                .unwrap();
            assert!(
                time > crossing && time < crossing + 2.0,
                "diverged at {time}, θ̇ = ω₁ at {crossing}"
            );
        }
        e => panic!("{e}"),
    }
}

#[test]
fn non_finite_inputs_and_states_name_the_coordinate_and_time() {
    // Reference: the simulator's contract: a non-finite value is a typed error naming the
    // coordinate and the time, never a panic or a silent NaN trajectory.
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Torque(Signal::function(|t| if t < 0.3 { 0.2 } else { f64::NAN })),
    )
    .unwrap();
    for method in [
        Method::dop853(1e-8, 1e-10),
        Method::rodas(1e-6, 1e-8),
        Method::exponential(1e-6, 1e-8),
        Method::rk4(1e-3),
    ] {
        let err = sim
            .run(&SimulationOptions::new(1.0).method(method.clone()))
            .unwrap_err();
        eprintln!("{method:?}: {err}");
        match err {
            SimulationError::NonFinite {
                time,
                coordinate,
                quantity,
            } => {
                assert_eq!(coordinate, "motor");
                assert_eq!(quantity, "torque input");
                assert!((0.3..0.4).contains(&time), "time {time}");
            }
            e => panic!("{e}"),
        }
    }
    // A NaN initial modal coordinate.
    let mut sim = Simulation::new(&model);
    let mut q0 = vec![0.0; model.nq()];
    q0[2] = f64::NAN;
    let err = sim
        .run(&SimulationOptions::new(1.0).initial_state(q0, vec![0.0; model.nq()]))
        .unwrap_err();
    assert_eq!(
        err,
        SimulationError::NonFinite {
            time: 0.0,
            coordinate: "beam.w2".into(),
            quantity: "position"
        }
    );
    assert_eq!(
        err.to_string(),
        "non-finite position of `beam.w2` at t = 0 s"
    );
    // Set-up errors name the place.
    let mut sim = Simulation::new(&model);
    let e = sim.drive("mtor", Drive::Free).unwrap_err().to_string();
    assert!(
        e.contains("`mtor`") && e.contains("did you mean `motor`"),
        "{e}"
    );
    let e = sim
        .run(&SimulationOptions::new(-1.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("t_end"), "{e}");
    let e = sim
        .run(&SimulationOptions::new(1.0).initial_state(vec![0.0; 2], vec![0.0; 5]))
        .unwrap_err();
    assert!(matches!(
        e,
        SimulationError::InitialState {
            what: "q0",
            expected: 5,
            given: 2,
            ..
        }
    ));
    let rb = self::robot("rotating_beam.urdf");
    let m2 = ChainModel::new(&rb, [0.0; 3]).unwrap();
    let mut s2 = Simulation::new(&m2);
    assert!(matches!(
        s2.drive("hub_joint", Drive::Voltage(1.0.into())),
        Err(SimulationError::NoMotor { .. })
    ));
}

#[test]
fn dc_motor_with_and_without_inductance() {
    // Reference: the armature equation L di/dt = u − R i − k_t N θ̇ with T = N k_t i. The electrical time
    // constant L/R = 0.27 ms is far below the mechanical ones, so the L = 0 model (i = (u − k_t N θ̇)/R,
    // no current state) must agree closely (singular perturbation, error O(L/R)); the algebraic current is
    // checked against its formula, and at the end the current must satisfy the quasi-static equation.
    let robot = robot("paper_rig_roll15.urdf");
    let (kt, r, l, n) = match robot.joint("motor").unwrap().actuator {
        Some(chain::Actuator::DcMotor {
            torque_constant,
            resistance,
            inductance,
            gear_ratio,
            ..
        }) => (torque_constant, resistance, inductance, gear_ratio),
        _ => unreachable!(),
    };
    let model = ChainModel::new(&robot, G).unwrap();
    let u = |t: f64| if t < 0.5 { 2.0 } else { -1.0 };
    let opts = SimulationOptions::new(1.0).output(OutputTimes::Even(0.01));
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Voltage(Signal::function(u)))
        .unwrap();
    let with_l = sim.run(&opts).unwrap();
    drop(sim);
    // The model owns the motor data: the file again with L = 0.
    let text = testkit::robots::robot_text("paper_rig_roll15.urdf");
    assert!(text.contains(r#"inductance="8.2e-5""#));
    let robot = from_str(&text.replace(r#"inductance="8.2e-5""#, r#"inductance="0""#)).unwrap();
    let model = ChainModel::new(&robot, G).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Voltage(Signal::function(u)))
        .unwrap();
    let without = sim.run(&opts).unwrap();
    assert_eq!(with_l.header.motors, ["motor"]);
    let mut worst_q = 0.0f64;
    for k in 0..without.len() {
        let (t, qd) = (without.times[k], without.qd[k][0]);
        let i = without.motor_currents[k][0];
        assert!(
            (i - (u(t) - kt * n * qd) / r).abs() < 1e-12,
            "algebraic current at {t}"
        );
        assert!((without.joint_torques[k][0] - n * kt * i).abs() < 1e-12);
        worst_q = worst_q.max((with_l.q[k][0] - without.q[k][0]).abs());
    }
    let end = with_l.len() - 1;
    let i_qs = (u(1.0) - kt * n * with_l.qd[end][0]) / r;
    eprintln!(
        "DC motor: L = {l:e} H vs L = 0: max |Δθ| = {worst_q:.2e} rad (θ(1 s) = {:.4} rad); i(1 s) = {:.4} A vs \
         quasi-static {i_qs:.4} A",
        with_l.q[end][0], with_l.motor_currents[end][0]
    );
    assert!(with_l.q[50][0] > 0.05, "the motor turns");
    assert!(worst_q < 1e-3 * with_l.q.iter().fold(0.0f64, |m, q| m.max(q[0].abs())));
    assert!((with_l.motor_currents[end][0] - i_qs).abs() < 1e-2 * i_qs.abs().max(1.0));
}

#[test]
fn sampled_pd_controller_with_zero_order_hold() {
    // Reference: a sampled-data loop with a zero-order hold is the same ODE between samples whatever the
    // integrator: DOP853 and fixed-step RK4 (both restarted at every sample) must agree to the RK4 error, the
    // law must be called exactly once per sample (t = kT_s), and a PD law drives the hub to its set point.
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let ts = 2e-3;
    let mut results = Vec::new();
    for method in [Method::dop853(1e-10, 1e-12), Method::rk4(2.5e-4)] {
        let calls = Cell::new(0usize);
        let last_t = Cell::new(-1.0);
        let mut sim = Simulation::new(&model);
        sim.controller(Controller::new(ts, &["motor"], |t, q, qd| {
            assert!((t - calls.get() as f64 * ts).abs() < 1e-12, "sample at {t}");
            assert!(t > last_t.get());
            last_t.set(t);
            calls.set(calls.get() + 1);
            vec![2.0 * (0.5 - q[0]) - 0.4 * qd[0]]
        }))
        .unwrap();
        let run = sim
            .run(
                &SimulationOptions::new(2.0)
                    .method(method)
                    .output(OutputTimes::Even(0.1)),
            )
            .unwrap();
        drop(sim);
        assert_eq!(calls.get(), 1000);
        results.push(run);
    }
    let (a, b) = (&results[0], &results[1]);
    let diff = (0..a.len())
        .map(|k| (a.q[k][0] - b.q[k][0]).abs())
        .fold(0.0, f64::max);
    let end = a.len() - 1;
    eprintln!(
        "PD at 500 Hz: θ(2 s) = {:.5} rad (set point 0.5), DOP853 vs RK4 max |Δθ| = {diff:.2e} rad; DOP853 {} \
         steps, RK4 {} steps",
        a.q[end][0], a.stats.accepted_steps, b.stats.accepted_steps
    );
    assert!((a.q[end][0] - 0.5).abs() < 0.05);
    assert!(diff < 1e-6, "{diff:e}");
    // The held output is the reported joint torque (between samples it is constant).
    assert!((a.joint_torques[1][0] - b.joint_torques[1][0]).abs() < 1e-4);
}

#[test]
fn csv_has_the_documented_header() {
    let robot = robot("paper_rig_roll15.urdf");
    let model = ChainModel::new(&robot, G).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Prescribed(Profile::cycloidal(1.0, 0.2).unwrap()),
    )
    .unwrap();
    let run = sim
        .run(&SimulationOptions::new(0.3).output(OutputTimes::Even(0.1)))
        .unwrap();
    let mut bytes = Vec::new();
    run.write_csv_to(&mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,q:motor,qd:motor,tip_w:beam,tip_v:beam,beam.w1,beam.w2,beam.v1,beam.v2,ee_x,ee_y,ee_z,\
         ee_dx,ee_dy,ee_dz,ee_rx,ee_ry,ee_rz,tau:motor"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[3][1], 1.0);
    // The end point is the beam's tip; its rigid pose p − d is the undeformed tip, 0.05 + 1.2 m off the
    // axis at the hub angle, and the deviation is the vibration the move left.
    for (i, trig) in [(9, 1f64.cos()), (10, 1f64.sin())] {
        assert!((rows[3][i] - rows[3][i + 3] - 1.25 * trig).abs() < 1e-12);
    }
    assert!(rows[3][13].abs() > 1e-3, "{:?}", rows[3]);
    assert_eq!(
        run.column("tau:motor").unwrap(),
        run.driving_torque("motor").unwrap()
    );
}
