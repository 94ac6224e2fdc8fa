//! The robots people already have: every URDF file of example-robot-data 6.0.0 (PyPI) loads or is refused
//! by the rule of `docs/urdf-extension.md` ("Loading existing URDF files"), with the warnings the rule
//! predicts, and with joint dynamics off its rigid inverse dynamics equals Pinocchio's to 1e-12 of the
//! torque scale at three seeded states, fixed base.
//!
//! Reference: Pinocchio (PyPI `pin`, version in the JSON header) on the same files after the rule's inertia
//! repair, and the rule's warning counts computed independently with numpy, both by
//! `bench/reference/pinocchio_corpus.py`, committed as `bench/reference/pinocchio_corpus.json`.
//!
//! The files are not in the repository: set `FLEXROBOT_URDF_CORPUS` to the package's `robots/` directory
//! (`.ci/run` installs the package and sets it). Unset, the test prints a note and passes; set to a
//! directory that lacks a file, it fails.

use chain::{
    ChainModel, ChainWorkspace, InertiaRepair, LoadError, LoadOptions, LoadWarning, from_file_with,
    inverse_dynamics,
};
use serde_json::Value;
use std::path::PathBuf;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn corpus_dir() -> Option<PathBuf> {
    let Some(dir) = std::env::var_os("FLEXROBOT_URDF_CORPUS") else {
        println!(
            "note: FLEXROBOT_URDF_CORPUS is not set; the example-robot-data corpus test is skipped \
             (.ci/run sets it)"
        );
        return None;
    };
    let dir = PathBuf::from(dir);
    assert!(
        dir.is_dir(),
        "FLEXROBOT_URDF_CORPUS={} is not a directory",
        dir.display()
    );
    Some(dir)
}

fn reference() -> Value {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/../bench/reference/pinocchio_corpus.json"))
        .expect("committed reference");
    serde_json::from_str(&text).expect("JSON")
}

/// The warnings by the reference's classes.
fn counts(warnings: &[LoadWarning]) -> [usize; 5] {
    let mut c = [0; 5];
    for w in warnings {
        match w {
            LoadWarning::NonPhysicalInertia {
                repair: InertiaRepair::Kept,
                ..
            } => c[0] += 1,
            LoadWarning::NonPhysicalInertia { .. } => c[1] += 1,
            LoadWarning::MasslessRotaryInertia { .. } => c[2] += 1,
            LoadWarning::NonStandardElement { .. } => c[3] += 1,
            LoadWarning::UnnamedRobot { .. } => c[4] += 1,
            _ => panic!("a warning the reference does not classify: {w}"),
        }
    }
    c
}

#[test]
fn example_robot_data_loads_by_the_rule_and_matches_pinocchio() {
    let Some(dir) = corpus_dir() else {
        return;
    };
    let data = reference();
    let files = data["files"].as_object().expect("files");
    assert_eq!(
        files.len(),
        69,
        "the 69 URDF files of example-robot-data 6.0.0"
    );
    let off = LoadOptions::default().joint_dynamics(false);
    let strict = LoadOptions::default().strict(true);
    let (mut loaded, mut warned, mut refused, mut worst) = (0, 0, 0, 0.0f64);
    for (rel, entry) in files {
        let path = dir.join(rel);
        assert!(
            path.is_file(),
            "{} is missing from FLEXROBOT_URDF_CORPUS={}",
            rel,
            dir.display()
        );
        let result = from_file_with(&path, &off);
        if let Some(reason) = entry.get("refused") {
            // The only refusal the rule makes in this corpus: a <robot> with no <link> (Pinocchio refuses
            // the file too). The error names <robot>'s line.
            assert_eq!(reason, "no <link>");
            match result {
                Err(LoadError::MissingElement { child, line, .. }) => {
                    assert_eq!(child, "link", "{rel}");
                    assert!(line > 1, "{rel}: the line of <robot>, after the comments");
                }
                other => panic!("{rel}: expected the missing-<link> error, got {other:?}"),
            }
            refused += 1;
            continue;
        }
        let robot = result.unwrap_or_else(|e| panic!("{rel}: {e}"));
        loaded += 1;
        let w = &entry["warnings"];
        let want = [
            "inertia_kept",
            "inertia_projected",
            "massless_rotary",
            "non_standard_kinds",
            "unnamed_robot",
        ]
        .map(|k| w[k].as_u64().expect("count") as usize);
        assert_eq!(counts(robot.warnings()), want, "{rel}: warnings by class");
        for warning in robot.warnings() {
            assert!(warning.line() > 0, "{rel}: {warning}");
        }
        if robot.warnings().is_empty() {
            from_file_with(&path, &strict).unwrap_or_else(|e| panic!("{rel} strictly: {e}"));
        } else {
            warned += 1;
            match from_file_with(&path, &strict) {
                Err(LoadError::Strict { warning }) => {
                    assert_eq!(&warning, &robot.warnings()[0], "{rel}")
                }
                other => panic!("{rel}: strict loading should fail, got {other:?}"),
            }
        }
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).expect("model");
        let names = model.coordinate_names();
        let joints: Vec<&str> = entry["joints"]
            .as_array()
            .expect("joints")
            .iter()
            .map(|j| j.as_str().expect("name"))
            .collect();
        assert_eq!(names.len(), joints.len(), "{rel}: coordinates");
        let perm: Vec<usize> = joints
            .iter()
            .map(|j| {
                names
                    .iter()
                    .position(|c| c == j)
                    .unwrap_or_else(|| panic!("{rel}: no coordinate {j}"))
            })
            .collect();
        let ours = |v: &[f64]| {
            let mut out = vec![0.0; v.len()];
            for (i, &k) in perm.iter().enumerate() {
                out[k] = v[i];
            }
            out
        };
        let mut ws = ChainWorkspace::<f64>::new(&model);
        for s in entry["states"].as_array().expect("states") {
            let (q, v, a) = (
                ours(&numbers(&s["q"])),
                ours(&numbers(&s["v"])),
                ours(&numbers(&s["a"])),
            );
            let tau_ref = numbers(&s["tau"]);
            let tau = inverse_dynamics(&model, &mut ws, &q, &v, &a).clone();
            let scale = tau_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, &k) in perm.iter().enumerate() {
                let d = (tau[k] - tau_ref[i]).abs() / scale;
                worst = worst.max(d);
                assert!(
                    d <= 1e-12,
                    "{rel}: joint {}: tau {} vs Pinocchio {} (scale {scale:e})",
                    joints[i],
                    tau[k],
                    tau_ref[i]
                );
            }
        }
    }
    println!(
        "example-robot-data: {loaded} load ({warned} with warnings), {refused} refused; max |tau - \
         tau_pinocchio| / max |tau_pinocchio| = {worst:.2e}"
    );
    assert_eq!(loaded + refused, 69);
}
