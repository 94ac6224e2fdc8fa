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
    // Cholesky M = L Lᵀ (lower triangle of ws.cholesky).
    for j in 0..nq {
        let mut d = ws.mass[(j, j)].clone();
        for k in 0..j {
            let l = ws.cholesky[(j, k)].clone();
            d -= l.clone() * l;
        }
        let ljj = d.sqrt();
        for i in j + 1..nq {
            let mut s = ws.mass[(i, j)].clone();
            for k in 0..j {
                s -= ws.cholesky[(i, k)].clone() * &ws.cholesky[(j, k)];
            }
            ws.cholesky[(i, j)] = s / &ljj;
        }
        ws.cholesky[(j, j)] = ljj;
    }
    // Solve L y = r, then Lᵀ x = y, in place.
    for i in 0..nq {
        let mut s = ws.acceleration[i].clone();
        for k in 0..i {
            s -= ws.cholesky[(i, k)].clone() * &ws.acceleration[k];
        }
        ws.acceleration[i] = s / &ws.cholesky[(i, i)];
    }
    for i in (0..nq).rev() {
        let mut s = ws.acceleration[i].clone();
        for k in i + 1..nq {
            s -= ws.cholesky[(k, i)].clone() * &ws.acceleration[k];
        }
        ws.acceleration[i] = s / &ws.cholesky[(i, i)];
    }
    &ws.acceleration
}
