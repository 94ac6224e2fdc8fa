//! Load errors of the `flex:` elements: unknown or misplaced elements and attributes, damping lists,
//! sensors, motors and actuators where they do not belong.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::LoadError;
use load_errors_support::*;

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
