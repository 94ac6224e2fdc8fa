//! The matrix exponential and zero-order-hold discretisation.
//!
//! [`expm`] is nalgebra 0.35's `Matrix::exp`, behind input checks. That routine is a port of scipy's
//! `expm`: scaling and squaring with a Padé approximant of degree 3, 5, 7, 9 or 13 chosen from 1-norm
//! bounds of powers of A (Higham 2005, *SIAM J. Matrix Anal. Appl.* 26, 1179–1193), with the refined
//! backward-error test that prevents over-scaling (Al-Mohy & Higham 2009, *SIAM J. Matrix Anal. Appl.*
//! 31, 970–989). `control/tests/control.rs` checks it against scipy.linalg.expm and closed forms, so no
//! separate Padé(13) is written here. What the wrapper adds: nalgebra's routine returns NaN for
//! non-finite input and, for ‖A‖₁ ≳ 10³⁰, overflows in the powers that choose the scaling (and could
//! then choose ~2⁶⁴ squarings), so such input is a typed error; and the result is checked to be finite.

use super::{ControlError, check_matrix, norm1};
use nalgebra::DMatrix;

/// Above this 1-norm the powers A², …, A¹⁰ used to choose the scaling could overflow.
const MAX_NORM: f64 = 1e30;

/// The matrix exponential e^A of a square matrix.
///
/// * `a`: A, n × n, finite, ‖A‖₁ ≤ 10³⁰ (else [`ControlError::NonFinite`] or
///   [`ControlError::OutOfRange`]).
///
/// Method: nalgebra's scaling and squaring with Padé approximants (Higham 2005; Al-Mohy & Higham
/// 2009; module documentation). [`ControlError::OutOfRange`] also when e^A overflows.
///
/// ```
/// use control::expm;
/// use nalgebra::dmatrix;
///
/// // e^{[[0, ω], [−ω, 0]] t} is the rotation by −ωt.
/// let (w, t) = (3.0_f64, 0.7_f64);
/// let e = expm(&(dmatrix![0.0, w; -w, 0.0] * t)).unwrap();
/// let (s, c) = (w * t).sin_cos();
/// assert!((e - dmatrix![c, s; -s, c]).norm() < 1e-15);
/// ```
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_matrix("A", a, (n, n))?;
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let norm = norm1(a);
    if norm > MAX_NORM {
        return Err(ControlError::OutOfRange {
            what: "‖A‖₁ for expm",
            value: norm,
        });
    }
    let e = a.exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::OutOfRange {
            what: "‖A‖₁ for expm (e^A overflows)",
            value: norm,
        });
    }
    Ok(e)
}

/// The zero-order-hold discretisation of x' = Ax + Bu at sample time T: x_{k+1} = Φx_k + Γu_k with
/// Φ = e^{AT} and Γ = ∫₀ᵀ e^{Aτ} dτ B, returned as `(Φ, Γ)`.
///
/// * `a`: A, n × n, in s⁻¹; `b`: B, n × m; `sample_time`: T > 0, in s.
///
/// Both come from one exponential of the block matrix, e^{[[A, B], [0, 0]]T} = [[Φ, Γ], [0, I]]
/// (Van Loan 1978), computed by [`expm`]; A may be singular. The output matrices C and D are unchanged
/// by ZOH. Errors: [`ControlError::DimensionMismatch`], [`ControlError::NonFinite`], and
/// [`ControlError::OutOfRange`] for T ≤ 0, non-finite T, or an overflowing exponential.
///
/// ```
/// use control::zoh;
/// use nalgebra::dmatrix;
///
/// // Double integrator: Φ = [[1, T], [0, 1]], Γ = [T²/2, T]ᵀ.
/// let t = 0.01;
/// let (phi, gamma) = zoh(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0], t).unwrap();
/// assert!((phi - dmatrix![1.0, t; 0.0, 1.0]).norm() < 1e-16);
/// assert!((gamma - dmatrix![t * t / 2.0; t]).norm() < 1e-17);
/// ```
pub fn zoh(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    sample_time: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let n = a.nrows();
    let m = b.ncols();
    check_matrix("A", a, (n, n))?;
    check_matrix("B", b, (n, m))?;
    if !(sample_time > 0.0 && sample_time.is_finite()) {
        return Err(ControlError::OutOfRange {
            what: "sample time",
            value: sample_time,
        });
    }
    let mut block = DMatrix::<f64>::zeros(n + m, n + m);
    block.view_mut((0, 0), (n, n)).copy_from(&(a * sample_time));
    block.view_mut((0, n), (n, m)).copy_from(&(b * sample_time));
    let e = expm(&block)?;
    Ok((
        e.view((0, 0), (n, n)).clone_owned(),
        e.view((0, n), (n, m)).clone_owned(),
    ))
}

#[cfg(test)]
mod tests {
    //! Closed forms: the rotation generator, a nilpotent block (finite series), the scalar case, and
    //! the typed errors.
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn rotation_generator_over_many_turns() {
        // e^{[[0, ω], [−ω, 0]]} = [[cos ω, sin ω], [−sin ω, cos ω]]; large ω needs many squarings and
        // the error grows like ε·ω (the conditioning of the rotation angle).
        for w in [1e-8_f64, 0.3, 2.0, 50.0, 1e3] {
            let e = expm(&dmatrix![0.0, w; -w, 0.0]).unwrap();
            let (s, c) = w.sin_cos();
            let err = (e - dmatrix![c, s; -s, c]).norm();
            assert!(err <= 4.0 * f64::EPSILON * w.max(1.0), "ω = {w}: {err:e}");
        }
    }

    #[test]
    fn nilpotent_and_scalar_closed_forms() {
        // N strictly upper triangular 3 × 3: e^N = I + N + N²/2 exactly.
        let nil = dmatrix![0.0, 2.0, -3.0; 0.0, 0.0, 5.0; 0.0, 0.0, 0.0];
        let exact = DMatrix::identity(3, 3) + &nil + &nil * &nil * 0.5;
        assert!((expm(&nil).unwrap() - exact).norm() < 1e-14);
        for x in [-30.0_f64, -1.0, 0.0, 0.5, 20.0] {
            assert!((expm(&dmatrix![x]).unwrap()[(0, 0)] - x.exp()).abs() <= 1e-15 * x.exp());
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        assert!(matches!(
            expm(&dmatrix![1.0, f64::NAN; 0.0, 1.0]),
            Err(ControlError::NonFinite { what: "A" })
        ));
        assert!(matches!(
            expm(&dmatrix![1e31, 0.0; 0.0, 1.0]),
            Err(ControlError::OutOfRange { .. })
        ));
        assert!(matches!(
            expm(&dmatrix![800.0]),
            Err(ControlError::OutOfRange { .. })
        ));
        assert!(matches!(
            expm(&DMatrix::zeros(2, 3)),
            Err(ControlError::DimensionMismatch { .. })
        ));
        let a = dmatrix![0.0, 1.0; 0.0, 0.0];
        let b = dmatrix![0.0; 1.0];
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                zoh(&a, &b, t),
                Err(ControlError::OutOfRange {
                    what: "sample time",
                    ..
                })
            ));
        }
        assert!(matches!(
            zoh(&a, &dmatrix![1.0], 0.1),
            Err(ControlError::DimensionMismatch { what: "B", .. })
        ));
    }
}
