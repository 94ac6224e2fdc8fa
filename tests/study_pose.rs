//! A joint's start position as a study parameter (`q:JOINT`): parsed and checked against the robot, the
//! start pose of a maneuver (a prescribed joint's profile taken from it, any other joint starting there)
//! and the held pose of the modal metrics, each against a closed form or a symmetry.

use flexrobot::chain::{self, ModeMethod, ModeOptions, OperatingPoint, ParameterKind, Profile};
use flexrobot::study::{
    Design, EndPoint, Maneuver, ManeuverDrive, Metric, Parameter, Quantity, Sampling, StudyError,
};
use std::f64::consts::FRAC_PI_2;
use testkit::robots::robot_text;

/// A hub on a horizontal (y) axis carrying one beam along x: at q the beam points along
/// (cos q, 0, −sin q), so gravity −z loads it across with g cos q and along with g sin q.
fn pitched_beam(e: f64, i_y: f64, zeta: f64) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="pitched" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="pitch" type="revolute">
    <parent link="base"/><child link="hub"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <link name="hub">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="clamp" type="fixed">
    <parent link="hub"/><child link="beam"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="beam">
    <flex:beam length="0.5" modes="6" basis="clamped-free">
      <flex:material youngs_modulus="{e}" density="2700"/>
      <flex:section area="1e-4" i_y="{i_y}" i_z="{i_y}"/>
      <flex:damping w="{zeta}" v="{zeta}"/>
    </flex:beam>
  </link>
</robot>"#
    )
}

fn metric(name: &str) -> Metric {
    Metric::parse(name).expect("a metric name")
}

fn prescribed(joint: &str, spec: &str) -> (String, ManeuverDrive) {
    (
        joint.into(),
        ManeuverDrive::Prescribed(spec.parse::<Profile>().expect("a valid profile")),
    )
}

#[test]
fn joint_positions_parse_and_are_checked_against_the_robot() {
    let p = Parameter::parse("q:elbow_roll=0:1.5").unwrap();
    assert_eq!(p.kind, Quantity::JointPosition);
    assert_eq!(p.target.as_deref(), Some("elbow_roll"));
    assert_eq!(p.range, 0.0..1.5);
    assert_eq!(p.to_string(), "q:elbow_roll");
    assert_eq!(Parameter::parse("q@elbow_roll=0:1.5").unwrap(), p);
    // A joint angle may lie outside [−π, π] (a turn and a half), unlike a mounting angle.
    assert!(Parameter::parse("q:base_yaw=-4:4").is_ok());
    assert!(matches!(
        Parameter::parse("q:base_yaw=1:0"),
        Err(StudyError::Range { .. })
    ));
    // `q` names no file attribute: the other names still parse as before.
    assert_eq!(
        Parameter::parse("thickness@beam=0.001:0.002").unwrap().kind,
        Quantity::File(ParameterKind::Thickness)
    );

    let source = robot_text("elbow_roll_arm.urdf");
    let m = Maneuver::new(0.1, vec![prescribed("base_yaw", "const:0")]);
    let design = |spec: &str| {
        Design::new(
            &source,
            "elbow_roll_arm.urdf",
            &[Parameter::parse(spec).unwrap()],
            m.clone(),
            &[metric("f1")],
            EndPoint::Last,
        )
    };
    for (spec, says) in [
        ("q=0:1", "name the joint: q:JOINT"),
        (
            "q:elbow_rol=0:1",
            "no moving joint `elbow_rol` (did you mean `elbow_roll`",
        ),
        ("q:fore_clamp=0:1", "no moving joint `fore_clamp`"),
    ] {
        match design(spec) {
            Err(e @ StudyError::Target { .. }) => {
                assert!(e.to_string().contains(says), "{spec}: {e}");
            }
            other => panic!("{spec}: {other:?}"),
        }
    }
    let d = design("q:elbow_roll=0:1").unwrap();
    assert_eq!(d.parameter_labels(), ["q:elbow_roll"]);
}

/// A beam held at pitch q sags across its axis by the uniformly loaded cantilever's
/// ρA g cos q L⁴/(8EI). The joint is prescribed `const:0`, so the swept start position is the whole
/// pose: the profile is taken from it. The run starts in static equilibrium, so the error stays at the
/// sag. The beam is stiff (EI = 1.4e4 N·m², sag 1.5 µm), so the axial load g sin q changes the bending
/// stiffness by O(ρA g L³/EI) ≈ 2e-5 · O(0.1) and the foreshortening is O(sag/L) ≈ 3e-6 of the sag; six
/// clamped-free shapes represent the uniform load to about 6e-6 of it.
#[test]
fn a_prescribed_joint_is_moved_to_its_start_position() {
    let (e, i_y, l, rho_a, g): (f64, f64, f64, f64, f64) = (70e9, 2e-7, 0.5, 2700.0 * 1e-4, 9.81);
    let mut m = Maneuver::new(0.2, vec![prescribed("pitch", "const:0")]);
    m.gravity = [0.0, 0.0, -g];
    m.from_equilibrium = true;
    m.samples = 20;
    let design = Design::new(
        &pitched_beam(e, i_y, 0.3),
        "pitched",
        &[Parameter::parse("q:pitch=-1.2:1.2").unwrap()],
        m,
        &[metric("residual_error"), metric("residual_error_z")],
        EndPoint::Last,
    )
    .unwrap();
    let r = design
        .sweep(&Sampling::Grid { per_axis: 5 }, &|_, _| {})
        .unwrap();
    let sag = rho_a * g * l.powi(4) / (8.0 * e * i_y);
    for s in &r.samples {
        let q = s.values[0];
        let v = s.outcome.as_ref().unwrap();
        let expected = sag * q.cos();
        assert!(
            (v[0] - expected).abs() < 2e-5 * sag,
            "q = {q}: error {} against {expected}",
            v[0]
        );
        // Across the beam at pitch q: the vertical part is cos q of it.
        assert!(
            (v[1] - expected * q.cos()).abs() < 2e-5 * sag,
            "q = {q}: vertical error {} against {}",
            v[1],
            expected * q.cos()
        );
    }
}

/// A joint the maneuver leaves free starts at its swept position, at rest. Hanging straight down
/// (q = π/2) the beam is an undisturbed pendulum in equilibrium: it neither swings nor bends, so its
/// end-point error stays at the round-off of the start. Started horizontal (q = 0) it swings and bends.
#[test]
fn a_free_joint_starts_at_its_start_position() {
    let mut m = Maneuver::new(0.3, Vec::new());
    m.gravity = [0.0, 0.0, -9.81];
    m.samples = 30;
    let design = Design::new(
        &pitched_beam(70e9, 2e-9, 0.0),
        "pitched",
        &[Parameter::parse("q:pitch=0:1.5707963267948966").unwrap()],
        m,
        &[metric("peak_error")],
        EndPoint::Last,
    )
    .unwrap();
    let hanging = design.evaluate(&[FRAC_PI_2]).unwrap()[0];
    let horizontal = design.evaluate(&[0.0]).unwrap()[0];
    assert!(hanging < 1e-12, "hanging: {hanging}");
    assert!(horizontal > 1e-4, "horizontal: {horizontal}");
}

/// The modal metrics hold the swept joint at its position. With gravity off, turning the whole arm
/// about the vertical base axis is a symmetry, so the frequencies do not depend on q:base_yaw. With the
/// elbow and wrist pitch joints free, the elbow roll turns the forearm's bending planes against those
/// joints' axes, so the frequencies do depend on q:elbow_roll, and each equals the modal analysis of the
/// arm at that pose with that joint held.
#[test]
fn modal_metrics_hold_the_joint_at_its_position() {
    let source = robot_text("elbow_roll_arm.urdf");
    let m = Maneuver::new(0.1, vec![prescribed("shoulder_pitch", "const:0.3")]);
    let study = |spec: &str| {
        Design::new(
            &source,
            "elbow_roll_arm.urdf",
            &[Parameter::parse(spec).unwrap()],
            m.clone(),
            &[metric("f1"), metric("f2"), metric("f3")],
            EndPoint::Last,
        )
        .unwrap()
    };
    let yaw = study("q:base_yaw=0:2");
    let at0 = yaw.evaluate(&[0.0]).unwrap();
    let at2 = yaw.evaluate(&[2.0]).unwrap();
    for k in 0..3 {
        assert!(
            (at0[k] - at2[k]).abs() < 1e-9 * at0[k],
            "f{}: {} against {}",
            k + 1,
            at0[k],
            at2[k]
        );
    }

    let roll = study("q:elbow_roll=0:1.5");
    let f = roll.evaluate(&[1.2]).unwrap();
    let f0 = roll.evaluate(&[0.0]).unwrap();
    assert!(
        (f[0] - f0[0]).abs() > 1e-3 * f0[0],
        "f1 at roll 1.2: {} and at 0: {}",
        f[0],
        f0[0]
    );
    let robot = chain::from_str(&source).unwrap();
    let model = chain::ChainModel::new(&robot, [0.0; 3]).unwrap();
    let pose = OperatingPoint::rest(&model)
        .with_coordinate(&model, "shoulder_pitch", 0.3, 0.0)
        .unwrap()
        .with_coordinate(&model, "elbow_roll", 1.2, 0.0)
        .unwrap();
    let options = ModeOptions {
        operating_point: Some(pose),
        spin: Vec::new(),
        free: vec![
            "base_yaw".into(),
            "elbow_pitch".into(),
            "wrist_pitch".into(),
        ],
        method: ModeMethod::Symmetric,
    };
    let reference: Vec<f64> = chain::modal_analysis(&model, &options)
        .unwrap()
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.frequency_hz)
        .take(3)
        .collect();
    for k in 0..3 {
        assert!(
            (f[k] - reference[k]).abs() < 1e-12 * reference[k],
            "f{}: {} against {}",
            k + 1,
            f[k],
            reference[k]
        );
    }
}
