//! Rigid limit: the rigid UR5's inverse dynamics, mass matrix, bias, forward dynamics, kinetic energy and
//! tool-frame placement equal Pinocchio's to 1e-9.
//!
//! Reference: Pinocchio (PyPI `pin`, version in the JSON header) on the same `robots/ur5.urdf`, at ten seeded
//! random states, produced by `bench/reference/pinocchio_ur5.py` and committed as
//! `bench/reference/pinocchio_ur5.json`. Joints are matched by name.

use chain::{
    ChainModel, ChainWorkspace, bias_forces, forward_dynamics, forward_kinematics, from_file,
    inverse_dynamics, kinetic_energy, mass_matrix,
};
use serde_json::Value;

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn ur5_matches_pinocchio() {
    let root = env!("CARGO_MANIFEST_DIR");
    let text =
        std::fs::read_to_string(format!("{root}/../bench/reference/pinocchio_ur5.json")).unwrap();
    let data: Value = serde_json::from_str(&text).unwrap();
    let model = ChainModel::new(
        &from_file(testkit::robots::robot_path("ur5.urdf")).unwrap(),
        [0.0, 0.0, -9.81],
    )
    .unwrap();
    let names: Vec<String> = data["model"]["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    // perm[i] = our index of Pinocchio's coordinate i.
    let perm: Vec<usize> = names
        .iter()
        .map(|n| {
            model
                .coordinate_names()
                .iter()
                .position(|c| c == n)
                .expect("joint exists")
        })
        .collect();
    assert_eq!(model.nq(), 6);
    let ours = |v: &[f64]| {
        let mut out = vec![0.0; 6];
        for (i, &k) in perm.iter().enumerate() {
            out[k] = v[i];
        }
        out
    };
    let tool = model
        .bodies()
        .iter()
        .position(|b| b.name == "tool0")
        .expect("tool0 link");
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let mut worst = [0.0f64; 6];
    let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(1.0);
    for s in data["states"].as_array().unwrap() {
        let (q, v, a) = (
            ours(&vec_of(&s["q"])),
            ours(&vec_of(&s["v"])),
            ours(&vec_of(&s["a"])),
        );
        let tau = inverse_dynamics(&model, &mut ws, &q, &v, &a).clone();
        let tau_ref = vec_of(&s["rnea_tau"]);
        let scale = tau_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, &k) in perm.iter().enumerate() {
            worst[0] = worst[0].max(rel(tau[k], tau_ref[i], scale));
        }
        let m = mass_matrix(&model, &mut ws, &q).clone();
        let m_ref: Vec<Vec<f64>> = s["crba_M"].as_array().unwrap().iter().map(vec_of).collect();
        let mscale = m_ref
            .iter()
            .flatten()
            .fold(0.0f64, |acc, x| acc.max(x.abs()));
        for (i, &ki) in perm.iter().enumerate() {
            for (j, &kj) in perm.iter().enumerate() {
                worst[1] = worst[1].max(rel(m[(ki, kj)], m_ref[i][j], mscale));
            }
        }
        let h = bias_forces(&model, &mut ws, &q, &v).clone();
        let h_ref = vec_of(&s["nonlinear_effects"]);
        for (i, &k) in perm.iter().enumerate() {
            worst[2] = worst[2].max(rel(h[k], h_ref[i], scale));
        }
        let tau_in = ours(&vec_of(&s["aba_tau_in"]));
        let ddq = forward_dynamics(&model, &mut ws, &q, &v, &tau_in)
            .unwrap()
            .clone();
        let ddq_ref = vec_of(&s["aba_ddq"]);
        let ascale = ddq_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, &k) in perm.iter().enumerate() {
            worst[3] = worst[3].max(rel(ddq[k], ddq_ref[i], ascale));
        }
        let t = kinetic_energy(&model, &mut ws, &q, &v);
        worst[4] = worst[4].max(rel(t, s["kinetic_energy"].as_f64().unwrap(), t.abs()));
        forward_kinematics(&model, &mut ws, &q, &v, &a);
        let p = &ws.bodies[tool].position_world;
        let r = &ws.bodies[tool].rotation_world;
        let p_ref = vec_of(&s["frame_placement"]["translation"]);
        let r_ref: Vec<Vec<f64>> = s["frame_placement"]["rotation"]
            .as_array()
            .unwrap()
            .iter()
            .map(vec_of)
            .collect();
        for i in 0..3 {
            worst[5] = worst[5].max((p[i] - p_ref[i]).abs());
            for j in 0..3 {
                worst[5] = worst[5].max((r[(i, j)] - r_ref[i][j]).abs());
            }
        }
    }
    eprintln!(
        "UR5 vs Pinocchio, worst relative differences: ID {:e}, M {:e}, h {:e}, FD {:e}, T {:e}, tool0 pose {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
    for (what, w) in [
        "inverse dynamics",
        "mass matrix",
        "bias",
        "forward dynamics",
        "kinetic energy",
        "tool0 placement",
    ]
    .iter()
    .zip(worst)
    {
        assert!(w < 1e-9, "{what}: {w:e}");
    }
}
