//! Lyapunov and Stein equations by Bartels-Stewart on the real Schur form.

use super::{ControlError, check_matrix};
use nalgebra::{DMatrix, DVector};

use super::schur::{real_schur, schur_blocks};

/// Solves the continuous Lyapunov equation AᵀX + XA + C = 0 (the observability-Gramian form).
///
/// * `a`: A, n × n; `c`: C, n × n (X is symmetric when C is).
///
/// Bartels–Stewart (1972): with the real Schur form A = UTUᵀ, Y = UᵀXU solves TᵀY + YT = −UᵀCU, which
/// is solved block by block (1 × 1 and 2 × 2 diagonal blocks, each a Kronecker system of order ≤ 4) in
/// O(n³). It has a unique solution iff λᵢ + λⱼ ≠ 0 for all eigenvalues of A; otherwise, to working
/// precision, [`ControlError::Singular`].
///
/// ```
/// use control::solve_lyapunov;
/// use nalgebra::dmatrix;
///
/// let a = dmatrix![-1.0, 2.0; 0.0, -3.0];
/// let c = dmatrix![1.0, 0.0; 0.0, 1.0];
/// let x = solve_lyapunov(&a, &c).unwrap();
/// assert!((a.transpose() * &x + &x * &a + c).norm() < 1e-14);
/// ```
pub fn solve_lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_matrix("A", a, (n, n))?;
    check_matrix("C", c, (n, n))?;
    let (u, t) = real_schur(a, "A")?;
    let f = -(u.transpose() * c * &u);
    let scale = t.norm().max(f64::MIN_POSITIVE);
    let blocks = schur_blocks(&t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    for &(i0, p) in &blocks {
        for &(j0, q) in &blocks {
            let mut rhs = f.view((i0, j0), (p, q)).clone_owned();
            if i0 > 0 {
                rhs -= t.view((0, i0), (i0, p)).transpose() * y.view((0, j0), (i0, q));
            }
            if j0 > 0 {
                rhs -= y.view((i0, 0), (p, j0)) * t.view((0, j0), (j0, q));
            }
            // (I_q ⊗ T_iiᵀ + T_jjᵀ ⊗ I_p) vec(Y_ij) = vec(rhs), column-major vec.
            let mut k = DMatrix::<f64>::zeros(p * q, p * q);
            for col in 0..q {
                for row in 0..p {
                    for s in 0..p {
                        k[(row + col * p, s + col * p)] += t[(i0 + s, i0 + row)];
                    }
                    for s in 0..q {
                        k[(row + col * p, row + s * p)] += t[(j0 + s, j0 + col)];
                    }
                }
            }
            let block = solve_small(k, &rhs, scale, "the Lyapunov operator (λᵢ + λⱼ ≈ 0)")?;
            y.view_mut((i0, j0), (p, q)).copy_from(&block);
        }
    }
    Ok(&u * y * u.transpose())
}

/// Solves the discrete Lyapunov (Stein) equation AᵀXA − X + C = 0.
///
/// * `a`: A, n × n; `c`: C, n × n (X is symmetric when C is).
///
/// Bartels–Stewart as in [`solve_lyapunov`], for TᵀYT − Y = −UᵀCU, keeping the finished block rows of
/// YT so that the whole solve is O(n³). It has a unique solution iff λᵢλⱼ ≠ 1 for all eigenvalues of A;
/// otherwise, to working precision, [`ControlError::Singular`].
///
/// ```
/// use control::solve_stein;
/// use nalgebra::dmatrix;
///
/// let a = dmatrix![0.5, 1.0; 0.0, -0.8];
/// let c = dmatrix![2.0, 0.0; 0.0, 1.0];
/// let x = solve_stein(&a, &c).unwrap();
/// assert!((a.transpose() * &x * &a - &x + c).norm() < 1e-14);
/// ```
pub fn solve_stein(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_matrix("A", a, (n, n))?;
    check_matrix("C", c, (n, n))?;
    let (u, t) = real_schur(a, "A")?;
    let f = -(u.transpose() * c * &u);
    let scale = 1.0 + t.norm_squared();
    let blocks = schur_blocks(&t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    // Z = YT, block row by block row as Y's rows are finished.
    let mut z = DMatrix::<f64>::zeros(n, n);
    for &(i0, p) in &blocks {
        for &(j0, q) in &blocks {
            let mut rhs = f.view((i0, j0), (p, q)).clone_owned();
            if i0 > 0 {
                rhs -= t.view((0, i0), (i0, p)).transpose() * z.view((0, j0), (i0, q));
            }
            if j0 > 0 {
                rhs -= t.view((i0, i0), (p, p)).transpose()
                    * (y.view((i0, 0), (p, j0)) * t.view((0, j0), (j0, q)));
            }
            // (T_jjᵀ ⊗ T_iiᵀ − I) vec(Y_ij) = vec(rhs).
            let mut k = DMatrix::<f64>::zeros(p * q, p * q);
            for col in 0..q {
                for row in 0..p {
                    for tc in 0..q {
                        for s in 0..p {
                            k[(row + col * p, s + tc * p)] =
                                t[(j0 + tc, j0 + col)] * t[(i0 + s, i0 + row)];
                        }
                    }
                    k[(row + col * p, row + col * p)] -= 1.0;
                }
            }
            let block = solve_small(k, &rhs, scale, "the Stein operator (λᵢλⱼ ≈ 1)")?;
            y.view_mut((i0, j0), (p, q)).copy_from(&block);
        }
        let row = y.view((i0, 0), (p, n)) * &t;
        z.view_mut((i0, 0), (p, n)).copy_from(&row);
    }
    Ok(&u * y * u.transpose())
}

/// Solves the Kronecker system `k` vec(Y) = vec(`rhs`) of order ≤ 4 by LU with full pivoting; a pivot
/// at or below ε·`scale` counts as singular. (A badly scaled 2 × 2 Schur block makes this system far
/// more ill-conditioned than its eigenvalues λᵢ + λⱼ suggest, so the test is only for true singularity;
/// the residual checks of the callers judge the accuracy.)
pub(super) fn solve_small(
    k: DMatrix<f64>,
    rhs: &DMatrix<f64>,
    scale: f64,
    what: &'static str,
) -> Result<DMatrix<f64>, ControlError> {
    let (p, q) = rhs.shape();
    let lu = k.full_piv_lu();
    let u = lu.u();
    let smallest = (0..p * q)
        .map(|i| u[(i, i)].abs())
        .fold(f64::INFINITY, f64::min);
    if smallest.is_nan() || smallest <= f64::EPSILON * scale {
        return Err(ControlError::Singular { what });
    }
    let v = DVector::from_column_slice(rhs.as_slice());
    let solution = lu.solve(&v).ok_or(ControlError::Singular { what })?;
    Ok(DMatrix::from_column_slice(p, q, solution.as_slice()))
}
