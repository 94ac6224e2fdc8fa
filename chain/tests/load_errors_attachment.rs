//! A flexible link's standard `<inertial>` is the whole link's rigid limit (docs/urdf-extension.md, "The
//! standard `<inertial>` of a flexible link"): the loader splits it into the beam and the attachment, and a
//! remainder that is no rigid body is a typed error naming the link and the line.
//!
//! Reference: the rig's beam is a slender bar of 1.2 m, 0.002 × 0.040 m, ρ = 2700 kg/m³: mass
//! ρAL = 0.2592 kg, centre of mass at L/2 = 0.6 m, I_yy = I_zz = ρAL·L²/12 = 0.031104 kg·m² about it and
//! I_xx = 0 (a torsion-free beam's sections carry no polar inertia, docs/model.md §9.2); the other numbers
//! are parallel-axis sums of it with a point mass, written out in each case.

#[path = "load_errors_support/mod.rs"]
mod support;

use chain::{AttachmentProblem, LoadError, from_str};
use support::{RIG, line_of, rig_with};

const BEAM: &str = "  <link name=\"beam\">\n";

/// The rig with the beam link given `<inertial>` (origin x, mass, ixx, iyy, izz), its lines marked.
fn rig_inertial(x: &str, mass: &str, ixx: &str, iyy: &str, izz: &str) -> String {
    rig_with(
        BEAM,
        &format!(
            "  <link name=\"beam\">\n    <inertial>\n      <origin xyz=\"{x} 0 0\" rpy=\"0 0 0\"/>\n      \
             <mass value=\"{mass}\"/>\n      <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" \
             izz=\"{izz}\"/>\n    </inertial>\n"
        ),
    )
}

fn attachment_error(text: &str) -> (AttachmentProblem, u32, String) {
    match from_str(text) {
        Err(e @ LoadError::Attachment { .. }) => {
            let message = e.to_string();
            let LoadError::Attachment {
                link,
                problem,
                line,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(link, "beam");
            assert!(message.contains(&format!("line {line}")), "{message}");
            assert!(message.contains("link `beam`"), "{message}");
            (problem, line, message)
        }
        other => panic!("expected an attachment error, got {other:?}"),
    }
}

#[test]
fn less_mass_than_the_beam_is_a_negative_mass_at_the_mass_line() {
    // Old-rule style: the <inertial> holds a 0.2 kg body only, lighter than the 0.2592 kg beam.
    let text = rig_inertial("0.6", "0.2", "1e-6", "0.03", "0.03");
    let (problem, line, message) = attachment_error(&text);
    match problem {
        AttachmentProblem::NegativeMass { mass, beam_mass } => {
            assert!((mass + 0.0592).abs() < 1e-12, "{mass}");
            assert!((beam_mass - 0.2592).abs() < 1e-15, "{beam_mass}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(line, line_of(&text, "<mass value=\"0.2\"/>"));
    assert!(message.contains("negative mass"), "{message}");
}

#[test]
fn an_indefinite_remainder_is_not_positive_at_the_inertia_line() {
    // Beam + 0.1 kg at its centre with diag(1e-4, -1e-4, 1e-4): the remainder has a negative moment.
    let text = rig_inertial("0.6", "0.3592", "1e-4", "0.031004", "0.031204");
    let (problem, line, message) = attachment_error(&text);
    let AttachmentProblem::NotPositive { moments } = problem else {
        panic!("{problem:?}");
    };
    assert!((moments[0] + 1e-4).abs() < 1e-12, "{moments:?}");
    assert_eq!(line, line_of(&text, "<inertia ixx=\"1e-4\""));
    assert!(message.contains("not positive semidefinite"), "{message}");
}

#[test]
fn a_remainder_against_the_triangle_inequality_is_refused_at_the_inertia_line() {
    // Remainder diag(1e-4, 1e-4, 5e-4) at the beam's centre: 1e-4 + 1e-4 < 5e-4.
    let text = rig_inertial("0.6", "0.3592", "1e-4", "0.031204", "0.031604");
    let (problem, line, message) = attachment_error(&text);
    let AttachmentProblem::Triangle { moments } = problem else {
        panic!("{problem:?}");
    };
    assert!((moments[2] - 5e-4).abs() < 1e-12, "{moments:?}");
    assert_eq!(line, line_of(&text, "<inertia ixx=\"1e-4\""));
    assert!(message.contains("triangle inequality"), "{message}");
}

#[test]
fn a_massless_remainder_with_inertia_is_refused() {
    // The beam's mass exactly, but 1e-4 kg·m² more about x: rotary inertia without mass.
    let text = rig_inertial("0.6", "0.2592", "1e-4", "0.031104", "0.031104");
    let (problem, line, _) = attachment_error(&text);
    assert_eq!(problem, AttachmentProblem::Massless);
    assert_eq!(line, line_of(&text, "<inertia ixx=\"1e-4\""));
}

#[test]
fn the_beams_own_rigid_limit_in_decimals_is_no_attachment() {
    // 0.2592 and 0.031104 are the closed forms rounded to decimal: zero up to rounding.
    let text = rig_inertial("0.6", "0.2592", "0", "0.031104", "0.031104");
    let r = from_str(&text).unwrap();
    let beam = r.link("beam").unwrap();
    assert!(beam.inertial.is_none(), "{:?}", beam.inertial);
    let total = beam.rigid_limit().unwrap();
    assert!((total.mass - 0.2592).abs() < 1e-15);
    assert!((total.origin.xyz[0] - 0.6).abs() < 1e-15);
    assert!((total.inertia[3] - 0.031104).abs() < 1e-15);
}

#[test]
fn a_link_without_inertial_is_the_beam_alone() {
    let r = from_str(RIG).unwrap();
    let beam = r.link("beam").unwrap();
    assert!(beam.inertial.is_none());
    assert!((beam.mass() - 0.2592).abs() < 1e-15);
}

#[test]
fn a_point_mass_at_the_tip_is_recovered_as_the_attachment() {
    // Beam + 0.5 kg at x = 1.2: M = 0.7592 kg, c = (0.2592·0.6 + 0.5·1.2)/M, and about c
    // I_yy = I_zz = 0.031104 + 0.2592(0.6 − c)² + 0.5(1.2 − c)², I_xx = 0.
    let (mb, ma) = (0.2592f64, 0.5f64);
    let m = mb + ma;
    let c = (mb * 0.6 + ma * 1.2) / m;
    let i = 0.031104 + mb * (0.6 - c).powi(2) + ma * (1.2 - c).powi(2);
    let text = rig_inertial(
        &format!("{c:?}"),
        &format!("{m:?}"),
        "0",
        &format!("{i:?}"),
        &format!("{i:?}"),
    );
    let r = from_str(&text).unwrap();
    let a = r.link("beam").unwrap().inertial.expect("an attachment");
    assert!((a.mass - 0.5).abs() < 1e-12, "{a:?}");
    assert!((a.origin.xyz[0] - 1.2).abs() < 1e-12, "{a:?}");
    for v in a.inertia {
        assert!(v.abs() < 1e-12, "{a:?}");
    }
}
