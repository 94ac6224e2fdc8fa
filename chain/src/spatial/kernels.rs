//! Small allocation-free products shared by the algorithms (the chain's counterpart of flexlink's kernels):
//! constant `f64` data times generic-scalar vectors, and 3×3 products and cross products of generic
//! scalars written out term by term. nalgebra's generic kernels compute each entry as `1·a·x + 1·y`, three
//! dual products instead of one, and are not inlined; these sum in nalgebra's order, so f64 results and
//! symbolic expressions are the same.

use flexlink::Scalar;
use nalgebra::{ArrayStorage, Matrix3, Vector3};

/// `m·v` for a constant matrix and a generic vector.
#[inline]
pub(crate) fn cmul<S: Scalar>(m: &Matrix3<f64>, v: &Vector3<S>) -> Vector3<S> {
    Vector3::from_fn(|r, _| {
        let mut acc = S::zero();
        for c in 0..3 {
            acc.add_scaled(&v[c], m[(r, c)]);
        }
        acc
    })
}

/// `c·v` for a constant vector direction `c` and a generic scalar `s`: the vector c·s.
#[inline]
pub(crate) fn cscale<S: Scalar>(c: &Vector3<f64>, s: &S) -> Vector3<S> {
    Vector3::new(s.clone() * c[0], s.clone() * c[1], s.clone() * c[2])
}

#[inline]
pub(crate) fn lift<S: Scalar>(m: &Matrix3<f64>) -> Matrix3<S> {
    m.map(S::from)
}

/// Σ_j c_j x_j.
#[inline]
pub(crate) fn dot_c<S: Scalar>(c: &[f64], x: &[S]) -> S {
    let mut acc = S::zero();
    for (cj, xj) in c.iter().zip(x) {
        acc.add_scaled(xj, *cj);
    }
    acc
}

/// xᵀ M y for a constant matrix.
#[inline]
pub(crate) fn quad<S: Scalar>(m: &nalgebra::DMatrix<f64>, x: &[S], y: &[S]) -> S {
    let mut acc = S::zero();
    for (i, xi) in x.iter().enumerate() {
        let mut row = S::zero();
        for (j, yj) in y.iter().enumerate() {
            row.add_scaled(yj, m[(i, j)]);
        }
        acc += row * xi;
    }
    acc
}

// The 3-vector and 3×3 products of the kinematics and the inverse dynamics, generic over the scalar.
//
// Written by hand because nalgebra's generic products run every entry through its BLAS-style kernels
// (`y = α·a·x + β·y` with α = β = 1 as scalars, not inlined): for a vector dual each entry then costs three
// dual×dual products instead of one, and the 136-264-byte values are moved through memory; for the jets of
// the linearization that was about 40 % of a pass. The sums run in nalgebra's order (column by column, the
// new term first), so `f64` results are bit-for-bit those of nalgebra's products, and symbolic expressions
// are built node for node as before.

/// `a × b`.
#[inline]
pub(crate) fn cross<S: Scalar>(a: &Vector3<S>, b: &Vector3<S>) -> Vector3<S> {
    Vector3::new(
        a[1].clone() * &b[2] - a[2].clone() * &b[1],
        a[2].clone() * &b[0] - a[0].clone() * &b[2],
        a[0].clone() * &b[1] - a[1].clone() * &b[0],
    )
}

/// Σ_k a(·, k) b_k over the three rows at once, in nalgebra's gemv order: column by column, each column's
/// three terms before the next (the new term first), so that symbolic expressions get the same nodes.
#[inline]
fn gemv3<S: Scalar>(a: impl Fn(usize, usize) -> S, b: impl Fn(usize) -> S) -> Vector3<S> {
    let (b0, b1, b2) = (b(0), b(1), b(2));
    let y0 = a(0, 0) * &b0;
    let y1 = a(1, 0) * &b0;
    let y2 = a(2, 0) * &b0;
    let y0 = a(0, 1) * &b1 + y0;
    let y1 = a(1, 1) * &b1 + y1;
    let y2 = a(2, 1) * &b1 + y2;
    let y0 = a(0, 2) * &b2 + y0;
    let y1 = a(1, 2) * &b2 + y1;
    let y2 = a(2, 2) * &b2 + y2;
    Vector3::new(y0, y1, y2)
}

/// `m v`.
#[inline]
pub(crate) fn mul_mv<S: Scalar>(m: &Matrix3<S>, v: &Vector3<S>) -> Vector3<S> {
    gemv3(|r, c| m[(r, c)].clone(), |k| v[k].clone())
}

/// `mᵀ v` (without forming the transpose).
#[inline]
pub(crate) fn mul_tv<S: Scalar>(m: &Matrix3<S>, v: &Vector3<S>) -> Vector3<S> {
    gemv3(|r, c| m[(c, r)].clone(), |k| v[k].clone())
}

/// `a b`, column by column.
#[inline]
pub(crate) fn mul_mm<S: Scalar>(a: &Matrix3<S>, b: &Matrix3<S>) -> Matrix3<S> {
    let col = |c: usize| {
        let ArrayStorage([column]) = gemv3(|r, k| a[(r, k)].clone(), |k| b[(k, c)].clone()).data;
        column
    };
    let (c0, c1, c2) = (col(0), col(1), col(2));
    Matrix3::from_data(ArrayStorage([c0, c1, c2]))
}

// The same products with one constant (`f64`) factor, for the parameters of a rigid mount and of a
// body's mass distribution: a dual×f64 product per term instead of dual×dual, same order of sums.

/// `a × c` for a constant `c`.
#[inline]
pub(crate) fn cross_vc<S: Scalar>(a: &Vector3<S>, c: &Vector3<f64>) -> Vector3<S> {
    Vector3::new(
        a[1].clone() * c[2] - a[2].clone() * c[1],
        a[2].clone() * c[0] - a[0].clone() * c[2],
        a[0].clone() * c[1] - a[1].clone() * c[0],
    )
}

/// Σ_k a(·, k) b_k for a constant `a`, in [`gemv3`]'s order.
#[inline(always)]
fn gemv3_c<S: Scalar>(a: impl Fn(usize, usize) -> f64, b: impl Fn(usize) -> S) -> Vector3<S> {
    let (b0, b1, b2) = (b(0), b(1), b(2));
    let y0 = b0.clone() * a(0, 0);
    let y1 = b0.clone() * a(1, 0);
    let y2 = b0 * a(2, 0);
    let y0 = b1.clone() * a(0, 1) + y0;
    let y1 = b1.clone() * a(1, 1) + y1;
    let y2 = b1 * a(2, 1) + y2;
    let y0 = b2.clone() * a(0, 2) + y0;
    let y1 = b2.clone() * a(1, 2) + y1;
    let y2 = b2 * a(2, 2) + y2;
    Vector3::new(y0, y1, y2)
}

/// `c v` for a constant `c`.
#[inline]
pub(crate) fn mul_cv<S: Scalar>(c: &Matrix3<f64>, v: &Vector3<S>) -> Vector3<S> {
    gemv3_c(|r, k| c[(r, k)], |k| v[k].clone())
}

/// `cᵀ v` for a constant `c`.
#[inline]
pub(crate) fn mul_ctv<S: Scalar>(c: &Matrix3<f64>, v: &Vector3<S>) -> Vector3<S> {
    gemv3_c(|r, k| c[(k, r)], |k| v[k].clone())
}

/// `mᵀ c` for a constant vector `c`.
#[inline]
pub(crate) fn mul_tvc<S: Scalar>(m: &Matrix3<S>, c: &Vector3<f64>) -> Vector3<S> {
    let y0 = m[(0, 0)].clone() * c[0];
    let y1 = m[(0, 1)].clone() * c[0];
    let y2 = m[(0, 2)].clone() * c[0];
    let y0 = m[(1, 0)].clone() * c[1] + y0;
    let y1 = m[(1, 1)].clone() * c[1] + y1;
    let y2 = m[(1, 2)].clone() * c[1] + y2;
    let y0 = m[(2, 0)].clone() * c[2] + y0;
    let y1 = m[(2, 1)].clone() * c[2] + y1;
    let y2 = m[(2, 2)].clone() * c[2] + y2;
    Vector3::new(y0, y1, y2)
}

/// `c m` for a constant `c`, column by column.
#[inline]
pub(crate) fn mul_cm<S: Scalar>(c: &Matrix3<f64>, m: &Matrix3<S>) -> Matrix3<S> {
    let col = |j: usize| {
        let ArrayStorage([column]) = gemv3_c(|r, k| c[(r, k)], |k| m[(k, j)].clone()).data;
        column
    };
    let (c0, c1, c2) = (col(0), col(1), col(2));
    Matrix3::from_data(ArrayStorage([c0, c1, c2]))
}

/// `c × b` for a constant `c`.
#[inline]
pub(crate) fn cross_cv<S: Scalar>(c: &Vector3<f64>, b: &Vector3<S>) -> Vector3<S> {
    Vector3::new(
        b[2].clone() * c[1] - b[1].clone() * c[2],
        b[0].clone() * c[2] - b[2].clone() * c[0],
        b[1].clone() * c[0] - b[0].clone() * c[1],
    )
}

/// `v c` for a constant scalar `c`.
#[inline]
pub(crate) fn scale_c<S: Scalar>(v: &Vector3<S>, c: f64) -> Vector3<S> {
    Vector3::new(v[0].clone() * c, v[1].clone() * c, v[2].clone() * c)
}
