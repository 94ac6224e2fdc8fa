//! Lyapunov and Stein solves against the Kronecker form (vec(AXB) = (Bᵀ ⊗ A)vec X, the textbook
//! identity, e.g. Horn & Johnson, *Topics in Matrix Analysis*, §4.3), the Schur fallback, and SDA
//! against closed forms.
use super::lyapunov::*;
use super::schur::*;
use super::*;
use nalgebra::linalg::Schur;
use nalgebra::{DMatrix, DVector};
use testkit::SplitMix;

/// A deterministic pseudo-random matrix with entries in [−1, 1] (testkit's SplitMix).
fn random(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = SplitMix(seed);
    DMatrix::from_fn(rows, cols, |_, _| rng.symmetric(1.0))
}

/// The n² × n² Kronecker solve of `op` vec(X) = −vec(C): the reference for n ≤ 40.
fn kronecker_solve(op: DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = c.nrows();
    let v = -DVector::from_column_slice(c.as_slice());
    let x = op.lu().solve(&v).unwrap();
    DMatrix::from_column_slice(n, n, x.as_slice())
}

fn kron(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    a.kronecker(b)
}

#[test]
fn lyapunov_matches_kronecker_and_has_tiny_residual() {
    for (n, seed) in [(1, 1), (2, 2), (5, 3), (9, 4), (16, 5)] {
        // Shift to make A stable with complex eigenvalues (2 × 2 blocks) present.
        let a = random(n, n, seed) * 2.0 - DMatrix::identity(n, n) * (n as f64);
        let c = random(n, n, seed + 100);
        let x = solve_lyapunov(&a, &c).unwrap();
        let id = DMatrix::identity(n, n);
        let op = kron(&id, &a.transpose()) + kron(&a.transpose(), &id);
        let reference = kronecker_solve(op, &c);
        let residual =
            (a.transpose() * &x + &x * &a + &c).norm() / (c.norm() + 2.0 * (a.norm() * x.norm()));
        assert!(
            residual < 1e-15 * (n as f64),
            "n = {n}: residual {residual:e}"
        );
        assert!(
            (&x - &reference).norm() <= 1e-12 * reference.norm(),
            "n = {n}"
        );
    }
}

#[test]
fn stein_matches_kronecker_and_has_tiny_residual() {
    for (n, seed) in [(1, 11), (2, 12), (5, 13), (9, 14), (16, 15)] {
        let mut a = random(n, n, seed);
        let rho = eigenvalues(&a, "A")
            .unwrap()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        a *= 0.9 / rho;
        let c = random(n, n, seed + 100);
        let x = solve_stein(&a, &c).unwrap();
        let id = DMatrix::identity(n, n);
        let op = kron(&a.transpose(), &a.transpose()) - kron(&id, &id);
        let reference = kronecker_solve(op, &c);
        let residual = (a.transpose() * &x * &a - &x + &c).norm()
            / (c.norm() + x.norm() * (1.0 + a.norm_squared()));
        assert!(
            residual < 1e-15 * (n as f64),
            "n = {n}: residual {residual:e}"
        );
        assert!(
            (&x - &reference).norm() <= 1e-11 * reference.norm(),
            "n = {n}"
        );
    }
}

#[test]
fn singular_lyapunov_and_stein_operators_are_typed_errors() {
    // λ = ±1: λ₁ + λ₂ = 0. λ = 1: λ² = 1.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let c = DMatrix::identity(2, 2);
    assert!(matches!(
        solve_lyapunov(&a, &c),
        Err(ControlError::Singular { .. })
    ));
    assert!(matches!(
        solve_stein(&a, &c),
        Err(ControlError::Singular { .. })
    ));
    let wrong = DMatrix::identity(3, 3);
    assert!(matches!(
        solve_lyapunov(&a, &wrong),
        Err(ControlError::DimensionMismatch { what: "C", .. })
    ));
}

#[test]
fn schur_falls_back_on_the_cyclic_permutation() {
    // nalgebra's QR stalls on the 4-cycle; its eigenvalues are the 4th roots of unity.
    let p = DMatrix::from_row_slice(
        4,
        4,
        &[
            0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 1., 0., 0., 0.,
        ],
    );
    assert!(Schur::try_new(p.clone(), f64::EPSILON, 60 * 4 + 100).is_none());
    let (u, t) = real_schur(&p, "P").unwrap();
    assert!((&u * &t * u.transpose() - &p).norm() < 1e-14);
    let mut moduli: Vec<f64> = eigenvalues(&p, "P")
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .collect();
    moduli.sort_by(f64::total_cmp);
    assert!(moduli.iter().all(|m| (m - 1.0).abs() < 1e-14));
    // Stable and solvable: a Lyapunov equation with the permutation shifted left.
    let a = &p - DMatrix::identity(4, 4) * 2.0;
    let x = solve_lyapunov(&a, &DMatrix::identity(4, 4)).unwrap();
    let residual = (a.transpose() * &x + &x * &a + DMatrix::identity(4, 4)).norm();
    assert!(residual < 1e-13, "{residual:e}");
}

#[test]
fn doubling_alone_reaches_the_scalar_closed_form() {
    // Newton off: the SDA result itself, x' = ax + bu; X = (a + √(a² + b²q/r)) r/b².
    let options = RiccatiOptions {
        max_newton_steps: 0,
        ..RiccatiOptions::default()
    };
    for (a, b, q, r) in [
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 10.0, 0.1),
        (30.0, 2.0, 1e-3, 4.0),
        (0.0, 1.0, 1.0, 1.0),
    ] {
        let s = solve_care_with(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            &DMatrix::from_element(1, 1, q),
            &DMatrix::from_element(1, 1, r),
            None,
            &options,
        )
        .unwrap();
        let exact: f64 = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
        assert!(
            (s.x[(0, 0)] - exact).abs() <= 1e-13 * exact,
            "a = {a}: {} vs {exact}",
            s.x[(0, 0)]
        );
        assert_eq!(s.newton_steps, 0);
    }
}

#[test]
fn zero_states_and_zero_inputs_do_not_panic() {
    let empty = DMatrix::<f64>::zeros(0, 0);
    let s = solve_care(
        &empty,
        &DMatrix::zeros(0, 1),
        &empty,
        &DMatrix::identity(1, 1),
        None,
    )
    .unwrap();
    assert_eq!(s.gain.shape(), (1, 0));
    // No input: stable A gives the Lyapunov solution, unstable A is not stabilizable.
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -2.0]);
    let b = DMatrix::zeros(2, 0);
    let s = solve_care(
        &a,
        &b,
        &DMatrix::identity(2, 2),
        &DMatrix::zeros(0, 0),
        None,
    )
    .unwrap();
    let lyap = solve_lyapunov(&a, &DMatrix::identity(2, 2)).unwrap();
    assert!((&s.x - lyap).norm() < 1e-14);
    let s = solve_dare(
        &(&a * 0.3),
        &b,
        &DMatrix::identity(2, 2),
        &DMatrix::zeros(0, 0),
        None,
    )
    .unwrap();
    assert!(s.relative_residual < 1e-15);
    let unstable = -a;
    assert!(matches!(
        solve_care(
            &unstable,
            &b,
            &DMatrix::identity(2, 2),
            &DMatrix::zeros(0, 0),
            None
        ),
        Err(ControlError::NotStabilizable { .. })
    ));
}
