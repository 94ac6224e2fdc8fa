//! Forward dynamics of a chain: q̈ = M(q)⁻¹(τ − h(q, q̇)) by a Cholesky factorisation of M. The bias h is
//! one Newton-Euler pass at q̈ = 0; M is the composite-inertia recursion of
//! [`crate::algorithm::mass_matrix`], which reuses that pass's position kinematics.

use crate::algorithm::mass_matrix::{bias_forces, composite_mass_matrix};
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::DVector;

/// The accelerations q̈ = M(q)⁻¹(τ − h(q, q̇)) for generalised forces `tau` (joint torques or forces; modal
/// forces, usually zero). M is factorised by Cholesky without pivoting (M is symmetric positive definite for
/// small deflections; no branch on a scalar's value). The result is left in `ws.acceleration`. No heap
/// allocation for fixed-size scalars.
pub fn forward_dynamics<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> &'w DVector<S> {
    let nq = model.nq();
    assert_eq!(tau.len(), nq, "`tau` must have length nq = {nq}");
    bias_forces(model, ws, q, qd);
    for i in 0..nq {
        ws.acceleration[i] = tau[i].clone() - &ws.bias[i];
    }
    // The Newton-Euler pass left the poses and mount partials of q in ws.bodies.
    composite_mass_matrix(model, ws, q);
    // Cholesky M = L Lᵀ (lower triangle of ws.cholesky), column by column so that every inner loop runs
    // over contiguous column-major storage; the reciprocal pivots are kept for the solves.
    let n = nq;
    let l = ws.cholesky.as_mut_slice();
    let m = ws.mass.as_slice();
    let inv = ws.inverse_pivots.as_mut_slice();
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j * n);
        let col = &mut rest[j..n];
        col.clone_from_slice(&m[j * n + j..j * n + n]);
        for k in 0..j {
            let lk = &done[k * n + j..k * n + n];
            let ljk = lk[0].clone();
            for (c, x) in col.iter_mut().zip(lk) {
                *c -= x.clone() * &ljk;
            }
        }
        let ljj = col[0].sqrt();
        let r = S::one() / &ljj;
        col[0] = ljj;
        for c in &mut col[1..] {
            *c *= r.clone();
        }
        inv[j] = r;
    }
    // Solve L y = r, then Lᵀ x = y, in place.
    let x = ws.acceleration.as_mut_slice();
    for j in 0..n {
        let y = x[j].clone() * &inv[j];
        for (xi, lij) in x[j + 1..].iter_mut().zip(&l[j * n + j + 1..j * n + n]) {
            *xi -= lij.clone() * &y;
        }
        x[j] = y;
    }
    for i in (0..n).rev() {
        let mut s = x[i].clone();
        for (lki, xk) in l[i * n + i + 1..i * n + n].iter().zip(&x[i + 1..]) {
            s -= lki.clone() * xk;
        }
        x[i] = s * &inv[i];
    }
    &ws.acceleration
}
