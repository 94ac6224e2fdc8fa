//! Load errors of non-physical values: lengths, materials and sections, inertias and masses, joints and
//! gauges off the beam.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::{LoadError, LoadOptions, LoadWarning, from_str, from_str_with};
use load_errors_support::*;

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
    // The hub is rigid: its non-physical tensor is a warning by default (tests/load_warnings.rs) and an
    // error when loading strictly.
    let old = r#"izz="1.44e-3""#;
    let text = rig_with(old, r#"izz="-1.44e-3""#);
    let e = strict_err(&text);
    let line = line_of(&text, "<inertia ");
    assert!(
        matches!(&e, LoadError::Strict { warning: LoadWarning::NonPhysicalInertia { link, line: l, reason, .. } }
            if link == "hub" && *l == line && reason.contains("positive definite")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<inertia>", "link `hub`", "not positive definite"]);

    // Positive diagonal, but an off-diagonal term makes it indefinite.
    let text = rig_with(r#"ixy="0""#, r#"ixy="0.01""#);
    let e = strict_err(&text);
    assert!(
        matches!(&e, LoadError::Strict { warning: LoadWarning::NonPhysicalInertia { reason, .. } }
        if reason.contains("positive definite")),
        "{e:?}"
    );
    assert_line(&e.to_string(), line);
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    // 8.3e-4 + 8.3e-4 < 5e-3: positive definite, but no rigid body has these principal moments.
    let text = rig_with(r#"izz="1.44e-3""#, r#"izz="5e-3""#);
    let e = strict_err(&text);
    let line = line_of(&text, "<inertia ");
    assert!(
        matches!(&e, LoadError::Strict { warning: LoadWarning::NonPhysicalInertia { link, line: l, reason, .. } }
            if link == "hub" && *l == line && reason.contains("triangle")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(&msg, &["<inertia>", "link `hub`", "triangle inequality"]);
}

/// The error `text` must produce when loaded strictly.
fn strict_err(text: &str) -> LoadError {
    match from_str_with(text, &LoadOptions::default().strict(true)) {
        Ok(r) => panic!("expected an error, but robot `{}` loaded", r.name()),
        Err(e) => e,
    }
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

    // A massless rigid body with rotary inertia is rejected when loading strictly.
    let text = rig_with(r#"<mass value="0.8"/>"#, r#"<mass value="0"/>"#);
    let e = strict_err(&text);
    assert!(
        matches!(&e, LoadError::Strict { warning: LoadWarning::MasslessRotaryInertia { link, .. } } if link == "hub"),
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
