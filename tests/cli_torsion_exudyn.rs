//! Bending-torsion coupling in a chain against a peer library: the rolled two-link arm
//! (robots/two_link_arm_roll30.urdf) with twisting links (`modes_t`, docs/model.md §9) against Exudyn's
//! geometrically exact 3-D beams with the bars' own torsion stiffness GJ.
//!
//! Reference: bench/compare/results/two_link_twist_exudyn_reference.csv, written by
//! `bench/compare/two_link_exudyn.py --twist --twist-refine` (Exudyn 1.13.6, its header has the settings):
//! the finest histories (64 elements per link, h = 0.625 ms) of the benchmark manoeuvre (shoulder
//! cycloidal:1.2,1.6, elbow cycloidal:0.8,0.8, gravity off, 3 s) and of the same manoeuvre with both angles
//! × 0.1. Both codes use the
//! same G = E/(2(1 + 0.33)), the same J (Roark's rectangle formula, flexlink::Section::rectangle) and the
//! same polar inertia ρ(I_y + I_z). Error of a quantity: max_t |y − y_ref| / max_t |y_ref|.
//!
//! What was measured (BENCHMARKS.md, the rolled arm's torsion): with the bars' GJ, Exudyn's link-1
//! out-of-plane tip deflection moves by 86 % and link 2's tip height by 39 % from its torsion-rigid model;
//! flexrobot without twist is 70 % and 31 % off the reference, with twist (1 mode per link, the files' 2
//! loaded bending modes, RODAS4 at rtol 1e-6) 11 % and 3.9 % at the full motion, which is the size of the
//! gap of the two torsion-rigid models (13 % and 6.6 %: the beam's geometric nonlinearity, which flexrobot
//! keeps to second order), and at a tenth of the motion, where that gap drops out, 2.2e-3 and 4.9e-4
//! (torsion-rigid: 2.4e-2 and 6.2e-3). The tolerances below are the measured figures (in each test) with a
//! margin of 1.5 to 3, rounded: the integration's rtol and a change of build or platform move them far less,
//! while part of the small-motion gap is the reference's own discretization (on link 1's v the 32-element
//! run at h = 2.5 ms is 3.7e-3 off the reference, the 64-element one at h = 1.25 ms 1.2e-3). Each test also
//! checks that the torsion-rigid arm fails the same tolerance on the quantities the twist moves, so that it
//! is the twist that closes the gap.

mod cli_support;

use cli_support::{TempDir, TempRobot, flexrobot, text};
use std::collections::HashMap;
use std::path::Path;

const QUANTITIES: [&str; 7] = [
    "tip_w:link1",
    "tip_v:link1",
    "tip_w:link2",
    "tip_v:link2",
    "ee_x",
    "ee_y",
    "ee_z",
];

/// The reference CSV's columns by name (`t`, `e64h0.625ms/1/tip_w:link1`, ...), the `#` header skipped.
fn reference() -> HashMap<String, Vec<f64>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("bench/compare/results/two_link_twist_exudyn_reference.csv");
    columns(&std::fs::read_to_string(&path).unwrap())
}

fn columns(body: &str) -> HashMap<String, Vec<f64>> {
    let mut lines = body.lines().filter(|l| !l.starts_with('#'));
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, field) in cols.iter_mut().zip(line.split(',')) {
            c.push(field.parse().unwrap());
        }
    }
    names.into_iter().zip(cols).collect()
}

/// The shipped rolled arm, with `modes_t` twist modes on both links and G from ν = 0.33 (none for 0).
fn arm(modes_t: usize) -> String {
    let shipped =
        std::fs::read_to_string(testkit::robots::robot_path("two_link_arm_roll30.urdf")).unwrap();
    if modes_t == 0 {
        return shipped;
    }
    let (beam, material) = (r#"corrections="none""#, r#"density="2700"/>"#);
    assert_eq!(shipped.matches(beam).count(), 2);
    assert_eq!(shipped.matches(material).count(), 2);
    let twisting = shipped
        .replace(beam, &format!(r#"corrections="none" modes_t="{modes_t}""#))
        .replace(material, r#"density="2700" poisson="0.33"/>"#);
    // A twisting beam's rigid limit carries its sections' polar inertia: the <inertial>s follow.
    flexrobot::inertials::carry_attachments(&shipped, &twisting)
}

/// `flexrobot simulate` of the manoeuvre at `scale`, RODAS4 at rtol 1e-6: the CSV's columns.
fn simulate(modes_t: usize, scale: f64) -> HashMap<String, Vec<f64>> {
    let robot = TempRobot::new(&format!("exudyn-twist-{modes_t}-{scale}"), &arm(modes_t));
    let dir = TempDir::new(&format!("exudyn-twist-{modes_t}-{scale}"));
    let csv = dir.0.join("run.csv");
    let (shoulder, elbow) = (
        format!("shoulder=cycloidal:{},1.6", 1.2 * scale),
        format!("elbow=cycloidal:{},0.8", 0.8 * scale),
    );
    let out = flexrobot()
        .args(["simulate", robot.0.to_str().unwrap(), "--t-end", "3"])
        .args(["--prescribe", &shoulder, "--prescribe", &elbow])
        .args(["--gravity", "off", "--method", "rodas", "--rtol", "1e-6"])
        .args(["--atol", "1e-8", "--dt-out", "0.005", "-q", "--out"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    columns(&std::fs::read_to_string(&csv).unwrap())
}

/// Per quantity, max_t |y − y_ref| / max_t |y_ref| against the reference at `scale` ("1" or "0.1").
fn errors(run: &HashMap<String, Vec<f64>>, scale: &str) -> HashMap<&'static str, f64> {
    let r = reference();
    assert_eq!(run["t"].len(), r["t"].len());
    for (a, b) in run["t"].iter().zip(&r["t"]) {
        assert!((a - b).abs() < 1e-9, "sample times {a} and {b}");
    }
    QUANTITIES
        .iter()
        .map(|&q| {
            let (y, y_ref) = (&run[q], &r[&format!("e64h0.625ms/{scale}/{q}")]);
            let peak = y_ref.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let gap = y
                .iter()
                .zip(y_ref)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            (q, gap / peak)
        })
        .collect()
}

fn check(scale: &str, tolerance: &[(&str, f64)], rigid_fails: &[&str]) {
    let s: f64 = scale.parse().unwrap();
    let twist = errors(&simulate(1, s), scale);
    let rigid = errors(&simulate(0, s), scale);
    for &(q, tol) in tolerance {
        assert!(
            twist[q] <= tol,
            "scale {scale}, {q}: the twisting arm is {:.2e} off Exudyn (tolerance {tol:.1e}); all: {twist:?}",
            twist[q]
        );
        if rigid_fails.contains(&q) {
            assert!(
                rigid[q] > tol,
                "scale {scale}, {q}: the torsion-rigid arm is within {tol:.1e} too ({:.2e})",
                rigid[q]
            );
        }
    }
}

#[test]
fn the_twisting_arm_follows_exudyn_with_the_bars_gj_at_a_tenth_of_the_motion() {
    // Linear regime: measured 2.3e-4, 2.2e-3, 6.5e-4, 6.5e-4, 6.9e-7, 2.4e-5, 4.9e-4.
    let tol = [
        ("tip_w:link1", 5e-4),
        ("tip_v:link1", 4e-3),
        ("tip_w:link2", 1.5e-3),
        ("tip_v:link2", 1.5e-3),
        ("ee_x", 2e-6),
        ("ee_y", 6e-5),
        ("ee_z", 1e-3),
    ];
    // torsion-rigid: tip_v:link1 2.4e-2, tip_v:link2 4.7e-3, ee_z 6.2e-3
    check("0.1", &tol, &["tip_v:link1", "tip_v:link2", "ee_z"]);
}

#[test]
fn the_twisting_arm_follows_exudyn_with_the_bars_gj_at_the_full_motion() {
    // The geometric gap of the torsion-rigid pair remains (4.5e-2, 0.13, 5.3e-2, 4.5e-2, 6.5e-3, 1.2e-3,
    // 6.6e-2); measured with twist 4.5e-2, 0.11, 5.0e-2, 4.8e-2, 6.5e-3, 1.1e-3, 3.9e-2.
    let tol = [
        ("tip_w:link1", 7e-2),
        ("tip_v:link1", 0.17),
        ("tip_w:link2", 7.5e-2),
        ("tip_v:link2", 7e-2),
        ("ee_x", 1e-2),
        ("ee_y", 2e-3),
        ("ee_z", 6e-2),
    ];
    // torsion-rigid: tip_v:link1 0.70, tip_v:link2 0.13, ee_z 0.31
    check("1", &tol, &["tip_v:link1", "tip_v:link2", "ee_z"]);
}
