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

/// Constant matrices of one column count stacked one below the other, column after column, for the
/// products of the small blocks that one state multiplies many times (the sections' slope integrals):
/// out = M x runs over the few columns (the shapes of one field), each a contiguous slice swept without an
/// index check, which at the few shapes of a link is most of a product's cost.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ColumnStack {
    rows: usize,
    data: Vec<f64>,
}

impl ColumnStack {
    /// The matrices `blocks` stacked one below the other.
    pub(crate) fn new(blocks: &[&DMatrix<f64>]) -> Self {
        let cols = blocks.first().map_or(0, |m| m.ncols());
        assert!(
            blocks.iter().all(|m| m.ncols() == cols),
            "stacked blocks have one column count"
        );
        let rows = blocks.iter().map(|m| m.nrows()).sum();
        let data = (0..cols)
            .flat_map(|j| {
                blocks
                    .iter()
                    .flat_map(move |m| m.column(j).iter().copied().collect::<Vec<_>>())
            })
            .collect();
        Self { rows, data }
    }

    /// out = M x (out.len() = rows, x.len() = columns), the columns summed in order. Performs no heap
    /// allocation.
    #[inline]
    pub(crate) fn mul_into<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        debug_assert_eq!(out.len(), self.rows);
        debug_assert_eq!(x.len() * self.rows, self.data.len());
        let mut columns = self.data.chunks_exact(self.rows.max(1));
        let (Some(x0), Some(c0)) = (x.first(), columns.next()) else {
            out.fill(S::zero()); // no columns (a field without shapes): structurally zero
            return;
        };
        for (o, m) in out.iter_mut().zip(c0) {
            *o = x0.clone() * *m;
        }
        for (xj, column) in x[1..].iter().zip(columns) {
            for (o, m) in out.iter_mut().zip(column) {
                o.add_scaled(xj, *m);
            }
        }
    }

    /// (ox, oy) = (M x, M y) in one sweep of M, each as [`Self::mul_into`] forms it.
    #[inline]
    pub(crate) fn mul2_into<S: Scalar>(&self, x: &[S], y: &[S], ox: &mut [S], oy: &mut [S]) {
        debug_assert_eq!((ox.len(), oy.len()), (self.rows, self.rows));
        debug_assert_eq!((x.len() * self.rows, y.len()), (self.data.len(), x.len()));
        let mut columns = self.data.chunks_exact(self.rows.max(1));
        let (Some(x0), Some(y0), Some(c0)) = (x.first(), y.first(), columns.next()) else {
            ox.fill(S::zero()); // no columns (a field without shapes): structurally zero
            oy.fill(S::zero());
            return;
        };
        for ((a, b), m) in ox.iter_mut().zip(oy.iter_mut()).zip(c0) {
            *a = x0.clone() * *m;
            *b = y0.clone() * *m;
        }
        for ((xj, yj), column) in x[1..].iter().zip(&y[1..]).zip(columns) {
            for ((a, b), m) in ox.iter_mut().zip(oy.iter_mut()).zip(column) {
                a.add_scaled(xj, *m);
                b.add_scaled(yj, *m);
            }
        }
    }
}
