//! The static equilibrium under gravity (`chain::static_equilibrium`): the cantilever's tip deflection
//! against Euler-Bernoulli's closed form within the assumed-modes truncation bound, Newton's quadratic
//! convergence to a round-off residual, a run started there staying at rest, and the error paths. Each test
//! names its reference.

use chain::{
    ChainModel, Drive, EquilibriumOptions, Method, OutputTimes, Profile, Simulation,
    SimulationError, SimulationOptions, StaticEquilibriumError, bias_forces, from_str,
    static_equilibrium,
};

const G: [f64; 3] = [0.0, 0.0, -9.81];
/// The rig's roll misalignment ζ_L (paper_rig_roll15.urdf: clamp rpy = π/12).
const ZETA: f64 = std::f64::consts::PI / 12.0;

fn text(file: &str) -> String {
    std::fs::read_to_string(testkit::robots::robot_path(file)).unwrap()
}

/// paper_rig_roll15.urdf with `modes` per plane and, if `payload` > 0, a point payload of that mass (kg)
/// fixed at the beam's tip (docs/urdf-extension.md, "payload").
fn rig(modes: usize, payload: f64) -> ChainModel {
    let mut t = text("paper_rig_roll15.urdf").replace("modes=\"2\"", &format!("modes=\"{modes}\""));
    if payload > 0.0 {
        t = t.replace(
            "</robot>",
            &format!(
                r#"<joint name="tip" type="fixed"><parent link="beam"/><child link="payload"/>
                   <origin xyz="1.2 0 0"/></joint>
                   <link name="payload"><inertial><mass value="{payload}"/>
                   <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/></inertial></link>
                   </robot>"#
            ),
        );
    }
    ChainModel::new(&from_str(&t).unwrap(), G).unwrap()
}

/// The elbow-roll arm with Young's modulus `e` (Pa) in both tubes (70e9 as shipped).
fn arm(e: &str) -> ChainModel {
    let t = text("elbow_roll_arm.urdf").replace(
        "youngs_modulus=\"70e9\"",
        &format!("youngs_modulus=\"{e}\""),
    );
    ChainModel::new(&from_str(&t).unwrap(), G).unwrap()
}

fn tip(model: &ChainModel, q: &[f64], link: &str) -> [f64; 2] {
    let b = model.bodies().iter().find(|b| b.name == link).unwrap();
    let f = b.flexible.as_ref().unwrap();
    flexlink::tip_deflection(
        f,
        &q[b.modal_offset..b.modal_offset + f.modes_w() + f.modes_v()],
    )
}

fn equilibrium_tip(model: &ChainModel) -> [f64; 2] {
    let eq = static_equilibrium(
        model,
        &vec![0.0; model.nq()],
        &EquilibriumOptions::default(),
    )
    .unwrap();
    tip(model, &eq.q, "beam")
}

/// The rig's beam (paper_rig_roll15.urdf): aluminium 1200 × 40 × 2 mm, E = 70 GPa, ρ = 2700 kg/m³; w along
/// y (E·I_z, the 2 mm side), v along z (E·I_y).
const L: f64 = 1.2;
const RHO_A: f64 = 2700.0 * 0.04 * 0.002;
const EI_Z: f64 = 70e9 * 0.04 * 0.002 * 0.002 * 0.002 / 12.0;
const EI_Y: f64 = 70e9 * 0.002 * 0.04 * 0.04 * 0.04 / 12.0;

/// The roots λ_j of 1 + cos λ cosh λ = 0 (clamped-free), by Newton on cos λ + 1/cosh λ = 0 (the same
/// roots, no overflow) from (2j − 1)π/2.
fn clamped_free_root(j: usize) -> f64 {
    let mut x = (2 * j - 1) as f64 * std::f64::consts::FRAC_PI_2;
    for _ in 0..50 {
        let f = x.cos() + 1.0 / x.cosh();
        let df = -x.sin() - x.tanh() / x.cosh();
        x -= f / df;
    }
    x
}

#[test]
fn cantilever_tip_deflection_is_euler_bernoulli_within_the_truncation_bound() {
    // Reference: Euler-Bernoulli cantilever under its weight, δ = ρA g L⁴/(8EI) (Timoshenko & Gere,
    // Mechanics of Materials, table of cantilever deflections). The clamp's roll ζ = 15° splits gravity
    // (−z in the world) into g_y = −g sin ζ on w (E·I_z) and g_z = −g cos ζ on v (E·I_y).
    // Truncation: the modal series of the static tip deflection under a uniform load alternates in sign
    // with decreasing terms (clamped-free modes, measured: relative error +1.3e-2, −9.1e-4, +1.6e-4,
    // −4.2e-5 for 1..4 modes), so by Leibniz's bound the error of n modes is at most the first omitted
    // term |δ_{n+1} − δ_n|; the test checks that bound for n = 2 (the shipped rig), 4 and 8.
    let g = 9.81;
    let closed = [
        -g * ZETA.sin() * RHO_A * L.powi(4) / (8.0 * EI_Z),
        -g * ZETA.cos() * RHO_A * L.powi(4) / (8.0 * EI_Y),
    ];
    for n in [2, 4, 8] {
        let (d, next) = (
            equilibrium_tip(&rig(n, 0.0)),
            equilibrium_tip(&rig(n + 1, 0.0)),
        );
        for k in 0..2 {
            let (err, bound) = ((d[k] - closed[k]).abs(), (next[k] - d[k]).abs());
            eprintln!(
                "{n} modes, {}: δ = {:.6e} m, closed form {:.6e} m, relative error {:.2e}, bound {:.2e}",
                ["w", "v"][k],
                d[k],
                closed[k],
                err / closed[k].abs(),
                bound / closed[k].abs()
            );
            assert!(err <= bound, "{n} modes, plane {k}: {err:e} > {bound:e}");
        }
    }
}

#[test]
fn tip_payload_adds_the_point_load_deflection_within_the_truncation_bound() {
    // Reference: δ = ρA g L⁴/(8EI) + m_p g L³/(3EI) (Euler-Bernoulli, superposition of the uniform load
    // and the tip load; Timoshenko & Gere). Truncation: the uniform part's error is below its first omitted
    // term (Leibniz, as above); the tip load's modal series P Σ φ_j(L)²/k_j has the positive terms
    // (PL³/3EI)·12/λ_j⁴ (φ_j(L)² = 1, k_j = EI γ_j⁴ L/4 for the normalisation ∫φ² = L/4 of flexlink's basis),
    // so its error is the tail Σ_{j>n} 12/λ_j⁴ of that series (summed here to j = 2000, λ_j from
    // 1 + cos λ cosh λ = 0). The payload is 50 g, a point mass (negligible rotary inertia).
    let (g, mp, n) = (9.81, 0.05, 8);
    let tail: f64 = (n + 1..=2000)
        .map(|j| 12.0 / clamped_free_root(j).powi(4))
        .sum();
    let d = equilibrium_tip(&rig(n, mp));
    let (dn, dn1) = (
        equilibrium_tip(&rig(n, 0.0)),
        equilibrium_tip(&rig(n + 1, 0.0)),
    );
    for (k, (ei, gk)) in [(EI_Z, -g * ZETA.sin()), (EI_Y, -g * ZETA.cos())]
        .into_iter()
        .enumerate()
    {
        let point = gk * mp * L.powi(3) / (3.0 * ei);
        let closed = gk * RHO_A * L.powi(4) / (8.0 * ei) + point;
        let bound = (dn1[k] - dn[k]).abs() + point.abs() * tail;
        let err = (d[k] - closed).abs();
        eprintln!(
            "{n} modes + {mp} kg payload, {}: δ = {:.6e} m, closed form {closed:.6e} m, relative error \
             {:.2e}, bound {:.2e}",
            ["w", "v"][k],
            d[k],
            err / closed.abs(),
            bound / closed.abs()
        );
        assert!(err <= bound, "plane {k}: {err:e} > {bound:e}");
    }
}

#[test]
fn newton_converges_quadratically_to_a_round_off_residual() {
    // Reference: Newton's method with the exact Jacobian converges quadratically near a regular root,
    // ‖Δ_{k+1}‖ ≤ C‖Δ_k‖² (Dennis & Schnabel, Numerical Methods for Unconstrained Optimization and
    // Nonlinear Equations, thm. 5.2.1). The elbow arm's balance is nonlinear in η (the forearm hangs on the
    // upper arm's deflected, rotated tip, docs/model.md §6); with E = 1 GPa its upper arm sags ~17 % of its
    // length, so several steps are above round-off. Quadratic: C_k = ‖Δ_{k+1}‖/‖Δ_k‖² stays within a
    // factor 4 while the steps fall by orders of magnitude (linear convergence would make C_k grow like
    // 1/‖Δ_k‖). The residual at the solution is round-off: ≤ 1e-13 of the initial gravity load ‖h_η(θ, 0)‖.
    for e in ["70e9", "1e9"] {
        let model = arm(e);
        let mut q = vec![0.0; model.nq()];
        q[1] = 0.3; // shoulder_pitch
        let eq = static_equilibrium(&model, &q, &EquilibriumOptions::default()).unwrap();
        let mut ws = chain::ChainWorkspace::<f64>::new(&model);
        let h0 = bias_forces(&model, &mut ws, &q, &vec![0.0; model.nq()]).amax();
        let c: Vec<f64> = eq
            .steps
            .windows(2)
            .filter(|s| s[1] > 1e-14)
            .map(|s| s[1] / (s[0] * s[0]))
            .collect();
        eprintln!(
            "E = {e} Pa: Newton steps ‖Δη‖∞ = {:?} m, C_k = {c:.3?} 1/m, residual {:.2e} N of a load {h0:.3} N",
            eq.steps, eq.residual
        );
        assert!(eq.steps.len() <= 6, "{} iterations", eq.steps.len());
        assert!(eq.residual <= 1e-13 * h0, "residual {:e}", eq.residual);
        let (lo, hi) = c
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!(hi <= 4.0 * lo, "C_k = {c:?}");
        if e == "1e9" {
            assert!(
                c.len() >= 2,
                "too few steps above round-off: {:?}",
                eq.steps
            );
        }
        // Joint coordinates are held.
        for b in model.bodies() {
            if let Some(j) = b.coordinate {
                assert_eq!(eq.q[j], q[j]);
            }
        }
    }
}

/// The largest change of any tip deflection over a run from its first sample (m).
fn tip_drift(run: &chain::Trajectory) -> f64 {
    let first = &run.tip_deflections[0];
    run.tip_deflections
        .iter()
        .flat_map(|d| {
            d.iter()
                .zip(first)
                .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_run_started_from_equilibrium_stays_at_rest_and_one_from_the_straight_beam_rings() {
    // Reference: an equilibrium is a fixed point of the state equations (q̇ = 0, q̈ = M⁻¹(τ − h(q, 0)) = 0),
    // so the free rig (DOP853, EXPRB43, RODAS4) (no input, its hub axis vertical so gravity has no moment about it) stays there; from
    // the undeflected beam the same rig oscillates about that equilibrium, reaching beyond it (its first w
    // mode has f = 1.14 Hz, so within 1 s the tip passes the equilibrium deflection δ_w).
    let robot = from_str(&text("paper_rig_roll15.urdf")).unwrap();
    let model = ChainModel::new(&robot, G).unwrap();
    let options = SimulationOptions::new(1.0)
        .method(Method::dop853(1e-10, 1e-12))
        .output(OutputTimes::Even(0.01));
    let mut sim = Simulation::new(&model);
    let still = sim
        .run(&options.clone().from_static_equilibrium(true))
        .unwrap();
    // RODAS4 and EXPRB43 are stable for the stiff modes at any step, so at a fixed point (nothing for the
    // error control to see) they cross the second in a step or two.
    for (label, m) in [
        ("EXPRB43", Method::exponential(1e-10, 1e-12)),
        ("RODAS4", Method::rodas(1e-10, 1e-12)),
    ] {
        let r = sim
            .run(&options.clone().method(m).from_static_equilibrium(true))
            .unwrap();
        let drift = tip_drift(&r);
        eprintln!(
            "{label} from equilibrium: {} steps, tip drift {drift:.2e} m",
            r.stats.accepted_steps
        );
        assert!(r.stats.accepted_steps <= 2, "{label}");
        assert!(drift <= 1e-12 * equilibrium_tip(&model)[0].abs(), "{label}");
    }
    let ringing = sim.run(&options).unwrap();
    let dw = equilibrium_tip(&model)[0].abs();
    let (d_still, d_ring) = (tip_drift(&still), tip_drift(&ringing));
    eprintln!(
        "from equilibrium: tip drift {d_still:.2e} m in {} steps ({} evaluations); from the straight beam: \
         {d_ring:.3e} m in {} steps (δ_w = {dw:.4e} m)",
        still.stats.accepted_steps, still.stats.evaluations, ringing.stats.accepted_steps
    );
    assert!(d_still <= 1e-12 * dw, "drift {d_still:e}");
    assert!(d_ring >= dw, "{d_ring:e} < {dw:e}");
    // DOP853 is explicit: even at rest its step stays within the stability bound of the stiffest mode
    // (f_v2 = 143.2 Hz, ω = 900 rad/s; measured 202 steps in 1 s), but no longer the accuracy bound of the
    // ringing (measured 1826 steps).
    assert!(still.stats.accepted_steps < ringing.stats.accepted_steps);
    // The run's first state is the equilibrium.
    assert!((still.tip_deflections[0][0][0].abs() - dw).abs() <= 1e-15);
}

#[test]
fn a_run_from_equilibrium_uses_the_prescribed_joints_at_t_0() {
    // Reference: the equilibrium is for the joint coordinates at t = 0 (SimulationOptions docs): with the
    // elbow arm's shoulder prescribed at a constant 0.3 rad (q0 says 0) and every other joint held at 0, the
    // first state's modal coordinates equal static_equilibrium at shoulder_pitch = 0.3, and, every joint
    // held, the arm stays at rest there.
    let robot = from_str(&text("elbow_roll_arm.urdf")).unwrap();
    let model = ChainModel::new(&robot, G).unwrap();
    let mut sim = Simulation::new(&model);
    for j in [
        "base_yaw",
        "shoulder_pitch",
        "elbow_pitch",
        "elbow_roll",
        "wrist_pitch",
    ] {
        let theta = if j == "shoulder_pitch" { 0.3 } else { 0.0 };
        sim.drive(j, Drive::Prescribed(Profile::constant(theta).unwrap()))
            .unwrap();
    }
    let run = sim
        .run(
            &SimulationOptions::new(1.0)
                .method(Method::dop853(1e-10, 1e-12))
                .output(OutputTimes::Even(0.1))
                .from_static_equilibrium(true),
        )
        .unwrap();
    let mut q = vec![0.0; model.nq()];
    q[1] = 0.3;
    let eq = static_equilibrium(&model, &q, &EquilibriumOptions::default()).unwrap();
    for c in 0..model.nq() {
        assert!(
            (run.q[0][c] - eq.q[c]).abs() <= 1e-15,
            "{}",
            model.coordinate_names()[c]
        );
    }
    let scale = tip(&model, &eq.q, "upper_arm")[1].abs();
    eprintln!(
        "elbow arm from equilibrium: drift {:.2e} m (tip deflection {scale:.3e} m), {} steps",
        tip_drift(&run),
        run.stats.accepted_steps
    );
    assert!(tip_drift(&run) <= 1e-12 * scale);
}

#[test]
fn non_finite_coordinates_are_named() {
    // Reference: the error contract (COMMON.md: errors name the place, never a silent NaN).
    let model = rig(2, 0.0);
    let mut q = vec![0.0; model.nq()];
    q[3] = f64::NAN;
    let e = static_equilibrium(&model, &q, &EquilibriumOptions::default()).unwrap_err();
    assert_eq!(
        e,
        StaticEquilibriumError::NonFinite {
            coordinate: "beam.v1".into(),
            quantity: "position"
        }
    );
    assert!(e.to_string().contains("`beam.v1`"), "{e}");
    // Through the simulator: the q0 of the run, wrapped.
    let mut sim = Simulation::new(&model);
    let mut q0 = vec![0.0; model.nq()];
    q0[0] = f64::INFINITY;
    let e = sim
        .run(
            &SimulationOptions::new(0.1)
                .initial_state(q0, vec![0.0; model.nq()])
                .from_static_equilibrium(true),
        )
        .unwrap_err();
    assert!(
        matches!(&e, SimulationError::StaticEquilibrium { source: StaticEquilibriumError::NonFinite { coordinate, .. } } if coordinate == "motor"),
        "{e:?}"
    );
    assert!(e.to_string().contains("`motor`"), "{e}");
}

#[test]
fn too_few_iterations_fail_with_the_worst_coordinate() {
    // Reference: the error contract. One Newton step cannot solve the elbow arm's nonlinear balance (its
    // second step is 7e-9 m, far above rtol·‖η‖ = 1e-13 m), so max_iterations = 1 fails, naming the
    // residual and the modal coordinate where it is largest.
    let model = arm("70e9");
    let mut q = vec![0.0; model.nq()];
    q[1] = 0.3;
    let options = EquilibriumOptions {
        max_iterations: 1,
        ..Default::default()
    };
    let e = static_equilibrium(&model, &q, &options).unwrap_err();
    let StaticEquilibriumError::NotConverged {
        iterations,
        residual,
        coordinate,
        ..
    } = &e
    else {
        panic!("{e:?}");
    };
    eprintln!("{e}");
    assert_eq!(*iterations, 1);
    assert!(*residual > 0.0);
    assert!(model.coordinate_names().contains(coordinate));
    assert!(
        coordinate.contains(".w") || coordinate.contains(".v"),
        "{coordinate}"
    );
    assert!(e.to_string().contains(&format!("`{coordinate}`")), "{e}");
}

#[test]
fn a_column_buckling_under_its_weight_has_no_stable_equilibrium() {
    // Reference: an upright cantilever buckles under its own weight when ρA g L³/EI > 7.837 (Greenhill
    // 1881; Timoshenko & Gere, Theory of Elastic Stability, §2.10). The rig's strip, 2.5 m long and standing
    // on its clamp (gravity along −x of the beam), has ρA g L³/(E·I_z) = 17.7: the stiffness of its w plane
    // is not positive definite at the straight shape, and the error names `beam.w1`. At 1.2 m (1.96) it
    // stands.
    let t = text("paper_rig_roll0.urdf");
    // The longer strip alone: its <inertial> (the 1.2 m strip's rigid limit) is dropped, so that the link
    // is the beam alone (docs/urdf-extension.md, "The standard <inertial> of a flexible link").
    let (head, rest) = t.split_once("<link name=\"beam\">").unwrap();
    let (_, tail) = rest.split_once("</inertial>").unwrap();
    let tall =
        format!("{head}<link name=\"beam\">{tail}").replace("length=\"1.2\"", "length=\"2.5\"");
    for (text, stands) in [(t.as_str(), true), (tall.as_str(), false)] {
        let model = ChainModel::new(&from_str(text).unwrap(), [-9.81, 0.0, 0.0]).unwrap();
        let r = static_equilibrium(
            &model,
            &vec![0.0; model.nq()],
            &EquilibriumOptions::default(),
        );
        match (r, stands) {
            (Ok(eq), true) => assert!(eq.q.iter().all(|v| v.abs() < 1e-12), "{:?}", eq.q),
            (Err(e), false) => {
                eprintln!("{e}");
                assert!(
                    matches!(&e, StaticEquilibriumError::NotPositiveDefinite { coordinate, pivot, .. }
                        if coordinate == "beam.w1" && *pivot < 0.0),
                    "{e:?}"
                );
                assert!(e.to_string().contains("`beam.w1`"), "{e}");
            }
            (r, _) => panic!("{r:?}"),
        }
    }
}
