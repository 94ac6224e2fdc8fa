//! `control::lqg_servo`: the discrete LQG servo with integral action.
//!
//! The plant is the classical two-inertia flexible drive (a hub J₁ driven by u, a load J₂ on a spring k
//! with a damper c; states [θ₁, θ₂, θ̇₁, θ̇₂]), the smallest model with a rigid mode (a double pole at
//! z = 1) and a lightly damped flexible mode, like the paper's rig. The hub angle θ₁ and the spring
//! deflection θ₁ − θ₂ are measured (a potentiometer and a strain gauge); the load angle θ₂ = y₀ − y₁ is
//! integrated.
//!
//! References:
//! * the separation principle: the loop's eigenvalues are eig(Φ_a − Γ_aK_a) ∪ eig(Φ − LC) (the loop
//!   matrix is block triangular in [x_a; x − x̂]; Franklin, Powell & Workman, *Digital Control of
//!   Dynamic Systems*, §8.5), checked on the loop matrix assembled here from the public gains;
//! * integral action: at an equilibrium of the loop x_I is constant, so H y = r exactly, with or
//!   without a constant input disturbance the model lacks (final-value theorem);
//! * the Riccati residuals, recomputed here from X and P independently of the solver;
//! * `step` allocates nothing (a thread-local counting allocator).

use control::{
    DiscreteController, LqgError, LqgWeights, SampledPlant, ServoReference, lqg_servo, zoh,
};
use nalgebra::{Complex, DMatrix, DVector, dmatrix};

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

const TS: f64 = 0.01;
const EQ: ServoReference = ServoReference::Equilibrium;

/// The two-inertia plant (A, B), continuous: J₁ = 0.1, J₂ = 0.05 kg·m², k = 20 N·m/rad,
/// c = 0.01 N·m·s/rad (flexible mode near 3.9 Hz, ζ ≈ 0.1 %).
fn two_inertia() -> (DMatrix<f64>, DMatrix<f64>) {
    let (j1, j2, k, c) = (0.1, 0.05, 20.0, 0.01);
    let a = dmatrix![
        0.0, 0.0, 1.0, 0.0;
        0.0, 0.0, 0.0, 1.0;
        -k / j1, k / j1, -c / j1, c / j1;
        k / j2, -k / j2, c / j2, -c / j2
    ];
    let b = dmatrix![0.0; 0.0; 1.0 / j1; 0.0];
    (a, b)
}

/// y = [θ₁, θ₁ − θ₂].
fn measurements() -> DMatrix<f64> {
    dmatrix![1.0, 0.0, 0.0, 0.0; 1.0, -1.0, 0.0, 0.0]
}

/// θ₂ = y₀ − y₁.
fn integrated() -> DMatrix<f64> {
    dmatrix![1.0, -1.0]
}

fn weights() -> LqgWeights {
    LqgWeights {
        q: DMatrix::from_diagonal(&DVector::from_vec(vec![10.0, 100.0, 0.1, 0.1, 200.0])) * TS,
        r: dmatrix![1.0] * TS,
        qn: DMatrix::from_diagonal(&DVector::from_vec(vec![1e-10, 1e-10, 1e-6, 1e-6])),
        rn: dmatrix![1e-8, 0.0; 0.0, 1e-8],
    }
}

fn design_with(reference: ServoReference) -> (DMatrix<f64>, DMatrix<f64>, DiscreteController) {
    let (a, b) = two_inertia();
    let (phi, gamma) = zoh(&a, &b, TS).unwrap();
    let ctl = lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &gamma,
            c: &measurements(),
            sample_time: TS,
        },
        &integrated(),
        &weights(),
        reference,
    )
    .unwrap();
    (phi, gamma, ctl)
}

fn design() -> (DMatrix<f64>, DMatrix<f64>, DiscreteController) {
    design_with(ServoReference::Equilibrium)
}

/// The loop matrix in the state [x; x_I; x̂] (plant, integrators, predictor), assembled from the gains:
/// u = −K_x x̂ − K_I x_I (r = 0), x⁺ = Φx + Γu, x_I⁺ = x_I − T_s H C x, x̂⁺ = Φx̂ + Γu + L C (x − x̂).
fn loop_matrix(phi: &DMatrix<f64>, gamma: &DMatrix<f64>, ctl: &DiscreteController) -> DMatrix<f64> {
    let n = phi.nrows();
    let ni = ctl.integral().len();
    let c = measurements();
    let (kx, ki, l) = (ctl.state_gain(), ctl.integral_gain(), ctl.predictor_gain());
    let mut m = DMatrix::<f64>::zeros(2 * n + ni, 2 * n + ni);
    // Rows of x.
    m.view_mut((0, 0), (n, n)).copy_from(phi);
    m.view_mut((0, n), (n, ni)).copy_from(&(-(gamma * ki)));
    m.view_mut((0, n + ni), (n, n)).copy_from(&(-(gamma * kx)));
    // Rows of x_I.
    m.view_mut((n, 0), (ni, n))
        .copy_from(&(integrated() * &c * -TS));
    m.view_mut((n, n), (ni, ni))
        .copy_from(&DMatrix::identity(ni, ni));
    // Rows of x̂.
    m.view_mut((n + ni, 0), (n, n)).copy_from(&(l * &c));
    m.view_mut((n + ni, n), (n, ni)).copy_from(&(-(gamma * ki)));
    m.view_mut((n + ni, n + ni), (n, n))
        .copy_from(&(phi - gamma * kx - l * &c));
    m
}

/// Greedy matching of two eigenvalue lists: the largest distance from an element of `a` to its nearest
/// unmatched element of `b`.
fn match_distance(a: &[Complex<f64>], b: &[Complex<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut free: Vec<Complex<f64>> = b.to_vec();
    let mut worst = 0.0_f64;
    for z in a {
        let (k, d) = free
            .iter()
            .enumerate()
            .map(|(k, w)| (k, (z - w).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        worst = worst.max(d);
        free.swap_remove(k);
    }
    worst
}

#[test]
fn loop_eigenvalues_are_the_regulator_and_estimator_eigenvalues() {
    let (phi, gamma, ctl) = design();
    let loop_eig: Vec<Complex<f64>> = loop_matrix(&phi, &gamma, &ctl)
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    let union = ctl.closed_loop_eigenvalues();
    assert_eq!(union.len(), 2 * 4 + 1);
    let d = match_distance(&loop_eig, &union);
    assert!(d <= 1e-10, "separation principle: max distance {d:e}");
    // The two designs' eigenvalues, recomputed from the gains.
    let (phi_a, gamma_a) = ctl.augmented_plant();
    let reg: Vec<Complex<f64>> = (&phi_a - &gamma_a * &ctl.regulator().k)
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    let est: Vec<Complex<f64>> = (&phi - ctl.predictor_gain() * measurements())
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    let recomputed: Vec<Complex<f64>> = reg.into_iter().chain(est).collect();
    assert!(match_distance(&recomputed, &union) <= 1e-10);
    let rho = union.iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!(rho < 1.0, "spectral radius {rho}");
}

/// DARE residual ‖AᵀXA − X − (AᵀXB)(R + BᵀXB)⁻¹(BᵀXA) + Q‖ over the sum of the terms' norms (LU solve).
fn dare_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let g = b.transpose() * x * a;
    let s = r + b.transpose() * x * b;
    let quad = g.transpose() * s.lu().solve(&g).unwrap();
    let axa = a.transpose() * x * a;
    (&axa - x - &quad + q).norm() / (q.norm() + x.norm() + axa.norm() + quad.norm())
}

#[test]
fn riccati_residuals_are_small() {
    let (phi, _, ctl) = design();
    let w = weights();
    let (phi_a, gamma_a) = ctl.augmented_plant();
    let reg = dare_residual(&phi_a, &gamma_a, &w.q, &w.r, &ctl.regulator().x);
    let filt = dare_residual(
        &phi.transpose(),
        &measurements().transpose(),
        &w.qn,
        &w.rn,
        &ctl.filter().p,
    );
    assert!(
        reg <= 1e-10 && ctl.regulator().relative_residual <= 1e-10,
        "regulator {reg:e}"
    );
    assert!(
        filt <= 1e-10 && ctl.filter().relative_residual <= 1e-10,
        "filter {filt:e}"
    );
    // The augmented plant has the documented structure.
    let c_e = ctl.integrated_output();
    assert_eq!(c_e, dmatrix![0.0, 1.0, 0.0, 0.0]);
    assert!((phi_a.view((4, 0), (1, 4)) - &c_e * -TS).norm() == 0.0);
    assert_eq!(phi_a[(4, 4)], 1.0);
}

/// Runs the linear loop for `samples` steps with reference `r` and a constant input disturbance `d`
/// (added to the plant's input, unknown to the controller); returns the final plant state.
fn run_loop(ctl: &mut DiscreteController, r: f64, d: f64, samples: usize) -> DVector<f64> {
    let (a, b) = two_inertia();
    let (phi, gamma) = zoh(&a, &b, TS).unwrap();
    let c = measurements();
    let mut x = DVector::zeros(4);
    for _ in 0..samples {
        let y = &c * &x;
        let u = ctl.step(&[r], y.as_slice()).unwrap()[0];
        x = &phi * &x + &gamma * (u + d);
    }
    x
}

#[test]
fn a_step_settles_with_zero_steady_state_error() {
    for reference in [ServoReference::Equilibrium, ServoReference::IntegratorOnly] {
        step_settles(reference);
    }
}

fn step_settles(reference: ServoReference) {
    let (_, _, mut ctl) = design_with(reference);
    // Without disturbance, the reference feed-forward already holds the load at r; with a disturbance the
    // integrator alone removes the offset. Slowest loop eigenvalue |z| sets the horizon.
    let rho = ctl
        .closed_loop_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let samples = (30.0 / -rho.ln()).ceil() as usize; // ρ^N ≈ e⁻³⁰
    for d in [0.0, 0.2] {
        ctl.reset();
        let x = run_loop(&mut ctl, 0.3, d, samples);
        assert!(
            (x[1] - 0.3).abs() <= 1e-9,
            "d = {d}: θ₂ = {} after {samples} samples",
            x[1]
        );
        assert!(x[2].abs() <= 1e-9 && x[3].abs() <= 1e-9);
    }
    // Without the integrator's action the disturbance would leave an offset: the estimate is biased.
    assert!((ctl.estimate()[1] - 0.3).abs() > 1e-6);
    // The equilibrium reference: N_x r is the plant at rest at θ₁ = θ₂ = r, N_u = 0 (no static input).
    let (nx, nu) = ctl.reference_gains();
    if reference == ServoReference::Equilibrium {
        assert!((nx - dmatrix![1.0; 1.0; 0.0; 0.0]).norm() <= 1e-12 && nu.norm() <= 1e-12);
    } else {
        assert!(nx.norm() == 0.0 && nu.norm() == 0.0);
    }
}

#[test]
fn step_is_the_loop_matrix() {
    // The controller's step reproduces the loop matrix (r = 0, from a non-zero initial state).
    let (phi, gamma, mut ctl) = design();
    let m = loop_matrix(&phi, &gamma, &ctl);
    let c = measurements();
    let mut z = DVector::from_vec(vec![0.1, -0.05, 0.3, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let mut x = z.rows(0, 4).clone_owned();
    for _ in 0..200 {
        let y = &c * &x;
        let u = ctl.step(&[0.0], y.as_slice()).unwrap()[0];
        x = &phi * &x + &gamma * u;
        z = &m * &z;
        let err = (&x - z.rows(0, 4)).norm() + (ctl.estimate() - z.rows(5, 4)).norm();
        assert!(err <= 1e-13, "{err:e}");
        assert!((ctl.integral()[0] - z[4]).abs() <= 1e-13);
    }
}

#[test]
fn step_does_not_allocate() {
    let (_, _, mut ctl) = design();
    let y = [0.01, 0.002];
    let _ = ctl.step(&[0.3], &y).unwrap();
    let mut acc = 0.0;
    let allocations = testkit::count(|| {
        for _ in 0..100 {
            acc += ctl.step(&[0.3], &y).unwrap()[0];
        }
    });
    assert!(acc.is_finite());
    assert_eq!(allocations, 0, "allocations in step");
}

#[test]
fn errors_name_the_matrix() {
    let (a, b) = two_inertia();
    let (phi, gamma) = zoh(&a, &b, TS).unwrap();
    let (c, h, w) = (measurements(), integrated(), weights());
    let dim = |e: LqgError| match e {
        LqgError::DimensionMismatch { what, .. } => what,
        other => panic!("not a dimension error: {other}"),
    };
    let err = lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &dmatrix![1.0; 0.0],
            c: &c,
            sample_time: TS,
        },
        &h,
        &w,
        EQ,
    )
    .unwrap_err();
    assert_eq!(dim(err), "Γ");
    assert_eq!(
        dim(lqg_servo(
            SampledPlant {
                phi: &phi,
                gamma: &gamma,
                c: &c,
                sample_time: TS
            },
            &dmatrix![1.0, 0.0, 0.0],
            &w,
            EQ
        )
        .unwrap_err()),
        "H"
    );
    let bad_q = LqgWeights {
        q: DMatrix::identity(4, 4),
        ..w.clone()
    };
    assert_eq!(
        dim(lqg_servo(
            SampledPlant {
                phi: &phi,
                gamma: &gamma,
                c: &c,
                sample_time: TS
            },
            &h,
            &bad_q,
            EQ
        )
        .unwrap_err()),
        "Q"
    );
    let bad_rn = LqgWeights {
        rn: dmatrix![1.0],
        ..w.clone()
    };
    assert_eq!(
        dim(lqg_servo(
            SampledPlant {
                phi: &phi,
                gamma: &gamma,
                c: &c,
                sample_time: TS
            },
            &h,
            &bad_rn,
            EQ
        )
        .unwrap_err()),
        "Rn"
    );
    assert!(matches!(
        lqg_servo(
            SampledPlant {
                phi: &phi,
                gamma: &gamma,
                c: &c,
                sample_time: 0.0
            },
            &h,
            &w,
            EQ
        ),
        Err(LqgError::SampleTime(_))
    ));
    let mut nan = phi.clone();
    nan[(0, 0)] = f64::NAN;
    assert!(matches!(
        lqg_servo(
            SampledPlant {
                phi: &nan,
                gamma: &gamma,
                c: &c,
                sample_time: TS
            },
            &h,
            &w,
            EQ
        ),
        Err(LqgError::NonFinite { what: "Φ" })
    ));
    // No input: the rigid mode and the integrator (z = 1) are unreachable.
    let e = lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &DMatrix::zeros(4, 1),
            c: &c,
            sample_time: TS,
        },
        &h,
        &w,
        EQ,
    )
    .unwrap_err();
    assert!(
        matches!(e, LqgError::NotStabilizable { eigenvalue } if (eigenvalue.re - 1.0).abs() < 1e-6)
    );
    assert!(e.to_string().contains("(Φ_a, Γ_a)"));
    // The deflection integrated: ∫(θ₁ − θ₂) = (J₂θ̇₂ − c(θ₁ − θ₂))/k + const is fixed by the other
    // states (the deflection's transfer function has a zero at z = 1), so the integrator is unreachable.
    let e = lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &gamma,
            c: &c,
            sample_time: TS,
        },
        &dmatrix![0.0, 1.0],
        &w,
        EQ,
    )
    .unwrap_err();
    assert!(
        matches!(e, LqgError::NotStabilizable { eigenvalue } if (eigenvalue.re - 1.0).abs() < 1e-6)
    );
    // An unstable mode (z = 1.1) the measurement does not see: x₁⁺ = x₁ + u measured, x₂⁺ = 1.1x₂ + u not.
    let e = lqg_servo(
        SampledPlant {
            phi: &dmatrix![1.0, 0.0; 0.0, 1.1],
            gamma: &dmatrix![1.0; 1.0],
            c: &dmatrix![1.0, 0.0],
            sample_time: TS,
        },
        &dmatrix![1.0],
        &LqgWeights {
            q: DMatrix::identity(3, 3),
            r: dmatrix![1.0],
            qn: DMatrix::identity(2, 2),
            rn: dmatrix![1.0],
        },
        EQ,
    )
    .unwrap_err();
    assert!(
        matches!(e, LqgError::NotDetectable { eigenvalue } if (eigenvalue.re - 1.1).abs() < 1e-6),
        "{e}"
    );
    assert!(e.to_string().contains("(C, Φ)"));
    // Two integrated outputs, one input: no equilibrium reference (checked before the Riccati solves).
    let two = LqgWeights {
        q: DMatrix::identity(6, 6),
        ..w.clone()
    };
    let h2 = dmatrix![1.0, 0.0; 1.0, -1.0];
    assert!(matches!(
        lqg_servo(
            SampledPlant {
                phi: &phi,
                gamma: &gamma,
                c: &c,
                sample_time: TS
            },
            &h2,
            &two,
            EQ
        ),
        Err(LqgError::NoEquilibrium {
            inputs: 1,
            integrated: 2
        })
    ));
    // Wrong run-time input.
    let (_, _, mut ctl) = design();
    assert_eq!(dim(ctl.step(&[0.3], &[0.0]).unwrap_err()), "y");
    assert_eq!(dim(ctl.step(&[], &[0.0, 0.0]).unwrap_err()), "r");
    assert!(matches!(
        ctl.step(&[0.3], &[f64::NAN, 0.0]),
        Err(LqgError::NonFinite { what: "y" })
    ));
    assert_eq!(
        ctl.estimate().norm(),
        0.0,
        "a refused step leaves the state unchanged"
    );
}
