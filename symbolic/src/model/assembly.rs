//! The forms the generic algorithms run in: M in body frames and one collection pass over M, h and q̈.

use crate::expr::{Expr, collect_linear, size};
use chain::{ChainModel, ChainWorkspace};
use flexlink::Scalar;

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
