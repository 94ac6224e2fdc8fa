//! `control` against independent references and closed forms.
//!
//! * Stored cases (`tests/reference/riccati_cases.rs`, written by `riccati_cases.py`, versions in its
//!   header): scipy.linalg.solve_continuous_are / solve_discrete_are / expm, and python-control's
//!   lqr / dlqr / dlqe with method='slycot' (SLICOT SB02MD and SG02AD). This test needs no Python.
//! * Closed forms: the scalar CARE X = (a + √(a² + b²q/r)) r/b² (with a cross term through
//!   a₀ = a − bn/r, q₀ = q − n²/r), the scalar DARE, the double integrator's ZOH, the rotation
//!   generator's exponential.
//! * Every Riccati solution: relative residual ≤ 1e-10, recomputed here independently of the solver, and
//!   a stable closed loop.
//! * Failures are typed errors: not stabilizable, not detectable, no stabilizing solution, bad input.
//!
//! Run with `--nocapture` to see the per-case table of residuals and differences.

use control::{
    ControlError, RiccatiOptions, dkalman, dlqr, expm, lqr, solve_care, solve_care_with,
    solve_dare, solve_dare_with, zoh,
};
use nalgebra::{Complex, DMatrix, dmatrix};
use proptest::prelude::*;

/// The stored cases (generated; `include!` keeps rustfmt off them).
#[allow(dead_code)]
mod reference {
    include!("reference/riccati_cases.rs");
}
use reference::{EXPM_CASES, KALMAN_CASE, RICCATI_CASES, RiccatiCase, VERSIONS, ZOH_CASES};

fn mat(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, data)
}

fn rel(x: &DMatrix<f64>, reference: &DMatrix<f64>) -> f64 {
    (x - reference).norm() / reference.norm()
}

/// The case's matrices (A, B, Q, R, N).
fn matrices(c: &RiccatiCase) -> [DMatrix<f64>; 5] {
    [
        mat(c.n, c.n, c.a),
        mat(c.n, c.m, c.b),
        mat(c.n, c.n, c.q),
        mat(c.m, c.m, c.r),
        c.n_cross
            .map_or_else(|| DMatrix::zeros(c.n, c.m), |n| mat(c.n, c.m, n)),
    ]
}

/// The relative residual of X, written out here independently of the solver (LU solves, no Cholesky):
/// CARE ‖AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q‖ / (‖Q‖ + 2‖AᵀX‖ + ‖(XB + N)R⁻¹(BᵀX + Nᵀ)‖), DARE likewise.
fn residual(discrete: bool, m: &[DMatrix<f64>; 5], x: &DMatrix<f64>) -> f64 {
    let [a, b, q, r, n] = m;
    if discrete {
        let g = b.transpose() * x * a + n.transpose();
        let s = r + b.transpose() * x * b;
        let quad = g.transpose() * s.lu().solve(&g).unwrap();
        let axa = a.transpose() * x * a;
        let res = &axa - x - &quad + q;
        res.norm() / (q.norm() + x.norm() + axa.norm() + quad.norm())
    } else {
        let g = b.transpose() * x + n.transpose();
        let quad = g.transpose() * r.clone().lu().solve(&g).unwrap();
        let atx = a.transpose() * x;
        let res = &atx + atx.transpose() - &quad + q;
        res.norm() / (q.norm() + 2.0 * atx.norm() + quad.norm())
    }
}

fn max_modulus_or_real(discrete: bool, eig: &[Complex<f64>]) -> f64 {
    eig.iter()
        .map(|z| if discrete { z.norm() } else { z.re })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Reference: scipy.linalg.solve_{continuous,discrete}_are and python-control lqr/dlqr (slycot).
/// The forward error of X is bounded by about cond·ε, so the tolerance on X and K is 1e-13·max(1, κ(X))
/// with κ(X) = ‖X‖₂‖X⁻¹‖₂ from scipy (a proxy of the Riccati condition number), at least 1e-9.
#[test]
fn riccati_cases_match_scipy_and_slycot() {
    eprintln!("references: {VERSIONS}");
    eprintln!(
        "{:34} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>3} {:>2}",
        "case",
        "resid",
        "res scipy",
        "dX scipy",
        "dX slyc",
        "dK scipy",
        "dK slyc",
        "stab",
        "it",
        "nw"
    );
    for c in RICCATI_CASES {
        let m = matrices(c);
        let [a, b, q, r, n] = &m;
        let n_opt = c.n_cross.map(|_| n);
        let s = if c.discrete {
            solve_dare(a, b, q, r, n_opt)
        } else {
            solve_care(a, b, q, r, n_opt)
        }
        .unwrap_or_else(|e| panic!("{}: {e}", c.name));
        let x_scipy = mat(c.n, c.n, c.x_scipy);
        let x_control = mat(c.n, c.n, c.x_control);
        let k_scipy = mat(c.m, c.n, c.k_scipy);
        let k_control = mat(c.m, c.n, c.k_control);
        let own = residual(c.discrete, &m, &s.x);
        let theirs = residual(c.discrete, &m, &x_scipy);
        let eig: Vec<_> = s.closed_loop_eigenvalues.iter().copied().collect();
        let stability = max_modulus_or_real(c.discrete, &eig);
        let (dxs, dxc, dks, dkc) = (
            rel(&s.x, &x_scipy),
            rel(&s.x, &x_control),
            rel(&s.gain, &k_scipy),
            rel(&s.gain, &k_control),
        );
        eprintln!(
            "{:34} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:>3} {:>2}",
            c.name,
            s.relative_residual,
            theirs,
            dxs,
            dxc,
            dks,
            dkc,
            stability,
            s.doubling_steps,
            s.newton_steps
        );
        assert!(
            s.relative_residual <= 1e-10 && own <= 1e-10,
            "{}: residual {own:e}",
            c.name
        );
        assert!(
            (s.relative_residual - own).abs() <= 1e-12,
            "{}: reported residual",
            c.name
        );
        if c.discrete {
            assert!(stability < 1.0, "{}", c.name);
        } else {
            assert!(stability < 0.0, "{}", c.name);
        }
        let tol = (1e-13 * c.cond_x).max(1e-9);
        for (what, d) in [
            ("X scipy", dxs),
            ("X slycot", dxc),
            ("K scipy", dks),
            ("K slycot", dkc),
        ] {
            assert!(
                d <= tol,
                "{}: {what} differs by {d:e} (tolerance {tol:e})",
                c.name
            );
        }
        // The LQR wrappers return the same numbers.
        let design = if c.discrete {
            dlqr(a, b, q, r, n_opt)
        } else {
            lqr(a, b, q, r, n_opt)
        }
        .unwrap();
        assert_eq!(design.k, s.gain);
        assert_eq!(design.x, s.x);
    }
}

/// Reference: the stored ZOH case (scipy expm of [[A, B], [0, 0]]T) and its dlqr, reproduced from the
/// continuous model by our own `zoh`.
#[test]
fn zoh_then_dlqr_reproduces_the_stored_discrete_flexible_case() {
    let z = &ZOH_CASES[0];
    let (phi, gamma) = zoh(&mat(z.n, z.n, z.a), &mat(z.n, z.m, z.b), z.sample_time).unwrap();
    let (dphi, dgamma) = (
        rel(&phi, &mat(z.n, z.n, z.phi)),
        rel(&gamma, &mat(z.n, z.m, z.gamma)),
    );
    eprintln!(
        "zoh {}: |dPhi|/|Phi| = {dphi:.2e}, |dGamma|/|Gamma| = {dgamma:.2e}",
        z.name
    );
    assert!(dphi <= 1e-14 && dgamma <= 1e-13);
    let c = RICCATI_CASES
        .iter()
        .find(|c| c.name == "hub_two_modes_integral_zoh_1ms")
        .unwrap();
    let [_, _, q, r, _] = matrices(c);
    let d = dlqr(&phi, &gamma, &q, &r, None).unwrap();
    let dk = rel(&d.k, &mat(c.m, c.n, c.k_scipy));
    eprintln!(
        "dlqr on our zoh: residual {:.2e}, |dK|/|K| vs scipy {dk:.2e}",
        d.relative_residual
    );
    assert!(d.relative_residual <= 1e-10 && dk <= 1e-8);
}

/// Reference: the closed form of the scalar CARE with cross term, 2aX − (bX + n)²/r + q = 0:
/// X = (a₀ + √(a₀² + b²q₀/r)) r/b² with a₀ = a − bn/r, q₀ = q − n²/r; K = (bX + n)/r.
#[test]
fn scalar_care_closed_form() {
    for (a, b, q, r, n) in [
        (1.0_f64, 1.0_f64, 1.0_f64, 1.0_f64, 0.0_f64),
        (-3.0, 0.2, 5.0, 0.01, 0.0),
        (50.0, 3.0, 1e-6, 1e3, 0.0),
        (0.0, 1.0, 1.0, 1e-8, 0.0),
        (2.0, 1.0, 4.0, 1.0, 1.5),
        (-1.0, -2.0, 1.0, 2.0, -0.5),
    ] {
        let s = solve_care(
            &dmatrix![a],
            &dmatrix![b],
            &dmatrix![q],
            &dmatrix![r],
            Some(&dmatrix![n]),
        )
        .unwrap();
        let (a0, q0) = (a - b * n / r, q - n * n / r);
        let x = (a0 + (a0 * a0 + b * b * q0 / r).sqrt()) * r / (b * b);
        let k = (b * x + n) / r;
        let (ex, ek) = (
            (s.x[(0, 0)] - x).abs() / x,
            (s.gain[(0, 0)] - k).abs() / k.abs(),
        );
        assert!(
            ex <= 1e-13 && ek <= 1e-12,
            "{a} {b} {q} {r} {n}: X {} vs {x} ({ex:e}), K ({ek:e})",
            s.x[(0, 0)]
        );
        assert!(s.closed_loop_eigenvalues[0].re < 0.0 && s.relative_residual <= 1e-14);
    }
}

/// Reference: the scalar DARE x⁺ = ax + bu, b²X² + (r − a²r − qb²)X − qr = 0 (positive root).
#[test]
fn scalar_dare_closed_form() {
    for (a, b, q, r) in [
        (0.9_f64, 1.0_f64, 1.0_f64, 1.0_f64),
        (3.0, 0.01, 1.0, 1e-3),
        (0.0, 1.0, 2.0, 1.0),
        (-1.0, 0.5, 1e-4, 10.0),
    ] {
        let s = solve_dare(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], None).unwrap();
        let p = r - a * a * r - q * b * b;
        let x = (-p + (p * p + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        assert!(
            (s.x[(0, 0)] - x).abs() <= 1e-13 * x,
            "{a}: {} vs {x}",
            s.x[(0, 0)]
        );
        assert!(s.closed_loop_eigenvalues[0].norm() < 1.0);
    }
}

/// A deterministic orthogonal matrix (QR of a fixed matrix), to hide structure from the solver.
fn orthogonal(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| ((3 * i + 7 * j + 1) as f64).sin())
        .qr()
        .q()
}

/// Reference: the PBH test, by construction. An unstable (or marginal) mode that no input reaches.
#[test]
fn non_stabilizable_input_is_a_typed_error() {
    let eye = DMatrix::<f64>::identity(3, 3);
    // Continuous: diag(2, −1, −3) with the first state unactuated, plain and rotated.
    let a = DMatrix::from_diagonal(&nalgebra::dvector![2.0, -1.0, -3.0]);
    let b = dmatrix![0.0; 1.0; 1.0];
    let t = orthogonal(3);
    for (a, b) in [(a.clone(), b.clone()), (&t * &a * t.transpose(), &t * &b)] {
        match solve_care(&a, &b, &eye, &dmatrix![1.0], None) {
            Err(ControlError::NotStabilizable { eigenvalue }) => {
                assert!((eigenvalue.re - 2.0).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
    }
    // An unactuated double integrator (a Jordan block at 0) coupled to an actuated stable state,
    // rotated: its eigenvalues move by ~√ε, so the strict test before the iteration may pass it, and the
    // loose test after the failure names it.
    let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 0.0; 0.0, 0.0, -1.0];
    let b = dmatrix![0.0; 0.0; 1.0];
    let (ar, br) = (&t * &a * t.transpose(), &t * &b);
    for (a, b) in [(a, b), (ar, br)] {
        match solve_care(&a, &b, &eye, &dmatrix![1.0], None) {
            Err(ControlError::NotStabilizable { eigenvalue }) => assert!(eigenvalue.norm() < 1e-5),
            other => panic!("{other:?}"),
        }
    }
    // Discrete: an unactuated pole at 1.5, and an unactuated integrator at exactly 1.
    for pole in [1.5, 1.0] {
        let a = DMatrix::from_diagonal(&nalgebra::dvector![pole, 0.5]);
        match solve_dare(
            &a,
            &dmatrix![0.0; 1.0],
            &DMatrix::identity(2, 2),
            &dmatrix![1.0],
            None,
        ) {
            Err(ControlError::NotStabilizable { eigenvalue }) => {
                assert!((eigenvalue.re - pole).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
    }
    // The flexible case with its input removed.
    let c = &RICCATI_CASES[0];
    let [a, _, q, r, _] = matrices(c);
    assert!(matches!(
        solve_care(&a, &DMatrix::zeros(c.n, 1), &q, &r, None),
        Err(ControlError::NotStabilizable { .. })
    ));
}

/// Reference: an undamped, actuated oscillator that Q does not weight: the Hamiltonian has the
/// eigenvalues ±iω, so no stabilizing solution exists (the optimum leaves the mode alone).
#[test]
fn unweighted_boundary_mode_has_no_stabilizing_solution() {
    let w = 3.0;
    let a = dmatrix![0.0, w, 0.0; -w, 0.0, 0.0; 0.0, 0.0, -1.0];
    let b = dmatrix![0.0; 1.0; 1.0];
    let q = DMatrix::from_diagonal(&nalgebra::dvector![0.0, 0.0, 1.0]);
    match solve_care(&a, &b, &q, &dmatrix![1.0], None) {
        Err(ControlError::NoStabilizingSolution { eigenvalue }) => {
            assert!((eigenvalue.im.abs() - w).abs() < 1e-6)
        }
        other => panic!("{other:?}"),
    }
    // Discrete: a rotation (|z| = 1), unweighted.
    let (s, c) = 0.3_f64.sin_cos();
    let a = dmatrix![c, s, 0.0; -s, c, 0.0; 0.0, 0.0, 0.5];
    match solve_dare(&a, &b, &q, &dmatrix![1.0], None) {
        Err(ControlError::NoStabilizingSolution { eigenvalue }) => {
            assert!((eigenvalue.norm() - 1.0).abs() < 1e-6)
        }
        other => panic!("{other:?}"),
    }
    // Weighting the mode a little makes it solvable, with a closed loop just inside the boundary.
    let q = DMatrix::from_diagonal(&nalgebra::dvector![1e-6, 1e-6, 1.0]);
    let sol = solve_dare(&a, &b, &q, &dmatrix![1.0], None).unwrap();
    assert!(sol.relative_residual <= 1e-10);
}

/// Reference: with Q = 0 the stabilizing solution moves each unstable pole to its mirror image (−λ̄ in
/// continuous time, 1/λ̄ in discrete time) and leaves the stable ones (the minimum-energy stabilizing
/// control; e.g. Anderson & Moore, *Optimal Control: Linear Quadratic Methods*, 1990, §3.2 and its
/// discrete analogue). (Q, A) is not detectable, so the plain doubling converges to X = 0 and the
/// solver must recover (step 5 of `control::riccati`).
#[test]
fn undetectable_unstable_modes_are_mirrored() {
    let sorted = |v: Vec<Complex<f64>>| {
        let mut v = v;
        v.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
        v
    };
    let a = dmatrix![1.0, 5.0, 0.0; -5.0, 1.0, 0.0; 0.0, 0.0, -2.0];
    let b = dmatrix![0.0; 1.0; 1.0];
    let s = solve_care(&a, &b, &DMatrix::zeros(3, 3), &dmatrix![1.0], None).unwrap();
    let eig = sorted(s.closed_loop_eigenvalues.iter().copied().collect());
    let expected = sorted(vec![
        Complex::new(-1.0, -5.0),
        Complex::new(-1.0, 5.0),
        Complex::new(-2.0, 0.0),
    ]);
    for (z, e) in eig.iter().zip(&expected) {
        assert!((z - e).norm() < 1e-10, "{eig:?}");
    }
    assert!(s.relative_residual <= 1e-10);
    let a = DMatrix::from_diagonal(&nalgebra::dvector![2.0, -1.25, 0.5]);
    let b = dmatrix![1.0; 1.0; 1.0];
    let s = solve_dare(&a, &b, &DMatrix::zeros(3, 3), &dmatrix![1.0], None).unwrap();
    let mut moduli: Vec<f64> = s.closed_loop_eigenvalues.iter().map(|z| z.re).collect();
    moduli.sort_by(f64::total_cmp);
    for (z, e) in moduli.iter().zip([-0.8, 0.5, 0.5]) {
        assert!((z - e).abs() < 1e-7, "{moduli:?}");
    }
    assert!(s.relative_residual <= 1e-10);
}

/// Reference: a closed form. A = diag(a₁, a₂) with |a₁| > 1 unexcited by the noise (Qn = diag(0, q₂)),
/// C = [1, 0]: the filter DARE decouples into p₁ = a₁²p₁ − a₁²p₁²/(p₁ + r), so p₁ = r(a₁² − 1), and the
/// Lyapunov equation p₂ = a₂²p₂ + q₂; the estimator pole of mode 1 is a₁r/(p₁ + r) = 1/a₁.
#[test]
fn kalman_with_an_unexcited_unstable_mode_is_the_closed_form() {
    let (a1, a2, q2, r) = (1.25_f64, 0.6_f64, 0.3_f64, 0.2_f64);
    let f = dkalman(
        &DMatrix::from_diagonal(&nalgebra::dvector![a1, a2]),
        &dmatrix![1.0, 0.0],
        &DMatrix::from_diagonal(&nalgebra::dvector![0.0, q2]),
        &dmatrix![r],
        None,
    )
    .unwrap();
    let p = DMatrix::from_diagonal(&nalgebra::dvector![
        r * (a1 * a1 - 1.0),
        q2 / (1.0 - a2 * a2)
    ]);
    assert!(rel(&f.p, &p) <= 1e-12, "{}", f.p);
    let p1 = p[(0, 0)];
    assert!(rel(&f.predictor_gain, &dmatrix![a1 * p1 / (p1 + r); 0.0]) <= 1e-12);
    let mut poles: Vec<f64> = f.estimator_eigenvalues.iter().map(|z| z.re).collect();
    poles.sort_by(f64::total_cmp);
    assert!(
        (poles[0] - a2).abs() < 1e-12 && (poles[1] - 1.0 / a1).abs() < 1e-12,
        "{poles:?}"
    );
}

/// Bad input never panics; each failure names the argument.
#[test]
fn invalid_input_is_a_typed_error() {
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    let q = DMatrix::<f64>::identity(2, 2);
    let r = dmatrix![1.0];
    fn dim<T: std::fmt::Debug>(e: Result<T, ControlError>) -> &'static str {
        match e {
            Err(ControlError::DimensionMismatch { what, .. }) => what,
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        dim(solve_care(&DMatrix::zeros(2, 3), &b, &q, &r, None)),
        "A"
    );
    assert_eq!(
        dim(solve_care(&a, &DMatrix::zeros(3, 1), &q, &r, None)),
        "B"
    );
    assert_eq!(
        dim(solve_care(&a, &b, &DMatrix::identity(3, 3), &r, None)),
        "Q"
    );
    assert_eq!(
        dim(solve_dare(&a, &b, &q, &DMatrix::identity(2, 2), None)),
        "R"
    );
    assert_eq!(
        dim(solve_dare(&a, &b, &q, &r, Some(&DMatrix::zeros(1, 2)))),
        "N"
    );
    assert_eq!(dim(dkalman(&a, &DMatrix::zeros(1, 3), &q, &r, None)), "C");
    let mut bad = a.clone();
    bad[(0, 1)] = f64::NAN;
    assert!(matches!(
        solve_care(&bad, &b, &q, &r, None),
        Err(ControlError::NonFinite { what: "A" })
    ));
    assert!(matches!(
        solve_care(&a, &b, &q, &dmatrix![f64::INFINITY], None),
        Err(ControlError::NonFinite { what: "R" })
    ));
    assert!(matches!(
        solve_care(&a, &b, &dmatrix![1.0, 0.5; 0.0, 1.0], &r, None),
        Err(ControlError::NotSymmetric { what: "Q", .. })
    ));
    assert!(matches!(
        solve_dare(&a, &b, &q, &dmatrix![-1.0], None),
        Err(ControlError::NotPositiveDefinite { what: "R" })
    ));
    assert!(matches!(
        dkalman(&a, &dmatrix![1.0, 0.0], &q, &dmatrix![0.0], None),
        Err(ControlError::NotPositiveDefinite { what: "Rn" })
    ));
    let options = RiccatiOptions {
        residual_tolerance: f64::NAN,
        ..RiccatiOptions::default()
    };
    assert!(matches!(
        solve_care_with(&a, &b, &q, &r, None, &options),
        Err(ControlError::OutOfRange { .. })
    ));
    // An iteration limit too small to converge is NoConvergence, with the residual of the last iterate.
    let c = &RICCATI_CASES[1];
    let [a, b, q, r, _] = matrices(c);
    let options = RiccatiOptions {
        max_doubling_steps: 2,
        ..RiccatiOptions::default()
    };
    match solve_dare_with(&a, &b, &q, &r, None, &options) {
        Err(ControlError::NoConvergence {
            iterations: 2,
            residual,
        }) => assert!(residual > 1e-8),
        other => panic!("{other:?}"),
    }
}

/// Reference: scipy (solve_discrete_are on the dual) and python-control's dlqe (slycot) for the
/// predictor gain L = APCᵀ(CPCᵀ + Rn)⁻¹, and the identities L = AM, Z = (I − MC)P.
#[test]
fn kalman_predictor_matches_scipy_and_slycot() {
    let k = &KALMAN_CASE;
    let a = mat(k.n, k.n, k.a);
    let c = mat(k.p, k.n, k.c);
    let qn = mat(k.n, k.n, k.qn);
    let rn = mat(k.p, k.p, k.rn);
    let f = dkalman(&a, &c, &qn, &rn, None).unwrap();
    let (l_s, l_c, p_s, p_c) = (
        mat(k.n, k.p, k.l_scipy),
        mat(k.n, k.p, k.l_control),
        mat(k.n, k.n, k.p_scipy),
        mat(k.n, k.n, k.p_control),
    );
    let (dls, dlc, dps, dpc, dms) = (
        rel(&f.predictor_gain, &l_s),
        rel(&f.predictor_gain, &l_c),
        rel(&f.p, &p_s),
        rel(&f.p, &p_c),
        rel(&f.current_gain, &mat(k.n, k.p, k.m_scipy)),
    );
    // The filter DARE residual, recomputed as the regulator DARE of (Aᵀ, Cᵀ, Qn, Rn).
    let dual = [
        a.transpose(),
        c.transpose(),
        qn.clone(),
        rn.clone(),
        DMatrix::zeros(k.n, k.p),
    ];
    let own = residual(true, &dual, &f.p);
    let theirs = (residual(true, &dual, &p_s), residual(true, &dual, &p_c));
    let worst = f
        .estimator_eigenvalues
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    eprintln!(
        "kalman {}: residual {:.2e} (scipy {:.2e}, slycot {:.2e}); |dL| scipy {dls:.2e} slycot {dlc:.2e}; \
         |dP| scipy {dps:.2e} slycot {dpc:.2e}; |dM| scipy {dms:.2e}; max|eig(A − LC)| {worst:.9}",
        k.name, f.relative_residual, theirs.0, theirs.1
    );
    assert!(f.relative_residual <= 1e-10 && own <= 1e-10);
    assert!(worst < 1.0);
    // scipy and slycot themselves differ by 2e-8 in L on this case (Rn = diag(1e-8, 1e-6)).
    for d in [dls, dlc, dps, dpc, dms] {
        assert!(d <= 1e-6, "{d:e}");
    }
    assert!(rel(&(&a * &f.current_gain), &f.predictor_gain) <= 1e-12);
    let z = &f.p - &f.current_gain * &c * &f.p;
    assert!(rel(&f.z, &z) <= 1e-12);
}

/// Reference: observability by construction. The integral state of the 7-state plant is seen by
/// neither the hub angle nor the strain and sits at z = 1: (C, A) is not detectable.
#[test]
fn kalman_on_an_unobservable_integrator_is_not_detectable() {
    let c = &RICCATI_CASES[1];
    let a = mat(c.n, c.n, c.a);
    let mut cm = DMatrix::zeros(2, 7);
    cm[(0, 0)] = 1.0;
    cm[(1, 1)] = 3.0;
    cm[(1, 2)] = -7.5;
    let qn = DMatrix::identity(7, 7) * 1e-6;
    match dkalman(&a, &cm, &qn, &DMatrix::identity(2, 2), None) {
        Err(ControlError::NotDetectable { eigenvalue }) => {
            assert!((eigenvalue - Complex::new(1.0, 0.0)).norm() < 1e-9)
        }
        other => panic!("{other:?}"),
    }
}

/// Reference: mpmath.expm at 60 digits (the exact exponential rounded to f64) and scipy.linalg.expm
/// on the stored matrices. The error bound of scaling and squaring is relative to ‖A‖·‖e^A‖ (Higham
/// 2005), hence the tolerance 1e-15·max(1, ‖A‖_F) on ‖ΔE‖_F/‖E‖_F.
#[test]
fn expm_matches_mpmath_and_scipy() {
    for c in EXPM_CASES {
        let m = mat(c.n, c.n, c.m);
        let exact = mat(c.n, c.n, c.expm_exact);
        let scipy = mat(c.n, c.n, c.expm);
        let e = expm(&m).unwrap();
        let (d, ds) = (rel(&e, &exact), rel(&scipy, &exact));
        eprintln!(
            "expm {:18} ‖M‖_F = {:9.2e}: |E - exact|/|exact| = {d:.2e} (scipy {ds:.2e}), |E - scipy|/|E| = {:.2e}",
            c.name,
            m.norm(),
            rel(&e, &scipy)
        );
        assert!(d <= 1e-15 * m.norm().max(1.0), "{}: {d:e}", c.name);
    }
}

/// Reference: the closed forms e^{[[0, ω], [−ω, 0]]t} = [[cos ωt, sin ωt], [−sin ωt, cos ωt]] and, for
/// the double integrator, Φ = [[1, T], [0, 1]], Γ = [T²/2, T]ᵀ.
#[test]
fn expm_rotation_and_double_integrator_zoh_closed_forms() {
    for (w, t) in [
        (1.0_f64, 0.1_f64),
        (2.0 * std::f64::consts::PI * 17.0, 1e-3),
        (10.0, 12.0),
    ] {
        let e = expm(&(dmatrix![0.0, w; -w, 0.0] * t)).unwrap();
        let (s, c) = (w * t).sin_cos();
        assert!((e - dmatrix![c, s; -s, c]).norm() <= 4.0 * f64::EPSILON * (w * t).max(1.0));
    }
    for t in [1e-4_f64, 1e-3, 0.5, 20.0] {
        let (phi, gamma) = zoh(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0], t).unwrap();
        assert!(rel(&phi, &dmatrix![1.0, t; 0.0, 1.0]) <= 1e-15);
        assert!(rel(&gamma, &dmatrix![t * t / 2.0; t]) <= 1e-15);
    }
}

/// A 40-state beam-like plant (hub + 19 lightly damped modes) in continuous time and by ZOH at 1 ms:
/// the size this module is written for, with eigenvalues near the boundary.
#[test]
fn forty_state_flexible_plant() {
    let modes = 19;
    let nq = modes + 1;
    let n = 2 * nq;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, 1);
    for i in 0..nq {
        a[(i, nq + i)] = 1.0;
    }
    // Modal form of M q'' + D q' + K q = e τ with the hub coupled to each mode (participation 1/i).
    a[(nq, nq)] = -0.01;
    b[(nq, 0)] = 10.0;
    for i in 1..nq {
        let w = 20.0 * (2 * i - 1) as f64;
        a[(nq + i, i)] = -w * w;
        a[(nq + i, nq + i)] = -2.0 * 0.005 * w;
        b[(nq + i, 0)] = 10.0 / i as f64;
    }
    let q = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            if i < nq { 100.0 } else { 1.0 }
        } else {
            0.0
        }
    });
    let r = dmatrix![1e-3];
    let s = solve_care(&a, &b, &q, &r, None).unwrap();
    let (phi, gamma) = zoh(&a, &b, 1e-3).unwrap();
    let d = solve_dare(&phi, &gamma, &(&q * 1e-3), &(&r * 1e-3), None).unwrap();
    let eig_c: Vec<_> = s.closed_loop_eigenvalues.iter().copied().collect();
    let eig_d: Vec<_> = d.closed_loop_eigenvalues.iter().copied().collect();
    eprintln!(
        "40 states: CARE residual {:.2e} ({} doublings, {} Newton), max Re {:.3e}; \
         DARE residual {:.2e} ({} doublings, {} Newton), max |z| {:.9}",
        s.relative_residual,
        s.doubling_steps,
        s.newton_steps,
        max_modulus_or_real(false, &eig_c),
        d.relative_residual,
        d.doubling_steps,
        d.newton_steps,
        max_modulus_or_real(true, &eig_d)
    );
    let m = [a, b, q, r, DMatrix::zeros(n, 1)];
    assert!(s.relative_residual <= 1e-10 && residual(false, &m, &s.x) <= 1e-10);
    assert!(d.relative_residual <= 1e-10);
    assert!(max_modulus_or_real(false, &eig_c) < 0.0 && max_modulus_or_real(true, &eig_d) < 1.0);
}

#[test]
fn a_nearly_uncontrollable_problem_is_a_typed_error_not_a_wrong_answer() {
    // Reference: a draw of the property test below, (n, m) = (6, 1), every eigenvalue of A unstable and
    // the controllability matrix's singular values spanning 240 to 9e-4: ‖X‖ ≈ 1e10, so rounding limits
    // the relative residual to ~6e-6 (Newton's steps cannot lower it). The solver must say so.
    let (n, seed, shift) = (6, 4_121_264_860_081_589_936_u64, 1.831_216_151_464_968_3);
    let a = seeded(n, n, seed) * 2.0 + DMatrix::identity(n, n) * shift;
    let b = seeded(n, 1, seed ^ 1);
    let c = seeded(n, n, seed ^ 2);
    let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
    let sr = seeded(1, 1, seed ^ 3);
    let r = DMatrix::identity(1, 1) + &sr * sr.transpose() * 0.1;
    match solve_care(&a, &b, &q, &r, None) {
        Err(ControlError::NoConvergence { residual, .. }) => {
            assert!(residual > 1e-10 && residual < 1e-4, "residual {residual:e}")
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

/// σ_max/σ_min of [B, ÂB, …, Âⁿ⁻¹B] with Â = A/max(1, ‖A‖₂): how close (A, B) is to uncontrollable.
fn controllability_condition(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let (n, m) = (a.nrows(), b.ncols());
    let scaled = a / a.norm().max(1.0);
    let mut k = DMatrix::zeros(n, n * m);
    let mut block = b.clone();
    for i in 0..n {
        k.view_mut((0, i * m), (n, m)).copy_from(&block);
        block = &scaled * block;
    }
    let sv = k.singular_values();
    sv.max() / sv.min()
}

/// A deterministic matrix with entries in [−1, 1) from a seed.
fn seeded(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    DMatrix::from_fn(rows, cols, |_, _| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        2.0 * ((state >> 11) as f64 / (1_u64 << 53) as f64) - 1.0
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Law: for random, well controllable A, B with Q = CᵀC + εI > 0, R > 0 and a cross term small
    /// enough to keep [[Q, N], [Nᵀ, R]] > 0, both solvers give residual ≤ 1e-10 and a stable closed loop,
    /// and Newton refinement never makes the doubling's residual worse. On rare draws (A, B) is nearly
    /// uncontrollable, ‖X‖ reaches ~1e10 and rounding limits the relative residual to ~1e-6 (scipy reaches
    /// only ~1e-7 there): those must give a typed error or a true, small residual, never a panic or a
    /// wrong answer.
    #[test]
    fn random_problems_solve_to_small_residual(
        n in 1_usize..9, m in 1_usize..4, seed in any::<u64>(), shift in -2.0_f64..2.0, cross in 0.0_f64..0.5
    ) {
        let a = seeded(n, n, seed) * 2.0 + DMatrix::identity(n, n) * shift;
        let b = seeded(n, m, seed ^ 1);
        let c = seeded(n, n, seed ^ 2);
        let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
        let sr = seeded(m, m, seed ^ 3);
        let r = DMatrix::identity(m, m) + &sr * sr.transpose() * 0.1;
        // N = CᵀE with ‖E‖₂ ≤ ‖E‖_F ≤ 1/2 ≤ λ_min(R): Q − NR⁻¹Nᵀ ≥ 0.1 I.
        let nc = c.transpose() * seeded(n, m, seed ^ 4) * (cross / ((n * m) as f64).sqrt());
        let m5 = [a.clone(), b.clone(), q.clone(), r.clone(), nc.clone()];
        // The law's domain: (A, B) well controllable, the controllability matrix [B, ÂB, …, Âⁿ⁻¹B]
        // (Â = A/max(1, ‖A‖)) of condition ≤ 1e4. Outside it the solvers must still not panic.
        let well_conditioned = controllability_condition(&a, &b) <= 1e4;
        let plain = RiccatiOptions { max_newton_steps: 0, residual_tolerance: 1.0, ..RiccatiOptions::default() };
        let s0 = solve_care_with(&a, &b, &q, &r, Some(&nc), &plain);
        let s = solve_care(&a, &b, &q, &r, Some(&nc));
        if well_conditioned {
            let (s0, s) = (s0.unwrap(), s.unwrap());
            prop_assert!(s0.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
            prop_assert!(s.relative_residual <= 1e-10 && residual(false, &m5, &s.x) <= 1e-10);
            prop_assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
            prop_assert!(s.relative_residual <= s0.relative_residual);
        } else if let Ok(s) = s {
            // A solution is returned only within the solver's tolerance (1e-8), with its true residual,
            // and stabilizing.
            let true_residual = residual(false, &m5, &s.x);
            prop_assert!(s.relative_residual <= 1e-8 && true_residual <= 2.0 * s.relative_residual + 1e-15);
            prop_assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        }
        let ad = &a * 0.5;
        let m5d = [ad.clone(), b.clone(), q.clone(), r.clone(), nc.clone()];
        match solve_dare(&ad, &b, &q, &r, Some(&nc)) {
            Ok(d) => {
                // The solver's contract (residual within its tolerance, 1e-8, and reported truly)
                // everywhere; the law's 1e-10 in its domain.
                let true_residual = residual(true, &m5d, &d.x);
                prop_assert!(d.relative_residual <= 1e-8 && true_residual <= 2.0 * d.relative_residual + 1e-15);
                if controllability_condition(&ad, &b) <= 1e4 {
                    prop_assert!(d.relative_residual <= 1e-10 && true_residual <= 1e-10);
                }
                prop_assert!(d.closed_loop_eigenvalues.iter().all(|z| z.norm() < 1.0));
            }
            Err(e) => prop_assert!(controllability_condition(&ad, &b) > 1e4, "{e}"),
        }
    }
}
