//! Load errors of the kinematic graph: unknown links (with suggestions), cycles, roots, two parents, joint
//! types, duplicate names.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::LoadError;
use load_errors_support::*;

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
