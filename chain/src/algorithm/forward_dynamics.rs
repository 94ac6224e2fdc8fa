//! Forward dynamics of a chain: q̈ = M(q)⁻¹(τ − h(q, q̇)) by the Cholesky factorisation of M
//! ([`crate::linalg`]). The bias h is one Newton-Euler pass at q̈ = 0; M is the composite-inertia recursion
//! of [`crate::algorithm::mass_matrix`], which reuses that pass's position kinematics.

use crate::algorithm::mass_matrix::{bias_forces, composite_mass_matrix};
use crate::linalg::{cholesky, cholesky_solve};
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::DVector;
use thiserror::Error;

/// Why [`forward_dynamics`] has no accelerations.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ForwardDynamicsError {
    /// M(q) is not positive definite: the Cholesky pivot of this coordinate is not positive and finite (a
    /// coordinate without inertia, or deflections far outside the small-deflection range).
    #[error(
        "the mass matrix is not positive definite at this state: pivot of coordinate `{coordinate}` is {pivot:e} (deflections outside the small-deflection range?)"
    )]
    NotPositiveDefinite {
        /// The coordinate whose pivot failed.
        coordinate: String,
        /// The pivot's value.
        pivot: f64,
    },
}

/// The accelerations q̈ = M(q)⁻¹(τ − h(q, q̇)) for generalised forces `tau` (joint torques or forces; modal
/// forces, usually zero). M is factorised by Cholesky without pivoting (M is symmetric positive definite for
/// small deflections). The result is left in `ws.acceleration`. No heap allocation for fixed-size scalars.
///
/// # Errors
/// [`ForwardDynamicsError::NotPositiveDefinite`] naming the coordinate whose pivot fails; `ws.acceleration`
/// then holds τ − h.
pub fn forward_dynamics<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    tau: &[S],
) -> Result<&'w DVector<S>, ForwardDynamicsError> {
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
    cholesky(nq, |i, j| m[(i, j)].clone(), factor).map_err(|e| {
        ForwardDynamicsError::NotPositiveDefinite {
            coordinate: model.coordinate_names[e.index].clone(),
            pivot: e.pivot,
        }
    })?;
    cholesky_solve(factor, nq, acceleration.as_mut_slice());
    Ok(&ws.acceleration)
}
