//! The matrix φ-functions (`ode::phi`) against closed forms: scalars (diagonal matrices), the undamped
//! and the damped oscillator's state matrices at large h·ω (where the scaling and modified squaring does
//! the work), a nilpotent Jordan block, and, for random matrices, nalgebra's independent `Matrix::exp`
//! (Padé with scaling and squaring) and the identity φ_k(Z) = Z φ_{k+1}(Z) + I/k!.

use nalgebra::DMatrix;
use ode::phi::{ORDER, PhiFunctions};
use proptest::prelude::*;

fn factorial(k: usize) -> f64 {
    (1..=k).map(|j| j as f64).product()
}

/// φ_k(z) of a scalar: the Taylor series Σ z^j/(j+k)! for |z| < 4 (60 terms, far past convergence),
/// otherwise the closed form z^{−k}(e^z − Σ_{j<k} z^j/j!), which is accurate there.
fn scalar_phi(k: usize, z: f64) -> f64 {
    if z.abs() < 4.0 {
        (0..60).map(|j| z.powi(j as i32) / factorial(j + k)).sum()
    } else {
        let partial: f64 = (0..k).map(|j| z.powi(j as i32) / factorial(j)).sum();
        (z.exp() - partial) / z.powi(k as i32)
    }
}

/// Row-major n×n from a nalgebra matrix.
fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * n).map(|k| m[(k / n, k % n)]).collect()
}

fn as_matrix(v: &[f64], n: usize) -> DMatrix<f64> {
    DMatrix::from_row_slice(n, n, v)
}

/// Closed form for invertible Z: φ_k(Z) = Z^{−k}(e^Z − Σ_{j<k} Z^j/j!), with e^Z given.
fn closed_form(z: &DMatrix<f64>, exp: &DMatrix<f64>, k: usize) -> DMatrix<f64> {
    let n = z.nrows();
    let inv = z.clone().try_inverse().expect("invertible");
    let mut partial = DMatrix::zeros(n, n);
    let mut power = DMatrix::identity(n, n);
    for j in 0..k {
        partial += &power / factorial(j);
        power = &power * z;
    }
    let mut r = exp - partial;
    for _ in 0..k {
        r = &inv * r;
    }
    r
}

/// φ_k(Z) = Σ_j Z^j/(j+k)! to 60 terms (for ‖Z‖ < 4, far past convergence).
fn series(z: &DMatrix<f64>, k: usize) -> DMatrix<f64> {
    let n = z.nrows();
    let mut sum = DMatrix::zeros(n, n);
    let mut power = DMatrix::identity(n, n);
    for j in 0..60 {
        sum += &power / factorial(j + k);
        power = &power * z;
    }
    sum
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, b| a.max(b.abs()))
}

#[test]
fn diagonal_matrices_give_the_scalar_functions() {
    // Reference: the scalar φ_k (series or closed form). Eigenvalues from a fast decaying one (−700, as a
    // stiff friction pole at a large step) to a growing one (+8). ‖Z‖₁ = 700 takes s = 10 doublings, and
    // each doubling can double the relative error (the classic bound for squaring, Higham, *Functions of
    // Matrices*, SIAM 2008, §10.3): the tolerance is 4·2ˢ·ε ≈ 9e-13.
    let tol = 4.0 * 1024.0 * f64::EPSILON;
    let lambdas = [-700.0, -50.0, -3.0, -0.5, 0.0, 1e-3, 0.7, 2.0, 8.0];
    let n = lambdas.len();
    let mut z = vec![0.0; n * n];
    for (i, l) in lambdas.iter().enumerate() {
        z[i * n + i] = *l;
    }
    let mut p = PhiFunctions::new(n);
    assert!(p.compute(&z));
    for k in 0..=ORDER {
        for (i, &l) in lambdas.iter().enumerate() {
            for (got, z) in [(p.full(k)[i * n + i], l), (p.half(k)[i * n + i], l / 2.0)] {
                let want = scalar_phi(k, z);
                assert!(
                    (got - want).abs() <= tol * want.abs().max(1e-300),
                    "φ_{k}({z}) = {got:e}, want {want:e}"
                );
            }
            for j in 0..n {
                if j != i {
                    assert_eq!(p.full(k)[i * n + j], 0.0);
                }
            }
        }
    }
}

#[test]
fn undamped_oscillator_at_large_steps() {
    // Reference: e^Z for Z = h[[0, 1], [−ω², 0]] is [[cos, sin/ω], [−ω sin, cos]] at hω; the φ_k by the
    // closed form. h·ω up to 1000 (the rig's 143 Hz mode over a 1.1 s step) needs about 10 doublings;
    // the tolerance allows the growth of round-off through them (about hω·ε).
    for (omega, h) in [
        (1.0, 0.5),
        (2.0 * std::f64::consts::PI * 22.85, 0.05),
        (900.0, 1.1),
    ] {
        let z = DMatrix::from_row_slice(2, 2, &[0.0, h, -omega * omega * h, 0.0]);
        let (s, c) = (omega * h).sin_cos();
        let exp = DMatrix::from_row_slice(2, 2, &[c, s / omega, -omega * s, c]);
        let mut p = PhiFunctions::new(2);
        assert!(p.compute(&row_major(&z)));
        for k in 0..=ORDER {
            // The closed form cancels badly for small hω; there the Taylor series is the reference.
            let want = if omega * h < 4.0 {
                series(&z, k)
            } else {
                closed_form(&z, &exp, k)
            };
            let got = as_matrix(p.full(k), 2);
            // Entries scale as 1, 1/ω, ω: compare in the balanced frame diag(1, ω).
            let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, omega]));
            let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0 / omega]));
            let err = max_abs(&(&d * (&got - &want) * &dinv));
            let scale = max_abs(&(&d * &want * &dinv)).max(1.0 / factorial(k));
            assert!(
                err <= 1e-14 * (omega * h).max(1.0) * scale,
                "ω = {omega}, h = {h}, φ_{k}: error {err:e} (scale {scale:e})"
            );
        }
    }
}

#[test]
fn damped_oscillator_matches_nalgebra_exp_and_the_closed_form() {
    // Reference: nalgebra's `exp` (an independent algorithm: Padé approximant with scaling and squaring)
    // for φ₀, then the closed form for φ₁…φ₄. A lightly damped 143 Hz mode, ζ = 0.005, at h = 20 ms: the
    // state matrix's ‖·‖₁ ≈ ω² ≈ 8e5, so this exercises the balancing.
    let omega = 2.0 * std::f64::consts::PI * 143.2;
    let zeta = 0.005;
    let h = 0.02;
    let z = DMatrix::from_row_slice(2, 2, &[0.0, h, -omega * omega * h, -2.0 * zeta * omega * h]);
    let exp = z.clone().exp();
    let mut p = PhiFunctions::new(2);
    assert!(p.compute(&row_major(&z)));
    // Balanced, ‖D⁻¹ZD‖₁ ≈ 2ωh ≈ 36 takes 5 doublings; unbalanced ‖Z‖₁ ≈ ω²h ≈ 1.6e4 would take 13.
    assert!(p.doublings() <= 6, "{} doublings", p.doublings());
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, omega]));
    let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0 / omega]));
    for k in 0..=ORDER {
        let want = closed_form(&z, &exp, k);
        let got = as_matrix(p.full(k), 2);
        let err = max_abs(&(&d * (&got - &want) * &dinv));
        let scale = max_abs(&(&d * &want * &dinv)).max(1.0 / factorial(k));
        assert!(err <= 1e-12 * scale, "φ_{k}: error {err:e}");
    }
}

#[test]
fn nilpotent_jordan_block() {
    // Reference: for N² = 0, φ_k(N) = I/k! + N/(k+1)! exactly (a free, undamped joint's [[0, h], [0, 0]]).
    let a = 37.5;
    let mut p = PhiFunctions::new(2);
    assert!(p.compute(&[0.0, a, 0.0, 0.0]));
    for k in 0..=ORDER {
        let want = [
            1.0 / factorial(k),
            a / factorial(k + 1),
            0.0,
            1.0 / factorial(k),
        ];
        for (g, w) in p.full(k).iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-15 * w.abs().max(1.0),
                "φ_{k}: {g} vs {w}"
            );
        }
    }
}

#[test]
fn non_finite_input_is_refused() {
    let mut p = PhiFunctions::new(2);
    assert!(!p.compute(&[0.0, f64::NAN, 0.0, 0.0]));
    assert!(!p.compute(&[f64::INFINITY, 0.0, 0.0, 0.0]));
}

#[test]
fn advancing_an_oscillator_forty_times_matches_the_closed_form() {
    // Reference: the closed form of the undamped oscillator (as above) at hω = 900, reached by forty
    // advances of δ = h/40 from φ_k(δZ₁) (Z₁ = [[0, 1], [−ω², 0]]), as the dense output of a 1 s step with
    // 25 ms outputs does; the same tolerance as the direct computation at that hω (about hω·ε growth).
    let (omega, h, m) = (900.0, 1.0, 40);
    let delta = h / m as f64;
    let w = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, 0.0]);
    let (mut p, mut step) = (PhiFunctions::new(2), PhiFunctions::new(2));
    assert!(p.compute(&row_major(&(&w * delta))));
    assert!(step.compute(&row_major(&(&w * delta))));
    for i in 1..m {
        p.advance(&step, i as f64 * delta, delta);
    }
    let z = &w * h;
    let (s, c) = (omega * h).sin_cos();
    let exp = DMatrix::from_row_slice(2, 2, &[c, s / omega, -omega * s, c]);
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, omega]));
    let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0 / omega]));
    for k in 0..=ORDER {
        let want = closed_form(&z, &exp, k);
        let err = max_abs(&(&d * (&as_matrix(p.full(k), 2) - &want) * &dinv));
        let scale = max_abs(&(&d * &want * &dinv)).max(1.0 / factorial(k));
        assert!(
            err <= 1e-14 * omega * h * scale,
            "φ_{k} after {m} advances: error {err:e} (scale {scale:e})"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// For any matrix W and a, b > 0: φ_k(aW) advanced by φ_k(bW) equals φ_k((a + b)W) computed directly
    /// (the addition formula of `PhiFunctions::advance`, from φ_k's integral form).
    #[test]
    fn advance_equals_the_direct_computation(
        n in 1usize..7,
        entries in proptest::collection::vec(-3.0f64..3.0, 49),
        a in 0.05f64..1.0,
        b in 0.05f64..1.0,
    ) {
        let w = DMatrix::from_fn(n, n, |i, j| entries[i * 7 + j]);
        let (mut p, mut by, mut direct) = (PhiFunctions::new(n), PhiFunctions::new(n), PhiFunctions::new(n));
        prop_assert!(p.compute(&row_major(&(&w * a))));
        prop_assert!(by.compute(&row_major(&(&w * b))));
        prop_assert!(direct.compute(&row_major(&(&w * (a + b)))));
        p.advance(&by, a, b);
        let scale = max_abs(&as_matrix(direct.full(0), n)).max(1.0);
        for k in 0..=ORDER {
            let diff = max_abs(&(as_matrix(p.full(k), n) - as_matrix(direct.full(k), n)));
            prop_assert!(diff <= 1e-12 * scale, "φ_{}: advance off by {:e}", k, diff);
        }
    }

    /// For any matrix: φ₀ equals nalgebra's exp, φ_k(Z) = Z φ_{k+1}(Z) + I/k! (the defining recurrence;
    /// after the doublings it is no longer built in), φ₀(Z) = φ₀(Z/2)², and the half-step functions obey
    /// the same recurrence for Z/2.
    #[test]
    fn recurrence_and_exponential_hold(
        n in 1usize..7,
        entries in proptest::collection::vec(-6.0f64..6.0, 49),
    ) {
        let z = DMatrix::from_fn(n, n, |i, j| entries[i * 7 + j]);
        let mut p = PhiFunctions::new(n);
        prop_assert!(p.compute(&row_major(&z)));
        let exp = z.clone().exp();
        let scale = max_abs(&exp).max(1.0);
        let phi0 = as_matrix(p.full(0), n);
        prop_assert!(max_abs(&(&phi0 - &exp)) <= 1e-12 * scale, "exp differs by {:e}", max_abs(&(&phi0 - &exp)));
        let half0 = as_matrix(p.half(0), n);
        prop_assert!(max_abs(&(&half0 * &half0 - &phi0)) <= 1e-12 * scale);
        for (funcs, zz) in [(0, z.clone()), (1, &z / 2.0)] {
            for k in 0..ORDER {
                let get = |k| as_matrix(if funcs == 0 { p.full(k) } else { p.half(k) }, n);
                let lhs = get(k);
                let rhs = &zz * get(k + 1) + DMatrix::identity(n, n) / factorial(k);
                prop_assert!(
                    max_abs(&(&lhs - &rhs)) <= 1e-12 * scale,
                    "φ_{} recurrence off by {:e}", k, max_abs(&(&lhs - &rhs))
                );
            }
        }
    }
}
