//! The composite-inertia mass matrix against its definition.
//!
//! Reference: M(q) is the Hessian of the kinetic energy in q̇, so its column i is the inertial part of the
//! Lagrange equations for q̈ = e_i at q̇ = 0: M e_i = τ(q, 0, e_i) − τ(q, 0, 0), with τ the (independent)
//! recursive Newton-Euler inverse dynamics (gravity, elastic and damping terms cancel in the difference).
//! The recursion of `chain::mass_matrix` (Featherstone's CRBA, extended to beams) must equal these columns
//! to round-off, on every shipped robot at random states, in f64 and in `DualSVec64` (value and the
//! derivative parts ∂M/∂q·d, which the linearisation uses): within 1e-12 of max |M| (the derivative parts
//! with O(1) joint and O(1 mm) modal directions; the recursion works in root coordinates, so a derivative
//! that is exactly zero, such as ∂M/∂θ of the rig's hub, comes out at round-off of |M|, not bit-exact).

use chain::{ChainModel, ChainWorkspace, from_file, inverse_dynamics, mass_matrix};
use flexlink::Scalar;
use nalgebra::{Const, DMatrix};
use num_dual::{Derivative, DualSVec64};
use proptest::prelude::*;
use testkit::SplitMix;

const ROBOTS: [&str; 5] = [
    "paper_rig_roll0.urdf",
    "paper_rig_roll15.urdf",
    "rotating_beam.urdf",
    "elbow_roll_arm.urdf",
    "ur5.urdf",
];
/// Directions of the dual derivative.
const ND: usize = 3;
type D = DualSVec64<ND>;

fn model(file: &str) -> ChainModel {
    let path = testkit::robots::robot_path(file);
    ChainModel::new(&from_file(&path).unwrap(), [0.0, 0.0, -9.81]).unwrap()
}

fn is_modal(name: &str) -> bool {
    name.contains(".w") || name.contains(".v")
}

/// The oracle: columns τ(q, 0, e_i) − τ(q, 0, 0) of public inverse dynamics.
fn columns<S: Scalar>(m: &ChainModel, ws: &mut ChainWorkspace<S>, q: &[S]) -> DMatrix<S> {
    let n = m.nq();
    let zero = vec![S::zero(); n];
    let tau0 = inverse_dynamics(m, ws, q, &zero, &zero).clone();
    let mut out = DMatrix::from_element(n, n, S::zero());
    for i in 0..n {
        let mut e = zero.clone();
        e[i] = S::one();
        let tau = inverse_dynamics(m, ws, q, &zero, &e);
        for r in 0..n {
            out[(r, i)] = tau[r].clone() - &tau0[r];
        }
    }
    out
}

/// max |A − B| over the entries, for the parts picked by `part`.
fn max_diff<S>(a: &DMatrix<S>, b: &DMatrix<S>, part: impl Fn(&S) -> f64) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (part(x) - part(y)).abs())
        .fold(0.0, f64::max)
}

/// max |B| over the entries, for the parts picked by `part`.
fn max_abs<S>(b: &DMatrix<S>, part: impl Fn(&S) -> f64) -> f64 {
    b.iter().map(|x| part(x).abs()).fold(0.0, f64::max)
}

/// Coordinates from unit-interval samples `u`: joints O(1) rad or m, modal coordinates ≤ 2 mm.
fn coordinates(m: &ChainModel, u: &[f64]) -> Vec<f64> {
    m.coordinate_names()
        .iter()
        .zip(u)
        .map(|(n, x)| (2.0 * x - 1.0) * if is_modal(n) { 2e-3 } else { 1.5 })
        .collect()
}

/// Relative differences (f64 M, dual value, dual derivative parts, all over max |M|; and the derivative
/// parts over max |∂M/∂q·d|, for the record).
fn check(file: &str, m: &ChainModel, u: &[f64]) -> [f64; 4] {
    let q = coordinates(m, u);
    let mut ws = ChainWorkspace::<f64>::new(m);
    let fast = mass_matrix(m, &mut ws, &q).clone();
    let oracle = columns(m, &mut ws, &q);
    let scale = max_abs(&oracle, |x| *x);
    let e = max_diff(&fast, &oracle, |x| *x) / scale;
    // Duals: derivative directions on every coordinate (modal ones scaled to their range).
    let qd: Vec<D> = q
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let d = nalgebra::SVector::<f64, ND>::from_fn(|k, _| {
                let s = ((i * 7 + k * 3) % 5) as f64 - 2.0;
                if is_modal(&m.coordinate_names()[i]) {
                    s * 1e-3
                } else {
                    s
                }
            });
            D::new(*x, Derivative::some(d))
        })
        .collect();
    let mut wd = ChainWorkspace::<D>::new(m);
    let fast_d = mass_matrix(m, &mut wd, &qd).clone();
    let oracle_d = columns(m, &mut wd, &qd);
    let ev = max_diff(&fast_d, &oracle_d, |x| x.re) / scale;
    let (mut ed, mut ed_own) = (0.0f64, 0.0f64);
    for k in 0..ND {
        let eps = |x: &D| x.eps.unwrap_generic(Const::<ND>, Const::<1>)[k];
        let diff = max_diff(&fast_d, &oracle_d, eps);
        ed = ed.max(diff / scale);
        ed_own = ed_own.max(diff / max_abs(&oracle_d, eps));
    }
    assert!(
        e <= 1e-12,
        "{file}: f64 M differs from the columns by {e:e}"
    );
    assert!(ev <= 1e-12, "{file}: dual M value differs by {ev:e}");
    assert!(
        ed <= 1e-12,
        "{file}: dual ∂M/∂q differs by {ed:e} of max |M|"
    );
    [e, ev, ed, ed_own]
}

#[test]
fn composite_inertia_equals_newton_euler_columns_on_every_robot() {
    for file in ROBOTS {
        let m = model(file);
        let mut rng = SplitMix(0x9e37_79b9_7f4a_7c15);
        let mut worst = [0.0f64; 4];
        for _ in 0..20 {
            let u: Vec<f64> = (0..m.nq()).map(|_| rng.next_f64()).collect();
            for (w, e) in worst.iter_mut().zip(check(file, &m, &u)) {
                *w = w.max(e);
            }
        }
        eprintln!(
            "{file}: max |M − columns| / max |M|: f64 {:.1e}, dual value {:.1e}, dual ∂M/∂q·d {:.1e} \
             ({:.1e} of max |∂M/∂q·d|)",
            worst[0], worst[1], worst[2], worst[3]
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn composite_inertia_equals_columns_for_any_elbow_arm_state(
        u in proptest::collection::vec(0.0f64..1.0, 13),
    ) {
        let m = model("elbow_roll_arm.urdf");
        prop_assume!(m.nq() == u.len());
        check("elbow_roll_arm.urdf", &m, &u);
    }
}

#[test]
fn mass_matrix_leaves_the_bias_and_torques_alone() {
    // Reference: the documented contract of `mass_matrix` (position kinematics only; `ws.bias` and `ws.tau`
    // keep the last bias and inverse dynamics), which the simulator and the CLI rely on.
    let m = model("elbow_roll_arm.urdf");
    let n = m.nq();
    let q = coordinates(&m, &vec![0.3; n]);
    let qd = vec![0.2; n];
    let mut ws = ChainWorkspace::<f64>::new(&m);
    let bias = chain::bias_forces(&m, &mut ws, &q, &qd).clone();
    let tau = ws.tau.clone();
    mass_matrix(&m, &mut ws, &q);
    assert_eq!(ws.bias, bias);
    assert_eq!(ws.tau, tau);
}
