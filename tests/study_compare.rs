//! `flexrobot::study::compare`: each column of the table against a closed form, and the shipped wrist
//! study's designs against what they are built to share.

use flexrobot::study::{Candidate, CompareOptions, Maneuver, ManeuverDrive, StudyError, compare};
use std::f64::consts::TAU;
use testkit::robots::robot_text;

/// A hub on a vertical axis carrying one horizontal beam (along x, hub offset `h`) and, when `payload` is
/// given, a point-like payload of that mass fixed at the tip.
fn one_link(e: f64, i_z: f64, i_y: f64, zeta: f64, payload: Option<f64>) -> String {
    let payload = payload.map_or(String::new(), |m| {
        format!(
            r#"
  <joint name="tip" type="fixed">
    <parent link="beam"/><child link="payload"/><origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{m}"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>"#
        )
    });
    format!(
        r#"<?xml version="1.0"?>
<robot name="one_link" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="hub_joint" type="revolute">
    <parent link="base"/><child link="hub"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
    <flex:actuator type="torque"/>
  </joint>
  <link name="hub">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="clamp" type="fixed">
    <parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
  <link name="beam">
    <flex:beam length="0.5" modes="6" basis="clamped-free">
      <flex:material youngs_modulus="{e}" density="2700"/>
      <flex:section area="1e-4" i_y="{i_y}" i_z="{i_z}"/>
      <flex:damping w="{zeta}" v="{zeta}"/>
    </flex:beam>
  </link>{payload}
</robot>"#
    )
}

fn candidate(name: &str, source: String) -> Candidate {
    Candidate {
        name: name.into(),
        source,
    }
}

fn drive(joint: &str, spec: &str) -> (String, ManeuverDrive) {
    (
        joint.into(),
        ManeuverDrive::Prescribed(spec.parse().expect("a valid profile")),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The peak driving torque of a stiff arm under a cycloidal move is the rigid body's: J θ̈_max with
/// θ̈_max = 2πA/T² (the cycloid A(τ − sin 2πτ/2π)) and J = J_hub + ρA[(h+L)³ − h³]/3 + m_p(h+L)² + J_p
/// (docs/model.md, the link's J_0). The beam is stiff enough (first mode near 500 Hz) that its
/// quasi-static deflection changes the torque by about (ω_move/ω_1)² ≈ 1e-6·O(1); the cycloid's jerk at
/// t = 0 rings the beam, and ζ = 0.5 damps that ringing out within a millisecond.
#[test]
fn peak_torque_of_a_stiff_arm_is_the_rigid_inertia_times_the_peak_acceleration() {
    let (a, t) = (1.0, 1.0);
    let mut m = Maneuver::new(0.5, vec![drive("hub_joint", "cycloidal:1,1")]);
    m.gravity = [0.0; 3];
    let source = one_link(7e12, 1e-8, 1e-8, 0.5, Some(0.2));
    let r = compare(
        &[candidate("stiff", source)],
        &m,
        &CompareOptions::default(),
    )
    .unwrap();
    let d = &r.designs[0];
    let (rho_a, h, l): (f64, f64, f64) = (2700.0 * 1e-4, 0.05, 0.5);
    let j = 0.01 + rho_a * ((h + l).powi(3) - h.powi(3)) / 3.0 + 0.2 * (h + l).powi(2) + 1e-6;
    let expected = j * TAU * a / (t * t);
    assert_eq!(d.peak_torques.len(), 1);
    assert_eq!(d.peak_torques[0].0, "hub_joint");
    // The peak lies at τ = 1/4, an output time (1000 samples over 2 s).
    assert!(
        rel(d.peak_torques[0].1, expected) < 1e-6,
        "{} against {expected}",
        d.peak_torques[0].1
    );
    // Masses: hub 1 kg, beam ρAL, payload 0.2 kg; everything turns with the hub.
    let total = 1.0 + rho_a * l + 0.2;
    assert!(rel(d.total_mass, total) < 1e-14);
    assert!(rel(d.moving_mass, total) < 1e-14);
}

/// A held, horizontal, heavily damped cantilever under gravity settles on its static sag, so the
/// residual vertical end-point error is ρAgL⁴/(8EI_y) (the uniformly loaded cantilever), and the horizontal
/// one is the foreshortening, second order in the sag.
#[test]
fn residual_vertical_error_of_a_held_cantilever_is_its_static_sag() {
    let (e, i_y, l, rho_a, g): (f64, f64, f64, f64, f64) = (70e9, 2e-9, 0.5, 2700.0 * 1e-4, 9.81);
    // First v mode: 3.516/(2π L²) √(EI/ρA) ≈ 3.2 Hz; ζ = 0.3 leaves e^(−2π·0.3·3.2·4) ≈ 4e-11 of the start
    // transient after 4 s.
    let mut m = Maneuver::new(8.0, vec![drive("hub_joint", "const:0")]);
    m.gravity = [0.0, 0.0, -g];
    m.residual_from = Some(4.0);
    let source = one_link(e, 8e-9, i_y, 0.3, None);
    let r = compare(&[candidate("sag", source)], &m, &CompareOptions::default()).unwrap();
    let d = &r.designs[0];
    let sag = rho_a * g * l.powi(4) / (8.0 * e * i_y);
    // Six clamped-free modes represent the uniform-load deflection to about 6e-6 of it.
    assert!(
        rel(d.residual_error.z, sag) < 2e-5,
        "{} against {sag}",
        d.residual_error.z
    );
    // The undamped first swing overshoots the static sag, at most by a factor 2 (a suddenly applied load).
    assert!(d.peak_error.z > sag && d.peak_error.z < 2.0 * sag);
    // Foreshortening of the sagged beam: |u(L)| = ½∫v'² ≈ (sag/L)²·L·O(1), far below the sag.
    assert!(d.residual_error.horizontal < 1e-2 * sag);
    assert_eq!(d.residual_error.y, 0.0);
}

/// The frequencies of a held, uniform cantilever are the clamped-free ones,
/// f = (γL)²/(2πL²)·√(EI/ρA) with γ₁L = 1.8751040687; with I_y = 4 I_z the first v mode is at twice the
/// first w mode, and the second w mode, at (4.6940911/1.8751041)² ≈ 6.27 times, comes after it.
#[test]
fn frequencies_of_a_held_cantilever_are_the_clamped_free_ones() {
    let (e, i_z, l, rho_a) = (70e9, 1e-8, 0.5, 2700.0 * 1e-4);
    let mut m = Maneuver::new(0.1, vec![drive("hub_joint", "const:0")]);
    m.gravity = [0.0; 3];
    let options = CompareOptions {
        frequencies: 3,
        ..CompareOptions::default()
    };
    let source = one_link(e, i_z, 4.0 * i_z, 0.01, None);
    let r = compare(&[candidate("cantilever", source)], &m, &options).unwrap();
    let f = &r.designs[0].frequencies_hz;
    let base = (e * i_z / rho_a).sqrt() / (TAU * l * l);
    let (g1, g2) = (1.875_104_068_711_961_f64, 4.694_091_132_974_175_f64);
    assert!(rel(f[0], g1 * g1 * base) < 1e-12, "{f:?}");
    assert!(rel(f[1], 2.0 * g1 * g1 * base) < 1e-12, "{f:?}");
    assert!(rel(f[2], g2 * g2 * base) < 1e-12, "{f:?}");
}

/// The shipped wrist study's designs share their links, motors and total mass (their files say so):
/// the elbow housing's 0.25 kg roll unit and the 0.1 kg flange move to the wrist, nothing else.
#[test]
fn the_wrist_designs_have_the_same_mass_and_differ_in_the_forearm_load() {
    let mut m = Maneuver::new(1.0, vec![drive("base_yaw", "cycloidal:1,0.5")]);
    m.gravity = [0.0; 3];
    let r = compare(
        &[
            candidate("conventional", robot_text("conventional_wrist_arm.urdf")),
            candidate("elbow roll", robot_text("elbow_roll_arm.urdf")),
        ],
        &m,
        &CompareOptions::default(),
    )
    .unwrap();
    let tubes = 2700.0 * (1.3430e-4 * 0.5 + 1.26e-4 * 0.45);
    let rigid = 0.9 + 0.3 + 0.7 + 0.1 + 0.3 + 0.5;
    for d in &r.designs {
        assert!(rel(d.total_mass, rigid + tubes) < 1e-12, "{}", d.name);
        // The pedestal is massless: every body moves.
        assert_eq!(d.moving_mass, d.total_mass);
        assert_eq!(d.driven, ["base_yaw"]);
    }
    // Less mass on the forearm's tip (0.8 kg against 1.15 kg): a stiffer-looking arm.
    let [conventional, elbow_roll] = [&r.designs[0], &r.designs[1]];
    assert!(elbow_roll.frequencies_hz[0] > conventional.frequencies_hz[0]);
    // A yaw move of an arm stretched out horizontally, gravity off, deflects only in the horizontal plane.
    for d in &r.designs {
        assert!(
            d.peak_error.z < 1e-9 * d.peak_error.horizontal,
            "{}",
            d.name
        );
    }
}

#[test]
fn a_joint_no_design_has_is_an_error_naming_it() {
    let m = Maneuver::new(1.0, vec![drive("base_yw", "cycloidal:1,0.5")]);
    let e = compare(
        &[candidate("elbow roll", robot_text("elbow_roll_arm.urdf"))],
        &m,
        &CompareOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, StudyError::NoDesignHas { .. }), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("`base_yw`") && text.contains("base_yaw"),
        "{text}"
    );
    let e = compare(&[], &m, &CompareOptions::default()).unwrap_err();
    assert!(matches!(e, StudyError::InvalidOption { .. }), "{e:?}");
}

/// A limit case of the elbow-roll study: with a forearm of round section (I_y = I_z) and a wrist whose
/// bodies are symmetric about the forearm's axis, turning the elbow roll joint is a symmetry of the arm,
/// so a yaw move gives the same horizontal end-point error at every roll angle (to the integration
/// tolerance); the shipped, rectangular forearm does not have that symmetry, and the roll angle matters.
#[test]
fn the_roll_angle_is_a_symmetry_of_an_axisymmetric_forearm() {
    let shipped = robot_text("elbow_roll_arm.urdf");
    let round = shipped
        .replace(
            r#"i_y="1.4067e-8" i_z="4.5495e-9""#,
            r#"i_y="1.4067e-8" i_z="1.4067e-8""#,
        )
        .replace(
            r#"ixx="1.09375e-4" ixy="0" ixz="0" iyy="9.375e-5" iyz="0" izz="1.09375e-4""#,
            r#"ixx="1.09375e-4" ixy="0" ixz="0" iyy="1.09375e-4" iyz="0" izz="1.09375e-4""#,
        );
    assert_ne!(round, shipped);
    let peak = |source: &str, roll: f64| {
        let mut m = Maneuver::new(
            1.0,
            vec![
                drive("base_yaw", "cycloidal:1,0.5"),
                drive("elbow_roll", &format!("const:{roll}")),
            ],
        );
        m.gravity = [0.0; 3];
        let r = compare(
            &[candidate("arm", source.into())],
            &m,
            &CompareOptions::default(),
        )
        .unwrap();
        r.designs[0].peak_error.horizontal
    };
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (a, b) = (peak(&round, 0.0), peak(&round, half_pi));
    assert!(rel(b, a) < 1e-8, "round forearm: {a} at 0, {b} at π/2");
    let (a, b) = (peak(&shipped, 0.0), peak(&shipped, half_pi));
    assert!(
        rel(b, a) > 0.05,
        "rectangular forearm: {a} at 0, {b} at π/2"
    );
}
