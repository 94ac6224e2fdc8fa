//! The forms the generic algorithms run in: M in body frames, the model with fixed rigid bodies merged,
//! and one collection pass over M, h and q̈.

use crate::expr::{Expr, collect_linear, size};
use chain::{ChainModel, ChainWorkspace, Motion, Mount};
use flexlink::Scalar;
use nalgebra::Matrix3;

/// The mass matrix, row-major, by `chain::mass_matrix_body_frames`: the composite-inertia recursion in
/// body frames, where rigid inertias, motion subspaces and rigid mounts are constants and only the joint
/// rotations and the beam mounts' poses depend on q (see the module docs for why this form). M is
/// symmetric (the chain is Lagrangian, `chain/tests/dynamics.rs`), so the upper triangle is the lower's
/// mirror and generated code computes each entry once. Generic, so that the symbolic path's derivatives
/// can be checked against dual numbers running the same code.
pub fn mass_matrix_rows<S: Scalar>(model: &ChainModel, q: &[S]) -> Vec<S> {
    let nq = model.nq();
    let mut ws = ChainWorkspace::<S>::new(model);
    let m = chain::mass_matrix_body_frames(model, &mut ws, q);
    let mut full = vec![S::zero(); nq * nq];
    for j in 0..nq {
        for i in j..nq {
            full[j * nq + i] = m[(i, j)].clone();
            full[i * nq + j] = m[(i, j)].clone();
        }
    }
    full
}

/// M, h and q̈ with their sums collected ([`collect_linear`], one pass over all three so that what they
/// share stays shared), unless that does not make them smaller.
pub(super) fn collect_all(
    nq: usize,
    mass: &[Expr],
    bias: &[Expr],
    acc: &[Expr],
) -> (Vec<Expr>, Vec<Expr>, Vec<Expr>) {
    let all: Vec<Expr> = mass.iter().chain(bias).chain(acc).copied().collect();
    let collected = collect_linear(&all);
    let mut out = if size(&collected).dag_operations < size(&all).dag_operations {
        collected
    } else {
        all
    };
    let acc = out.split_off(nq * nq + nq);
    let bias = out.split_off(nq * nq);
    (out, bias, acc)
}

/// The same chain with every rigid body that hangs by a fixed joint from a rigid parent merged into that
/// parent (its mass, first moment and inertia moved to the parent's frame, its children re-mounted on
/// the parent): the two move as one body, so M and h are unchanged (to round-off), and the generic
/// algorithms below do one body's work less per Newton-Euler pass (the elbow-roll arm's payload, fixed to
/// the wrist housing, saves it in each of the 13 mass-matrix columns). A body on a beam, or carrying a
/// beam, is kept as it is.
pub fn lump_fixed_bodies(model: &ChainModel) -> ChainModel {
    let mut out = model.clone();
    let rigid_fixed = |m: &ChainModel, b: usize| {
        let body = &m.bodies[b];
        body.motion == Motion::Fixed
            && body.flexible.is_none()
            && matches!(body.mount, Mount::Rigid { .. })
            && body.parent.is_some_and(|p| m.bodies[p].flexible.is_none())
    };
    while let Some(b) = (1..out.bodies.len()).find(|&b| rigid_fixed(&out, b)) {
        let body = out.bodies.remove(b);
        let (Some(p), Mount::Rigid { translation: r }) = (body.parent, body.mount) else {
            unreachable!("checked by rigid_fixed")
        };
        let rot = body.mount_rotation;
        // Xᵀ I X of the module chain::algorithm::mass_matrix: (m, Rh + m r, R I Rᵀ + 2(r·Rh)𝟙 − Rh rᵀ −
        // r (Rh)ᵀ + m(|r|²𝟙 − r rᵀ)).
        let h = rot * body.first_moment;
        let m = body.mass;
        let inertia = rot * body.inertia * rot.transpose()
            + Matrix3::identity() * (2.0 * r.dot(&h) + m * r.dot(&r))
            - h * r.transpose()
            - r * h.transpose()
            - r * r.transpose() * m;
        let parent = &mut out.bodies[p];
        parent.mass += m;
        parent.first_moment += h + r * m;
        parent.inertia += inertia;
        for c in out.bodies.iter_mut() {
            match c.parent {
                Some(x) if x == b => {
                    c.parent = Some(p);
                    if let Mount::Rigid { translation } = &mut c.mount {
                        *translation = r + rot * *translation;
                    }
                    c.mount_rotation = rot * c.mount_rotation;
                }
                Some(x) if x > b => c.parent = Some(x - 1),
                _ => {}
            }
        }
    }
    out
}
