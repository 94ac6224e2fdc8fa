//! The Cayley transform and the structure-preserving doubling (steps 2 and 3), and the PBH test that
//! names an unreached mode.

use super::{ControlError, Time, norm1, symmetrize};
use nalgebra::linalg::SVD;
use nalgebra::{Complex, DMatrix};

use super::schur::eigenvalues;
use super::{DoublingFailure, Pbh, Pencil, Reduced, RiccatiOptions};

/// Step 2: the Cayley transform of the Hamiltonian to (E₀, G₀, H₀).
pub(super) fn cayley(reduced: &Reduced) -> Result<Pencil, ControlError> {
    let Reduced { a0, g, q0: h } = reduced;
    let n = a0.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let base = (a0.norm_squared() + g.norm() * h.norm()).sqrt();
    let base = if base.is_finite() && base > 0.0 {
        base
    } else {
        1.0
    };
    let rcond = |m: &DMatrix<f64>, inv: &DMatrix<f64>| 1.0 / (norm1(m) * norm1(inv));
    let mut best: Option<(f64, f64, DMatrix<f64>, DMatrix<f64>)> = None;
    for factor in [1.0, 1.7, 0.6, 3.0, 0.35, 5.0] {
        let gamma = base * factor;
        let a_gamma = a0 - &identity * gamma;
        let Some(a_inv) = a_gamma.clone().try_inverse() else {
            continue;
        };
        let v = &a_gamma + g * a_inv.transpose() * h;
        let Some(v_inv) = v.clone().try_inverse() else {
            continue;
        };
        let score = rcond(&a_gamma, &a_inv).min(rcond(&v, &v_inv));
        if !score.is_finite() {
            continue;
        }
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, gamma, a_inv, v_inv));
        }
        if score >= 1e-3 {
            break;
        }
    }
    let singular = ControlError::Singular {
        what: "the Cayley transform (A₀ − γI or V) for every shift γ tried",
    };
    let (score, gamma, a_inv, v_inv) = best.ok_or(singular.clone())?;
    if score < 1e3 * f64::EPSILON {
        return Err(singular);
    }
    let two_gamma = 2.0 * gamma;
    let e0 = identity + &v_inv * two_gamma;
    let g0 = symmetrize(&(&v_inv * g * a_inv.transpose() * two_gamma));
    let h0 = symmetrize(&(v_inv.transpose() * h * a_inv * two_gamma));
    Ok(Pencil {
        e: e0,
        g: g0,
        h: h0,
    })
}

/// Step 3: the doubling iteration from (E₀, G₀, H₀); returns lim H_k and the number of steps.
pub(super) fn doubling(
    pencil: Pencil,
    options: &RiccatiOptions,
) -> Result<(DMatrix<f64>, usize), DoublingFailure> {
    let Pencil {
        mut e,
        mut g,
        mut h,
    } = pencil;
    let n = e.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let mut previous = f64::INFINITY;
    for k in 1..=options.max_doubling_steps {
        let lu = (&identity + &g * &h).lu();
        let (Some(w_e), Some(w_g)) = (lu.solve(&e), lu.solve(&g)) else {
            return Err(DoublingFailure::Singular);
        };
        let e_next = &e * &w_e;
        let g_next = symmetrize(&(&g + &e * w_g * e.transpose()));
        let h_next = symmetrize(&(&h + e.transpose() * &h * w_e));
        if [&e_next, &g_next, &h_next]
            .iter()
            .any(|m| m.iter().any(|v| !v.is_finite()))
        {
            return Err(DoublingFailure::NonFinite(k));
        }
        let scale = h_next.norm();
        let change = (&h_next - &h).norm();
        let change = if scale > 0.0 { change / scale } else { change };
        e = e_next;
        g = g_next;
        h = h_next;
        if change <= options.doubling_tolerance || (change < 1e-9 && change >= 0.5 * previous) {
            return Ok((h, k));
        }
        previous = change;
    }
    Err(DoublingFailure::NotConverged(options.max_doubling_steps, h))
}

/// A PBH test of (A, B): the first eigenvalue of A not in the open stability region (`boundary_only`:
/// on its boundary), both to within `tol.band`, whose left eigenvectors B does not reach.
pub(super) fn unreached_mode(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    time: Time,
    boundary_only: bool,
    tol: Pbh,
) -> Result<Option<Complex<f64>>, ControlError> {
    let n = a.nrows();
    let scale = a.norm();
    let candidate = |z: &Complex<f64>| match (time, boundary_only) {
        (Time::Continuous, false) => z.re >= -tol.band * scale,
        (Time::Continuous, true) => z.re.abs() <= tol.band * scale,
        (Time::Discrete, false) => z.norm() >= 1.0 - tol.band,
        (Time::Discrete, true) => (z.norm() - 1.0).abs() <= tol.band,
    };
    let b_norm = b.norm();
    let bc = b.map(|v| Complex::new(v / b_norm.max(f64::MIN_POSITIVE), 0.0));
    for z in eigenvalues(a, "A")?
        .iter()
        .filter(|z| z.im >= 0.0 && candidate(z))
    {
        if b_norm == 0.0 {
            return Ok(Some(*z));
        }
        let shifted = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(a[(i, j)], 0.0) - if i == j { *z } else { Complex::new(0.0, 0.0) }
        });
        let Some(svd) = SVD::try_new(shifted, true, false, f64::EPSILON, 1000 * n.max(1)) else {
            continue;
        };
        let Some(u) = svd.u else { continue };
        let k = svd
            .singular_values
            .iter()
            .filter(|s| **s <= tol.null * scale)
            .count()
            .max(1);
        if b.ncols() < k {
            return Ok(Some(*z));
        }
        let w = u.columns(n - k, k);
        let reach = w.adjoint() * &bc;
        let Some(s) = SVD::try_new(reach, false, false, f64::EPSILON, 1000 * n.max(1)) else {
            continue;
        };
        if s.singular_values[k - 1] <= tol.reach {
            return Ok(Some(*z));
        }
    }
    Ok(None)
}
