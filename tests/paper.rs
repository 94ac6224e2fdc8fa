//! The paper's Experiments 1 and 2 (`flexrobot::paper`, `flexrobot paper`) against what the physics says
//! must happen (docs/model.md §5.6 "Expected results" and §8.5 and §8.16):
//!
//! * ζ_L = 0, p(0) = ṗ(0) = 0, no gravity: p ≡ 0 exactly (§8.5);
//! * ζ_L = 15°: the hub's acceleration drives p1 with −tan ζ_L times the drive of q1 (the mass matrix's
//!   couplings b c and −a c, §4), p1 is present with the size of its quasi-static response
//!   aα_1θ̈_b/ω_v1², and oscillates between the clamped f_v1 and the free-hub frequency;
//! * θ_e and q1 are almost unchanged: the in-plane drive scales by cos ζ_L;
//! * integral action: θ_e settles at the reference;
//! * the command writes every file, parseable and non-empty, and exits 2 on bad input.
//!
//! One study (2.5 s simulated per experiment) is shared by the tests.

#[cfg(feature = "cli")]
use assert_cmd::Command;
use flexrobot::paper::{RIG_ROLL15_URDF, Study, StudyParameters, hub_drive, out_of_plane_mode};
use std::sync::OnceLock;

/// Simulated time: the step settles in about 1.7 s; p1's oscillation is measured in the first 0.25 s.
const T_END: f64 = 2.5;

fn study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        Study::run(StudyParameters {
            t_end: T_END,
            ..StudyParameters::default()
        })
        .expect("the study runs")
    })
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[test]
fn out_of_plane_motion_is_exactly_zero_at_zero_roll() {
    // docs/model.md §8.5: with ζ_L = ζ_A = 0 and no gravity the p equations are homogeneous in (p, ṗ), so
    // p(0) = ṗ(0) = 0 keeps p ≡ 0.
    let run = &study().exp1;
    let [_, _, _, p1, p2] = run.coordinates;
    let tr = &run.trajectory;
    for c in [p1, p2] {
        let p = peak(&tr.q.iter().map(|q| q[c]).collect::<Vec<_>>());
        let pd = peak(&tr.qd.iter().map(|q| q[c]).collect::<Vec<_>>());
        assert!(
            p <= 1e-12 && pd <= 1e-12,
            "{}: |p| {p:e} m, |ṗ| {pd:e} m/s",
            tr.header.coordinate_names[c]
        );
    }
    assert_eq!(study().report.exp1.peak_p1, peak(&run.p[0]));
}

#[test]
fn the_hub_drives_p1_with_minus_tan_roll_relative_to_q1() {
    // docs/model.md §4.2: the θ column of M is b c on the q rows and −a c on the p rows (a = sin ζ_L,
    // b = cos ζ_L), so the hub-acceleration drive of p1 is −tan ζ_L times that of q1, at every instant.
    let s = study();
    let rig15 = flexrobot::chain::from_str(RIG_ROLL15_URDF).unwrap();
    let (fq, fp) = hub_drive(&rig15, &s.exp2).unwrap();
    let expected = -(15f64.to_radians().tan());
    let scale = peak(&fq);
    assert!(scale > 0.0);
    let mut checked = 0;
    for (q, p) in fq.iter().zip(&fp) {
        if q.abs() >= 1e-3 * scale {
            assert!((p / q - expected).abs() <= 1e-12, "{} vs {expected}", p / q);
            checked += 1;
        }
    }
    assert!(checked > s.exp2.t.len() / 2);
    assert!((s.report.drive_ratio - expected).abs() <= 1e-12);
    assert!((s.report.expected_drive_ratio - expected).abs() <= 1e-15);
}

#[test]
fn p1_is_present_at_15_degrees_with_its_quasi_static_size() {
    // docs/model.md §5.6: p1 ≈ −aα_1θ̈_b/ω_v1² quasi-statically (α_1 = −c_1/μ). The response to θ̈_b is that
    // static gain times a dynamic factor: at least ½ (the response lags but reaches the level of the
    // drive's largest value, which lasts longer than a period of f_v1), and at most 2 for a drive that
    // starts abruptly (the step response of an oscillator) plus the decaying ringing: 3.
    let s = study();
    let run = &s.exp2;
    let [theta, _, _, p1, _] = run.coordinates;
    let rig15 = flexrobot::chain::from_str(RIG_ROLL15_URDF).unwrap();
    let model = flexrobot::chain::ChainModel::new(&rig15, [0.0; 3]).unwrap();
    let mut ws = flexrobot::chain::ChainWorkspace::<f64>::new(&model);
    let m = flexrobot::chain::mass_matrix(&model, &mut ws, &vec![0.0; model.nq()]).clone();
    let k_v1 = {
        let link = model
            .bodies()
            .iter()
            .find_map(|b| b.flexible.as_ref())
            .unwrap();
        link.basis_frequencies(flexlink::Plane::V)[0].powi(2) * m[(p1, p1)]
    };
    let theta_dd = peak(
        &run.trajectory
            .qdd
            .iter()
            .map(|a| a[theta])
            .collect::<Vec<_>>(),
    );
    let quasi_static = m[(p1, theta)].abs() * theta_dd / k_v1;
    let p = s.report.exp2.peak_p1;
    assert!(
        (0.5 * quasi_static..=3.0 * quasi_static).contains(&p),
        "peak |p1| = {p:e} m, quasi-static {quasi_static:e} m"
    );
}

#[test]
fn p1_oscillates_between_the_clamped_and_the_free_hub_frequency() {
    // The p1 mode couples to the hub through −a c: with the hub held it is the clamped f_v1 = 22.85 Hz,
    // with the hub free and undamped the mass coupling raises it (25.4 Hz here); any hub damping puts it
    // in between. So the measured frequency must lie in [f_v1, f_free]; tolerance 1 % each side for the
    // measurement (5-7 half periods of 21 ms on 1 ms samples, linear interpolation, phase-free filters).
    let r = &study().report;
    let rig15 = flexrobot::chain::from_str(RIG_ROLL15_URDF).unwrap();
    let f_free = out_of_plane_mode(&rig15, None).unwrap().0;
    assert!((r.f_v1 - 22.85).abs() < 0.01, "f_v1 = {}", r.f_v1);
    assert!(f_free > r.f_v1 && (f_free - r.f_v1_free_hub).abs() < 1e-12);
    let f = r.p1_frequency.expect("p1 oscillates");
    assert!(
        f >= 0.99 * r.f_v1 && f <= 1.01 * f_free,
        "p1 at {f} Hz, outside [{}, {f_free}] Hz",
        r.f_v1
    );
    assert!(
        r.p1_window.1 - r.p1_window.0 >= 2.0 / r.f_v1,
        "window {:?}",
        r.p1_window
    );
    // Between samples the ZOH holds the voltage, so the hub carries the back-EMF damping (N k_t)²/R: the
    // linearized 15° rig then has its p1 mode at (f_held, ζ_held). The controller's own feedback at 23 Hz
    // comes on top; it is weak there (its model has no mode near 23 Hz, and half a sample of delay is 21°
    // of phase), so f within 2 % of f_held, and ζ within a factor 2 (damping added through the hub is not
    // monotonic: tripling the hub damping lowers ζ_held from 6 % to 3 %).
    let (f_held, zeta_held) = r.p1_mode_voltage_held;
    assert!(
        (f / f_held - 1.0).abs() <= 0.02,
        "p1 at {f} Hz vs {f_held} Hz"
    );
    let zeta = r.p1_damping.expect("a decaying oscillation");
    assert!(
        (0.5 * zeta_held..=2.0 * zeta_held).contains(&zeta),
        "ζ = {zeta} vs {zeta_held}"
    );
}

#[test]
fn end_point_angle_and_q1_are_almost_unchanged_at_15_degrees() {
    // Two first-order effects of the roll on the in-plane motion (docs/model.md §4.2, M's θ column b c and
    // −a c): the hub's drive of q scales by b = cos ζ_L (−3.4 %), and the in-plane inertial coupling of
    // the link to the hub, b²cᵀM_qq⁻¹c, drops by a² = sin² ζ_L (6.7 %; the rest, a²cᵀM_qq⁻¹c, couples to
    // p, whose mode lies 20 times above the loop's bandwidth and barely moves). Each changes the flexible
    // response by at most its own fraction of it, so |Δq1| ≤ (1 − b + a²) max|q1| and
    // |Δθ_e| ≤ (1 − b + a²) max|θ_e − θ_b| (the loop's reaction, Δθ_b, is part of that change).
    let s = study();
    let (e1, e2) = (&s.exp1, &s.exp2);
    let (a, b) = 15f64.to_radians().sin_cos();
    let bound = 1.0 - b + a * a;
    let flexible: Vec<f64> = e1
        .theta_e
        .iter()
        .zip(&e1.theta_b)
        .map(|(e, b)| e - b)
        .collect();
    let (dq, dte) = (s.report.q1_difference, s.report.theta_e_difference);
    assert!(
        dq <= bound * peak(&e1.q[0]),
        "Δq1 {dq:e} vs {:e}",
        bound * peak(&e1.q[0])
    );
    assert!(
        dte <= bound * peak(&flexible),
        "Δθ_e {dte:e} vs {:e}",
        bound * peak(&flexible)
    );
    // Relative to the move itself both are small: θ_e differs by under 2 % of the step.
    assert!(dte <= 0.02 * 0.3);
    // And the difference is there (the rolled link is a different plant).
    assert!(dq > 0.1 * (1.0 - b) * peak(&e1.q[0]) && e1.q[0] != e2.q[0]);
}

#[test]
fn the_step_settles_with_integral_action() {
    // Integral action on the measured θ_e: the loop's only equilibrium has θ_e = r, despite the Coulomb
    // friction and the motor inductance the design model lacks. Settled within 2 % before the end.
    let s = study();
    for f in [&s.report.exp1, &s.report.exp2] {
        assert!(
            f.settling_time < T_END - 0.3,
            "settling {}",
            f.settling_time
        );
        assert!((f.final_theta_e - 0.3).abs() <= 0.006);
        assert!(f.overshoot < 0.2 && f.peak_q1 > 1e-3);
    }
}

#[test]
fn the_nonlinear_loop_follows_the_linear_design_loop_at_zero_roll() {
    // The design model with the controller, iterated as the discrete linear loop x⁺ = Φx + Γu, against
    // the full nonlinear simulation at ζ_L = 0 at the sample instants. What the design leaves out bounds
    // the difference: the Coulomb friction, 0.05 N·m against hub torques of k_u·u ≈ 2.7 N·m (2 %); the
    // centrifugal softening of q, θ̇_b²/ω_w1² ≤ 0.6² / 51 (0.7 %); the motor's inductance, a lag of
    // L/R = 0.27 ms against T_s = 5 ms (a few ‰). Together ≤ 3 % of the step.
    use flexrobot::control::zoh;
    let s = study();
    let ts = s.parameters.sample_time;
    let (phi, gamma) = zoh(&s.design.a, &s.design.b, ts).unwrap();
    let c = s.sensors.measurement_matrix();
    let c_e = s.controller.integrated_output();
    let mut ctl = s.controller.clone();
    ctl.reset();
    let mut x = nalgebra::DVector::<f64>::zeros(6);
    let per_sample = (ts / s.parameters.output_interval).round() as usize;
    let mut worst = 0.0_f64;
    for k in 0..(T_END / ts) as usize {
        let nonlinear = s.exp1.theta_e[k * per_sample];
        worst = worst.max((nonlinear - (&c_e * &x)[0]).abs());
        let y = &c * &x;
        let u = ctl.step(&[0.3], y.as_slice()).unwrap()[0];
        x = &phi * &x + &gamma * u;
    }
    println!("max |θ_e nonlinear − θ_e linear| = {worst:e} rad");
    assert!(
        worst <= 0.03 * 0.3,
        "max |θ_e nonlinear − θ_e linear| = {worst:e} rad"
    );
    // The peak hub rate behind the centrifugal estimate.
    let rate = s
        .exp1
        .trajectory
        .qd
        .iter()
        .map(|qd| qd[s.exp1.coordinates[0]].abs())
        .fold(0.0, f64::max);
    println!("peak θ̇_b = {rate} rad/s");
    assert!(rate <= 0.6, "θ̇_b peaks at {rate} rad/s");
}

#[cfg(feature = "cli")]
fn flexrobot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
}

#[cfg(feature = "cli")]
#[test]
fn the_command_writes_every_file() {
    let dir = std::env::temp_dir().join(format!("flexrobot-paper-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = flexrobot()
        .args(["paper", "--t-end", "0.5", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("p1/q1 hub-drive ratio"));
    for name in Study::FILES {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert!(!bytes.is_empty(), "{name} is empty");
        if name.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name} is not a PNG");
        } else {
            let text = String::from_utf8(bytes).unwrap();
            let mut lines = text.lines();
            assert_eq!(lines.next(), Some("t,theta_b,theta_e,q1,q2,p1,p2,u,i"));
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
                .collect();
            assert_eq!(rows.len(), 501, "{name}: 0.5 s at 1 ms");
            assert!(
                rows.iter()
                    .all(|r| r.len() == 9 && r.iter().all(|v| v.is_finite()))
            );
            assert!((rows[500][0] - 0.5).abs() < 1e-12);
        }
    }
    // Nothing else is left behind (the staging directory is removed).
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), Study::FILES.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(feature = "cli")]
#[test]
fn the_command_refuses_bad_input_with_exit_2() {
    let file =
        std::env::temp_dir().join(format!("flexrobot-paper-test-{}.file", std::process::id()));
    std::fs::write(&file, "x").unwrap();
    let out = flexrobot()
        .args(["paper", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a directory"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    let _ = std::fs::remove_file(&file);
    let out = flexrobot()
        .args(["paper", "--t-end", "-1", "--out", "unused"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        flexrobot().args(["paper"]).output().unwrap().status.code(),
        Some(2)
    );
}
