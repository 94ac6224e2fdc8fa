//! Proof that the integrators' steps perform no heap allocation once started.
//!
//! A counting `#[global_allocator]` (`testkit::CountingAllocator`, shared with the other crates' tests) counts the
//! allocations on this thread while counting is on. This binary holds a single `#[test]`. Each method
//! is started, takes a few warm-up steps, and then must allocate nothing in 50 more: RODAS4, ROS34PW2 with
//! the system's Jacobian and with a second-order source, and generalized-α through both its faces.
//! (Drake's `LimitMalloc`, RBD.jl's `@ballocated`.)

use differential_equations::linalg::Matrix;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use ode::galpha::{AlphaParameters, GeneralizedAlpha};
use ode::rodas::Rodas4;
use ode::rosw::{JacobianSource, Refresh, Ros34pw2, Structure};
use ode::tangent::{SecondOrderSystem, Tangent};

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
use testkit::count;

/// Two coupled oscillators, one stiff (ω = 1e4), forced: y = (q₁, q₂, v₁, v₂).
struct Pair;
const K: [[f64; 2]; 2] = [[1e8 + 1.0, -1.0], [-1.0, 2.0]];

impl ODE<f64, Vec<f64>> for Pair {
    fn diff(&self, t: f64, y: &Vec<f64>, dy: &mut Vec<f64>) {
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = -K[0][0] * y[0] - K[0][1] * y[1] - 0.1 * y[2] + t.sin();
        dy[3] = -K[1][0] * y[0] - K[1][1] * y[1] - 0.1 * y[3] - y[1].powi(3);
    }

    fn jacobian(&self, _t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        j.fill(0.0);
        j[(0, 2)] = 1.0;
        j[(1, 3)] = 1.0;
        for r in 0..2 {
            for c in 0..2 {
                j[(2 + r, c)] = -K[r][c];
            }
            j[(2 + r, 2 + r)] = -0.1;
        }
        j[(3, 1)] -= 3.0 * y[1] * y[1];
    }
}

impl SecondOrderSystem for Pair {
    fn dim(&self) -> usize {
        2
    }

    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        r[0] = a[0] + K[0][0] * q[0] + K[0][1] * q[1] + 0.1 * v[0] - t.sin();
        r[1] = a[1] + K[1][0] * q[0] + K[1][1] * q[1] + 0.1 * v[1] + q[1].powi(3);
    }

    fn tangent(&self, _t: f64, q: &[f64], _v: &[f64], _a: &[f64], tangent: &mut Tangent) {
        let (m, c, k) = tangent.blocks_mut();
        m.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
        c.copy_from_slice(&[0.1, 0.0, 0.0, 0.1]);
        k.copy_from_slice(&[K[0][0], K[0][1], K[1][0], K[1][1] + 3.0 * q[1] * q[1]]);
    }
}

/// The second-order source of [`Pair`]: M = I, C = 0.1·I, the linear K.
struct PairTangent;

impl JacobianSource for PairTangent {
    fn structure(&self) -> Structure {
        Structure::SecondOrder { positions: 2 }
    }

    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        _ode: &F,
        _t: f64,
        _y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        if let Refresh::SecondOrder(t) = out {
            let (m, c, k) = t.blocks_mut();
            m.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
            c.copy_from_slice(&[0.1, 0.0, 0.0, 0.1]);
            k.copy_from_slice(&[K[0][0], K[0][1], K[1][0], K[1][1]]);
        }
    }
}

/// Allocations in 50 steps of `m` after `init` and 5 warm-up steps.
fn steps_allocations<M: OrdinaryNumericalMethod<f64, Vec<f64>>>(m: &mut M) -> usize {
    let y0 = vec![1e-4, 0.5, 0.0, 0.0];
    m.init(&Pair, 0.0, 10.0, &y0).expect("init");
    for _ in 0..5 {
        m.step(&Pair).expect("step");
    }
    count(|| {
        for _ in 0..50 {
            m.step(&Pair).expect("step");
        }
    })
}

#[test]
fn steps_allocate_nothing() {
    let mut counts = Vec::new();
    counts.push(("RODAS4", steps_allocations(&mut Rodas4::new(1e-6, 1e-9))));
    let mut w = Ros34pw2::new(1e-6, 1e-9);
    w.max_jacobian_age = 3;
    counts.push(("ROS34PW2, system Jacobian", steps_allocations(&mut w)));
    let mut w = Ros34pw2::with_source(1e-6, 1e-9, PairTangent);
    w.max_jacobian_age = 3;
    counts.push(("ROS34PW2, second-order source", steps_allocations(&mut w)));
    let p = AlphaParameters::chung_hulbert(0.8).expect("ρ∞");
    let mut g = GeneralizedAlpha::new(p, 1e-3).expect("step");
    counts.push(("generalized-α, first-order face", steps_allocations(&mut g)));
    let mut g = GeneralizedAlpha::new(p, 1e-3).expect("step");
    g.start(&Pair, 0.0, &[1e-4, 0.5], &[0.0, 0.0])
        .expect("start");
    for _ in 0..5 {
        g.advance(&Pair).expect("step");
    }
    // Slow convergence refreshes the blocks: make it happen inside the counted steps too.
    g.refresh_contraction = 0.0;
    let n = count(|| {
        for _ in 0..50 {
            g.advance(&Pair).expect("step");
        }
    });
    counts.push(("generalized-α, second-order face", n));
    assert!(g.stats().tangents > 5, "{:?}", g.stats());
    for (name, n) in &counts {
        assert_eq!(*n, 0, "{name}: {n} allocations in 50 steps ({counts:?})");
    }
}
