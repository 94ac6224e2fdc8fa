//! The body-frame composite-inertia mass matrix against its definition and against the root-coordinate one.
//!
//! Reference: M(q) is the Hessian of the kinetic energy in q̇, so its column i is M e_i = τ(q, 0, e_i) −
//! τ(q, 0, 0), with τ the (independent) recursive Newton-Euler inverse dynamics; and `chain::mass_matrix`
//! (the same recursion in root coordinates, itself checked against these columns in `mass_matrix.rs`).
//! `chain::mass_matrix_body_frames` must equal both to round-off, within 1e-12 of max |M|, on every shipped
//! robot at random states (joints O(1) rad, modal coordinates ≤ 2 mm).

use chain::{
    ChainModel, ChainWorkspace, from_file, inverse_dynamics, mass_matrix, mass_matrix_body_frames,
};
use nalgebra::DMatrix;

const ROBOTS: [&str; 5] = [
    "paper_rig_roll0.urdf",
    "paper_rig_roll15.urdf",
    "rotating_beam.urdf",
    "elbow_roll_arm.urdf",
    "ur5.urdf",
];

fn model(file: &str) -> ChainModel {
    let path = testkit::robots::robot_path(file);
    ChainModel::new(&from_file(&path).unwrap(), [0.0, 0.0, -9.81]).unwrap()
}

/// The oracle: columns τ(q, 0, e_i) − τ(q, 0, 0) of public inverse dynamics.
fn columns(m: &ChainModel, ws: &mut ChainWorkspace<f64>, q: &[f64]) -> DMatrix<f64> {
    let n = m.nq();
    let zero = vec![0.0; n];
    let tau0 = inverse_dynamics(m, ws, q, &zero, &zero).clone();
    let mut out = DMatrix::zeros(n, n);
    for i in 0..n {
        let mut e = zero.clone();
        e[i] = 1.0;
        let tau = inverse_dynamics(m, ws, q, &zero, &e);
        for r in 0..n {
            out[(r, i)] = tau[r] - tau0[r];
        }
    }
    out
}

#[test]
fn body_frame_composite_inertia_equals_columns_and_root_form_on_every_robot() {
    for file in ROBOTS {
        let m = model(file);
        let mut ws = ChainWorkspace::<f64>::new(&m);
        let mut seed = 0x2545f4914f6cdd1du64;
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..20 {
            let q: Vec<f64> = m
                .coordinate_names()
                .iter()
                .map(|name| {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    let u = 2.0 * ((seed >> 11) as f64 / (1u64 << 53) as f64) - 1.0;
                    let modal = name.contains(".w") || name.contains(".v");
                    u * if modal { 2e-3 } else { 1.5 }
                })
                .collect();
            let body = mass_matrix_body_frames(&m, &mut ws, &q).clone();
            let root = mass_matrix(&m, &mut ws, &q).clone();
            let oracle = columns(&m, &mut ws, &q);
            let scale = oracle.amax();
            let e_cols = (&body - &oracle).amax() / scale;
            let e_root = (&body - &root).amax() / scale;
            assert!(
                e_cols <= 1e-12,
                "{file}: differs from the columns by {e_cols:e}"
            );
            assert!(
                e_root <= 1e-12,
                "{file}: differs from mass_matrix by {e_root:e}"
            );
            worst = (worst.0.max(e_cols), worst.1.max(e_root));
        }
        eprintln!(
            "{file}: max |M_body − columns| / max |M| {:.1e}, |M_body − M_root| / max |M| {:.1e}",
            worst.0, worst.1
        );
    }
}
