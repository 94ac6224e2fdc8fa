//! The shared part of the `load_errors_*` tests: one test per class of load error, each checking the typed
//! variant (and its fields) and that the message names the place — the element, link or joint, attribute,
//! and the correct 1-based line (`line N`).
//!
//! Every case starts from one valid inline rig ([`RIG`]) and changes one thing; the expected line is computed
//! from the mutated text (the line of a marker string), so the tests do not depend on hand-counted lines.

#![allow(dead_code)] // each test file uses a part of the helpers

use chain::{LoadError, Owner, from_str};

/// The paper's rig, trimmed: a base, a motor joint with a DC motor and a pot, a hub, a fixed clamp with
/// h = 0.05 m and a 15° roll, and the flexible beam with per-mode damping and one strain gauge.
pub const RIG: &str = r#"<?xml version="1.0"?>
<robot name="rig" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub">
    <inertial>
      <mass value="0.8"/>
      <inertia ixx="8.2667e-4" ixy="0" ixz="0" iyy="8.2667e-4" iyz="0" izz="1.44e-3"/>
    </inertial>
  </link>
  <link name="beam">
    <flex:beam length="1.2" modes="2">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.040"/>
      <flex:damping w="0.01 0.02" v="0.005"/>
    </flex:beam>
    <flex:strain_gauge name="sg_w1" station="0.159" face="+y"/>
  </link>
  <joint name="motor" type="continuous">
    <parent link="base"/>
    <child link="hub"/>
    <axis xyz="0 0 1"/>
    <flex:actuator type="dc_motor" torque_constant="0.0302" resistance="0.299"/>
    <flex:angle_sensor name="pot"/>
  </joint>
  <joint name="clamp" type="fixed">
    <parent link="hub"/>
    <child link="beam"/>
    <origin xyz="0.05 0 0" rpy="0.2617993877991494 0 0"/>
  </joint>
</robot>
"#;

/// The joint that closes the rig's `clamp` joint, used to append elements at the end of the robot.
pub const END: &str = "</robot>";

/// `RIG` with `old` (which must occur exactly once) replaced by `new`.
pub fn rig_with(old: &str, new: &str) -> String {
    edit(RIG, old, new)
}

pub fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(
        text.matches(old).count(),
        1,
        "`{old}` must occur exactly once in the text"
    );
    text.replacen(old, new, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> u32 {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"));
    1 + text[..at].matches('\n').count() as u32
}

/// The error `text` must produce.
pub fn load_err(text: &str) -> LoadError {
    match from_str(text) {
        Ok(r) => panic!("expected an error, but robot `{}` loaded", r.name()),
        Err(e) => e,
    }
}

/// The message starts with `line N:` (or `line N,` for XML errors) — exactly N, not a longer number.
#[track_caller]
pub fn assert_line(msg: &str, n: u32) {
    assert!(
        msg.starts_with(&format!("line {n}:")) || msg.starts_with(&format!("line {n},")),
        "message should name line {n}: {msg}"
    );
}

/// The message names every one of `parts` (names in backticks are written as they appear).
#[track_caller]
pub fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message should contain {p:?}: {msg}");
    }
}

pub fn in_link(name: &str) -> Owner {
    Owner(Some(("link", name.to_string())))
}

pub fn in_joint(name: &str) -> Owner {
    Owner(Some(("joint", name.to_string())))
}

/// Values that parse as f64 (Rust's parser accepts `NaN`, `inf`, `infinity`; `1e400` overflows to inf) but
/// are not positive and finite.
pub const NOT_POSITIVE: &[&str] = &[
    "0", "-0", "-1.2", "NaN", "nan", "inf", "-inf", "infinity", "1e400",
];

#[track_caller]
pub fn assert_non_physical(old: &str, attr: &str, element: &str, bad: &str) {
    let new = format!("{attr}=\"{bad}\"");
    let text = rig_with(old, &edit(old, &attr_of(old, attr), &new));
    let e = load_err(&text);
    let line = line_of(&text, &new);
    assert!(
        matches!(&e, LoadError::NonPhysical { element: el, owner, attribute, line: l, .. }
            if el == element && *owner == in_link("beam") && attribute == attr && *l == line),
        "{attr} = {bad}: {e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &[&format!("<{element}>"), "link `beam`", &format!("`{attr}`")],
    );
}

/// The `attr="..."` text inside `element_text`.
pub fn attr_of(element_text: &str, attr: &str) -> String {
    let start = element_text
        .find(&format!(" {attr}=\""))
        .unwrap_or_else(|| panic!("{attr} not in {element_text}"))
        + 1;
    let value_start = start + attr.len() + 2;
    let end = value_start + element_text[value_start..].find('"').unwrap();
    element_text[start..=end].to_string()
}
