//! Load errors of the twist's attributes (docs/urdf-extension.md, `modes_t`): the shear modulus or Poisson's
//! ratio, the section's torsion constant and polar moment, the twist's damping ratios and mode count, each
//! naming the element, the link, the attribute and the line.
//!
//! The rig and the helpers are in `load_errors_support/mod.rs`.

mod load_errors_support;

use chain::{LoadError, from_str};
use load_errors_support::*;

const MATERIAL: &str = r#"<flex:material youngs_modulus="70e9" density="2700"/>"#;

/// The rig's beam twisting with two modes, its material given `shear`.
fn twisting(shear: &str) -> String {
    let text = rig_with(r#"modes="2">"#, r#"modes="2" modes_t="2">"#);
    edit(
        &text,
        MATERIAL,
        &format!(r#"<flex:material youngs_modulus="70e9" density="2700" {shear}/>"#),
    )
}

#[test]
fn a_twisting_rig_loads_with_g_from_poissons_ratio() {
    // G = E/(2(1 + ν)) for an isotropic material: 70 GPa and ν = 0.25 give 28 GPa.
    let robot = from_str(&twisting(r#"poisson="0.25""#)).unwrap();
    let beam = robot.link("beam").unwrap();
    let g = beam.beam().unwrap().shear_modulus_value().unwrap();
    assert!((g - 28e9).abs() < 1e-3, "{g}");
    let f = beam.flexible().unwrap();
    assert_eq!(f.modes_t(), 2);
    let names = robot.graph().coordinates();
    assert!(names.iter().any(|c| c.name == "beam.t2"), "{names:?}");
}

#[test]
fn a_twisting_beam_without_a_shear_modulus_names_the_material() {
    let text = rig_with(r#"modes="2">"#, r#"modes="2" modes_t="1">"#);
    let e = load_err(&text);
    let line = line_of(&text, "<flex:material");
    assert!(
        matches!(&e, LoadError::MissingForTwist { element: "flex:material", owner, line: l, .. }
            if *owner == in_link("beam") && *l == line),
        "{e:?}"
    );
    let msg = e.to_string();
    assert_line(&msg, line);
    assert_names(
        &msg,
        &["<flex:material>", "link `beam`", "shear_modulus", "poisson"],
    );
}

#[test]
fn a_twisting_general_section_without_a_torsion_constant_names_the_section() {
    let text = twisting(r#"shear_modulus="26e9""#);
    let text = edit(
        &text,
        r#"<flex:rectangle along_y="0.002" along_z="0.040"/>"#,
        r#"<flex:section area="8e-5" i_y="1.0667e-8" i_z="2.6667e-11"/>"#,
    );
    let text = edit(&text, r#"face="+y"/>"#, r#"face="+y" offset="0.001"/>"#);
    let e = load_err(&text);
    let line = line_of(&text, "<flex:section");
    assert!(
        matches!(&e, LoadError::MissingForTwist { element: "flex:section", attribute: "torsion", line: l, .. }
            if *l == line),
        "{e:?}"
    );
    assert_names(
        &e.to_string(),
        &["<flex:section>", "link `beam`", "`torsion`"],
    );
}

#[test]
fn non_physical_shear_modulus_and_poisson_ratio() {
    let with =
        |attrs: &str| format!(r#"<flex:material youngs_modulus="70e9" density="2700" {attrs}/>"#);
    for bad in NOT_POSITIVE {
        let text = rig_with(MATERIAL, &with(&format!(r#"shear_modulus="{bad}""#)));
        let e = load_err(&text);
        let line = line_of(&text, "shear_modulus=");
        assert!(
            matches!(&e, LoadError::NonPhysical { element, owner, attribute, line: l, .. }
                if element == "flex:material" && *owner == in_link("beam")
                    && attribute == "shear_modulus" && *l == line),
            "shear_modulus = {bad}: {e:?}"
        );
        assert_line(&e.to_string(), line);
    }
    // An isotropic material is stable for −1 < ν ≤ ½.
    for bad in ["-1", "-2", "0.6", "NaN", "inf"] {
        let text = rig_with(MATERIAL, &with(&format!(r#"poisson="{bad}""#)));
        let e = load_err(&text);
        assert!(
            matches!(&e, LoadError::NonPhysical { attribute, .. } if attribute == "poisson"),
            "poisson = {bad}: {e:?}"
        );
        assert_names(
            &e.to_string(),
            &["<flex:material>", "`poisson`", "(−1, 0.5]"],
        );
    }
    // Both at once is ambiguous.
    let text = rig_with(MATERIAL, &with(r#"shear_modulus="26e9" poisson="0.33""#));
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, .. } if attribute == "poisson"),
        "{e:?}"
    );
}

#[test]
fn a_torsion_constant_above_the_polar_moment_is_refused() {
    // St-Venant: J ≤ I_y + I_z for every section (equal for circles and rings).
    let text = twisting(r#"shear_modulus="26e9""#);
    let text = edit(
        &text,
        r#"<flex:rectangle along_y="0.002" along_z="0.040"/>"#,
        r#"<flex:section area="8e-5" i_y="1.0e-8" i_z="2.0e-9" torsion="1.3e-8"/>"#,
    );
    let text = edit(&text, r#"face="+y"/>"#, r#"face="+y" offset="0.001"/>"#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::NonPhysical { element, attribute, .. }
            if element == "flex:section" && attribute == "torsion"),
        "{e:?}"
    );
    assert_names(&e.to_string(), &["`torsion`", "I_y + I_z"]);
    from_str(&edit(&text, r#"torsion="1.3e-8""#, r#"torsion="1.2e-8""#))
        .expect("J = I_y + I_z (a circle's) loads");
}

#[test]
fn non_physical_polar_moment() {
    let el = r#"<flex:section area="8e-5" i_y="1.0e-8" i_z="2.0e-9" torsion="1.0e-9" polar_moment="1.2e-8"/>"#;
    let base = rig_with(r#"<flex:rectangle along_y="0.002" along_z="0.040"/>"#, el);
    let base = edit(&base, r#"face="+y"/>"#, r#"face="+y" offset="0.001"/>"#);
    from_str(&base).expect("the section with a polar moment loads");
    for bad in NOT_POSITIVE {
        let new = format!(r#"polar_moment="{bad}""#);
        let text = edit(&base, r#"polar_moment="1.2e-8""#, &new);
        let e = load_err(&text);
        assert!(
            matches!(&e, LoadError::NonPhysical { attribute, line, .. }
                if attribute == "polar_moment" && *line == line_of(&text, &new)),
            "{bad}: {e:?}"
        );
    }
}

#[test]
fn twist_damping_lists_match_the_twist_modes() {
    let text = twisting(r#"shear_modulus="26e9""#);
    let text = edit(
        &text,
        r#"<flex:damping w="0.01 0.02" v="0.005"/>"#,
        r#"<flex:damping w="0.01 0.02" v="0.005" t="0.01 0.02 0.03"/>"#,
    );
    let e = load_err(&text);
    assert!(
        matches!(
            &e,
            LoadError::ModeListLength {
                plane: "t",
                given: 3,
                modes: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert_names(&e.to_string(), &["`t` lists 3 ratios for 2 modes"]);
    let ok = edit(&text, r#"t="0.01 0.02 0.03""#, r#"t="0.01 0.02""#);
    let robot = from_str(&ok).unwrap();
    assert_eq!(
        robot.link("beam").unwrap().beam().unwrap().damping_t,
        [0.01, 0.02]
    );
}

#[test]
fn too_many_twist_modes_name_modes_t() {
    let text = twisting(r#"shear_modulus="26e9""#);
    let text = edit(&text, r#"modes_t="2""#, r#"modes_t="1000""#);
    let e = load_err(&text);
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, .. } if attribute == "modes_t"),
        "{e:?}"
    );
    assert_names(&e.to_string(), &["`modes_t`", "1000"]);
}
