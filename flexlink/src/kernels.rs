//! Allocation-free products of constant `f64` matrices with generic-scalar vectors.
//!
//! Written by hand because nalgebra's products need both operands of one scalar type: lifting the
//! constants to `S` would cost a dual×dual product (and an allocation) per entry where dual×f64 suffices.

use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// out[i] = Σ_j m[(r0 + i, c0 + j)] x[j], for i < out.len(), j < x.len().
#[inline]
pub(crate) fn block_mul_into<S: Scalar>(
    m: &DMatrix<f64>,
    r0: usize,
    c0: usize,
    x: &[S],
    out: &mut [S],
) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = S::zero();
        for (j, xj) in x.iter().enumerate() {
            acc.add_scaled(xj, m[(r0 + i, c0 + j)]);
        }
        *o = acc;
    }
}

/// out[i] = Σ_j m[(j, i)] x[j], for i < out.len(), j < x.len(): the product with the transpose.
#[inline]
pub(crate) fn block_mul_transpose_into<S: Scalar>(m: &DMatrix<f64>, x: &[S], out: &mut [S]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = S::zero();
        for (j, xj) in x.iter().enumerate() {
            acc.add_scaled(xj, m[(j, i)]);
        }
        *o = acc;
    }
}

/// Σ_i a[i] x[i] for a constant vector `a` (only the first x.len() entries of `a` are used).
#[inline]
pub(crate) fn dot_const<S: Scalar>(a: &[f64], x: &[S]) -> S {
    let mut acc = S::zero();
    for (ai, xi) in a.iter().zip(x) {
        acc.add_scaled(xi, *ai);
    }
    acc
}

/// Σ_i x[i] y[i].
#[inline]
pub(crate) fn dot<S: Scalar>(x: &[S], y: &[S]) -> S {
    let mut acc = S::zero();
    for (xi, yi) in x.iter().zip(y) {
        acc += xi.clone() * yi;
    }
    acc
}
