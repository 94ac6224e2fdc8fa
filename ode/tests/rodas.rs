//! RODAS4 (`ode::rodas`, Hairer & Wanner II §IV.7): its order on closed-form problems, a classic stiff
//! problem against its published reference, and its dense output. Its accuracy on the paper rig is tested
//! where the simulator is (`chain/tests/simulate_methods.rs`).

use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;
use ode::rodas::Rodas4;

/// A damped oscillator y'' + 2ζω y' + ω² y = 0 as a first-order system (ω = 2π, ζ = 0.05).
struct Oscillator;
const OMEGA: f64 = 2.0 * std::f64::consts::PI;
const ZETA: f64 = 0.05;

impl ODE<f64, Vec<f64>> for Oscillator {
    fn diff(&self, _t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = y[1];
        dy[1] = -OMEGA * OMEGA * y[0] - 2.0 * ZETA * OMEGA * y[1];
    }
}

/// Closed form from y(0) = 1, y'(0) = 0: e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t), and its rate.
fn oscillator_exact(t: f64) -> [f64; 2] {
    let wd = OMEGA * (1.0 - ZETA * ZETA).sqrt();
    let s = ZETA * OMEGA;
    let e = (-s * t).exp();
    let (sin, cos) = (wd * t).sin_cos();
    [e * (cos + s / wd * sin), -e * (OMEGA * OMEGA / wd) * sin]
}

/// Prothero-Robinson y' = λ(y − sin t) + cos t, exact solution y = sin t from y(0) = 0 (non-autonomous:
/// exercises the h·dᵢ·f_t terms).
struct ProtheroRobinson(f64);

impl ODE<f64, Vec<f64>> for ProtheroRobinson {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = self.0 * (y[0] - t.sin()) + t.cos();
    }
}

/// Van der Pol in Hairer-Wanner's scaled form, ε = 1e-6 (μ = 1000): y₁' = y₂, y₂' = ((1 − y₁²)y₂ − y₁)/ε,
/// with its analytic Jacobian.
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

/// Integrates with the constant step h (tolerances so loose that every step is accepted) to `t_end`.
fn fixed_steps(ode: &impl ODE<f64, Vec<f64>>, y0: &[f64], h: f64, t_end: f64) -> Vec<f64> {
    let mut m = Rodas4::new(1e6, 1e6);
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

/// Integrates adaptively to `t_end`; returns the final state and the accepted steps.
fn adaptive(
    ode: &impl ODE<f64, Vec<f64>>,
    y0: &[f64],
    rtol: f64,
    atol: f64,
    t_end: f64,
) -> (Vec<f64>, usize) {
    let mut m = Rodas4::new(rtol, atol);
    m.init(ode, 0.0, t_end, &y0.to_vec()).expect("init");
    let mut accepted = 0;
    while t_end - m.t() > 1e-14 {
        if m.t() + m.h() > t_end {
            m.set_h(t_end - m.t());
        }
        m.step(ode).expect("step");
        if !matches!(m.status(), Status::RejectedStep) {
            accepted += 1;
        }
    }
    (m.y().clone(), accepted)
}

/// Observed orders log₂(e(h)/e(h/2)) over a sequence of halved steps.
fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

#[test]
fn order_four_on_the_damped_oscillator() {
    // Reference: the closed form. RODAS4 is of order 4 (Hairer-Wanner II, Table 7.2), so halving the
    // step divides the global error by about 2⁴ = 16.
    let errors: Vec<f64> = [0.05, 0.025, 0.0125, 0.00625]
        .iter()
        .map(|&h| {
            let y = fixed_steps(&Oscillator, &[1.0, 0.0], h, 2.0);
            let exact = oscillator_exact(2.0);
            (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs() / OMEGA)
        })
        .collect();
    for p in observed_orders(&errors) {
        assert!(
            (3.7..4.6).contains(&p),
            "observed order {p}, errors {errors:?}"
        );
    }
}

#[test]
fn order_four_on_a_non_autonomous_problem() {
    // Prothero-Robinson with λ = −1 (non-stiff): the exact solution sin t; the f_t terms must carry the
    // explicit time dependence to fourth order.
    let errors: Vec<f64> = [0.4, 0.2, 0.1, 0.05]
        .iter()
        .map(|&h| (fixed_steps(&ProtheroRobinson(-1.0), &[0.0], h, 2.0)[0] - 2f64.sin()).abs())
        .collect();
    for p in observed_orders(&errors) {
        assert!(
            (3.6..4.8).contains(&p),
            "observed order {p}, errors {errors:?}"
        );
    }
}

#[test]
fn stiff_prothero_robinson_is_accurate_with_large_steps() {
    // λ = −1e6: an explicit method would need h < 3e-6. RODAS4 is L-stable and stiffly accurate, so the
    // fast transient is damped and the smooth solution sin t is followed with steps set by its accuracy.
    let (y, steps) = adaptive(&ProtheroRobinson(-1e6), &[0.0], 1e-8, 1e-10, 2.0);
    assert!(
        (y[0] - 2f64.sin()).abs() < 1e-8,
        "error {}",
        (y[0] - 2f64.sin()).abs()
    );
    assert!(steps < 100, "{steps} steps");
}

#[test]
fn van_der_pol_matches_the_published_reference() {
    // Reference: the IVP test set of Mazzia & Magherini (Bari), problem VDPOL (Hairer-Wanner II §IV.10):
    // y(2) = (1.706167732170483, −0.8928097010247975) for ε = 1e-6, y(0) = (2, 0) (RADAU at 1e-18).
    let reference = [1.706167732170483, -0.8928097010247975];
    let mut previous = f64::INFINITY;
    for tol in [1e-4, 1e-6, 1e-8] {
        let (y, steps) = adaptive(&VanDerPol, &[2.0, 0.0], tol, tol, 2.0);
        let err = (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs());
        // The global error follows the tolerance (within a factor 10 of it) and falls with it.
        assert!(err < 10.0 * tol, "tol {tol}: error {err}");
        assert!(
            err < previous,
            "tol {tol}: error {err} not below {previous}"
        );
        previous = err;
        // Stiff: far fewer steps than an explicit method's ~2/(3e-6) for the ε = 1e-6 layer.
        assert!(steps < 20_000, "tol {tol}: {steps} steps");
    }
}

#[test]
fn dense_output_follows_the_closed_form_inside_the_steps() {
    // Reference: the closed form, at 40 points inside every accepted step; the interpolant is of order 3
    // (rodas.f's CONTRO), so its error is bounded by the same order of magnitude as the step's error.
    let ode = Oscillator;
    let mut m = Rodas4::new(1e-7, 1e-9);
    m.init(&ode, 0.0, 2.0, &vec![1.0, 0.0]).expect("init");
    let mut worst: f64 = 0.0;
    while 2.0 - m.t() > 1e-14 {
        if m.t() + m.h() > 2.0 {
            m.set_h(2.0 - m.t());
        }
        m.step(&ode).expect("step");
        if matches!(m.status(), Status::RejectedStep) {
            continue;
        }
        let (a, b) = (m.t_prev(), m.t());
        for k in 0..=40 {
            let t = a + (b - a) * k as f64 / 40.0;
            let y = m.interpolate(t).expect("inside the step");
            worst = worst.max((y[0] - oscillator_exact(t)[0]).abs());
        }
    }
    assert!(worst < 1e-6, "dense-output error {worst}");
    assert!(worst > 0.0);
}
