//! Kept parameters: the interpolated equations against the f64 model of a robot file edited to another
//! parameter value (an independent path: the loader reads the edited text), and the refusals.

mod common;

use chain::{ChainModel, ChainWorkspace};
use common::*;
use symbolic::{Basis, Parameter, SymbolicError, SymbolicRobot, Tape};

fn rig_text() -> String {
    std::fs::read_to_string(robot("paper_rig_roll15")).unwrap()
}

/// M and h of the symbolic robot at (q, q̇, params) against the f64 model of `text`.
fn compare(sym: &SymbolicRobot, text: &str, values: &[f64], rng: &mut SplitMix) -> f64 {
    let _scope = sym.context().enter();
    let r = chain::from_str(text).unwrap();
    let model = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let nq = sym.nq();
    let mut inputs = sym.q.clone();
    inputs.extend(&sym.qd);
    inputs.extend(sym.parameter_symbols());
    let roots: Vec<_> = sym.mass.iter().chain(&sym.bias).copied().collect();
    let tape = Tape::new(&roots, &inputs).unwrap();
    let mut worst = 0.0f64;
    for _ in 0..3 {
        let (q, qd) = random_state(rng, &sym.is_joint);
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let m = chain::mass_matrix(&model, &mut ws, &q).clone();
        let h = chain::bias_forces(&model, &mut ws, &q, &qd).clone();
        let mut x = q.clone();
        x.extend(&qd);
        x.extend(values);
        let got = tape.eval(&x);
        worst = worst.max(rel_err(&got[..nq * nq], m.transpose().as_slice()));
        worst = worst.max(rel_err(&got[nq * nq..], h.as_slice()));
    }
    worst
}

/// Reference: the rig file with E, the clamp's roll ζ_L and the hub offset h edited, loaded by the URDF
/// loader; to 1e-12 of the scale, as the states-only path (the interpolation systems are column-scaled and
/// small, so they add little round-off).
#[test]
fn kept_e_roll_and_hub_offset_equal_the_edited_robot_file() {
    let robot = chain::from_str(&rig_text()).unwrap();
    let keep: Vec<String> = ["E", "zeta_L", "h"].map(String::from).to_vec();
    let sym = SymbolicRobot::with_parameters(&robot, [0.0, 0.0, -9.81], &keep).unwrap();
    assert_eq!(sym.parameters.len(), 3);
    assert_eq!(sym.parameters[0].nominal, 70e9);
    let (e, roll, h) = (55e9, 0.4, 0.08);
    let text = rig_text()
        .replace(
            r#"youngs_modulus="70e9""#,
            &format!(r#"youngs_modulus="{e}""#),
        )
        .replace(
            r#"<origin xyz="0.05 0 0" rpy="0.2617993877991494 0 0"/>"#,
            &format!(r#"<origin xyz="{h} 0 0" rpy="{roll} 0 0"/>"#),
        );
    assert_ne!(text, rig_text());
    let err = compare(&sym, &text, &[e, roll, h], &mut SplitMix(3));
    println!("E, zeta_L, h kept: relative error {err:.1e}");
    assert!(err < 1e-12, "{err:e}");
    // And the nominal file at the nominal values.
    let err0 = compare(
        &sym,
        &rig_text(),
        &[70e9, 0.2617993877991494, 0.05],
        &mut SplitMix(4),
    );
    assert!(err0 < 1e-12, "{err0:e}");
}

/// Reference: the elbow-roll arm's file with the payload's mass edited (it hangs on the wrist, a rigid link
/// named explicitly), both beams pinned to clamped-free shapes, which do not depend on the payload.
#[test]
fn kept_payload_mass_equals_the_edited_robot_file() {
    let text = std::fs::read_to_string(robot("elbow_roll_arm")).unwrap();
    let text = text.replace("modes=\"2\">", "modes=\"2\" basis=\"clamped-free\">");
    assert_eq!(text.matches("basis=\"clamped-free\"").count(), 2);
    let robot = chain::from_str(&text).unwrap();
    let sym = SymbolicRobot::with_parameters(&robot, [0.0, 0.0, -9.81], &["mass:payload".into()])
        .unwrap();
    let edited = text.replace(
        "<mass value=\"0.5\"/>\n      <inertia ixx=\"3e-4\"",
        "<mass value=\"1.25\"/>\n      <inertia ixx=\"3e-4\"",
    );
    assert_ne!(edited, text);
    let err = compare(&sym, &edited, &[1.25], &mut SplitMix(5));
    println!("mass kept: relative error {err:.1e}");
    assert!(err < 1e-12, "{err:e}");
}

/// Reference: with the shipped (default, clamped-tip-mass) basis the payload is in the forearm's tip body,
/// so the forearm's mode shapes depend on its mass (docs/model.md §3.8): keeping it is refused, naming the
/// beam; a mass not carried by a loaded tip (the yaw housing, inboard of every beam) is kept.
#[test]
fn a_mass_in_a_loaded_tip_body_is_refused() {
    let arm = chain::from_file(robot("elbow_roll_arm")).unwrap();
    let g = [0.0, 0.0, -9.81];
    match SymbolicRobot::with_parameters(&arm, g, &["mass:payload".into()]) {
        Err(e @ SymbolicError::ChangesShapes { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("`payload`") && msg.contains("`forearm`"),
                "{msg}"
            );
        }
        other => panic!("expected ChangesShapes, got {:?}", other.err()),
    }
    match SymbolicRobot::with_parameters(&arm, g, &["mass:elbow_housing".into()]) {
        Err(SymbolicError::ChangesShapes { beam, .. }) => assert_eq!(beam, "upper_arm"),
        other => panic!("expected ChangesShapes, got {:?}", other.err()),
    }
    assert!(SymbolicRobot::with_parameters(&arm, g, &["mass:yaw_housing".into()]).is_ok());
}

/// Reference: h enters quadratically (T is quadratic in positions), so an affine basis must be refused by
/// the structural check, never returned silently wrong.
#[test]
fn a_wrong_basis_is_refused() {
    let robot = chain::from_str(&rig_text()).unwrap();
    let mut p = Parameter::parse("h", &robot).unwrap();
    p.basis = Basis::Affine;
    match SymbolicRobot::from_parameters(&robot, [0.0, 0.0, -9.81], vec![p]) {
        Err(SymbolicError::NotPolynomial { parameter, .. }) => assert_eq!(parameter, "h"),
        other => panic!("expected NotPolynomial, got {other:?}"),
    }
}

#[test]
fn unknown_ambiguous_and_wrong_targets_are_named() {
    let rig = chain::from_str(&rig_text()).unwrap();
    let arm = chain::from_file(robot("elbow_roll_arm")).unwrap();
    let g = [0.0, 0.0, -9.81];
    let err = |r, k: &str| SymbolicRobot::with_parameters(r, g, &[k.to_string()]).unwrap_err();
    assert!(matches!(
        err(&rig, "L"),
        SymbolicError::UnknownParameter { .. }
    ));
    match err(&arm, "EI_z") {
        SymbolicError::AmbiguousTarget { candidates, .. } => {
            assert_eq!(candidates, "upper_arm, forearm")
        }
        e => panic!("{e:?}"),
    }
    match err(&rig, "zeta_L:motor") {
        SymbolicError::BadTarget { candidates, .. } => assert_eq!(candidates, "clamp"),
        e => panic!("{e:?}"),
    }
    assert!(matches!(
        err(&rig, "mass"),
        SymbolicError::AmbiguousTarget { .. }
    ));
    // `m_p` could be a rigid link's mass or an added payload: refused, naming both.
    match err(&rig, "m_p") {
        e @ SymbolicError::ParameterName(_) => {
            let msg = e.to_string();
            assert!(msg.contains("`payload`") && msg.contains("`mass`"), "{msg}");
        }
        e => panic!("{e:?}"),
    }
    assert!(matches!(
        SymbolicRobot::with_parameters(&rig, g, &["h".into(), "h:clamp".into()]).unwrap_err(),
        SymbolicError::Duplicate { .. }
    ));
}
