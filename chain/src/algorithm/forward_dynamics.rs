//! Forward dynamics of a chain: q̈ = M(q)⁻¹(τ − h(q, q̇)) by the Cholesky factorisation of M
//! ([`crate::linalg`]). The bias h is one Newton-Euler pass at q̈ = 0; M is the composite-inertia recursion
//! of [`crate::algorithm::mass_matrix`], which reuses that pass's position kinematics.

use crate::algorithm::mass_matrix::{bias_forces, composite_mass_matrix};
use crate::linalg::{cholesky, cholesky_solve};
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::DVector;

/// The accelerations q̈ = M(q)⁻¹(τ − h(q, q̇)) for generalised forces `tau` (joint torques or forces; modal
/// forces, usually zero). M is factorised by Cholesky without pivoting (M is symmetric positive definite for
/// small deflections); a mass matrix that is not (a deflection far outside the model's range) gives NaN
/// accelerations, as the square root of its failing pivot would. The result is left in
/// `ws.acceleration`. No heap allocation for fixed-size scalars.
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
    let ChainWorkspace {
        mass,
        cholesky: factor,
        acceleration,
        ..
    } = ws;
    let m = &*mass;
    if cholesky(nq, |i, j| m[(i, j)].clone(), factor).is_ok() {
        cholesky_solve(factor, nq, acceleration.as_mut_slice());
    } else {
        acceleration.fill(S::from(f64::NAN));
    }
    &ws.acceleration
}
