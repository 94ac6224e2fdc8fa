//! EXPRB43 (`ode::exprb`, Hochbruck-Ostermann-Schweitzer 2009): exact on affine systems at any step,
//! its order on a nonlinear, non-autonomous closed form, and its dense output. Its accuracy on the paper
//! rig is tested where the simulator is (`chain/tests/simulate_methods.rs`).

use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;
use ode::exprb::Exprb43;

/// A forced, lightly damped 143.2 Hz oscillator x'' + 2ζωx' + ω²x = a + c·t (the rig's fastest mode):
/// affine in (t, x, x'), so EXPRB43 is exact whatever the step.
struct ForcedMode;
const W: f64 = 2.0 * std::f64::consts::PI * 143.2;
const Z: f64 = 0.005;
const A: f64 = 3.0e4;
const C: f64 = -2.0e3;

impl ODE<f64, Vec<f64>> for ForcedMode {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = y[1];
        dy[1] = A + C * t - W * W * y[0] - 2.0 * Z * W * y[1];
    }

    fn jacobian(&self, _t: f64, _y: &Vec<f64>, j: &mut Matrix<f64>) {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -W * W;
        j[(1, 1)] = -2.0 * Z * W;
    }
}

/// Closed form from x(0) = 0, x'(0) = 0: the particular solution α + βt (β = c/ω², α = (a − 2ζωβ)/ω²) plus
/// the damped homogeneous solution matching the initial conditions.
fn forced_mode_exact(t: f64) -> [f64; 2] {
    let beta = C / (W * W);
    let alpha = (A - 2.0 * Z * W * beta) / (W * W);
    let (x0, v0) = (-alpha, -beta);
    let s = Z * W;
    let wd = W * (1.0 - Z * Z).sqrt();
    let e = (-s * t).exp();
    let (sin, cos) = (wd * t).sin_cos();
    let b = (v0 + s * x0) / wd;
    let x = e * (x0 * cos + b * sin);
    let v = e * ((-s * x0 + wd * b) * cos + (-s * b - wd * x0) * sin);
    [alpha + beta * t + x, beta + v]
}

/// A nonlinear, non-autonomous oscillator with the exact solution x = sin t: a hardening spring,
/// x'' = −ω²x − k x³ − c x x' + (ω² − 1) sin t + k sin³ t + c sin t cos t, ω = 50, k = 300, c = 40 (the
/// cubic term's stiffness 3kx² is comparable with ω² along the solution; the x x' term makes the
/// nonlinearity act on both components), with its Jacobian.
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

fn nonlinear_exact(t: f64) -> [f64; 2] {
    [t.sin(), t.cos()]
}

/// Constant steps h (tolerances so loose that every step is accepted) to `t_end`, calling `visit` after
/// each.
fn fixed_steps_visiting(
    ode: &impl ODE<f64, Vec<f64>>,
    y0: &[f64],
    h: f64,
    t_end: f64,
    mut visit: impl FnMut(&Exprb43),
) -> Exprb43 {
    let mut m = Exprb43::new(1e6, 1e6);
    m.init(ode, 0.0, t_end, &y0.to_vec()).expect("init");
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        m.set_h(h);
        m.step(ode).expect("step");
        assert!(!matches!(m.status(), Status::RejectedStep));
        visit(&m);
    }
    assert!((m.t() - t_end).abs() < 1e-12);
    m
}

fn fixed_steps(ode: &impl ODE<f64, Vec<f64>>, y0: &[f64], h: f64, t_end: f64) -> Exprb43 {
    fixed_steps_visiting(ode, y0, h, t_end, |_| {})
}

/// Adaptive steps to `t_end`: the final state and the accepted and rejected steps.
fn adaptive(
    ode: &impl ODE<f64, Vec<f64>>,
    y0: &[f64],
    rtol: f64,
    atol: f64,
    t_end: f64,
) -> (Vec<f64>, usize, usize) {
    let mut m = Exprb43::new(rtol, atol);
    m.init(ode, 0.0, t_end, &y0.to_vec()).expect("init");
    let (mut accepted, mut rejected) = (0, 0);
    while t_end - m.t() > 1e-14 {
        if m.t() + m.h() > t_end {
            m.set_h(t_end - m.t());
        }
        m.step(ode).expect("step");
        if matches!(m.status(), Status::RejectedStep) {
            rejected += 1;
        } else {
            accepted += 1;
        }
    }
    (m.y().clone(), accepted, rejected)
}

#[test]
fn exact_on_an_affine_system_whatever_the_step() {
    // Reference: the closed form. The system is affine, so every Dᵢ vanishes and the method is the exact
    // flow (module docs): ten seconds of a 143 Hz mode, 1432 periods, in ten steps of one second
    // (h·ω = 900), to round-off.
    let m = fixed_steps(&ForcedMode, &[0.0, 0.0], 1.0, 10.0);
    let exact = forced_mode_exact(10.0);
    let y = m.y();
    let scale = [
        exact[0].abs().max(A / (W * W)),
        (C / (W * W)).abs().max(1e-3),
    ];
    for i in 0..2 {
        assert!(
            (y[i] - exact[i]).abs() <= 1e-10 * scale[i] * W,
            "component {i}: {} vs {}",
            y[i],
            exact[i]
        );
    }
    // Adaptively the error estimate is round-off, so the step grows by the controller's factor 5 per
    // step from the initial 1e-5 s: about a dozen steps for 10 s.
    let (y, accepted, rejected) = adaptive(&ForcedMode, &[0.0, 0.0], 1e-8, 1e-12, 10.0);
    assert!(
        accepted <= 20 && rejected == 0,
        "{accepted} accepted, {rejected} rejected"
    );
    assert!((y[0] - exact[0]).abs() <= 1e-9 * scale[0] * W);
}

#[test]
fn order_four_on_a_nonlinear_non_autonomous_oscillator() {
    // Reference: the closed form x = sin t. EXPRB43 has stiff order 4 (Hochbruck & Ostermann 2010, §2.4),
    // so halving the step divides the global error by about 16 (measured 4.00–4.11, from h·ω = 1 down;
    // the largest error over the run, since a single end point can sit near a zero of the error).
    let errors: Vec<f64> = [0.02, 0.01, 0.005, 0.0025, 0.00125]
        .iter()
        .map(|&h| {
            // The largest error over the run (a single end point can sit near a zero of the error).
            let mut worst = 0.0f64;
            fixed_steps_visiting(&NonlinearMode, &nonlinear_exact(0.0), h, 2.0, |m| {
                let (y, e) = (m.y(), nonlinear_exact(m.t()));
                worst = worst.max((y[0] - e[0]).abs().max((y[1] - e[1]).abs() / OMEGA));
            });
            worst
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    for p in &orders {
        assert!(
            (3.7..4.5).contains(p),
            "observed orders {orders:?}, errors {errors:?}"
        );
    }
}

#[test]
fn dense_output_is_of_the_methods_accuracy() {
    // Reference: the closed form inside each step. The dense output is the step's own formula at θh
    // (module docs), so its error is that of a step of length θh from the step's start: below the
    // end-of-step error bound of the same h.
    let h = 0.02;
    let ode = NonlinearMode;
    let mut m = Exprb43::new(1e6, 1e6);
    m.init(&ode, 0.0, 1.0, &nonlinear_exact(0.0).to_vec())
        .expect("init");
    let mut worst = 0.0f64;
    let mut worst_end = 0.0f64;
    for _ in 0..20 {
        m.set_h(h);
        m.step(&ode).expect("step");
        let (t0, t1) = (m.t_prev(), m.t());
        let e = nonlinear_exact(t1);
        worst_end = worst_end.max((m.y()[0] - e[0]).abs());
        for theta in [0.1, 0.3, 0.5, 0.77, 0.95] {
            let t = t0 + theta * (t1 - t0);
            let y = m.interpolate(t).expect("inside the step");
            worst = worst.max((y[0] - nonlinear_exact(t)[0]).abs());
        }
        let y = m.interpolate(t1).expect("at the end");
        assert_eq!(y, *m.y());
    }
    assert!(
        worst <= 1.5 * worst_end,
        "dense {worst:e}, steps {worst_end:e}"
    );
    assert!(worst < 1e-6, "dense output error {worst:e}");
    assert!(m.interpolate(m.t() + 0.01).is_err());
}

#[test]
fn dense_output_inside_one_long_step_is_exact_on_an_affine_system() {
    // Reference: the closed form. On the affine system the dense output is the exact flow at any θ (module
    // docs), so one step of 1 s (hω = 900) sampled every 10 ms must meet the closed form to the round-off
    // bound of `exact_on_an_affine_system_whatever_the_step`. Increasing, evenly spaced times take the
    // φ-functions' advances (`PhiFunctions::advance`, afresh every 32), the reversed order their direct
    // computation; both agree with the closed form, and an uneven time in between is served as well.
    let mut m = fixed_steps(&ForcedMode, &[0.0, 0.0], 1.0, 1.0);
    let scale = [A / (W * W), (C / (W * W)).abs().max(1e-3)];
    let times: Vec<f64> = (1..100).map(|k| k as f64 * 0.01).collect();
    let check = |t: f64, m: &mut Exprb43| {
        let (y, e) = (
            m.interpolate(t).expect("inside the step"),
            forced_mode_exact(t),
        );
        for i in 0..2 {
            assert!(
                (y[i] - e[i]).abs() <= 1e-10 * scale[i] * W,
                "t = {t}, component {i}: {} vs {}",
                y[i],
                e[i]
            );
        }
    };
    for &t in &times {
        check(t, &mut m);
    }
    check(0.123_456, &mut m);
    for &t in times.iter().rev() {
        check(t, &mut m);
    }
}
