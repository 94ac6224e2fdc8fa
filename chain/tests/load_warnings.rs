//! Loading existing URDF files (`docs/urdf-extension.md`, "Loading existing URDF files"): each class of
//! warning and of refusal on a minimal file, with the typed value, the line and the rule's repair; strict
//! loading; and the joint-dynamics switch.
//!
//! References: a rigid body's inertia is physical iff its principal moments are non-negative and meet the
//! triangle inequality (I = tr(Σ)·1 − Σ with Σ = ∫ r rᵀ dm ⪰ 0); the URDF specification's list of elements;
//! URDF's `<dynamics damping>` as viscous joint friction τ = b·q̇ (so for one revolute joint about the
//! vertical with no gravity torque, the torque at q̈ = 0 is exactly b·q̇).

mod load_errors_support;

use chain::{
    AttachmentProblem, ChainModel, ChainWorkspace, InertiaRepair, LoadError, LoadOptions,
    LoadWarning, from_file_with, from_str, from_str_with, inverse_dynamics,
};
use load_errors_support::{assert_line, assert_names, line_of};

/// One rigid link `arm` with `inertia` (the attributes of `<inertia>`) and `mass`, on a revolute joint about z.
fn arm(mass: &str, inertia: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="{mass}"/>
      <inertia {inertia}/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
"#
    )
}

/// One flexible link `beam` (1 m of a 40 × 2 mm aluminium strip, ρAL = 0.216 kg) on a hub about z, with
/// `inertial` (its `<inertial>` element with indentation and newline, or empty) before its `<flex:beam>`.
fn beam(inertial: &str) -> String {
    format!(
        r#"<robot name="beam" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="beam">
{inertial}    <flex:beam length="1" modes="1">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.04"/>
    </flex:beam>
  </link>
  <joint name="hub" type="continuous">
    <parent link="base"/>
    <child link="beam"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
"#
    )
}

fn strict() -> LoadOptions {
    LoadOptions::default().strict(true)
}

#[test]
fn semidefinite_placeholder_inertia_is_kept_with_a_warning() {
    // All six entries 1e-6: the matrix 1e-6·(1 1ᵀ) has principal moments 3e-6, 0, 0 (positive semidefinite).
    let text = arm(
        "1",
        r#"ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6""#,
    );
    let line = line_of(&text, "<inertia ");
    let robot = from_str(&text).unwrap();
    let [w] = robot.warnings() else {
        panic!("one warning: {:?}", robot.warnings())
    };
    assert!(
        matches!(w, LoadWarning::NonPhysicalInertia { link, repair: InertiaRepair::Kept, line: l, .. }
            if link == "arm" && *l == line),
        "{w:?}"
    );
    let msg = w.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["link `arm`", "not positive definite", "kept as written"],
    );
    assert_eq!(
        robot
            .link("arm")
            .unwrap()
            .inertial
            .as_ref()
            .unwrap()
            .inertia,
        [1e-6; 6]
    );
}

#[test]
fn triangle_breaking_inertia_is_kept_with_a_warning() {
    // 1 + 1 < 3: positive definite, but no rigid body has these principal moments.
    let text = arm("1", r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3""#);
    let robot = from_str(&text).unwrap();
    let [w] = robot.warnings() else {
        panic!("{:?}", robot.warnings())
    };
    assert!(
        matches!(w, LoadWarning::NonPhysicalInertia { reason, repair: InertiaRepair::Kept, .. }
            if reason.contains("triangle inequality")),
        "{w:?}"
    );
    assert_line(&w.to_string(), line_of(&text, "<inertia "));
}

#[test]
fn indefinite_inertia_is_replaced_by_the_nearest_physical_one() {
    // diag(−1e-3, 2e-3, 2e-3): Σ = tr/2 − e = (2.5e-3, −0.5e-3, −0.5e-3) clips to (2.5e-3, 0, 0), so the
    // repaired tensor is diag(0, 2.5e-3, 2.5e-3), a thin rod along x (hand computation).
    let text = arm(
        "1",
        r#"ixx="-1e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="2e-3""#,
    );
    let robot = from_str(&text).unwrap();
    let [w] = robot.warnings() else {
        panic!("{:?}", robot.warnings())
    };
    let LoadWarning::NonPhysicalInertia {
        repair: InertiaRepair::Projected(t),
        line,
        ..
    } = w
    else {
        panic!("{w:?}")
    };
    assert_eq!(*line, line_of(&text, "<inertia "));
    let want = [0.0, 0.0, 0.0, 2.5e-3, 0.0, 2.5e-3];
    for (a, b) in t.iter().zip(&want) {
        assert!((a - b).abs() < 1e-18, "{t:?}");
    }
    assert_eq!(
        &robot
            .link("arm")
            .unwrap()
            .inertial
            .as_ref()
            .unwrap()
            .inertia,
        t
    );
    assert_names(
        &w.to_string(),
        &["replaced by the nearest physical inertia", "iyy=2.5"],
    );
}

#[test]
fn non_physical_inertia_is_an_error_when_strict() {
    let text = arm("1", r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3""#);
    let e = from_str_with(&text, &strict()).unwrap_err();
    assert!(
        matches!(&e, LoadError::Strict { warning: LoadWarning::NonPhysicalInertia { link, .. } } if link == "arm"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line_of(&text, "<inertia "));
    assert_names(
        &msg,
        &["link `arm`", "triangle inequality", "loading strictly"],
    );
}

#[test]
fn massless_body_with_rotary_inertia_is_kept_with_a_warning() {
    let text = arm(
        "0",
        r#"ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4""#,
    );
    let line = line_of(&text, "<inertia ");
    let robot = from_str(&text).unwrap();
    let [w] = robot.warnings() else {
        panic!("{:?}", robot.warnings())
    };
    assert!(
        matches!(w, LoadWarning::MasslessRotaryInertia { link, repair: InertiaRepair::Kept, line: l }
            if link == "arm" && *l == line),
        "{w:?}"
    );
    assert_names(&w.to_string(), &["massless body with rotary inertia"]);
    let e = from_str_with(&text, &strict()).unwrap_err();
    assert_line(&e.to_string(), line);
}

/// A flexible link's `<inertial>` is its rigid limit: what it leaves beside the beam (ρAL = 0.216 kg at
/// x = L/2) must be a rigid body, so a tensor that breaks the triangle inequality (1 + 1 < 3, which the beam's
/// own L²/12 part cannot mend) is an error, never a warning, and strict or not.
#[test]
fn non_physical_inertia_of_a_flexible_link_is_always_an_error() {
    let text = &beam(
        r#"    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/>
    </inertial>
"#,
    );
    let e = from_str(text).unwrap_err();
    assert!(
        matches!(&e, LoadError::Attachment { link, problem: AttachmentProblem::Triangle { .. }, .. }
            if link == "beam"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(text, "<inertia "));
}

/// A flexible link without `<inertial>` is the beam alone (the same model as with its rigid limit written
/// out: ρAL = 0.216 kg), with a warning on the `<link>` line, because a URDF tool that does not read the
/// extension sees the link as massless; strictly loaded, it is an error.
#[test]
fn flexible_link_without_inertial_is_the_beam_alone_with_a_warning() {
    let bare = &beam("");
    let robot = from_str(bare).unwrap();
    let line = line_of(bare, r#"<link name="beam">"#);
    assert!(
        matches!(robot.warnings(), [LoadWarning::FlexibleWithoutInertial { link, line: l }]
            if link == "beam" && *l == line),
        "{:?}",
        robot.warnings()
    );
    assert!(robot.warnings()[0].to_string().contains("massless"));
    assert!((robot.mass() - 2700.0 * 0.002 * 0.04).abs() < 1e-15);
    // With the rigid limit written out (ρAL at L/2, ρAL·L²/12 about y and z): no warning, the same mass.
    let written = beam(
        r#"    <inertial>
      <origin xyz="0.5 0 0"/>
      <mass value="0.216"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.018"/>
    </inertial>
"#,
    );
    let full = from_str(&written).unwrap();
    assert!(full.warnings().is_empty(), "{:?}", full.warnings());
    assert_eq!(full.link("beam").unwrap().inertial, None);
    let e = from_str_with(bare, &strict()).unwrap_err();
    assert!(matches!(&e, LoadError::Strict { .. }), "{e:?}");
    assert_line(&e.to_string(), line);
}

#[test]
fn elements_outside_urdf_are_ignored_with_one_warning_per_kind() {
    // A capsule geometry twice (outside the URDF specification's box, cylinder, sphere and mesh), and a
    // tool's own element inside a link with a capsule inside it (not read at all).
    let text = r#"<robot name="caps">
  <link name="a">
    <collision><geometry><capsule radius="0.1" length="0.5"/></geometry></collision>
    <collision><geometry><capsule radius="0.1" length="0.4"/></geometry></collision>
    <collision_checking><capsule name="c"/></collision_checking>
  </link>
</robot>
"#;
    let robot = from_str(text).unwrap();
    let w = robot.warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        matches!(&w[0], LoadWarning::NonStandardElement { element, parent, count: 2, line, .. }
            if element == "capsule" && parent == "geometry" && *line == 3),
        "{:?}",
        w[0]
    );
    assert!(
        matches!(&w[1], LoadWarning::NonStandardElement { element, count: 1, line: 5, .. }
            if element == "collision_checking"),
        "{:?}",
        w[1]
    );
    let msg = w[0].to_string();
    assert_line(&msg, 3);
    assert_names(
        &msg,
        &[
            "<capsule>",
            "link `a`",
            "not part of URDF",
            "2 such elements",
        ],
    );
    assert!(from_str_with(text, &strict()).is_err());
}

#[test]
fn robot_without_a_name_is_named_after_the_file() {
    let text = "<robot>\n  <link name=\"a\"/>\n</robot>\n";
    let robot = from_str(text).unwrap();
    assert_eq!(robot.name(), "robot");
    assert!(
        matches!(robot.warnings(), [LoadWarning::UnnamedRobot { name, line: 1 }] if name == "robot"),
        "{:?}",
        robot.warnings()
    );
    let path = std::env::temp_dir().join(format!("flexrobot-unnamed-{}.urdf", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let robot = from_file_with(&path, &LoadOptions::default());
    std::fs::remove_file(&path).unwrap();
    let robot = robot.unwrap();
    assert_eq!(
        robot.name(),
        format!("flexrobot-unnamed-{}", std::process::id())
    );
}

#[test]
fn robot_without_links_names_the_robot_line() {
    let text = "<?xml version=\"1.0\"?>\n<!-- a stub -->\n<robot>\n</robot>\n";
    let e = from_str(text).unwrap_err();
    assert!(
        matches!(&e, LoadError::MissingElement { child, line: 3, .. } if child == "link"),
        "{e:?}"
    );
}

#[test]
fn texture_without_a_file_is_accepted() {
    // URDF's <texture filename> is optional in practice (materials are for display); urdf-rs requires it.
    let text = r#"<robot name="t">
  <link name="a">
    <visual>
      <geometry><box size="1 1 1"/></geometry>
      <material name="m"><texture/><color rgba="0 0 0 1"/></material>
    </visual>
  </link>
</robot>
"#;
    let robot = from_str(text).unwrap();
    assert!(robot.warnings().is_empty(), "{:?}", robot.warnings());
}

#[test]
fn structural_errors_name_their_line() {
    // A mesh without its file: required by URDF.
    let text = r#"<robot name="m">
  <link name="a">
    <visual>
      <geometry><mesh/></geometry>
    </visual>
  </link>
</robot>
"#;
    let e = from_str(text).unwrap_err();
    let msg = e.to_string();
    assert_line(&msg, 4);
    assert_names(&msg, &["<mesh>", "link `a`", "`filename`"]);
    // A geometry no reader knows: urdf-rs's own error, placed on the element it names.
    let text = r#"<robot name="m">
  <link name="a">
    <visual>
      <geometry>
        <cone radius="1"/>
      </geometry>
    </visual>
  </link>
</robot>
"#;
    let e = from_str(text).unwrap_err();
    assert!(matches!(&e, LoadError::Urdf { line: 5, .. }), "{e:?}");
    assert_line(&e.to_string(), 5);
    // A <limit> without velocity (required by URDF and by urdf-rs).
    let text = arm("1", r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#)
        .replace(r#" velocity="2""#, "");
    let e = from_str(&text).unwrap_err();
    assert_line(&e.to_string(), line_of(&text, "<limit "));
    assert_names(
        &e.to_string(),
        &["<limit>", "joint `shoulder`", "`velocity`"],
    );
}

#[test]
fn joint_dynamics_off_ignores_damping_and_friction() {
    let damped = arm(
        "1",
        r#"ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3""#,
    )
    .replace(
        "<limit ",
        r#"<dynamics damping="0.5" friction="0.2"/>
    <limit "#,
    );
    let qd = 1.5;
    let tau = |options: &LoadOptions| {
        let robot = from_str_with(&damped, options).unwrap();
        let joint = robot.joint("shoulder").unwrap();
        let friction = (joint.viscous_friction, joint.coulomb_friction);
        // Gravity along the joint axis: it exerts no torque about it.
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let mut ws = ChainWorkspace::<f64>::new(&model);
        (
            inverse_dynamics(&model, &mut ws, &[0.3], &[qd], &[0.0])[0],
            friction,
        )
    };
    let (on, f_on) = tau(&LoadOptions::default());
    let (off, f_off) = tau(&LoadOptions::default().joint_dynamics(false));
    assert_eq!(f_on, (0.5, 0.2));
    assert_eq!(f_off, (0.0, 0.0));
    // At q̈ = 0 about a vertical axis the only torque is the viscous one, b·q̇ (the rigid body turning at a
    // constant rate about a fixed axis needs none).
    assert!((on - 0.5 * qd).abs() < 1e-15, "{on}");
    assert!(off.abs() < 1e-15, "{off}");
}
