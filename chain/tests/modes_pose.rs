//! Modal analysis away from rest: the linearization is taken at the pose of
//! [`ModeOptions::operating_point`], with the mass matrix M(q) and the gravity stiffness ∂h/∂q of that
//! pose. Checked against closed forms: a rigid double pendulum (free shoulder, held elbow), a uniform beam
//! whose axial weight stiffens or softens it as it is pitched, and a pose change about the vertical axis
//! that leaves every frequency alone.

use chain::{ChainModel, ModeGroup, ModeOptions, OperatingPoint, RobotDescription, modal_analysis};
use flexlink::Plane;
use std::f64::consts::{FRAC_PI_2, TAU};

const G: f64 = 9.81;

/// Two rigid links hanging along −z from joints about y: the shoulder at the origin, the elbow `l1`
/// below it; link 1's centre of mass `a` below the shoulder, link 2's `b` below the elbow.
fn double_pendulum(m1: f64, a: f64, l1: f64, m2: f64, b: f64, iyy: f64) -> RobotDescription {
    let inertial = |m: f64, z: f64| {
        format!(
            r#"<inertial><origin xyz="0 0 {z}"/><mass value="{m}"/><inertia ixx="{iyy}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{iyy}"/></inertial>"#
        )
    };
    chain::from_str(&format!(
        r#"<?xml version="1.0"?>
<robot name="double_pendulum">
  <link name="base"/>
  <link name="upper">{}</link>
  <link name="lower">{}</link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 {}"/><axis xyz="0 1 0"/>
  </joint>
</robot>"#,
        inertial(m1, -a),
        inertial(m2, -b),
        -l1
    ))
    .unwrap()
}

#[test]
fn free_shoulder_with_held_elbow_has_the_closed_form_frequency_at_every_pose() {
    // Reference (Lagrange, one degree of freedom θ with the elbow held at β): V = −g[m1 a cos θ +
    // m2 (l1 cos θ + b cos(θ + β))], so K = ∂²V/∂θ² = g[m1 a cos θ + m2 (l1 cos θ + b cos(θ + β))];
    // the inertia about the shoulder I = 2 iyy + m1 a² + m2 (l1² + b² + 2 l1 b cos β) depends on the held
    // elbow angle. ω² = K/I; and the operating point's acceleration θ̈₀ = −g[m1 a sin θ + m2 (l1 sin θ +
    // b sin(θ + β))]/I is its distance from equilibrium.
    let (m1, a, l1, m2, b, iyy) = (1.3, 0.2, 0.5, 0.7, 0.35, 1e-3);
    let model = ChainModel::new(&double_pendulum(m1, a, l1, m2, b, iyy), [0.0, 0.0, -G]).unwrap();
    for (theta, beta) in [(0.0, 0.0), (0.4, 0.0), (0.0, 0.9), (0.3, -0.7), (0.9, 1.3)] {
        let op = OperatingPoint::rest(&model)
            .with_coordinate(&model, "shoulder", theta, 0.0)
            .unwrap()
            .with_coordinate(&model, "elbow", beta, 0.0)
            .unwrap();
        let options = ModeOptions {
            operating_point: Some(op),
            free: vec!["shoulder".into()],
            ..ModeOptions::default()
        };
        let modes = modal_analysis(&model, &options).unwrap();
        let k = G * (m1 * a * theta.cos() + m2 * (l1 * theta.cos() + b * (theta + beta).cos()));
        let inertia = 2.0 * iyy + m1 * a * a + m2 * (l1 * l1 + b * b + 2.0 * l1 * b * beta.cos());
        let want = (k / inertia).sqrt() / TAU;
        assert_eq!(modes.modes.len(), 1);
        let got = modes.modes[0].frequency_hz;
        assert!(
            (got - want).abs() <= 1e-10 * want,
            "θ = {theta}, β = {beta}: {got} Hz, closed form {want} Hz"
        );
        let acc = -G * (m1 * a * theta.sin() + m2 * (l1 * theta.sin() + b * (theta + beta).sin()))
            / inertia;
        let (state, distance) = modes.equilibrium_distance().unwrap();
        assert!(
            (distance - acc.abs()).abs() <= 1e-10 * G,
            "θ = {theta}, β = {beta}: |ẋ₀| = {distance}, closed form {}",
            acc.abs()
        );
        if distance > 0.0 {
            assert_eq!(state, "qd:shoulder");
        }
    }
}

/// A uniform beam (EI = ρA = L = 1, one clamped-free mode per plane) on a held joint about `axis`.
fn pitched_beam(axis: &str) -> RobotDescription {
    chain::from_str(&testkit::fixtures::unit_beam_on_hub(
        "pitched_beam",
        "pitch",
        axis,
        1.0,
        1,
    ))
    .unwrap()
}

/// ω² (rad²/s²) of the mode living in `plane` at the held pitch angle `theta`, gravity `g` along −z.
fn omega_sq(robot: &RobotDescription, g: f64, theta: f64, plane: Plane) -> f64 {
    let model = ChainModel::new(robot, [0.0, 0.0, -g]).unwrap();
    let op = OperatingPoint::rest(&model)
        .with_coordinate(&model, "pitch", theta, 0.0)
        .unwrap();
    let options = ModeOptions {
        operating_point: Some(op),
        ..ModeOptions::default()
    };
    let modes = modal_analysis(&model, &options).unwrap();
    let m = modes
        .modes
        .iter()
        .find(|m| matches!(m.dominant().0, ModeGroup::Link { plane: p, .. } if *p == plane))
        .unwrap();
    (m.frequency_hz * TAU).powi(2)
}

/// ∫₀¹ (1 − x) φ'(x)² dx / ∫₀¹ φ(x)² dx for the first clamped-free eigenfunction φ (β = 1.875104069,
/// σ = (cosh β + cos β)/(sinh β + sin β)), by composite Simpson on 4000 intervals.
fn axial_weight_ratio() -> f64 {
    let beta = 1.875_104_068_711_961_f64;
    let sigma = (beta.cosh() + beta.cos()) / (beta.sinh() + beta.sin());
    let phi = |x: f64| {
        let y = beta * x;
        y.cosh() - y.cos() - sigma * (y.sinh() - y.sin())
    };
    let dphi = |x: f64| {
        let y = beta * x;
        beta * (y.sinh() + y.sin() - sigma * (y.cosh() - y.cos()))
    };
    let simpson = |f: &dyn Fn(f64) -> f64| {
        let n = 4000;
        let h = 1.0 / n as f64;
        (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * f(i as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    simpson(&|x| (1.0 - x) * dphi(x).powi(2)) / simpson(&|x| phi(x).powi(2))
}

#[test]
fn a_pitched_beam_is_stiffened_or_softened_by_its_axial_weight() {
    // Reference (Rayleigh-Ritz with the exact clamped-free mode, docs/model.md §6): a joint about y at
    // angle θ turns the beam axis to (cos θ, 0, −sin θ), so gravity (0, 0, −g) has the axial component
    // g_x = g sin θ and the axial force N(x) = ρA g sin θ (L − x). The geometric stiffness ∫ N φ'² adds,
    // in units EI = ρA = L = 1, ω² = β⁴ + g sin θ ∫(1 − x) φ'² / ∫ φ² (β⁴ = 12.3624): hanging (θ = π/2)
    // stiffens, standing (θ = −π/2) softens. The w plane (along the link's y, horizontal at every θ)
    // carries no transverse weight.
    let robot = pitched_beam("0 1 0");
    let g = 1.0;
    let beta4 = 1.875_104_068_711_961_f64.powi(4);
    let ratio = axial_weight_ratio();
    for theta in [-FRAC_PI_2, -0.5, 0.0, 0.7, FRAC_PI_2] {
        let got = omega_sq(&robot, g, theta, Plane::W);
        let want = beta4 + g * theta.sin() * ratio;
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "θ = {theta}: ω² = {got}, closed form {want}"
        );
    }
}

#[test]
fn a_pose_change_about_the_vertical_leaves_the_frequencies_alone() {
    // Reference (symmetry): gravity along −z is invariant under a rotation about z, so turning the held
    // joint about the vertical changes no frequency of either plane, gravity on.
    let robot = pitched_beam("0 0 1");
    for plane in [Plane::W, Plane::V] {
        let at_rest = omega_sq(&robot, G, 0.0, plane);
        for theta in [0.8, 2.5, -1.9] {
            let turned = omega_sq(&robot, G, theta, plane);
            assert!(
                (turned - at_rest).abs() <= 1e-12 * at_rest,
                "{plane:?}, θ = {theta}: ω² = {turned} against {at_rest} at rest"
            );
        }
    }
}
