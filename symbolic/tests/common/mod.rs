//! Helpers shared by the symbolic integration tests: the shipped robots by stem and the f64 reference path
//! (the generator of states and the robot files come from `testkit`).
#![allow(dead_code)]

#[allow(unused_imports)]
pub use testkit::robots::robot_files;
#[allow(unused_imports)]
pub use testkit::{SplitMix, random_state};

use chain::{ChainModel, ChainWorkspace};
use std::path::{Path, PathBuf};

/// A shipped robot by file stem.
pub fn robot(stem: &str) -> PathBuf {
    testkit::robots::robot_path(&format!("{stem}.urdf"))
}

/// The model of a robot file with gravity on.
pub fn model(path: &Path) -> ChainModel {
    let r = chain::from_file(path).expect("shipped robots load");
    ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap()
}

/// (M row-major, h, q̈) of the generic f64 path.
pub fn reference(
    model: &ChainModel,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(model);
    let acc = chain::forward_dynamics(model, &mut ws, q, qd, tau)
        .expect("M positive definite at the test states")
        .as_slice()
        .to_vec();
    let m = (0..nq * nq).map(|k| ws.mass[(k / nq, k % nq)]).collect();
    (m, ws.bias.as_slice().to_vec(), acc)
}

/// max |a − b| / max |b| (the error relative to the vector's scale).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The backward error of accelerations `a` for M a = r (M row-major, from the f64 path): the residual
/// relative to the size of the terms, max_i |Σ_j M_ij a_j − r_i| / max_i (Σ_j |M_ij a_j| + |r_i|). It is
/// independent of M's conditioning (a forward comparison of two solves is not: their difference is bounded
/// by cond(M) times this).
pub fn backward_error(m: &[f64], a: &[f64], r: &[f64]) -> f64 {
    let n = a.len();
    let (mut res, mut size) = (0.0f64, 0.0f64);
    for i in 0..n {
        let (mut s, mut t) = (-r[i], r[i].abs());
        for j in 0..n {
            s += m[i * n + j] * a[j];
            t += (m[i * n + j] * a[j]).abs();
        }
        res = res.max(s.abs());
        size = size.max(t);
    }
    res / size.max(f64::MIN_POSITIVE)
}

/// cond₂(M) of a row-major symmetric positive definite M.
pub fn condition(m: &[f64]) -> f64 {
    let n = (m.len() as f64).sqrt() as usize;
    let ev = nalgebra::DMatrix::from_row_slice(n, n, m).symmetric_eigenvalues();
    ev.max() / ev.min()
}

/// Checks generated or symbolic accelerations `got` against the f64 path's `want` for M a = τ − h:
/// backward error ≤ 1e-12, and the forward difference within the linear-system bound cond(M)·10³ε (10³ε
/// for the ~10² operations behind each entry of M and h).
pub fn check_accelerations(
    what: &str,
    m: &[f64],
    h: &[f64],
    tau: &[f64],
    got: &[f64],
    want: &[f64],
) {
    // rel_err's max ignores NaN: a failed reference must fail here, not compare as equal.
    assert!(
        want.iter().all(|x| x.is_finite()),
        "{what}: the f64 path's q̈ is not finite (M not positive definite at this state)"
    );
    let r: Vec<f64> = tau.iter().zip(h).map(|(t, h)| t - h).collect();
    let be = backward_error(m, got, &r);
    assert!(be < 1e-12, "{what}: backward error {be:e}");
    let bound = condition(m) * 1e3 * f64::EPSILON;
    let fe = rel_err(got, want);
    assert!(
        fe < bound,
        "{what}: qdd differs by {fe:e} > cond(M)·10³ε = {bound:e}"
    );
}
