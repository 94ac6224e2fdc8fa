//! Eigenvalues and the real Schur form, with its diagonal blocks.

use super::ControlError;
use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix, DVector};

/// The eigenvalues of the square matrix `a` from its real Schur form, in Schur order.
pub(crate) fn eigenvalues(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<DVector<Complex<f64>>, ControlError> {
    let (_, t) = real_schur(a, what)?;
    let mut out = DVector::from_element(a.nrows(), Complex::new(0.0, 0.0));
    for (i, size) in schur_blocks(&t) {
        if size == 1 {
            out[i] = Complex::new(t[(i, i)], 0.0);
        } else {
            let (p, q, r, s) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half_trace = 0.5 * (p + s);
            let half_diff = 0.5 * (p - s);
            let disc = half_diff * half_diff + q * r;
            let root = if disc < 0.0 {
                Complex::new(0.0, (-disc).sqrt())
            } else {
                Complex::new(disc.sqrt(), 0.0)
            };
            out[i] = Complex::new(half_trace, 0.0) + root;
            out[i + 1] = Complex::new(half_trace, 0.0) - root;
        }
    }
    Ok(out)
}

/// A = UTUᵀ with U orthogonal and T upper quasi-triangular (1 × 1 and 2 × 2 diagonal blocks).
///
/// nalgebra's Francis QR has no exceptional shifts and can stall (on a cyclic permutation matrix, for
/// one); it is then retried on QᵀAQ for fixed pseudo-random orthogonal Q.
pub(crate) fn real_schur(
    a: &DMatrix<f64>,
    what: &'static str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let n = a.nrows();
    let max_iterations = 60 * n + 100;
    if let Some(s) = Schur::try_new(a.clone(), f64::EPSILON, max_iterations) {
        return Ok(s.unpack());
    }
    for seed in 1..=3_u64 {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64.wrapping_mul(seed);
        let random = DMatrix::from_fn(n, n, |_, _| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
        });
        let q = random.qr().q();
        if let Some(s) = Schur::try_new(q.transpose() * a * &q, f64::EPSILON, max_iterations) {
            let (u, t) = s.unpack();
            return Ok((q * u, t));
        }
    }
    Err(ControlError::SchurFailure { what })
}

/// The diagonal blocks (first index, size 1 or 2) of a real Schur form.
pub(super) fn schur_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}
