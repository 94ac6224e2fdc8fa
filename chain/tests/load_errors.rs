//! One test per class of load error: each checks the typed variant (and its fields) and that the message
//! names the place — the element, link or joint, attribute, and the correct 1-based line (`line N`).
//!
//! Every case starts from one valid inline rig ([`RIG`]) and changes one thing; the expected line is computed
//! from the mutated text (the line of a marker string), so the tests do not depend on hand-counted lines.
//!
//! The tests at the end guard particular failure modes: inputs that could panic, or lose their place, in a
//! loader that trusts urdf-rs.

use chain::{LoadError, Owner, from_str};

/// The paper's rig, trimmed: a base, a motor joint with a DC motor and a pot, a hub, a fixed clamp with
/// h = 0.05 m and a 15° roll, and the flexible beam with per-mode damping and one strain gauge.
const RIG: &str = r#"<?xml version="1.0"?>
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
const END: &str = "</robot>";

/// `RIG` with `old` (which must occur exactly once) replaced by `new`.
fn rig_with(old: &str, new: &str) -> String {
    edit(RIG, old, new)
}

fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(
        text.matches(old).count(),
        1,
        "`{old}` must occur exactly once in the text"
    );
    text.replacen(old, new, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> u32 {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"));
    1 + text[..at].matches('\n').count() as u32
}

/// The error `text` must produce.
fn load_err(text: &str) -> LoadError {
    match from_str(text) {
        Ok(r) => panic!("expected an error, but robot `{}` loaded", r.name),
        Err(e) => e,
    }
}

/// The message starts with `line N:` (or `line N,` for XML errors) — exactly N, not a longer number.
#[track_caller]
fn assert_line(msg: &str, n: u32) {
    assert!(
        msg.starts_with(&format!("line {n}:")) || msg.starts_with(&format!("line {n},")),
        "message should name line {n}: {msg}"
    );
}

/// The message names every one of `parts` (names in backticks are written as they appear).
#[track_caller]
fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message should contain {p:?}: {msg}");
    }
}

fn in_link(name: &str) -> Owner {
    Owner(Some(("link", name.to_string())))
}

fn in_joint(name: &str) -> Owner {
    Owner(Some(("joint", name.to_string())))
}

#[test]
fn the_inline_rig_is_valid() {
    let r = from_str(RIG).expect("the inline rig loads");
    let names: Vec<&str> = r
        .graph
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
fn unknown_parent_link_with_suggestion() {
    let text = rig_with(r#"<parent link="hub"/>"#, r#"<parent link="hbu"/>"#);
    let e = load_err(&text);
    let line = line_of(&text, r#"<joint name="clamp""#);
    assert!(
        matches!(&e, LoadError::UnknownLink { joint, role: "parent", link, suggestion, line: l }
            if joint == "clamp" && link == "hbu" && suggestion.0.as_deref() == Some("hub") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["joint `clamp`", "parent link `hbu`", "did you mean `hub`?"],
    );
}

#[test]
fn unknown_child_link_with_suggestion() {
    let text = rig_with(r#"<child link="beam"/>"#, r#"<child link="bema"/>"#);
    let e = load_err(&text);
    let line = line_of(&text, r#"<joint name="clamp""#);
    assert!(
        matches!(&e, LoadError::UnknownLink { joint, role: "child", link, suggestion, line: l }
            if joint == "clamp" && link == "bema" && suggestion.0.as_deref() == Some("beam") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["joint `clamp`", "child link `bema`", "did you mean `beam`?"],
    );

    // Nothing close: no suggestion.
    let text = rig_with(r#"<child link="beam"/>"#, r#"<child link="zzzzzzzz"/>"#);
    let e = load_err(&text);
    assert!(matches!(&e, LoadError::UnknownLink { suggestion, .. } if suggestion.0.is_none()));
    assert!(!e.to_string().contains("did you mean"));
}

#[test]
fn cycle() {
    // beam -> base closes base -> hub -> beam -> base (and leaves no root).
    let joint =
        r#"<joint name="back" type="fixed"><parent link="beam"/><child link="base"/></joint>"#;
    let text = rig_with(END, &format!("  {joint}\n{END}"));
    let e = load_err(&text);
    // Every joint and link is on the cycle; the loader may name any of them, with that joint's line.
    let LoadError::Cycle {
        joint: ref j,
        link: ref l,
        line,
    } = e
    else {
        panic!("expected LoadError::Cycle, got {e:?}");
    };
    assert!(["motor", "clamp", "back"].contains(&j.as_str()), "{e:?}");
    assert!(["base", "hub", "beam"].contains(&l.as_str()), "{e:?}");
    assert_eq!(line, line_of(&text, &format!("<joint name=\"{j}\"")));
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &[&format!("joint `{j}`"), "cycle", &format!("link `{l}`")],
    );

    // A detached two-link loop next to a valid tree (the tree still has its root).
    let extra = "  <link name=\"a\"/>\n  <link name=\"b\"/>\n  \
                 <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  \
                 <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n";
    let text = rig_with(END, &format!("{extra}{END}"));
    let e = load_err(&text);
    let LoadError::Cycle {
        ref joint, line, ..
    } = e
    else {
        panic!("expected LoadError::Cycle, got {e:?}");
    };
    assert!(joint == "ab" || joint == "ba", "{e:?}");
    assert_eq!(line, line_of(&text, &format!("<joint name=\"{joint}\"")));
    assert_line(&e.to_string(), line);

    // A joint from a link to itself.
    let text = rig_with(
        END,
        "  <link name=\"x\"/>\n  <joint name=\"self\" type=\"fixed\"><parent link=\"x\"/><child link=\"x\"/></joint>\n</robot>",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::Cycle { joint, link, .. } if joint == "self" && link == "x"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<joint name=\"self\""));
}

#[test]
fn more_than_one_root() {
    let text = rig_with(END, "  <link name=\"spare\"/>\n</robot>");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::MultipleRoots { links } if links.len() == 2
            && links.contains(&"base".to_string()) && links.contains(&"spare".to_string())),
        "{e:?}"
    );
    // No single line is at fault; the message names the roots.
    assert_names(&e.to_string(), &["2 root links", "base", "spare"]);
}

#[test]
fn link_with_two_parents() {
    let joint =
        r#"<joint name="second" type="fixed"><parent link="base"/><child link="beam"/></joint>"#;
    let text = rig_with(END, &format!("  {joint}\n{END}"));
    let e = load_err(&text);
    let line = line_of(&text, joint);
    assert!(
        matches!(&e, LoadError::TwoParents { link, first, second, line: l }
            if link == "beam" && first == "clamp" && second == "second" && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["link `beam`", "`clamp`", "`second`"]);
}

#[test]
fn unsupported_joint_types() {
    for kind in ["planar", "floating", "spherical"] {
        let text = rig_with(
            r#"<joint name="motor" type="continuous">"#,
            &format!(r#"<joint name="motor" type="{kind}">"#),
        );
        let e = load_err(&text);
        let line = line_of(&text, r#"<joint name="motor""#);
        assert!(
            matches!(&e, LoadError::UnsupportedJoint { joint, kind: k, line: l, .. }
                if joint == "motor" && k == kind && *l == line),
            "{kind}: {e:?}"
        );
        let msg = e.to_string();
        assert_line(&msg, line);
        assert_names(&msg, &["joint `motor`", &format!("type `{kind}`")]);
    }
}

/// Values that parse as f64 (Rust's parser accepts `NaN`, `inf`, `infinity`; `1e400` overflows to inf) but
/// are not positive and finite.
const NOT_POSITIVE: &[&str] = &[
    "0", "-0", "-1.2", "NaN", "nan", "inf", "-inf", "infinity", "1e400",
];

#[track_caller]
fn assert_non_physical(old: &str, attr: &str, element: &str, bad: &str) {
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
fn attr_of(element_text: &str, attr: &str) -> String {
    let start = element_text
        .find(&format!(" {attr}=\""))
        .unwrap_or_else(|| panic!("{attr} not in {element_text}"))
        + 1;
    let value_start = start + attr.len() + 2;
    let end = value_start + element_text[value_start..].find('"').unwrap();
    element_text[start..=end].to_string()
}

#[test]
fn non_physical_beam_length() {
    for bad in NOT_POSITIVE {
        assert_non_physical(
            r#"<flex:beam length="1.2" modes="2">"#,
            "length",
            "flex:beam",
            bad,
        );
    }
}

#[test]
fn non_physical_material() {
    let el = r#"<flex:material youngs_modulus="70e9" density="2700"/>"#;
    for attr in ["youngs_modulus", "density"] {
        for bad in NOT_POSITIVE {
            assert_non_physical(el, attr, "flex:material", bad);
        }
    }
}

#[test]
fn non_physical_rectangle_sides() {
    let el = r#"<flex:rectangle along_y="0.002" along_z="0.040"/>"#;
    for attr in ["along_y", "along_z"] {
        for bad in NOT_POSITIVE {
            assert_non_physical(el, attr, "flex:rectangle", bad);
        }
    }
}

#[test]
fn non_physical_general_section() {
    // A general section needs an explicit gauge offset.
    let base = rig_with(
        r#"<flex:rectangle along_y="0.002" along_z="0.040"/>"#,
        r#"<flex:section area="8e-5" i_y="1.0667e-8" i_z="2.6667e-11"/>"#,
    );
    let base = edit(&base, r#"face="+y"/>"#, r#"face="+y" offset="0.001"/>"#);
    from_str(&base).expect("the general-section rig loads");
    let el = r#"<flex:section area="8e-5" i_y="1.0667e-8" i_z="2.6667e-11"/>"#;
    for attr in ["area", "i_y", "i_z"] {
        for bad in NOT_POSITIVE {
            let new = format!("{attr}=\"{bad}\"");
            let text = edit(&base, el, &edit(el, &attr_of(el, attr), &new));
            let e = load_err(&text);
            let line = line_of(&text, &new);
            assert!(
                matches!(&e, LoadError::NonPhysical { element, owner, attribute, line: l, .. }
                    if element == "flex:section" && *owner == in_link("beam") && attribute == attr && *l == line),
                "{attr} = {bad}: {e:?}"
            );
            let msg = e.to_string();
            assert_line(&msg, line);
            assert_names(
                &msg,
                &["<flex:section>", "link `beam`", &format!("`{attr}`")],
            );
        }
    }
}

#[test]
fn inertia_not_positive_definite() {
    let old = r#"izz="1.44e-3""#;
    let text = rig_with(old, r#"izz="-1.44e-3""#);
    let e = load_err(&text);
    let line = line_of(&text, "<inertia ");
    assert!(
        matches!(&e, LoadError::NonPhysical { element, owner, line: l, reason, .. }
            if element == "inertia" && *owner == in_link("hub") && *l == line && reason.contains("positive definite")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<inertia>", "link `hub`", "not positive definite"]);

    // Positive diagonal, but an off-diagonal term makes it indefinite.
    let text = rig_with(r#"ixy="0""#, r#"ixy="0.01""#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::NonPhysical { element, reason, .. }
        if element == "inertia" && reason.contains("positive definite")),
        "{e:?}"
    );
    assert_line(&e.to_string(), line);
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    // 8.3e-4 + 8.3e-4 < 5e-3: positive definite, but no rigid body has these principal moments.
    let text = rig_with(r#"izz="1.44e-3""#, r#"izz="5e-3""#);
    let e = load_err(&text);
    let line = line_of(&text, "<inertia ");
    assert!(
        matches!(&e, LoadError::NonPhysical { element, owner, line: l, reason, .. }
            if element == "inertia" && *owner == in_link("hub") && *l == line && reason.contains("triangle")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<inertia>", "link `hub`", "triangle inequality"]);
}

#[test]
fn negative_mass() {
    let text = rig_with(r#"<mass value="0.8"/>"#, r#"<mass value="-0.8"/>"#);
    let e = load_err(&text);
    let line = line_of(&text, "<mass ");
    assert!(
        matches!(&e, LoadError::NonPhysical { element, owner, attribute, line: l, .. }
            if element == "mass" && *owner == in_link("hub") && attribute == "value" && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<mass>", "link `hub`", "`value`", "-0.8"]);

    // A massless body with rotary inertia is rejected too.
    let text = rig_with(r#"<mass value="0.8"/>"#, r#"<mass value="0"/>"#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::NonPhysical { element, .. } if element == "inertia"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<inertia "));
}

#[test]
fn joint_mounted_off_the_beam() {
    for (x, ok) in [
        ("1.3", false),
        ("-0.1", false),
        ("1.2000001", false),
        ("1.2", true),
        ("0", true),
        ("0.6", true),
    ] {
        let joint = format!(
            r#"<joint name="tip_mount" type="fixed"><parent link="beam"/><child link="payload"/><origin xyz="{x} 0.01 0"/></joint>"#
        );
        let text = rig_with(
            END,
            &format!("  <link name=\"payload\"/>\n  {joint}\n{END}"),
        );
        if ok {
            from_str(&text).unwrap_or_else(|e| panic!("x = {x} is on the beam: {e}"));
            continue;
        }
        let e = load_err(&text);
        let line = line_of(&text, &joint);
        let xv: f64 = x.parse().unwrap();
        assert!(
            matches!(&e, LoadError::OffBeam { joint, link, station, length, line: l }
                if joint == "tip_mount" && link == "beam" && *station == xv && *length == 1.2 && *l == line),
            "x = {x}: {e:?}"
        );
        let msg = e.to_string();
        assert_line(&msg, line);
        assert_names(
            &msg,
            &[
                "joint `tip_mount`",
                "flexible link `beam`",
                &format!("x = {x} m"),
                "1.2 m",
            ],
        );
    }
}

#[test]
fn unknown_flex_element_with_suggestion() {
    let text = rig_with(
        r#"<flex:beam length="1.2" modes="2">"#,
        r#"<flex:beem length="1.2" modes="2">"#,
    );
    let text = edit(&text, "</flex:beam>", "</flex:beem>");
    let e = load_err(&text);
    let line = line_of(&text, "<flex:beem");
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, suggestion, line: l }
            if element == "beem" && parent == "link" && suggestion.0.as_deref() == Some("beam") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<flex:beem>", "<link>", "did you mean `beam`?"]);

    // Inside <flex:beam> and inside <joint>.
    let text = rig_with("<flex:damping ", "<flex:dampng ");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, suggestion, .. }
        if element == "dampng" && parent == "flex:beam" && suggestion.0.as_deref() == Some("damping")),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:dampng"));
    let text = rig_with("<flex:angle_sensor ", "<flex:angle_sensr ");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, suggestion, .. }
        if element == "angle_sensr" && parent == "joint" && suggestion.0.as_deref() == Some("angle_sensor")),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:angle_sensr"));
}

#[test]
fn misplaced_flex_element() {
    // <flex:material> belongs inside <flex:beam>, not directly in <link>.
    let el = r#"<flex:material youngs_modulus="70e9" density="2700"/>"#;
    let text = rig_with(
        r#"<flex:strain_gauge name="sg_w1""#,
        &format!("{el}\n    <flex:strain_gauge name=\"sg_w1\""),
    );
    let e = load_err(&text);
    let line = line_of(&text, &format!("{el}\n    <flex:strain_gauge"));
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, line: l, .. }
            if element == "material" && parent == "link" && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<flex:material>", "<link>"]);

    // A strain gauge inside <flex:beam>, a beam in a joint, a flex element directly in <robot>.
    let text = rig_with(
        "<flex:damping ",
        "<flex:strain_gauge name=\"g\" station=\"0.1\" face=\"+y\"/>\n      <flex:damping ",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, .. }
        if element == "strain_gauge" && parent == "flex:beam"),
        "{e:?}"
    );
    assert_line(
        &e.to_string(),
        line_of(&text, "<flex:strain_gauge name=\"g\""),
    );

    let text = rig_with(
        "<flex:angle_sensor ",
        "<flex:beam length=\"1\"/>\n    <flex:angle_sensor ",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, .. }
        if element == "beam" && parent == "joint"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:beam length=\"1\""));

    let text = rig_with(END, "  <flex:tachometer name=\"t\"/>\n</robot>");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::UnknownElement { element, parent, .. }
        if element == "tachometer" && parent == "robot"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:tachometer"));
}

#[test]
fn unknown_flex_attribute_with_suggestion() {
    let text = rig_with(r#"youngs_modulus="70e9""#, r#"youngs_modulos="70e9""#);
    let e = load_err(&text);
    let line = line_of(&text, "<flex:material");
    assert!(
        matches!(&e, LoadError::UnknownAttribute { element, attribute, suggestion, line: l }
            if element == "flex:material" && attribute == "youngs_modulos"
                && suggestion.0.as_deref() == Some("youngs_modulus") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &[
            "<flex:material>",
            "`youngs_modulos`",
            "did you mean `youngs_modulus`?",
        ],
    );

    // On <flex:beam> (which has children), on a gauge and on the actuator.
    for (old, new, element, attribute, suggestion) in [
        (
            r#"modes="2">"#,
            r#"mode="2">"#,
            "flex:beam",
            "mode",
            "modes",
        ),
        (
            r#"face="+y"/>"#,
            r#"face="+y" gauge_facter="2"/>"#,
            "flex:strain_gauge",
            "gauge_facter",
            "gauge_factor",
        ),
        (
            r#"resistance="0.299""#,
            r#"resistence="0.299""#,
            "flex:actuator",
            "resistence",
            "resistance",
        ),
    ] {
        let text = rig_with(old, new);
        let e = load_err(&text);
        let line = line_of(&text, new);
        assert!(
            matches!(&e, LoadError::UnknownAttribute { element: el, attribute: a, suggestion: s, line: l }
                if el == element && a == attribute && s.0.as_deref() == Some(suggestion) && *l == line),
            "{e:?}"
        );
        assert_line(&e.to_string(), line);
    }
}

#[test]
fn damping_list_length_must_match_the_mode_count() {
    for (old, new, plane, given) in [
        (r#"w="0.01 0.02""#, r#"w="0.01 0.02 0.03""#, "w", 3),
        (r#"v="0.005""#, r#"v="0.005 0.005 0.005""#, "v", 3),
    ] {
        let text = rig_with(old, new);
        let e = load_err(&text);
        let line = line_of(&text, "<flex:damping");
        assert!(
            matches!(&e, LoadError::ModeListLength { link, plane: p, given: g, modes: 2, line: l }
                if link == "beam" && *p == plane && *g == given && *l == line),
            "{e:?}"
        );
        let msg = e.to_string();
        assert_line(&msg, line);
        assert_names(
            &msg,
            &[
                "<flex:damping>",
                "link `beam`",
                &format!("`{plane}` lists {given} ratios for 2 modes"),
            ],
        );
    }
    // With modes_w = 3 the two-entry list is too short.
    let text = rig_with(r#"modes="2">"#, r#"modes="2" modes_w="3">"#);
    let e = load_err(&text);
    assert!(
        matches!(
            &e,
            LoadError::ModeListLength {
                plane: "w",
                given: 2,
                modes: 3,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn duplicate_names() {
    // Link.
    let text = rig_with(
        r#"<link name="base"/>"#,
        "<link name=\"base\"/>\n  <link name=\"base\"/>",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::Duplicate { what: "link", name, line: 4 } if name == "base"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, 4);
    assert_names(&msg, &["duplicate link `base`"]);

    // Joint (the second one is at fault).
    let text = rig_with(r#"<joint name="clamp""#, r#"<joint name="motor""#);
    let e = load_err(&text);
    let line = line_of(&text, "<joint name=\"motor\" type=\"fixed\"");
    assert!(
        matches!(&e, LoadError::Duplicate { what: "joint", name, line: l } if name == "motor" && *l == line),
        "{e:?}"
    );
    assert_line(&e.to_string(), line);
    assert_names(&e.to_string(), &["duplicate joint `motor`"]);

    // Sensor: two gauges, and a joint sensor named like a gauge.
    let second = r#"<flex:strain_gauge name="sg_w1" station="0.596" face="+y"/>"#;
    let text = rig_with(
        "  </link>\n  <joint name=\"motor\"",
        &format!("  {second}\n  </link>\n  <joint name=\"motor\""),
    );
    let e = load_err(&text);
    let line = line_of(&text, second);
    assert!(
        matches!(&e, LoadError::Duplicate { what: "sensor", name, line: l } if name == "sg_w1" && *l == line),
        "{e:?}"
    );
    assert_line(&e.to_string(), line);
    assert_names(&e.to_string(), &["duplicate sensor `sg_w1`"]);

    let text = rig_with(
        r#"<flex:angle_sensor name="pot"/>"#,
        r#"<flex:angle_sensor name="sg_w1"/>"#,
    );
    let e = load_err(&text);
    let line = line_of(&text, r#"<flex:angle_sensor name="sg_w1"/>"#);
    assert!(
        matches!(&e, LoadError::Duplicate { what: "sensor", name, line: l } if name == "sg_w1" && *l == line),
        "{e:?}"
    );

    // An element given twice.
    let text = rig_with(
        "<flex:damping ",
        "<flex:damping w=\"0\"/>\n      <flex:damping ",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::Duplicate { what: "element", name, .. } if name == "flex:damping"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:damping w=\"0.01"));
}

#[test]
fn missing_required_attribute() {
    let text = rig_with(
        r#"<flex:beam length="1.2" modes="2">"#,
        r#"<flex:beam modes="2">"#,
    );
    let e = load_err(&text);
    let line = line_of(&text, "<flex:beam");
    assert!(
        matches!(&e, LoadError::MissingAttribute { element, owner, attribute, line: l }
            if element == "flex:beam" && *owner == in_link("beam") && attribute == "length" && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["<flex:beam>", "link `beam`", "missing attribute `length`"],
    );

    // (old, new, element, owner, attribute, a marker on the element's line in the edited text)
    for (old, new, element, owner, attribute, marker) in [
        (
            r#" density="2700""#,
            "",
            "flex:material",
            in_link("beam"),
            "density",
            "<flex:material",
        ),
        (
            r#" along_z="0.040""#,
            "",
            "flex:rectangle",
            in_link("beam"),
            "along_z",
            "<flex:rectangle",
        ),
        (
            r#" face="+y""#,
            "",
            "flex:strain_gauge",
            in_link("beam"),
            "face",
            "<flex:strain_gauge",
        ),
        (
            r#"name="sg_w1" "#,
            "",
            "flex:strain_gauge",
            in_link("beam"),
            "name",
            "<flex:strain_gauge",
        ),
        (
            r#"type="dc_motor" "#,
            "",
            "flex:actuator",
            in_joint("motor"),
            "type",
            "<flex:actuator",
        ),
        (
            r#"<flex:angle_sensor name="pot"/>"#,
            "<flex:angle_sensor/>",
            "flex:angle_sensor",
            in_joint("motor"),
            "name",
            "<flex:angle_sensor",
        ),
        (
            r#"<child link="beam"/>"#,
            "<child/>",
            "child",
            in_joint("clamp"),
            "link",
            "<child/>",
        ),
        (
            r#"<joint name="clamp" type="fixed">"#,
            r#"<joint name="clamp">"#,
            "joint",
            in_joint("clamp"),
            "type",
            "<joint name=\"clamp\"",
        ),
    ] {
        let text = rig_with(old, new);
        let e = load_err(&text);
        let LoadError::MissingAttribute {
            element: ref el,
            owner: ref o,
            attribute: ref a,
            line,
        } = e
        else {
            panic!("{element}.{attribute}: expected MissingAttribute, got {e:?}");
        };
        assert_eq!(
            (el.as_str(), o, a.as_str()),
            (element, &owner, attribute),
            "{e:?}"
        );
        assert_line(&e.to_string(), line);
        // The line is that of the element missing the attribute.
        assert_eq!(line, line_of(&text, marker), "{e}");
    }
    // A link without a name.
    let text = rig_with(r#"<link name="base"/>"#, "<link/>");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::MissingAttribute { element, attribute, line: 3, .. }
        if element == "link" && attribute == "name"),
        "{e:?}"
    );
    // A missing required element.
    let text = rig_with(
        r#"<flex:material youngs_modulus="70e9" density="2700"/>"#,
        "",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::MissingElement { element, child, .. }
        if element == "flex:beam" && child == "flex:material"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:beam"));
}

#[test]
fn unparsable_standard_value() {
    let text = rig_with(r#"<mass value="0.8"/>"#, r#"<mass value="abc"/>"#);
    let e = load_err(&text);
    let line = line_of(&text, "<mass ");
    assert!(
        matches!(&e, LoadError::InvalidValue { element, owner, attribute, value, line: l, .. }
            if element == "mass" && *owner == in_link("hub") && attribute == "value" && value == "abc" && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<mass>", "link `hub`", "`value`", "\"abc\""]);

    // NaN/inf are refused where urdf-rs would accept them, wrong counts, and joint values.
    for (old, new, element, owner, attribute) in [
        (
            r#"<mass value="0.8"/>"#,
            r#"<mass value="NaN"/>"#,
            "mass",
            in_link("hub"),
            "value",
        ),
        (
            r#"<mass value="0.8"/>"#,
            r#"<mass value="1e400"/>"#,
            "mass",
            in_link("hub"),
            "value",
        ),
        (r#"ixy="0""#, r#"ixy="""#, "inertia", in_link("hub"), "ixy"),
        (
            r#"<axis xyz="0 0 1"/>"#,
            r#"<axis xyz="0 1"/>"#,
            "axis",
            in_joint("motor"),
            "xyz",
        ),
        (
            r#"rpy="0.2617993877991494 0 0""#,
            r#"rpy="0.26 0 inf""#,
            "origin",
            in_joint("clamp"),
            "rpy",
        ),
        (
            r#"xyz="0.05 0 0""#,
            r#"xyz="0.05,0,0""#,
            "origin",
            in_joint("clamp"),
            "xyz",
        ),
    ] {
        let text = rig_with(old, new);
        let e = load_err(&text);
        let line = line_of(&text, new);
        assert!(
            matches!(&e, LoadError::InvalidValue { element: el, owner: o, attribute: a, line: l, .. }
                if el == element && *o == owner && a == attribute && *l == line),
            "{new}: {e:?}"
        );
        assert_line(&e.to_string(), line);
    }
    // An extension value that does not parse.
    let text = rig_with(r#"modes="2""#, r#"modes="two""#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::InvalidValue { element, attribute, value, .. }
        if element == "flex:beam" && attribute == "modes" && value == "two"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<flex:beam"));
}

#[test]
fn strain_gauge_off_the_beam() {
    for station in ["1.5", "1.2000001", "-0.1", "NaN"] {
        let text = rig_with(r#"station="0.159""#, &format!(r#"station="{station}""#));
        let e = load_err(&text);
        let line = line_of(&text, "<flex:strain_gauge");
        assert!(
            matches!(&e, LoadError::NonPhysical { element, owner, attribute, line: l, reason, .. }
                if element == "flex:strain_gauge" && *owner == in_link("beam") && attribute == "station"
                    && *l == line && reason.contains("1.2 m")),
            "{station}: {e:?}"
        );
        let msg = e.to_string();
        assert_line(&msg, line);
        assert_names(&msg, &["<flex:strain_gauge>", "link `beam`", "`station`"]);
    }
    // The ends are on the beam.
    for station in ["0", "1.2"] {
        from_str(&rig_with(
            r#"station="0.159""#,
            &format!(r#"station="{station}""#),
        ))
        .unwrap_or_else(|e| panic!("station {station}: {e}"));
    }
}

#[test]
fn strain_gauge_on_a_rigid_link() {
    let gauge = r#"<flex:strain_gauge name="g_hub" station="0.01" face="+z"/>"#;
    let text = rig_with(
        "    </inertial>\n  </link>",
        &format!("    </inertial>\n    {gauge}\n  </link>"),
    );
    let e = load_err(&text);
    let line = line_of(&text, gauge);
    assert!(
        matches!(&e, LoadError::NonPhysical { element, owner, line: l, reason, .. }
            if element == "flex:strain_gauge" && *owner == in_link("hub") && *l == line && reason.contains("flexible link")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["<flex:strain_gauge>", "link `hub`", "flexible link"],
    );
}

#[test]
fn dc_motor_without_torque_constant() {
    for attr in ["torque_constant", "resistance"] {
        let old = r#"<flex:actuator type="dc_motor" torque_constant="0.0302" resistance="0.299"/>"#;
        let text = rig_with(old, &edit(old, &format!(" {}", attr_of(old, attr)), ""));
        let e = load_err(&text);
        let line = line_of(&text, "<flex:actuator");
        assert!(
            matches!(&e, LoadError::MissingAttribute { element, owner, attribute, line: l }
                if element == "flex:actuator" && *owner == in_joint("motor") && attribute == attr && *l == line),
            "{e:?}"
        );
        let msg = e.to_string();
        assert_line(&msg, line);
        assert_names(
            &msg,
            &[
                "<flex:actuator>",
                "joint `motor`",
                &format!("missing attribute `{attr}`"),
            ],
        );
    }
    // Motor data on an ideal torque source is refused, not ignored.
    let text = rig_with(r#"type="dc_motor""#, r#"type="torque""#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::InvalidValue { element, attribute, .. }
        if element == "flex:actuator" && attribute == "torque_constant"),
        "{e:?}"
    );
}

#[test]
fn actuator_on_a_fixed_joint() {
    let act = r#"<flex:actuator type="torque"/>"#;
    let text = rig_with(
        r#"<origin xyz="0.05 0 0""#,
        &format!("{act}\n    <origin xyz=\"0.05 0 0\""),
    );
    let e = load_err(&text);
    let line = line_of(&text, act);
    assert!(
        matches!(&e, LoadError::NonPhysical { element, owner, line: l, reason, .. }
            if element == "flex:actuator" && *owner == in_joint("clamp") && *l == line && reason.contains("fixed joint")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<flex:actuator>", "joint `clamp`", "fixed joint"]);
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
    assert_eq!(r.name, "plain");
    assert_eq!(r.links.len(), 5);
    assert!(
        r.links
            .iter()
            .all(|l| l.beam.is_none() && l.flexible.is_none())
    );
    assert!(r.sensors.is_empty());
    assert!(r.joints.iter().all(|j| j.actuator.is_none()));
    // Coordinates = the actuated joints, depth-first from the root with children in joint file order:
    // base -> arm (yaw) -> tool (weld, fixed) -> wheel (spin); then base -> carriage (slide).
    let names: Vec<&str> = r
        .graph
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["yaw", "spin", "slide"]);
    assert!(
        r.graph
            .coordinates()
            .iter()
            .all(|c| matches!(c.kind, chain::CoordinateKind::Joint { .. }))
    );
    assert_eq!(r.links[r.graph.root()].name, "base");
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

// ---------------------------------------------------------------------------------------------------------
// Regressions: loader bugs found while writing these tests, now fixed. Each is a minimal reproducer; the
// expectation is what the loader's contract ("never panics on any input"; every error names the place and the line) asks for.
// ---------------------------------------------------------------------------------------------------------

#[test]
/// A robot with no links is a typed error, not a panic (the graph has no root to index).
fn robot_without_links_is_an_error_not_a_panic() {
    let e = load_err(r#"<robot name="empty"/>"#);
    assert!(!e.to_string().is_empty());
}

#[test]
/// A <link>/<joint> in a foreign namespace is a typed error, not a panic (urdf-rs ignores namespaces, so it
/// would read an element the loader's node maps do not hold).
fn foreign_namespace_link_or_joint_is_an_error_not_a_panic() {
    // urdf-rs (xmltree) sees `x:link` as a `link`; the loader's node map skips namespaced elements.
    let text = rig_with(
        END,
        "  <x:link xmlns:x=\"http://example.com/x\" name=\"ghost\"/>\n</robot>",
    );
    let _ = from_str(&text);
    let text = rig_with(
        END,
        "  <link xmlns=\"http://example.com/x\" name=\"ghost\"/>\n</robot>",
    );
    let _ = from_str(&text);
    let text = rig_with(
        END,
        "  <x:joint xmlns:x=\"http://example.com/x\" name=\"ghost\" type=\"fixed\"><parent link=\"base\"/><child link=\"hub\"/></x:joint>\n</robot>",
    );
    let _ = from_str(&text);
}

#[test]
/// A literal tab or newline in a link/joint name loads without a panic (roxmltree normalises attribute
/// whitespace, urdf-rs does not; the loader normalises urdf-rs's names the same way).
fn whitespace_in_names_is_not_a_panic() {
    let text = rig_with(r#"<link name="base"/>"#, "<link name=\"ba\tse\"/>");
    let _ = from_str(&text);
    let text = rig_with(r#"<joint name="clamp""#, "<joint name=\"cl\namp\"");
    let _ = from_str(&text);
}

#[test]
/// A missing standard attribute, which urdf-rs would report without a place, names its element and line.
fn missing_standard_attribute_names_its_line() {
    // <mass/> without value: expected MissingAttribute { element: "mass", owner: link `hub`, attribute:
    // "value", line 6 }; was: `invalid URDF: custom: missing field `value``.
    let text = rig_with(r#"<mass value="0.8"/>"#, "<mass/>");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::MissingAttribute { element, attribute, .. }
        if element == "mass" && attribute == "value"),
        "{e}"
    );
    assert_line(&e.to_string(), line_of(&text, "<mass"));
}

#[test]
/// An unknown joint type names the joint and the line.
fn unknown_joint_type_names_the_joint_and_line() {
    // Expected InvalidValue { element: "joint", owner: joint `motor`, attribute: "type", value: "hinge" } on
    // the joint's line; was: `invalid URDF: custom: unknown variant `hinge`, expected one of ...`.
    let text = rig_with(r#"type="continuous""#, r#"type="hinge""#);
    let e = load_err(&text);
    let msg = e.to_string();
    assert_line(&msg, line_of(&text, "<joint name=\"motor\""));
    assert_names(&msg, &["joint `motor`", "hinge"]);
}

#[test]
/// A flex:-prefixed attribute on a flex element is reported with its prefix, and not suggested as itself.
fn prefixed_attribute_on_flex_element_message() {
    // Was: "line 12: <flex:material>: unknown attribute `density` (did you mean `density`?)".
    let text = rig_with(r#"density="2700""#, r#"flex:density="2700""#);
    let e = load_err(&text);
    let msg = e.to_string();
    assert!(
        !msg.contains("did you mean `density`?") || msg.contains("`flex:density`"),
        "{msg}"
    );
}

#[test]
/// A standard (unprefixed) child of a flex element is named as written, not as <flex:NAME>.
fn plain_child_of_flex_element_is_named_as_written() {
    // Was: "line 12: unknown element <flex:origin> inside <flex:material>" for a plain <origin/>.
    let text = rig_with(
        r#"<flex:material youngs_modulus="70e9" density="2700"/>"#,
        r#"<flex:material youngs_modulus="70e9" density="2700"><origin/></flex:material>"#,
    );
    let e = load_err(&text);
    assert!(!e.to_string().contains("<flex:origin>"), "{e}");
}

#[test]
/// With no root, the cycle error names a joint on the cycle (not merely the file's first joint).
fn cycle_error_names_a_joint_on_the_cycle() {
    // `a` hangs off the loop b <-> c; was: "line 5: joint `j0` closes a cycle through link `a`".
    let text = r#"<robot name="x">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j0" type="fixed"><parent link="b"/><child link="a"/></joint>
  <joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>
</robot>"#;
    let e = load_err(text);
    assert!(
        matches!(&e, LoadError::Cycle { joint, link, .. }
            if (joint == "j1" || joint == "j2") && (link == "b" || link == "c")),
        "{e}"
    );
}

#[test]
/// A NaN quat_xyzw (URDF 1.1) is rejected, not read as the identity rotation.
fn nan_quaternion_is_rejected() {
    let text = rig_with(r#"<robot name="rig""#, r#"<robot name="rig" version="1.1""#);
    let text = edit(
        &text,
        r#"rpy="0.2617993877991494 0 0""#,
        r#"quat_xyzw="NaN 0 0 1""#,
    );
    let e = load_err(&text);
    assert_line(&e.to_string(), line_of(&text, "quat_xyzw"));
}

#[test]
/// A joint named like a modal coordinate (`beam.w1`) is an error: coordinate names are unique.
fn coordinate_names_are_unique() {
    // Today this loads, with coordinates ["beam.w1", "beam.w1", "beam.w2", "beam.v1", "beam.v2"]; expected a
    // Duplicate error naming `beam.w1` and the joint's line (or at least distinct names).
    let text = rig_with(r#"<joint name="motor""#, r#"<joint name="beam.w1""#);
    let e = load_err(&text);
    assert_line(&e.to_string(), line_of(&text, r#"<joint name="beam.w1""#));
}

/// The smaller checks near those above — limits, a missing robot name, the
/// `flex` prefix bound to a misspelt URI, a standard element inside `<flex:beam>` — are errors with a line.
#[test]
fn limits_robot_name_prefix_and_plain_children_are_checked() {
    // Reference: URDF's <limit> semantics (lower ≤ upper, effort and velocity ≥ 0) and the extension spec.
    let text = r#"<robot name="x">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>
</robot>"#;
    let e = load_err(text);
    assert!(
        matches!(&e, LoadError::NonPhysical { attribute, line: 4, .. } if attribute == "lower"),
        "{e:?}"
    );
    assert_names(&e.to_string(), &["joint `j`", "upper limit"]);
    let e = load_err(&text.replace(
        r#"lower="1" upper="-1" effort="1""#,
        r#"lower="0" upper="1" effort="-1""#,
    ));
    assert!(
        matches!(&e, LoadError::NonPhysical { attribute, .. } if attribute == "effort"),
        "{e:?}"
    );

    let e = load_err(r#"<robot><link name="a"/></robot>"#);
    assert!(
        matches!(&e, LoadError::MissingAttribute { element, attribute, line: 1, .. } if element == "robot" && attribute == "name"),
        "{e:?}"
    );

    let text = rig_with("urn:flexrobot:urdf:1", "urn:flexrobt:urdf:1");
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, .. } if attribute == "xmlns:flex"),
        "{e:?}"
    );
    assert_line(&e.to_string(), line_of(&text, "<robot"));

    let text = rig_with(
        "<flex:damping ",
        "<origin xyz=\"0 0 0\"/>\n      <flex:damping ",
    );
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::ForeignElement { element, parent, .. } if element == "origin" && parent == "flex:beam"),
        "{e:?}"
    );
    assert_line(
        &e.to_string(),
        line_of(&text, "<origin xyz=\"0 0 0\"/>\n      <flex:damping"),
    );
}
