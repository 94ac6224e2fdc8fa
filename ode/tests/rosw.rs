//! ROS34PW2 (`ode::rosw`, Rang & Angermann 2005): its order 3 with the exact Jacobian and with frozen or
//! wrong ones (the W-method property, Hairer & Wanner II §IV.7), L-stability, the stiff Prothero-Robinson
//! and Van der Pol problems against their references, the second-order (structured) Jacobian and the
//! dense output.

use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;
use ode::rosw::{JacobianSource, Refresh, Ros34pw2, Structure, SystemJacobian};

/// A nonlinear, non-autonomous oscillator with the exact solution x = sin t (the one of `tests/exprb.rs`):
/// x'' = −ω²x − k x³ − c x x' + (ω² − 1) sin t + k sin³ t + c sin t cos t, ω = 50, k = 300, c = 40.
struct NonlinearMode;
const OMEGA: f64 = 50.0;
const K: f64 = 300.0;
const CX: f64 = 40.0;

impl ODE<f64, Vec<f64>> for NonlinearMode {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        let s = t.sin();
        dy[0] = y[1];
        dy[1] = -OMEGA * OMEGA * y[0] - K * y[0].powi(3) - CX * y[0] * y[1]
            + (OMEGA * OMEGA - 1.0) * s
            + K * s.powi(3)
            + CX * s * t.cos();
    }

    fn jacobian(&self, _t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -OMEGA * OMEGA - 3.0 * K * y[0] * y[0] - CX * y[1];
        j[(1, 1)] = -CX * y[0];
    }
}

/// Prothero-Robinson y' = λ(y − sin t) + cos t, exact solution y = sin t from y(0) = 0.
struct ProtheroRobinson(f64);

impl ODE<f64, Vec<f64>> for ProtheroRobinson {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = self.0 * (y[0] - t.sin()) + t.cos();
    }

    fn jacobian(&self, _t: f64, _y: &Vec<f64>, j: &mut Matrix<f64>) {
        j[(0, 0)] = self.0;
    }
}

/// Van der Pol in Hairer-Wanner's scaled form, ε = 1e-6, with its analytic Jacobian.
struct VanDerPol;
const EPS: f64 = 1e-6;

impl ODE<f64, Vec<f64>> for VanDerPol {
    fn diff(&self, _t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / EPS;
    }

    fn jacobian(&self, _t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / EPS;
        j[(1, 1)] = (1.0 - y[0] * y[0]) / EPS;
    }
}

/// A dense source that writes `scale`·(the system's Jacobian) + `shift`·I: a deliberately wrong matrix.
struct Distorted {
    scale: f64,
    shift: f64,
}

impl JacobianSource for Distorted {
    fn structure(&self) -> Structure {
        Structure::Dense
    }

    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        ode: &F,
        t: f64,
        y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        if let Refresh::Dense(j) = out {
            ode.jacobian(t, y, j);
            for r in 0..y.len() {
                for c in 0..y.len() {
                    j[(r, c)] *= self.scale;
                }
                j[(r, r)] += self.shift;
            }
        }
    }
}

/// Constant steps h (tolerances so loose that every step is accepted) to `t_end`.
fn fixed_steps<S: JacobianSource>(
    mut m: Ros34pw2<S>,
    ode: &impl ODE<f64, Vec<f64>>,
    y0: &[f64],
    h: f64,
    t_end: f64,
) -> Vec<f64> {
    m.init(ode, 0.0, t_end, &y0.to_vec()).expect("init");
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        m.set_h(h);
        m.step(ode).expect("step");
        assert!(!matches!(m.status(), Status::RejectedStep));
    }
    assert!((m.t() - t_end).abs() < 1e-12);
    m.y().clone()
}

/// An adaptive run's counts.
#[derive(Debug)]
struct Counts {
    accepted: usize,
    rejected: usize,
    jacobians: usize,
}

/// Adaptive steps to `t_end`: the final state and the counts.
fn adaptive<S: JacobianSource>(
    mut m: Ros34pw2<S>,
    ode: &impl ODE<f64, Vec<f64>>,
    y0: &[f64],
    t_end: f64,
) -> (Vec<f64>, Counts) {
    m.init(ode, 0.0, t_end, &y0.to_vec()).expect("init");
    let (mut accepted, mut rejected, mut jacobians) = (0, 0, 0);
    while t_end - m.t() > 1e-14 {
        if m.t() + m.h() > t_end {
            m.set_h(t_end - m.t());
        }
        jacobians += m.step(ode).expect("step").jacobian;
        if matches!(m.status(), Status::RejectedStep) {
            rejected += 1;
        } else {
            accepted += 1;
        }
    }
    let counts = Counts {
        accepted,
        rejected,
        jacobians,
    };
    (m.y().clone(), counts)
}

fn loose() -> Ros34pw2 {
    Ros34pw2::new(1e6, 1e6)
}

/// Observed orders log₂(e(h)/e(h/2)).
fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

/// Global errors at t = 1 of the nonlinear mode for h = 0.02 … 0.0025 with the method `make` builds.
fn nonlinear_errors<S: JacobianSource>(steps: &[f64], make: impl Fn() -> Ros34pw2<S>) -> Vec<f64> {
    steps
        .iter()
        .map(|&h| {
            let y = fixed_steps(make(), &NonlinearMode, &[0.0, 1.0], h, 1.6);
            (y[0] - 1.6f64.sin())
                .abs()
                .max((y[1] - 1.6f64.cos()).abs() / OMEGA)
        })
        .collect()
}

#[test]
fn order_three_with_the_exact_jacobian_every_step() {
    // Reference: the closed forms x = sin t and (Prothero-Robinson, λ = −1) y = sin t. ROS34PW2 is of
    // order 3 (Rang & Angermann 2005), so halving the step divides the global error by about 2³ = 8; the
    // problems are non-autonomous (the h·dᵢ·f_t terms carry the forcing), the first nonlinear. With the
    // exact J the error constant is small (at h = 0.02 the error is 10⁴ below the frozen-J one) and the
    // third- and fourth-order terms partly cancel for h ≥ 0.01 (observed orders 1.7 to 2.7 there), so the
    // order is measured below h = 0.005.
    let errors = nonlinear_errors(&[0.005, 0.0025, 0.00125, 0.000625], || {
        let mut m = loose();
        m.max_jacobian_age = 1;
        m
    });
    let pr: Vec<f64> = [0.4, 0.2, 0.1, 0.05]
        .iter()
        .map(|&h| {
            (fixed_steps(loose(), &ProtheroRobinson(-1.0), &[0.0], h, 2.0)[0] - 2f64.sin()).abs()
        })
        .collect();
    for p in observed_orders(&pr) {
        assert!(
            (2.8..3.5).contains(&p),
            "Prothero-Robinson (λ = −1): observed order {p}, errors {pr:?}"
        );
    }
    for p in observed_orders(&errors) {
        assert!(
            (2.8..3.5).contains(&p),
            "observed order {p}, errors {errors:?}"
        );
    }
}

#[test]
fn order_three_with_a_frozen_jacobian() {
    // The W-method property (Hairer & Wanner II §IV.7): the order conditions hold with any matrix in
    // place of J, so J (and f_t) from t = 0 kept for the whole run, while the true one changes by
    // 3k·x² ≈ 900 ≈ 36 % of ω² along the solution, still gives order 3.
    let errors = nonlinear_errors(&[0.02, 0.01, 0.005, 0.0025], || {
        let mut m = loose();
        m.max_jacobian_age = usize::MAX;
        m
    });
    for p in observed_orders(&errors) {
        assert!(
            (2.8..3.5).contains(&p),
            "observed order {p}, errors {errors:?}"
        );
    }
}

#[test]
fn order_three_with_a_wrong_jacobian() {
    // A = 0.5·J + 10·I refreshed every step is no approximation of J at all, yet the order is 3
    // (W-method); RODAS4 with the same matrix would fall to order 1 or 2.
    let errors = nonlinear_errors(&[0.02, 0.01, 0.005, 0.0025], || {
        let mut m = Ros34pw2::with_source(
            1e6,
            1e6,
            Distorted {
                scale: 0.5,
                shift: 10.0,
            },
        );
        m.max_jacobian_age = 1;
        m
    });
    for p in observed_orders(&errors) {
        assert!(
            (2.8..3.6).contains(&p),
            "observed order {p}, errors {errors:?}"
        );
    }
}

#[test]
fn l_stable_the_stiff_limit_is_annihilated() {
    // R(∞) = 0 for the stiffly accurate, L-stable method: y' = λy with λh = −1e10 leaves y₁/y₀ ≈ 1/(λh)
    // (|R(z)| = O(1/|z|)).
    let y = fixed_steps(loose(), &ProtheroRobinson(-1e10), &[1.0], 1.0, 1.0);
    // y(1) = sin 1 + (exact transient e^{λ}·1 ≈ 0); the transient from y₀ − sin 0 = 1 must be gone.
    assert!(
        (y[0] - 1f64.sin()).abs() < 1e-8,
        "after one step of λh = −1e10: {}",
        y[0] - 1f64.sin()
    );
}

#[test]
fn stiff_prothero_robinson_with_large_steps() {
    // λ = −1e6: an explicit method would need h < 3e-6. The Prothero-Robinson conditions of ROS34PW2
    // (order 3 on y' = λ(y − g) + g' uniformly in λh) keep the smooth solution sin t accurate with steps
    // set by its accuracy, both with J every step and with one J for the whole run (J = λ is exact; f_t
    // is frozen too).
    for age in [1, usize::MAX] {
        let mut m = Ros34pw2::new(1e-8, 1e-10);
        m.max_jacobian_age = age;
        let (y, c) = adaptive(m, &ProtheroRobinson(-1e6), &[0.0], 2.0);
        let err = (y[0] - 2f64.sin()).abs();
        assert!(err < 1e-8, "age {age}: error {err}");
        assert!(c.accepted < 300, "age {age}: {c:?}");
        if age == usize::MAX {
            // Refreshed only at the start and after rejections.
            assert!(c.jacobians <= 1 + c.rejected, "{c:?}");
        }
    }
}

#[test]
fn van_der_pol_matches_the_published_reference() {
    // Reference: the IVP test set of Mazzia & Magherini (Bari), problem VDPOL: y(2) =
    // (1.706167732170483, −0.8928097010247975) for ε = 1e-6, y(0) = (2, 0).
    let reference = [1.706167732170483, -0.8928097010247975];
    for age in [1, 20] {
        let mut previous = f64::INFINITY;
        for tol in [1e-4, 1e-6, 1e-8] {
            let mut m = Ros34pw2::new(tol, tol);
            m.max_jacobian_age = age;
            let (y, c) = adaptive(m, &VanDerPol, &[2.0, 0.0], 2.0);
            let (steps, jacobians) = (c.accepted, c.jacobians);
            let err = (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs());
            // The global error follows the tolerance and falls with it.
            assert!(err < 30.0 * tol, "age {age}, tol {tol}: error {err}");
            assert!(err < previous, "age {age}, tol {tol}: error {err}");
            previous = err;
            // Stiff: far fewer steps than an explicit method's ~2/(3e-6).
            assert!(steps < 40_000, "age {age}, tol {tol}: {steps} steps");
            if age > 1 {
                // J reused: fewer refreshes than steps.
                assert!(
                    jacobians < steps,
                    "tol {tol}: {jacobians} Jacobians, {steps} steps"
                );
            }
        }
    }
}

/// A chain of three unit masses between walls, springs (1, 1, k, 1) from the left wall, the first mass
/// driven by sin t; y = (q, v). The spring k ties masses 2 and 3 into a mode of √(2k) rad/s (1.4e5 for
/// k = 1e10); the others are near 1 rad/s. Second-order structure: M = I, C = 0, K.
struct Springs {
    stiff: f64,
}

impl Springs {
    fn stiffness(&self, k: &mut [f64]) {
        let s = [1.0, 1.0, self.stiff, 1.0];
        k.fill(0.0);
        for i in 0..3 {
            k[i * 3 + i] = s[i] + s[i + 1];
        }
        for i in 0..2 {
            k[i * 3 + i + 1] = -s[i + 1];
            k[(i + 1) * 3 + i] = -s[i + 1];
        }
    }
}

impl ODE<f64, Vec<f64>> for Springs {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        let mut k = [0.0; 9];
        self.stiffness(&mut k);
        for i in 0..3 {
            dy[i] = y[3 + i];
            let mut f = if i == 0 { t.sin() } else { 0.0 };
            for j in 0..3 {
                f -= k[i * 3 + j] * y[j];
            }
            dy[3 + i] = f;
        }
    }

    fn jacobian(&self, _t: f64, _y: &Vec<f64>, j: &mut Matrix<f64>) {
        let mut k = [0.0; 9];
        self.stiffness(&mut k);
        j.fill(0.0);
        for i in 0..3 {
            j[(i, 3 + i)] = 1.0;
            for c in 0..3 {
                j[(3 + i, c)] = -k[i * 3 + c];
            }
        }
    }
}

/// The structured (second-order) source of a [`Springs`]: M = I, C = 0, K.
struct SpringTangent(Springs);

impl JacobianSource for SpringTangent {
    fn structure(&self) -> Structure {
        Structure::SecondOrder { positions: 3 }
    }

    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        _ode: &F,
        _t: f64,
        _y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        if let Refresh::SecondOrder(tangent) = out {
            let (m, c, k) = tangent.blocks_mut();
            m.fill(0.0);
            for i in 0..3 {
                m[i * 3 + i] = 1.0;
            }
            c.fill(0.0);
            self.0.stiffness(k);
        }
    }
}

#[test]
fn second_order_jacobian_matches_the_dense_one() {
    // The reduced solve (module docs) is algebraically the dense one with A = [[0, I], [−M⁻¹K, −M⁻¹C]]:
    // on a linear system with its exact tangent both runs agree to rounding, step for step (k = 1e4, so
    // that W is well conditioned and rounding stays near ε).
    let ode = Springs { stiff: 1e4 };
    let y0 = [0.0, 1e-3, 0.0, 0.1, 0.0, 0.0];
    let dense = fixed_steps(loose(), &ode, &y0, 0.01, 1.0);
    let mut m = Ros34pw2::with_source(1e6, 1e6, SpringTangent(Springs { stiff: 1e4 }));
    m.max_jacobian_age = usize::MAX;
    let reduced = fixed_steps(m, &ode, &y0, 0.01, 1.0);
    for (d, r) in dense.iter().zip(&reduced) {
        assert!((d - r).abs() < 1e-12, "{dense:?} vs {reduced:?}");
    }
}

#[test]
fn structured_source_takes_steps_unbound_by_the_stiff_mode() {
    // The 1.4e5 rad/s mode of k = 1e10 (an explicit method's stability bound is h < 2.8/ω ≈ 2e-5 s, 1e5
    // steps for 2 s) starts at rest and is barely excited; the slow modes are driven by sin t. With the
    // structured (here exact) tangent formed once, the steps follow the slow response. Reference for the
    // accuracy: the same run by RODAS4 (exact J every step) at a tolerance 100× tighter.
    let ode = Springs { stiff: 1e10 };
    let y0 = [0.0; 6];
    let mut m = Ros34pw2::with_source(1e-6, 1e-9, SpringTangent(Springs { stiff: 1e10 }));
    m.max_jacobian_age = usize::MAX;
    let (y, c) = adaptive(m, &ode, &y0, 2.0);
    assert!(c.jacobians <= 1 + c.rejected, "{c:?}");
    // 262 steps (mean ωh ≈ 1000 for the stiff mode), set by atol on the slow response.
    assert!(c.accepted < 500, "{c:?}");
    let mut r = ode::rodas::Rodas4::new(1e-8, 1e-11);
    r.init(&ode, 0.0, 2.0, &y0.to_vec()).expect("init");
    while 2.0 - r.t() > 1e-14 {
        if r.t() + r.h() > 2.0 {
            r.set_h(2.0 - r.t());
        }
        r.step(&ode).expect("step");
    }
    let reference = r.y();
    for i in 0..6 {
        let scale = reference[i].abs().max(1e-3);
        assert!(
            (y[i] - reference[i]).abs() < 1e-5 * scale,
            "component {i}: {} vs {}",
            y[i],
            reference[i]
        );
    }
}

#[test]
fn rejects_a_second_order_structure_longer_than_the_state() {
    struct TooLong;
    impl JacobianSource for TooLong {
        fn structure(&self) -> Structure {
            Structure::SecondOrder { positions: 4 }
        }
        fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
            &mut self,
            _: &F,
            _: f64,
            _: &Vec<f64>,
            _: &[f64],
            _: Refresh<'_>,
        ) {
        }
    }
    let mut m = Ros34pw2::with_source(1e-6, 1e-9, TooLong);
    let e = m.init(&Springs { stiff: 1.0 }, 0.0, 1.0, &vec![0.0; 6]);
    assert!(e.is_err());
}

#[test]
fn dense_output_follows_the_closed_form_inside_the_steps() {
    // Reference: the closed form at 40 points inside every accepted step; the cubic Hermite interpolant
    // is of the method's order 3, so its error is of the order of the step's error.
    let ode = NonlinearMode;
    let mut m = Ros34pw2::new(1e-7, 1e-9);
    m.init(&ode, 0.0, 1.0, &vec![0.0, 1.0]).expect("init");
    let mut worst: f64 = 0.0;
    while 1.0 - m.t() > 1e-14 {
        if m.t() + m.h() > 1.0 {
            m.set_h(1.0 - m.t());
        }
        m.step(&ode).expect("step");
        if matches!(m.status(), Status::RejectedStep) {
            continue;
        }
        let (a, b) = (m.t_prev(), m.t());
        for k in 0..=40 {
            let t = a + (b - a) * k as f64 / 40.0;
            let y = m.interpolate(t).expect("inside the step");
            worst = worst.max((y[0] - t.sin()).abs());
        }
    }
    assert!(worst < 1e-5, "dense-output error {worst}");
    assert!(worst > 0.0);
}

#[test]
fn system_jacobian_counts_its_cost() {
    // The statistics: a refresh costs n + 1 evaluations (forward differences) unless stated, plus two for
    // f_t.
    let mut m = Ros34pw2::with_source(1e-6, 1e-9, SystemJacobian { cost: Some(1) });
    m.max_jacobian_age = 1;
    m.init(&NonlinearMode, 0.0, 1.0, &vec![0.0, 1.0])
        .expect("init");
    let e = m.step(&NonlinearMode).expect("step");
    assert_eq!(e.jacobian, 1);
    assert_eq!(
        e.function,
        1 + 2 + 3 + usize::from(!matches!(m.status(), Status::RejectedStep))
    );
}
