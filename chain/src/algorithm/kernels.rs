//! Small allocation-free products of constant `f64` data with generic-scalar vectors, shared by the
//! algorithms (the chain's counterpart of flexlink's kernels).

use flexlink::Scalar;
use nalgebra::{Matrix3, Vector3};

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

/// `m v`.
#[inline]
pub(crate) fn mul_mv<S: Scalar>(m: &Matrix3<S>, v: &Vector3<S>) -> Vector3<S> {
    Vector3::from_fn(|r, _| {
        let mut acc = m[(r, 0)].clone() * &v[0];
        for c in 1..3 {
            acc = m[(r, c)].clone() * &v[c] + acc;
        }
        acc
    })
}

/// `mᵀ v` (without forming the transpose).
#[inline]
pub(crate) fn mul_tv<S: Scalar>(m: &Matrix3<S>, v: &Vector3<S>) -> Vector3<S> {
    Vector3::from_fn(|r, _| {
        let mut acc = m[(0, r)].clone() * &v[0];
        for c in 1..3 {
            acc = m[(c, r)].clone() * &v[c] + acc;
        }
        acc
    })
}

/// `a b`.
#[inline]
pub(crate) fn mul_mm<S: Scalar>(a: &Matrix3<S>, b: &Matrix3<S>) -> Matrix3<S> {
    Matrix3::from_fn(|r, col| {
        let mut acc = a[(r, 0)].clone() * &b[(0, col)];
        for k in 1..3 {
            acc = a[(r, k)].clone() * &b[(k, col)] + acc;
        }
        acc
    })
}
