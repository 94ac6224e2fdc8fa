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
//! flexrobot without twist is 64 % and 31 % off the reference. With twist (1 mode per link, the files' 2
//! loaded bending modes and `curvature="nonlinear"`, RODAS4 at rtol 1e-6) the arm is within 1.5e-3 (w₁),
//! 7.8e-3 (v₁), 2.1e-3 (w₂), 2.0e-3 (v₂) and 2.9e-3 (ee_z) at the full motion, about the 5e-3 within which
//! the two torsion-rigid models agree there (docs/model.md §2.8). The twist's turn of the flat bars'
//! principal axes in the bending energy (V_tb, docs/model.md §2.8) closes most of the gap: without it the
//! same arm is 0.11 (v₁), 5.4e-3 (w₂), 1.7e-2 (v₂) and 4.9e-2 (ee_z) off. At a tenth of the motion, where
//! the geometric terms drop out, the twisting arm is within 1.8e-3 (v₁) and 2.5e-4 (ee_z) (torsion-rigid:
//! 2.4e-2 and 6.5e-3). The tolerances below are the measured figures (in each test) with a margin of 1.5 to
//! 3, rounded: the integration's rtol and a change of build or platform move them far less, while part of
//! the small-motion gap is the reference's own discretization (on link 1's v the 32-element run at h = 2.5 ms is 3.7e-3 off the reference, the
//! 64-element one at h = 1.25 ms 1.2e-3). Each test also checks that the torsion-rigid arm fails the same
//! tolerance on the quantities the twist moves, so that it is the twist that closes the gap.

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
    eprintln!("scale {scale}: twisting {twist:?}; torsion-rigid {rigid:?}");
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
    // Linear regime: measured 1.1e-4, 1.8e-3, 5.1e-4, 6.3e-4, 2.4e-7, 7.0e-6, 2.5e-4.
    let tol = [
        ("tip_w:link1", 3e-4),
        ("tip_v:link1", 3.5e-3),
        ("tip_w:link2", 1e-3),
        ("tip_v:link2", 1e-3),
        ("ee_x", 6e-7),
        ("ee_y", 2e-5),
        ("ee_z", 5e-4),
    ];
    // torsion-rigid: tip_v:link1 2.4e-2, tip_v:link2 4.7e-3, ee_z 6.5e-3
    check("0.1", &tol, &["tip_v:link1", "tip_v:link2", "ee_z"]);
}

#[test]
fn the_twisting_arm_follows_exudyn_with_the_bars_gj_at_the_full_motion() {
    // Measured 1.5e-3, 7.8e-3, 2.1e-3, 2.0e-3, 2.0e-4, 4.8e-5, 2.9e-3.
    let tol = [
        ("tip_w:link1", 3e-3),
        ("tip_v:link1", 1.5e-2),
        ("tip_w:link2", 4e-3),
        ("tip_v:link2", 4e-3),
        ("ee_x", 4e-4),
        ("ee_y", 1e-4),
        ("ee_z", 6e-3),
    ];
    // torsion-rigid: tip_v:link1 0.64, tip_v:link2 8.4e-2, ee_z 0.31
    check("1", &tol, &["tip_v:link1", "tip_v:link2", "ee_z"]);
}
