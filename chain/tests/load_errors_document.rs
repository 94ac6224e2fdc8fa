//! Load errors of the document as a whole: malformed XML, no `<robot>`, the flex namespace's version, and plain URDF.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::{LoadError, from_str};
use load_errors_support::*;

#[test]
fn the_inline_rig_is_valid() {
    let r = from_str(RIG).expect("the inline rig loads");
    let names: Vec<&str> = r
        .graph()
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"]);
}

#[test]
fn malformed_xml_names_line_and_column() {
    // An unquoted attribute value on line 3 (`<link name=base/>`): the parser stops at the `b`.
    let text = rig_with(r#"<link name="base"/>"#, "<link name=base/>");
    let e = load_err(&text);
    let LoadError::Xml {
        line,
        column,
        ref message,
    } = e
    else {
        panic!("expected LoadError::Xml, got {e:?}");
    };
    assert_eq!(line, 3);
    let col_of_b = text.lines().nth(2).unwrap().find("base").unwrap() as u32 + 1;
    assert_eq!(column, col_of_b, "column of the unquoted value");
    assert!(!message.is_empty());
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("line 3, column {col_of_b}: malformed XML")),
        "{msg}"
    );

    // An unclosed element: reported where the parser finds the mismatch, with a position.
    let text = rig_with(r#"<link name="base"/>"#, r#"<link name="base">"#);
    let e = load_err(&text);
    assert!(
        matches!(e, LoadError::Xml { line, column, .. } if line == line_of(&text, END) && column >= 1),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, END));

    // An empty file.
    assert!(matches!(load_err(""), LoadError::Xml { line: 1, .. }));
}

#[test]
fn missing_robot_element() {
    let text = rig_with("<robot name=\"rig\"", "<robat name=\"rig\"");
    let text = edit(&text, "</robot>", "</robat>");
    let e = load_err(&text);
    assert!(
        matches!(e, LoadError::MissingElement { ref child, line: 2, .. } if child == "robot"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, 2);
    assert_names(&msg, &["<robot>"]);

    // A `robot` in some other namespace is not URDF's <robot> either.
    let text = rig_with(
        "<robot name=\"rig\"",
        "<robot xmlns=\"http://example.com/x\" name=\"rig\"",
    );
    assert!(
        matches!(load_err(&text), LoadError::MissingElement { ref child, .. } if child == "robot")
    );
}

#[test]
fn wrong_namespace_version() {
    let text = rig_with("urn:flexrobot:urdf:1", "urn:flexrobot:urdf:2");
    let e = load_err(&text);
    // Reported at the declaration, on <robot>.
    let line = line_of(&text, "<robot");
    assert!(
        matches!(&e, LoadError::InvalidValue { value, expected, line: l, .. }
            if value == "urn:flexrobot:urdf:2" && expected.contains("urn:flexrobot:urdf:1") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["urn:flexrobot:urdf:2", "urn:flexrobot:urdf:1", "<robot>"],
    );
}

#[test]
fn plain_urdf_loads_as_a_rigid_robot() {
    // No extension at all; joints listed before some of their links; a branching tree.
    let text = r#"<?xml version="1.0"?>
<robot name="plain">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <axis xyz="2 0 0"/>
    <limit lower="0" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <link name="arm">
    <visual><geometry><box size="0.5 0.05 0.05"/></geometry></visual>
    <collision><geometry><box size="0.5 0.05 0.05"/></geometry></collision>
  </link>
  <link name="carriage"/>
  <joint name="weld" type="fixed">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
  <joint name="spin" type="continuous">
    <parent link="tool"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel"/>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="arm"><material>Gazebo/Blue</material></gazebo>
</robot>
"#;
    let r = from_str(text).expect("a plain URDF loads");
    assert_eq!(r.name(), "plain");
    assert_eq!(r.links().len(), 5);
    assert!(
        r.links()
            .iter()
            .all(|l| l.beam().is_none() && l.flexible().is_none())
    );
    assert!(r.sensors().is_empty());
    assert!(r.joints().iter().all(|j| j.actuator.is_none()));
    // Coordinates = the actuated joints, depth-first from the root with children in joint file order:
    // base -> arm (yaw) -> tool (weld, fixed) -> wheel (spin); then base -> carriage (slide).
    let names: Vec<&str> = r
        .graph()
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["yaw", "spin", "slide"]);
    assert!(
        r.graph()
            .coordinates()
            .iter()
            .all(|c| matches!(c.kind, chain::CoordinateKind::Joint { .. }))
    );
    assert_eq!(r.links()[r.graph().root()].name, "base");
    assert!((r.mass() - 2.0).abs() < 1e-15);
    let yaw = r.joint("yaw").unwrap();
    assert_eq!(yaw.limits, Some((-1.5, 1.5)));
    assert_eq!((yaw.viscous_friction, yaw.coulomb_friction), (0.1, 0.2));
    assert_eq!(
        r.joint("slide").unwrap().axis,
        [1.0, 0.0, 0.0],
        "the axis is normalised"
    );
    assert_eq!(r.joint("spin").unwrap().limits, None);
}
