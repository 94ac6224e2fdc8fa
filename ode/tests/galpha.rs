//! Generalized-α (`ode::galpha`, Chung & Hulbert 1993 in Arnold & Brüls's form): order 2 on a damped
//! oscillator, a pendulum and a system with configuration-dependent inertia; its spectral radius at
//! ωh → ∞ and its period elongation against the closed forms from its characteristic polynomial
//! (`tests/reference/galpha_dispersion.py`); energy without drift at ρ∞ = 1; the typed Newton failure; the
//! first-order face.

use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use ode::galpha::{AlphaParameters, GeneralizedAlpha, GeneralizedAlphaError};
use ode::tangent::{SecondOrderSystem, Tangent};

/// m q̈ + c q̇ + k q = 0, one coordinate.
struct Oscillator {
    m: f64,
    c: f64,
    k: f64,
}

impl SecondOrderSystem for Oscillator {
    fn dim(&self) -> usize {
        1
    }

    fn residual(&self, _t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        r[0] = self.m * a[0] + self.c * v[0] + self.k * q[0];
    }

    fn tangent(&self, _t: f64, _q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
        let (m, c, k) = tangent.blocks_mut();
        (m[0], c[0], k[0]) = (self.m, self.c, self.k);
    }
}

/// The pendulum θ̈ + ω₀² sin θ = 0 (ω₀ = 2π rad/s).
struct Pendulum;
const W0: f64 = 2.0 * std::f64::consts::PI;

impl SecondOrderSystem for Pendulum {
    fn dim(&self) -> usize {
        1
    }

    fn residual(&self, _t: f64, q: &[f64], _v: &[f64], a: &[f64], r: &mut [f64]) {
        r[0] = a[0] + W0 * W0 * q[0].sin();
    }

    fn tangent(&self, _t: f64, q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
        let (m, c, k) = tangent.blocks_mut();
        (m[0], c[0], k[0]) = (1.0, 0.0, W0 * W0 * q[0].cos());
    }
}

/// The pendulum's period from rest at θ₀: T = 4K(k)/ω₀, k = sin(θ₀/2), K(k) = π/(2·AGM(1, √(1 − k²)))
/// (the complete elliptic integral by Gauss's arithmetic-geometric mean).
fn pendulum_period(theta0: f64) -> f64 {
    let k = (theta0 / 2.0).sin();
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    4.0 * std::f64::consts::PI / (2.0 * a) / W0
}

/// A coordinate with configuration-dependent inertia, from T = ½ m(q) v², m(q) = 2 + cos q, V = 10(1 − cos q):
/// m(q) q̈ + ½ m′(q) v² + 10 sin q = F(t), F made so that q = ½ sin 2t exactly (manufactured solution).
struct VariableInertia;

fn exact_variable(t: f64) -> [f64; 3] {
    [
        0.5 * (2.0 * t).sin(),
        (2.0 * t).cos(),
        -2.0 * (2.0 * t).sin(),
    ]
}

impl SecondOrderSystem for VariableInertia {
    fn dim(&self) -> usize {
        1
    }

    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        let lhs =
            |q: f64, v: f64, a: f64| (2.0 + q.cos()) * a - 0.5 * q.sin() * v * v + 10.0 * q.sin();
        let [qe, ve, ae] = exact_variable(t);
        r[0] = lhs(q[0], v[0], a[0]) - lhs(qe, ve, ae);
    }

    fn tangent(&self, _t: f64, q: &[f64], v: &[f64], a: &[f64], tangent: &mut Tangent) {
        let (m, c, k) = tangent.blocks_mut();
        let (s, co) = q[0].sin_cos();
        m[0] = 2.0 + co;
        c[0] = -s * v[0];
        k[0] = -s * a[0] - 0.5 * co * v[0] * v[0] + 10.0 * co;
    }
}

/// Runs `steps` steps of h from (q₀, v₀), calling `visit` after each.
fn run<S: SecondOrderSystem>(
    sys: &S,
    params: AlphaParameters,
    h: f64,
    steps: usize,
    q0: f64,
    v0: f64,
    mut visit: impl FnMut(&GeneralizedAlpha),
) -> GeneralizedAlpha {
    let mut m = GeneralizedAlpha::new(params, h)
        .and_then(|m| m.with_tolerances(1e-12, 1e-14))
        .expect("parameters");
    m.start(sys, 0.0, &[q0], &[v0]).expect("start");
    for _ in 0..steps {
        m.advance(sys).expect("step");
        visit(&m);
    }
    m
}

fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

fn all_parameters() -> Vec<(String, AlphaParameters)> {
    let mut p: Vec<(String, AlphaParameters)> = [0.0, 0.5, 0.8, 1.0]
        .iter()
        .map(|&r| {
            (
                format!("ρ∞ = {r}"),
                AlphaParameters::chung_hulbert(r).unwrap(),
            )
        })
        .collect();
    p.push(("HHT α = 0.1".into(), AlphaParameters::hht(0.1).unwrap()));
    p
}

#[test]
fn order_two_on_a_damped_oscillator() {
    // Reference: the closed form e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t) from q = 1, v = 0 (ω = 2π,
    // ζ = 0.05). Generalized-α is second order for γ = ½ − α_m + α_f (Chung & Hulbert 1993), so halving h
    // divides the error by about 4, for every ρ∞ and for HHT. ρ∞ = 0 reaches that ratio late (its
    // higher-order error terms are large: observed orders 0.25, 1.6, 1.84 from h = 0.01 to 0.00125), so
    // the steps start at ωh = 0.008.
    let (w, z) = (2.0 * std::f64::consts::PI, 0.05);
    let sys = Oscillator {
        m: 1.0,
        c: 2.0 * z * w,
        k: w * w,
    };
    let wd = w * (1.0 - z * z).sqrt();
    let exact = |t: f64| (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
    for (name, p) in all_parameters() {
        let errors: Vec<f64> = [0.00125, 0.000625, 0.0003125, 0.00015625]
            .iter()
            .map(|&h| {
                let m = run(&sys, p, h, (2.0 / h).round() as usize, 1.0, 0.0, |_| {});
                (m.q()[0] - exact(2.0)).abs()
            })
            .collect();
        for o in observed_orders(&errors) {
            assert!(
                (1.9..2.2).contains(&o),
                "{name}: order {o}, errors {errors:?}"
            );
        }
    }
}

#[test]
fn order_two_on_a_pendulum() {
    // Reference: the closed-form period T = 4K(sin(θ₀/2))/ω₀ of the pendulum released from rest at
    // θ₀ = 2 rad (far from linear: T is 1.33 times the small-amplitude period): after one period the state
    // is (θ₀, 0) again. Arnold & Brüls (2007) prove second order for the nonlinear case.
    let theta0 = 2.0;
    let period = pendulum_period(theta0);
    // The AGM against the tabulated T/T₀ = 1.18034 at θ₀ = 90°; θ₀ = 2 rad gives 1.3289.
    let t0 = 2.0 * std::f64::consts::PI / W0;
    assert!((pendulum_period(std::f64::consts::FRAC_PI_2) / t0 - 1.18034).abs() < 1e-5);
    for (name, p) in all_parameters() {
        let errors: Vec<f64> = [400, 800, 1600, 3200]
            .iter()
            .map(|&n| {
                let m = run(&Pendulum, p, period / n as f64, n, theta0, 0.0, |_| {});
                (m.q()[0] - theta0).abs().max(m.v()[0].abs() / W0)
            })
            .collect();
        for o in observed_orders(&errors) {
            assert!(
                (1.9..2.2).contains(&o),
                "{name}: order {o}, errors {errors:?}"
            );
        }
    }
}

#[test]
fn order_two_with_configuration_dependent_inertia() {
    // Reference: the manufactured solution q = ½ sin 2t. The mass depends on q and the tangent carries
    // ∂M/∂q·q̈ and the velocity term's derivatives; the forcing makes the system non-autonomous.
    for (name, p) in all_parameters() {
        let errors: Vec<f64> = [0.02, 0.01, 0.005, 0.0025]
            .iter()
            .map(|&h| {
                let [q0, v0, _] = exact_variable(0.0);
                let m = run(
                    &VariableInertia,
                    p,
                    h,
                    (2.0 / h).round() as usize,
                    q0,
                    v0,
                    |_| {},
                );
                let [qe, ve, _] = exact_variable(2.0);
                (m.q()[0] - qe).abs().max((m.v()[0] - ve).abs() / 2.0)
            })
            .collect();
        for o in observed_orders(&errors) {
            assert!(
                (1.9..2.3).contains(&o),
                "{name}: order {o}, errors {errors:?}"
            );
        }
    }
}

/// The positions q₀ … q_steps of the undamped oscillator q̈ = −Ω²q at h = 1 (so ωh = Ω) from q = 1,
/// v = 0.3.
fn positions(p: AlphaParameters, omega_h: f64, steps: usize) -> Vec<f64> {
    let sys = Oscillator {
        m: 1.0,
        c: 0.0,
        k: omega_h * omega_h,
    };
    let mut q = vec![1.0];
    run(&sys, p, 1.0, steps, 1.0, 0.3, |m| q.push(m.q()[0]));
    q
}

/// The characteristic polynomial λ³ − c₂λ² + c₁λ − c₀ of the one-step map on the undamped oscillator
/// at Ω = ωh, from the method itself: the positions satisfy the recurrence
/// q_{n+3} = c₂q_{n+2} − c₁q_{n+1} + c₀q_n (Cayley-Hamilton), solved from six consecutive steps.
fn characteristic(p: AlphaParameters, omega_h: f64) -> [f64; 3] {
    let q = positions(p, omega_h, 5);
    // [q₂ −q₁ q₀; q₃ −q₂ q₁; q₄ −q₃ q₂] (c₂, c₁, c₀) = (q₃, q₄, q₅), by Cramer's rule.
    let a = [
        [q[2], -q[1], q[0]],
        [q[3], -q[2], q[1]],
        [q[4], -q[3], q[2]],
    ];
    let rhs = [q[3], q[4], q[5]];
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    std::array::from_fn(|k| {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = rhs[r];
        }
        det(m) / d
    })
}

/// The principal roots r·e^{±iΩ̄} of the map at Ω = ωh, as (r, Ω̄): after `settle` steps, when the
/// spurious root's part has decayed (or, with a₀ = q̈₀ at ρ∞ = 1, was never excited), the positions follow
/// q_{n+2} = 2r cos Ω̄ q_{n+1} − r² q_n, solved from four consecutive steps.
fn principal(p: AlphaParameters, omega_h: f64, settle: usize) -> (f64, f64) {
    let q = positions(p, omega_h, settle + 3);
    let n = settle;
    // [q_{n+1} −q_n; q_{n+2} −q_{n+1}] (s, P) = (q_{n+2}, q_{n+3}).
    let det = -q[n + 1] * q[n + 1] + q[n] * q[n + 2];
    let s = (-q[n + 2] * q[n + 1] + q[n] * q[n + 3]) / det;
    let pp = (q[n + 1] * q[n + 3] - q[n + 2] * q[n + 2]) / det;
    let r = pp.sqrt();
    (r, (s / (2.0 * r)).acos())
}

/// The roots of λ³ − c₂λ² + c₁λ − c₀ (one real root by bisection, then the quadratic), as (re, im).
fn roots([c2, c1, c0]: [f64; 3]) -> [(f64, f64); 3] {
    let p = |x: f64| ((x - c2) * x + c1) * x - c0;
    let (mut lo, mut hi) = (-10.0, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if p(lo) * p(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let r = 0.5 * (lo + hi);
    // λ³ − c₂λ² + c₁λ − c₀ = (λ − r)(λ² + bλ + c).
    let b = r - c2;
    let c = c1 + r * b;
    let disc = b * b - 4.0 * c;
    if disc >= 0.0 {
        let s = disc.sqrt();
        [(r, 0.0), (0.5 * (-b + s), 0.0), (0.5 * (-b - s), 0.0)]
    } else {
        let s = (-disc).sqrt();
        [(r, 0.0), (-0.5 * b, 0.5 * s), (-0.5 * b, -0.5 * s)]
    }
}

#[test]
fn spectral_radius_at_infinite_frequency_is_rho_infinity() {
    // Chung & Hulbert (1993): with their parameters the amplification matrix's eigenvalues tend to −ρ∞
    // (all three) as ωh → ∞; HHT's tend to ρ∞ = (1 − α)/(1 + α) in modulus. Measured at ωh = 1e6 on the
    // implementation's own one-step map.
    let cases: Vec<(AlphaParameters, f64)> = [0.0, 0.3, 0.5, 0.8, 1.0]
        .iter()
        .map(|&r| (AlphaParameters::chung_hulbert(r).unwrap(), r))
        .chain([(AlphaParameters::hht(0.2).unwrap(), 0.8 / 1.2)])
        .collect();
    for (p, rho) in cases {
        let radius = if rho == 1.0 {
            // The spurious root (−1) is not excited from a₀ = q̈₀: the principal pair alone.
            principal(p, 1e6, 0).0
        } else {
            let rs = roots(characteristic(p, 1e6));
            rs.iter().map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max)
        };
        assert!(
            (radius - rho).abs() < 2e-3,
            "ρ∞ = {rho}: spectral radius {radius}"
        );
    }
}

/// The closed forms of `tests/reference/galpha_dispersion.py` to the second term: (T̄/T − 1, ξ̄) at Ω.
fn dispersion(p: AlphaParameters, omega: f64) -> (f64, f64) {
    let (m, f) = (p.alpha_m(), p.alpha_f());
    let c2 = 9.0 * f * f - 6.0 * f * m - 6.0 * f - 3.0 * m * m + 6.0 * m - 2.0;
    let c4 = 405.0 * f.powi(4) - 1260.0 * f.powi(3) * m - 180.0 * f.powi(3) - 810.0 * f * f * m * m
        + 2700.0 * f * f * m
        - 720.0 * f * f
        + 900.0 * f * m.powi(3)
        - 540.0 * f * m * m
        - 960.0 * f * m
        + 480.0 * f
        + 765.0 * m.powi(4)
        - 1980.0 * m.powi(3)
        + 1680.0 * m * m
        - 480.0 * m
        + 32.0;
    let d = (f - m) * (f + m - 1.0).powi(2);
    let period = -c2 / 24.0 * omega.powi(2) - c4 / 5760.0 * omega.powi(4);
    let d5 = 27.0 * f * f - 18.0 * f * m - 18.0 * f - 33.0 * m * m + 42.0 * m - 10.0;
    let damping = d / 8.0 * omega.powi(3) + d * d5 / 192.0 * omega.powi(5);
    (period, damping)
}

#[test]
fn period_elongation_and_damping_match_the_closed_form() {
    // Reference: the series of Chung & Hulbert's characteristic polynomial (tests/reference/
    // galpha_dispersion.py), to the Ω⁴ term of T̄/T − 1 and the Ω⁵ term of the algorithmic damping ratio
    // ξ̄, at Ω = ωh = 0.1 (the remainders are O(Ω⁴) relative, below 0.1 % even for ρ∞ = 0). With Chung & Hulbert's parameters
    // the leading terms are (11ρ∞² − 14ρ∞ + 11)/(24(1 + ρ∞)²)·Ω² and (1 − ρ∞)³/(2(1 + ρ∞)³)·Ω³; at
    // ρ∞ = 1, Ω²/12 (the trapezoidal rule) and no damping. The principal roots e^{(−ξ̄ ± i)Ω̄} of the
    // implementation's one-step map give Ω̄ and ξ̄ (after 300 steps, when the spurious root's part is
    // below rounding).
    let omega = 0.1;
    let mut cases: Vec<(String, AlphaParameters)> = [0.0, 0.5, 0.8, 1.0]
        .iter()
        .map(|&r| {
            (
                format!("ρ∞ = {r}"),
                AlphaParameters::chung_hulbert(r).unwrap(),
            )
        })
        .collect();
    cases.push(("HHT α = 0.1".into(), AlphaParameters::hht(0.1).unwrap()));
    cases.push(("HHT α = 0.3".into(), AlphaParameters::hht(0.3).unwrap()));
    for (name, p) in cases {
        let (r, omega_bar) = principal(p, omega, 300);
        let xi_bar = -r.ln() / omega_bar;
        let elongation = omega / omega_bar - 1.0;
        let (period, damping) = dispersion(p, omega);
        assert!(
            (elongation - period).abs() < 5e-3 * period,
            "{name}: T̄/T − 1 = {elongation:e}, closed form {period:e}"
        );
        assert!(
            (xi_bar - damping).abs() < 5e-3 * damping + 1e-12,
            "{name}: ξ̄ = {xi_bar:e}, closed form {damping:e}"
        );
    }
    // The closed form of Chung & Hulbert's parameters, for the record.
    let r: f64 = 0.8;
    let (period, _) = dispersion(AlphaParameters::chung_hulbert(r).unwrap(), 1e-3);
    let leading = (11.0 * r * r - 14.0 * r + 11.0) / (24.0 * (1.0 + r).powi(2)) * 1e-6;
    assert!((period - leading).abs() < 1e-5 * leading);
}

#[test]
fn no_energy_drift_without_numerical_damping() {
    // ρ∞ = 1 is the trapezoidal rule on linear systems (α_m = α_f = ½, a = q̈): the oscillator's energy
    // ½v² + ½ω²q² is a quadratic invariant it conserves exactly, here to rounding over 10⁴ steps of
    // ωh = 0.3. On the pendulum (θ₀ = 2 rad) the energy error is bounded and oscillates, O(h²), with no
    // secular drift: its largest excursion over the last tenth of 100 periods is no larger than over the
    // first tenth.
    let p = AlphaParameters::chung_hulbert(1.0).unwrap();
    let w = 3.0;
    let sys = Oscillator {
        m: 1.0,
        c: 0.0,
        k: w * w,
    };
    let energy = |q: f64, v: f64| 0.5 * v * v + 0.5 * w * w * q * q;
    let e0 = energy(1.0, 0.5);
    let mut worst: f64 = 0.0;
    run(&sys, p, 0.1, 10_000, 1.0, 0.5, |m| {
        worst = worst.max((energy(m.q()[0], m.v()[0]) - e0).abs() / e0);
    });
    assert!(
        worst < 1e-11,
        "linear oscillator: relative energy change {worst:e}"
    );

    let theta0 = 2.0;
    let n_per = 100;
    let period = pendulum_period(theta0);
    let energy = |q: f64, v: f64| 0.5 * v * v + W0 * W0 * (1.0 - q.cos());
    let e0 = energy(theta0, 0.0);
    let (mut first, mut last, mut k) = (0.0_f64, 0.0_f64, 0usize);
    let total = 100 * n_per;
    run(
        &Pendulum,
        p,
        period / n_per as f64,
        total,
        theta0,
        0.0,
        |m| {
            let de = (energy(m.q()[0], m.v()[0]) - e0).abs() / e0;
            if k < total / 10 {
                first = first.max(de);
            } else if k >= total - total / 10 {
                last = last.max(de);
            }
            k += 1;
        },
    );
    assert!(
        first > 0.0 && first < 1e-2,
        "pendulum: first excursion {first:e}"
    );
    assert!(
        last <= 1.01 * first,
        "pendulum: drift, {first:e} then {last:e}"
    );
}

#[test]
fn numerical_damping_removes_an_unresolved_mode() {
    // Two modes, ω = 1 and 1e5 rad/s, at h = 0.01 (ωh = 1000 for the second). With ρ∞ = 0.5 the fast mode
    // loses a factor ρ∞ per step (gone after 60 steps, 0.5⁶⁰ ≈ 1e-18), while the slow one is followed to
    // the method's O(h²) accuracy against its closed form cos t; with ρ∞ = 1 the fast mode keeps its
    // amplitude.
    struct TwoModes;
    impl SecondOrderSystem for TwoModes {
        fn dim(&self) -> usize {
            2
        }
        fn residual(&self, _t: f64, q: &[f64], _v: &[f64], a: &[f64], r: &mut [f64]) {
            r[0] = a[0] + q[0];
            r[1] = a[1] + 1e10 * q[1];
        }
        fn tangent(&self, _t: f64, _q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
            let (m, c, k) = tangent.blocks_mut();
            m.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
            c.fill(0.0);
            k.copy_from_slice(&[1.0, 0.0, 0.0, 1e10]);
        }
    }
    for (rho, fast_left) in [(0.5, false), (1.0, true)] {
        let mut m =
            GeneralizedAlpha::new(AlphaParameters::chung_hulbert(rho).unwrap(), 0.01).unwrap();
        m.start(&TwoModes, 0.0, &[1.0, 1e-6], &[0.0, 0.0]).unwrap();
        for _ in 0..100 {
            m.advance(&TwoModes).unwrap();
        }
        assert!(
            (m.q()[0] - 1f64.cos()).abs() < 1e-4,
            "ρ∞ = {rho}: slow mode {}",
            m.q()[0]
        );
        let fast = m.q()[1].abs().max(m.v()[1].abs() / 1e5);
        if fast_left {
            assert!(fast > 1e-7, "ρ∞ = 1: fast-mode amplitude {fast:e}");
        } else {
            assert!(fast < 1e-20, "ρ∞ = {rho}: fast-mode amplitude {fast:e}");
        }
    }
}

#[test]
fn newton_failure_is_a_typed_error_naming_the_time() {
    // A residual that becomes non-finite past t = 0.05 s: the step to 0.06 s fails, even with fresh
    // tangent blocks, and says so.
    struct Breaks;
    impl SecondOrderSystem for Breaks {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&self, t: f64, q: &[f64], _v: &[f64], a: &[f64], r: &mut [f64]) {
            r[0] = if t > 0.05 { f64::NAN } else { a[0] + q[0] };
        }
        fn tangent(&self, _t: f64, _q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
            let (m, c, k) = tangent.blocks_mut();
            (m[0], c[0], k[0]) = (1.0, 0.0, 1.0);
        }
    }
    let mut m = GeneralizedAlpha::new(AlphaParameters::chung_hulbert(0.8).unwrap(), 0.01).unwrap();
    m.start(&Breaks, 0.0, &[1.0], &[0.0]).unwrap();
    let mut result = Ok(());
    for _ in 0..10 {
        result = m.advance(&Breaks);
        if result.is_err() {
            break;
        }
    }
    match result {
        Err(GeneralizedAlphaError::NewtonFailed { time, .. }) => {
            assert!((time - 0.06).abs() < 1e-12, "time {time}")
        }
        other => panic!("expected a Newton failure, got {other:?}"),
    }
    assert!(
        (m.t() - 0.05).abs() < 1e-12,
        "the state stays at the last good step"
    );
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert_eq!(
        AlphaParameters::chung_hulbert(1.5),
        Err(GeneralizedAlphaError::SpectralRadius(1.5))
    );
    assert_eq!(
        AlphaParameters::hht(0.5),
        Err(GeneralizedAlphaError::HhtAlpha(0.5))
    );
    let p = AlphaParameters::chung_hulbert(0.5).unwrap();
    assert_eq!(
        GeneralizedAlpha::new(p, -1.0).err(),
        Some(GeneralizedAlphaError::Step(-1.0))
    );
    let mut m = GeneralizedAlpha::new(p, 0.01).unwrap();
    assert_eq!(m.advance(&Pendulum), Err(GeneralizedAlphaError::NotStarted));
    assert!(matches!(
        m.start(&Pendulum, 0.0, &[1.0, 2.0], &[0.0]),
        Err(GeneralizedAlphaError::Dimension { .. })
    ));
}

/// The pendulum as a first-order system y = (θ, θ̇).
struct PendulumOde;

impl ODE<f64, Vec<f64>> for PendulumOde {
    fn diff(&self, _t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = y[1];
        dy[1] = -W0 * W0 * y[0].sin();
    }

    fn jacobian(&self, _t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        j[(0, 0)] = 0.0;
        j[(0, 1)] = 1.0;
        j[(1, 0)] = -W0 * W0 * y[0].cos();
        j[(1, 1)] = 0.0;
    }
}

#[test]
fn first_order_face_runs_the_same_method() {
    // Through `OrdinaryNumericalMethod` on y = (θ, θ̇) the method is the same one (M = I, tangent from
    // the Jacobian): the same states as the second-order face to the Newton tolerance, and a dense output
    // between the steps that follows the steps' values.
    let p = AlphaParameters::chung_hulbert(0.8).unwrap();
    let h = 0.01;
    let direct = run(&Pendulum, p, h, 100, 2.0, 0.0, |_| {});
    let mut m = GeneralizedAlpha::new(p, h)
        .and_then(|m| m.with_tolerances(1e-12, 1e-14))
        .unwrap();
    m.init(&PendulumOde, 0.0, 1.0, &vec![2.0, 0.0])
        .expect("init");
    let mut previous = m.y().clone();
    for _ in 0..100 {
        m.step(&PendulumOde).expect("step");
        let mid = m.interpolate(0.5 * (m.t_prev() + m.t())).expect("inside");
        // Between the ends, to the interpolant's O(h²) in θ per step (θ̇ changes by up to ω₀²h ≈ 0.4).
        assert!((mid[0] - 0.5 * (previous[0] + m.y()[0])).abs() < 0.01);
        previous = m.y().clone();
    }
    assert!((m.t() - 1.0).abs() < 1e-12);
    assert!(
        (m.y()[0] - direct.q()[0]).abs() < 1e-10,
        "{} vs {}",
        m.y()[0],
        direct.q()[0]
    );
    assert!((m.y()[1] - direct.v()[1 - 1]).abs() < 1e-9);
    // A state whose first half is not the rate of the second is refused.
    struct NotSecondOrder;
    impl ODE<f64, Vec<f64>> for NotSecondOrder {
        fn diff(&self, _t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
            dy[0] = -y[0];
            dy[1] = -y[1];
        }
    }
    let mut m = GeneralizedAlpha::new(p, h).unwrap();
    assert!(m.init(&NotSecondOrder, 0.0, 1.0, &vec![1.0, 1.0]).is_err());
}
