//! Every shipped robot's rigid limit (`RobotDescription::rigid_limit`: every beam rigid, each flexible
//! link keeping its rigid-body inertia) has the inverse dynamics and mass matrix that Pinocchio computes
//! from the same file, read as a standard URDF (its flex: elements ignored, its flexible links' standard
//! `<inertial>`s their rigid limits, docs/urdf-extension.md), to 1e-10.
//!
//! Reference: Pinocchio (PyPI `pin`, version in the JSON header), `buildModelFromUrdf` with a fixed base, at
//! ten seeded states per robot, produced by `bench/reference/pinocchio_robots.py` and committed as
//! `bench/reference/pinocchio_robots.json`. Joints are matched by name. Pinocchio has no joint friction
//! or rotor inertia, so the drive terms (viscous friction b q̇, reflected rotor inertia N²J_r) are taken
//! out of flexrobot's side. The JSON records each file's SHA-256; a file edited since is regenerated with
//! the script.

use chain::{ChainModel, ChainWorkspace, from_file, inverse_dynamics, mass_matrix};
use serde_json::Value;

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn every_robot_rigid_limit_matches_pinocchio() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/../bench/reference/pinocchio_robots.json"))
        .unwrap();
    let data: Value = serde_json::from_str(&text).unwrap();
    let robots = data["robots"].as_object().unwrap();
    let files = testkit::robots::robot_files();
    assert_eq!(robots.len(), files.len(), "one entry per shipped robot");
    let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(1.0);
    for path in files {
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let r = &robots[stem];
        let robot = from_file(&path).unwrap().rigid_limit().unwrap();
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let names: Vec<&str> = r["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        assert_eq!(model.nq(), names.len(), "{stem}: joints only");
        // perm[i] = our index of Pinocchio's coordinate i.
        let perm: Vec<usize> = names
            .iter()
            .map(|n| {
                model
                    .coordinate_names()
                    .iter()
                    .position(|c| c == n)
                    .unwrap_or_else(|| panic!("{stem}: joint {n}"))
            })
            .collect();
        let n = names.len();
        let ours = |v: &[f64]| {
            let mut out = vec![0.0; n];
            for (i, &k) in perm.iter().enumerate() {
                out[k] = v[i];
            }
            out
        };
        // The drive terms Pinocchio does not have, per coordinate.
        let mut rotor = vec![0.0; n];
        let mut viscous = vec![0.0; n];
        for b in model.bodies() {
            if let Some(k) = b.coordinate {
                rotor[k] = b.rotor_inertia;
                viscous[k] = b.viscous_friction;
            }
        }
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let (mut worst_tau, mut worst_m) = (0.0f64, 0.0f64);
        for s in r["states"].as_array().unwrap() {
            let (q, v, a) = (
                ours(&vec_of(&s["q"])),
                ours(&vec_of(&s["v"])),
                ours(&vec_of(&s["a"])),
            );
            let tau = inverse_dynamics(&model, &mut ws, &q, &v, &a).clone();
            let tau_ref = vec_of(&s["rnea_tau"]);
            let scale = tau_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, &k) in perm.iter().enumerate() {
                let t = tau[k] - rotor[k] * a[k] - viscous[k] * v[k];
                worst_tau = worst_tau.max(rel(t, tau_ref[i], scale));
            }
            let m = mass_matrix(&model, &mut ws, &q).clone();
            let m_ref: Vec<Vec<f64>> = s["crba_M"].as_array().unwrap().iter().map(vec_of).collect();
            let mscale = m_ref
                .iter()
                .flatten()
                .fold(0.0f64, |acc, x| acc.max(x.abs()));
            for (i, &ki) in perm.iter().enumerate() {
                for (j, &kj) in perm.iter().enumerate() {
                    let own = m[(ki, kj)] - if ki == kj { rotor[ki] } else { 0.0 };
                    worst_m = worst_m.max(rel(own, m_ref[i][j], mscale));
                }
            }
        }
        eprintln!(
            "{stem}: rigid limit vs Pinocchio, worst relative difference: ID {worst_tau:.2e}, M {worst_m:.2e}"
        );
        assert!(worst_tau < 1e-10, "{stem}: inverse dynamics {worst_tau:e}");
        assert!(worst_m < 1e-10, "{stem}: mass matrix {worst_m:e}");
    }
}
