//! Load errors of standard URDF attributes: missing required ones and unparsable values.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::LoadError;
use load_errors_support::*;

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
