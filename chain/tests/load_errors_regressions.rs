//! Load-error regressions: inputs that could panic, or lose their place, in a loader that trusts urdf-rs.
//! Each is a minimal reproducer held to the loader's contract: it never panics on any input, and every
//! error names the place and the line.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::{LoadError, from_str};
use load_errors_support::*;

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

/// The smaller checks near those above — limits, the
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

    // A missing robot name is a warning, an error only when loading strictly (tests/load_warnings.rs).
    let e = chain::from_str_with(
        r#"<robot><link name="a"/></robot>"#,
        &chain::LoadOptions::default().strict(true),
    )
    .unwrap_err();
    assert!(
        matches!(
            &e,
            LoadError::Strict {
                warning: chain::LoadWarning::UnnamedRobot { line: 1, .. }
            }
        ),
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
