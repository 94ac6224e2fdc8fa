//! Cost against accuracy of the stiff integrators on a small flexible-arm-like model: two joint angles and
//! 16 modal coordinates (8 per link, 15 rad/s to 1.2e5 rad/s, 1 % damping) with configuration-dependent
//! inertia coupling (the inertia of the joints and the joint-mode coupling depend on the elbow angle),
//! gravity, and a 1.5 s torque manoeuvre.
//!
//! `cargo run --release -p flexrobot-ode --example many_modes`
//!
//! Each method runs the manoeuvre; its error is the largest deviation over a 10 ms output grid, relative to
//! the signal's range, of the joint angles and of the "tip" deflection Σ ηₖ, from a reference run
//! (RODAS4 at rtol 1e-10). Each run is repeated seven times and the shortest wall time kept (the machine is
//! shared). The Jacobian for RODAS4 and ROS34PW2 (system) is formed by central differences
//! of f (2n = 72 evaluations); the structured source writes J ≈ [[0, I], [−M⁻¹K, −M⁻¹D]] from the current
//! mass matrix and the constant modal stiffness and damping, no evaluation of f; generalized-α uses the
//! same blocks as its iteration matrix (modified Newton).

use std::cell::RefCell;
use std::time::Instant;

use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;
use nalgebra::{SMatrix, SVector};
use ode::galpha::{AlphaParameters, GeneralizedAlpha};
use ode::rodas::Rodas4;
use ode::rosw::{JacobianSource, Refresh, Ros34pw2, Structure};
use ode::tangent::{SecondOrderSystem, Tangent};

const NR: usize = 2;
const NM: usize = 16;
const N: usize = NR + NM;
const T_END: f64 = 1.5;
type Mat = SMatrix<f64, N, N>;
type Vector = SVector<f64, N>;

/// The model's constants.
struct Arm {
    omega: [f64; NM],
    zeta: f64,
    /// Coupling of mode k with the shoulder (constant part), the elbow, and the shoulder's cos θ₂ part.
    s1: [f64; NM],
    s2: [f64; NM],
    s1c: [f64; NM],
    evaluations: RefCell<usize>,
}

impl Arm {
    fn new() -> Self {
        let mut omega = [0.0; NM];
        let (mut s1, mut s2, mut s1c) = ([0.0; NM], [0.0; NM], [0.0; NM]);
        for k in 0..8 {
            omega[k] = 15.0 * 3.3f64.powi(k as i32);
            omega[8 + k] = 25.0 * 3.3f64.powi(k as i32);
            s1[k] = 0.05 / (k + 1) as f64;
            s1[8 + k] = 0.03 / (k + 1) as f64;
            s1c[8 + k] = 0.015 / (k + 1) as f64;
            s2[8 + k] = 0.03 / (k + 1) as f64;
        }
        Self {
            omega,
            zeta: 0.01,
            s1,
            s2,
            s1c,
            evaluations: RefCell::new(0),
        }
    }

    /// M(θ₂) and ∂M/∂θ₂.
    fn mass(&self, q: &[f64]) -> (Mat, Mat) {
        let (s, c) = q[1].sin_cos();
        let mut m = Mat::identity();
        let mut dm = Mat::zeros();
        m[(0, 0)] = 2.0 + 0.8 * c;
        m[(0, 1)] = 0.5 + 0.4 * c;
        m[(1, 0)] = m[(0, 1)];
        m[(1, 1)] = 0.5;
        dm[(0, 0)] = -0.8 * s;
        dm[(0, 1)] = -0.4 * s;
        dm[(1, 0)] = -0.4 * s;
        for k in 0..NM {
            let j = NR + k;
            m[(0, j)] = self.s1[k] + self.s1c[k] * c;
            m[(j, 0)] = m[(0, j)];
            m[(1, j)] = self.s2[k];
            m[(j, 1)] = self.s2[k];
            dm[(0, j)] = -self.s1c[k] * s;
            dm[(j, 0)] = dm[(0, j)];
        }
        (m, dm)
    }

    /// f(q, v, t) of M q̈ = f: torques, gravity, the velocity terms of T = ½vᵀM(θ₂)v, modal stiffness and
    /// damping.
    fn force(&self, t: f64, q: &[f64], v: &[f64], dm: &Mat) -> Vector {
        *self.evaluations.borrow_mut() += 1;
        let vv = Vector::from_column_slice(v);
        let mut f = -(dm * vv) * v[1];
        f[1] += 0.5 * vv.dot(&(dm * vv));
        let ramp = if t < T_END {
            (std::f64::consts::PI * t / T_END).sin()
        } else {
            0.0
        };
        f[0] += 3.0 * ramp * ramp - 5.0 * q[0].sin() - (q[0] + q[1]).sin();
        f[1] += -ramp * (2.0 * std::f64::consts::PI * t / T_END).cos() - (q[0] + q[1]).sin();
        for k in 0..NM {
            let w = self.omega[k];
            f[NR + k] -= w * w * q[NR + k] + 2.0 * self.zeta * w * v[NR + k];
        }
        f
    }

    /// The modal stiffness and damping blocks (zero for the joints).
    fn modal_blocks(&self, c: &mut [f64], k: &mut [f64]) {
        c.fill(0.0);
        k.fill(0.0);
        for m in 0..NM {
            let (i, w) = (NR + m, self.omega[m]);
            k[i * N + i] = w * w;
            c[i * N + i] = 2.0 * self.zeta * w;
        }
    }
}

impl ODE<f64, Vec<f64>> for Arm {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        let (q, v) = y.split_at(N);
        let (m, dm) = self.mass(q);
        let f = self.force(t, q, v, &dm);
        let a = m
            .cholesky()
            .map(|c| c.solve(&f))
            .unwrap_or(Vector::repeat(f64::NAN));
        dy[..N].copy_from_slice(v);
        dy[N..].copy_from_slice(a.as_slice());
    }

    /// Central differences of f (72 evaluations).
    fn jacobian(&self, t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        let mut yp = [0.0; 2 * N];
        yp.copy_from_slice(y);
        let (mut fp, mut fm) = (vec![0.0; 2 * N], vec![0.0; 2 * N]);
        let mut yv = y.clone();
        for c in 0..2 * N {
            let d = 1e-6 * (1.0 + y[c].abs());
            yv[c] = yp[c] + d;
            self.diff(t, &yv, &mut fp);
            yv[c] = yp[c] - d;
            self.diff(t, &yv, &mut fm);
            yv[c] = yp[c];
            for r in 0..2 * N {
                j[(r, c)] = (fp[r] - fm[r]) / (2.0 * d);
            }
        }
    }
}

impl SecondOrderSystem for Arm {
    fn dim(&self) -> usize {
        N
    }

    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        let (m, dm) = self.mass(q);
        let f = self.force(t, q, v, &dm);
        let res = m * Vector::from_column_slice(a) - f;
        r.copy_from_slice(res.as_slice());
    }

    fn tangent(&self, _t: f64, q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
        let (m, _) = self.mass(q);
        let (mm, c, k) = tangent.blocks_mut();
        for i in 0..N {
            for j in 0..N {
                mm[i * N + j] = m[(i, j)];
            }
        }
        self.modal_blocks(c, k);
    }
}

/// The structured source: M(q) and the constant modal K, D.
struct ArmSource<'a>(&'a Arm);

impl JacobianSource for ArmSource<'_> {
    fn structure(&self) -> Structure {
        Structure::SecondOrder { positions: N }
    }

    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        _ode: &F,
        t: f64,
        y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        if let Refresh::SecondOrder(tangent) = out {
            self.0.tangent(t, &y[..N], &y[N..], &[], tangent);
        }
    }
}

/// The 10 ms output grid: joint angles and tip deflection Σηₖ.
type Samples = Vec<[f64; 3]>;

fn sample(y: &[f64]) -> [f64; 3] {
    [y[0], y[1], y[NR..N].iter().sum()]
}

fn grid() -> Vec<f64> {
    (0..=150).map(|k| k as f64 * 0.01).collect()
}

/// Runs an adaptive or fixed-step method to T_END with its dense output on the grid; (samples, steps,
/// J refreshes, decompositions).
fn run<M>(m: &mut M, arm: &Arm) -> (Samples, usize, usize, usize)
where
    M: OrdinaryNumericalMethod<f64, Vec<f64>> + Interpolation<f64, Vec<f64>>,
{
    let y0 = vec![0.0; 2 * N];
    let mut stats = m.init(arm, 0.0, T_END, &y0).expect("init");
    let mut out = vec![sample(&y0)];
    let g = grid();
    let mut next = 1;
    let mut steps = 0;
    while T_END - m.t() > 1e-12 {
        if m.t() + m.h() > T_END {
            m.set_h(T_END - m.t());
        }
        stats += m.step(arm).expect("step");
        if matches!(m.status(), Status::RejectedStep) {
            continue;
        }
        steps += 1;
        while next < g.len() && g[next] <= m.t() + 1e-12 {
            let y = if (g[next] - m.t()).abs() < 1e-12 {
                m.y().clone()
            } else {
                m.interpolate(g[next]).expect("dense")
            };
            out.push(sample(&y));
            next += 1;
        }
    }
    (out, steps, stats.jacobian, stats.decompositions)
}

/// Largest deviation from the reference over the grid, relative to the reference's range, per signal.
fn error(s: &Samples, reference: &Samples) -> [f64; 3] {
    std::array::from_fn(|c| {
        let range = reference.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        s.iter()
            .zip(reference)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .fold(0.0, f64::max)
            / range
    })
}

/// Runs `f` `repeats` times; prints the counts, the shortest wall time and the errors.
fn report(
    name: &str,
    arm: &Arm,
    reference: &Samples,
    repeats: usize,
    f: impl Fn() -> (Samples, usize, usize, usize),
) {
    let mut wall = f64::INFINITY;
    let mut result = None;
    for _ in 0..repeats {
        *arm.evaluations.borrow_mut() = 0;
        let start = Instant::now();
        let r = f();
        wall = wall.min(start.elapsed().as_secs_f64());
        result = Some(r);
    }
    let Some((s, steps, jac, lu)) = result else {
        return;
    };
    let e = error(&s, reference);
    println!(
        "| {name:<40} | {steps:>6} | {:>8} | {jac:>5} | {lu:>5} | {:>8.2} | {:>7.0} | {:>8.1e} | {:>8.1e} |",
        arm.evaluations.borrow(),
        wall * 1e3,
        T_END / wall,
        e[0].max(e[1]),
        e[2],
    );
}

fn main() {
    let arm = Arm::new();
    let mut r = Rodas4::new(1e-10, 1e-12);
    let (reference, steps, _, _) = run(&mut r, &arm);
    println!("reference: RODAS4 rtol 1e-10, {steps} steps");
    println!(
        "| method                                   |  steps | f evals  | J/tan |  LU   | wall ms  | × real  | joints   | tip      |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for tol in [1e-3, 1e-4, 1e-6] {
        report(
            &format!("RODAS4, J every step, rtol {tol:.0e}"),
            &arm,
            &reference,
            7,
            || run(&mut Rodas4::new(tol, tol * 1e-2), &arm),
        );
        report(
            &format!("ROS34PW2, J every step, rtol {tol:.0e}"),
            &arm,
            &reference,
            7,
            || {
                let mut m = Ros34pw2::new(tol, tol * 1e-2);
                m.max_jacobian_age = 1;
                run(&mut m, &arm)
            },
        );
        report(
            &format!("ROS34PW2, J reused (20), rtol {tol:.0e}"),
            &arm,
            &reference,
            7,
            || run(&mut Ros34pw2::new(tol, tol * 1e-2), &arm),
        );
        report(
            &format!("ROS34PW2, structured, rtol {tol:.0e}"),
            &arm,
            &reference,
            7,
            || {
                let mut m = Ros34pw2::with_source(tol, tol * 1e-2, ArmSource(&arm));
                m.max_jacobian_age = 1;
                run(&mut m, &arm)
            },
        );
    }
    for h in [1e-2, 5e-3, 2e-3, 1e-3] {
        report(
            &format!("generalized-α ρ∞ = 0.8, h = {h}"),
            &arm,
            &reference,
            7,
            || {
                let p = AlphaParameters::chung_hulbert(0.8).expect("ρ∞");
                let mut g = GeneralizedAlpha::new(p, h)
                    .expect("h")
                    .with_tolerances(1e-10, 1e-12)
                    .expect("tol");
                g.start(&arm, 0.0, &[0.0; N], &[0.0; N]).expect("start");
                let mut out = vec![sample(&[0.0; 2 * N])];
                let per = (0.01 / h).round() as usize;
                for k in 1..=(T_END / h).round() as usize {
                    g.advance(&arm).expect("step");
                    if k % per == 0 {
                        out.push(sample(&[g.q(), g.v()].concat()));
                    }
                }
                let s = g.stats();
                (out, s.steps, s.tangents, s.factorizations)
            },
        );
    }
    report("DOP853, rtol 1e-6", &arm, &reference, 1, || {
        let mut m: ExplicitRungeKutta<Ordinary, DormandPrince, f64, Vec<f64>, 8, 12, 16> =
            ExplicitRungeKutta::dop853()
                .rtol(1e-6)
                .atol(1e-8)
                .max_steps(10_000_000);
        run(&mut m, &arm)
    });
}
