//! Shared helpers of the validation tests: exact linearisation by forward-mode duals, symmetric generalised
//! eigenvalues, root finding, a deterministic random generator and ODE wrappers for `differential-equations`.
//!
//! Nothing here encodes physics: every matrix is obtained by evaluating the model's own public functions,
//! so the tests compare the model against closed forms, tables and conservation laws, not against a copy of
//! itself.
#![allow(dead_code)]

use differential_equations::prelude::*;
use flexlink::{
    BaseMotion, FlexibleLink, HubInput, HubLink, HubWorkspace, ModalWorkspace, TipLoad,
    forward_dynamics, inverse_dynamics, mass_matrix, modal_bias_forces, modal_forward_dynamics,
    prescribed_hub_dynamics,
};
use nalgebra::{DMatrix, DVector, Dyn, U1, Vector3};
use num_dual::{Derivative, DualDVec64};
use std::cell::RefCell;

/// Constants lifted to dynamic duals (no derivative part).
pub fn constants(x: &[f64]) -> Vec<DualDVec64> {
    x.iter().map(|&v| DualDVec64::from_re(v)).collect()
}

/// Independent variables: `x[i]` seeded with the unit direction `offset + i` of an `n`-dimensional space.
pub fn seeded(x: &[f64], offset: usize, n: usize) -> Vec<DualDVec64> {
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let mut e = DVector::zeros(n);
            e[offset + i] = 1.0;
            DualDVec64::new(v, Derivative::some(e))
        })
        .collect()
}

/// The derivative parts of `out` as the rows of a matrix, `out.len()` × `n`.
pub fn jacobian_of(out: &[DualDVec64], n: usize) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(out.len(), n);
    for (r, o) in out.iter().enumerate() {
        let d = o.eps.clone().unwrap_generic(Dyn(n), U1);
        for c in 0..n {
            j[(r, c)] = d[c];
        }
    }
    j
}

/// The real parts of `out`.
pub fn values_of(out: &[DualDVec64]) -> Vec<f64> {
    out.iter().map(|o| o.re).collect()
}

/// A hub input lifted to dynamic duals.
pub fn lift_input(u: &HubInput<f64>) -> HubInput<DualDVec64> {
    let v = |w: &Vector3<f64>| w.map(DualDVec64::from_re);
    HubInput {
        torque: DualDVec64::from_re(u.torque),
        base_acceleration: v(&u.base_acceleration),
        tip_force: v(&u.tip_force),
        tip_moment: v(&u.tip_moment),
    }
}

/// Exact linearisation of M(x)ẍ + h(x, ẋ) − Q_loads(x) about (x₀, ẋ₀, ẍ₀), from the model's
/// `inverse_dynamics` evaluated on duals: K = ∂τ/∂x, D = ∂τ/∂ẋ, and the model's own mass matrix M(x₀).
pub struct HubLinearisation {
    /// M(x₀).
    pub mass: DMatrix<f64>,
    /// ∂τ/∂ẋ.
    pub damping: DMatrix<f64>,
    /// ∂τ/∂x.
    pub stiffness: DMatrix<f64>,
    /// τ(x₀, ẋ₀, ẍ₀).
    pub residual: DVector<f64>,
}

pub fn linearise_hub(
    model: &HubLink,
    x0: &[f64],
    xd0: &[f64],
    xdd0: &[f64],
    input: &HubInput<f64>,
) -> HubLinearisation {
    let nq = model.nq();
    let mut ws = HubWorkspace::<DualDVec64>::new(model);
    let u = lift_input(input);
    let tau_x = inverse_dynamics(
        model,
        &mut ws,
        &seeded(x0, 0, nq),
        &constants(xd0),
        &constants(xdd0),
        &u,
    )
    .as_slice()
    .to_vec();
    let stiffness = jacobian_of(&tau_x, nq);
    let residual = DVector::from_vec(values_of(&tau_x));
    let tau_v = inverse_dynamics(
        model,
        &mut ws,
        &constants(x0),
        &seeded(xd0, 0, nq),
        &constants(xdd0),
        &u,
    )
    .as_slice()
    .to_vec();
    let damping = jacobian_of(&tau_v, nq);
    let mut wf = HubWorkspace::<f64>::new(model);
    let mass = mass_matrix(model, &mut wf, x0).clone();
    HubLinearisation {
        mass,
        damping,
        stiffness,
        residual,
    }
}

/// The rows/columns `range` of a square matrix.
pub fn block(m: &DMatrix<f64>, start: usize, len: usize) -> DMatrix<f64> {
    m.view((start, start), (len, len)).into_owned()
}

/// Eigenvalues of the symmetric-definite pencil K v = λ M v, ascending (M symmetric positive definite,
/// K symmetric; both are symmetrised against rounding).
///
/// A backward-stable eigensolver has absolute eigenvalue errors ~ ε‖M⁻¹K‖, i.e. relative errors of 1e-12
/// and more for the lowest eigenvalues of an 8-mode pencil; each eigenvalue is therefore refined as the
/// Rayleigh quotient vᵀKv / vᵀMv of its computed eigenvector (error quadratic in the vector's error), which
/// brings the lowest ones to ~1e-15 relative.
pub fn generalised_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let ms = (m + m.transpose()) * 0.5;
    let ks = (k + k.transpose()) * 0.5;
    let chol = ms
        .clone()
        .cholesky()
        .expect("mass matrix must be positive definite");
    let l = chol.l();
    let linv = l.clone().try_inverse().expect("Cholesky factor invertible");
    let a = &linv * &ks * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let vectors = linv.transpose() * eig.eigenvectors;
    let mut ev: Vec<f64> = vectors
        .column_iter()
        .map(|v| (v.transpose() * &ks * v)[0] / (v.transpose() * &ms * v)[0])
        .collect();
    ev.sort_by(|x, y| x.partial_cmp(y).unwrap());
    ev
}

/// Bisection of a sign change of `f` on [a, b] to |b − a| ≤ tol.
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let mut fa = f(a);
    assert!(fa * f(b) < 0.0, "no sign change on [{a}, {b}]");
    while b - a > tol {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// DOP853 (rtol 1e-12, atol 1e-14) with room for a twist's fast modes: the states at `times`, from
/// `y0` at `times[0]`.
pub fn dop853_states<O: ODE<f64, Vec<f64>>>(ode: &O, y0: Vec<f64>, times: &[f64]) -> Vec<Vec<f64>> {
    let sol = IVP::ode(ode, times[0], *times.last().unwrap(), y0)
        .t_eval(times)
        .method(
            ExplicitRungeKutta::dop853()
                .rtol(1e-12)
                .atol(1e-14)
                .max_steps(5_000_000),
        )
        .solve()
        .expect("integration succeeds");
    sol.y
}

/// Draws for the checks, from testkit's SplitMix64.
pub struct Rng(testkit::SplitMix);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(testkit::SplitMix(seed))
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }
    pub fn vec(&mut self, n: usize, amp: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-amp, amp)).collect()
    }
    /// A hub link's state (x, ẋ) of `nq` coordinates: the hub angle in [−π, π) and modal coordinates within
    /// ±`modal`; the hub rate in [−3, 3) rad/s and modal rates within ±0.3.
    pub fn hub_state(&mut self, nq: usize, modal: f64) -> (Vec<f64>, Vec<f64>) {
        let mut x = self.vec(nq, modal);
        x[0] = self.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let mut xd = self.vec(nq, 0.3);
        xd[0] = self.uniform(-3.0, 3.0);
        (x, xd)
    }
    pub fn vec3(&mut self, amp: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-amp, amp),
            self.uniform(-amp, amp),
            self.uniform(-amp, amp),
        )
    }
}

/// Relative difference ‖a − b‖∞ / max(‖a‖∞, ‖b‖∞).
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a
        .iter()
        .chain(b)
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Torque-driven hub link as an ODE, y = [x; ẋ], with the torque a function of time.
pub struct TorqueDriven<'a, F: Fn(f64) -> f64> {
    pub model: &'a HubLink,
    pub torque: F,
    pub ws: RefCell<HubWorkspace<f64>>,
}

impl<'a, F: Fn(f64) -> f64> TorqueDriven<'a, F> {
    pub fn new(model: &'a HubLink, torque: F) -> Self {
        Self {
            model,
            torque,
            ws: RefCell::new(HubWorkspace::new(model)),
        }
    }
}

impl<F: Fn(f64) -> f64> ODE<f64, Vec<f64>> for TorqueDriven<'_, F> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let nq = self.model.nq();
        let (x, xd) = y.split_at(nq);
        let mut ws = self.ws.borrow_mut();
        let acc = forward_dynamics(
            self.model,
            &mut ws,
            x,
            xd,
            &HubInput::torque((self.torque)(t)),
        );
        dydt[..nq].copy_from_slice(xd);
        dydt[nq..].copy_from_slice(acc.as_slice());
    }
}

/// Hub link with the hub acceleration θ̈(t) prescribed (θ, θ̇ integrated along), y = [x; ẋ].
pub struct PrescribedHub<'a, F: Fn(f64) -> f64> {
    pub model: &'a HubLink,
    pub theta_dd: F,
    pub ws: RefCell<HubWorkspace<f64>>,
}

impl<'a, F: Fn(f64) -> f64> PrescribedHub<'a, F> {
    pub fn new(model: &'a HubLink, theta_dd: F) -> Self {
        Self {
            model,
            theta_dd,
            ws: RefCell::new(HubWorkspace::new(model)),
        }
    }
}

impl<F: Fn(f64) -> f64> ODE<f64, Vec<f64>> for PrescribedHub<'_, F> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let nq = self.model.nq();
        let (x, xd) = y.split_at(nq);
        let mut ws = self.ws.borrow_mut();
        let (acc, _torque) = prescribed_hub_dynamics(
            self.model,
            &mut ws,
            x,
            xd,
            &(self.theta_dd)(t),
            &HubInput::zero(),
        );
        dydt[..nq].copy_from_slice(xd);
        dydt[nq..].copy_from_slice(acc.as_slice());
    }
}

/// The modal equations of one link under a constant base motion and tip load, y = [η; η̇], η = [q; p; r].
pub struct ModalOde<'a> {
    pub link: &'a FlexibleLink,
    pub base: BaseMotion<f64>,
    pub tip: TipLoad<f64>,
    pub ws: RefCell<ModalWorkspace<f64>>,
}

impl<'a> ModalOde<'a> {
    pub fn new(link: &'a FlexibleLink, base: BaseMotion<f64>, tip: TipLoad<f64>) -> Self {
        Self {
            link,
            base,
            tip,
            ws: RefCell::new(ModalWorkspace::new(link)),
        }
    }
}

impl ODE<f64, Vec<f64>> for ModalOde<'_> {
    fn diff(&self, _t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let n = self.link.modal_coordinates();
        let (x, xd) = y.split_at(n);
        let mut ws = self.ws.borrow_mut();
        let acc = modal_forward_dynamics(self.link, &mut ws, &self.base, x, xd, &self.tip);
        dydt[..n].copy_from_slice(xd);
        dydt[n..].copy_from_slice(acc.as_slice());
    }
}

/// Exact linearisation of the modal bias h(x, ẋ) of M_qq ẍ + h = 0 under a constant base motion:
/// (∂h/∂x, ∂h/∂ẋ, h(x₀, ẋ₀)) by duals of `modal_bias_forces`.
pub fn linearise_modal(
    link: &FlexibleLink,
    base: &BaseMotion<f64>,
    tip: &TipLoad<f64>,
    x0: &[f64],
    xd0: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let n = x0.len();
    let lift = |v: &Vector3<f64>| v.map(DualDVec64::from_re);
    let b = BaseMotion {
        angular_velocity: lift(&base.angular_velocity),
        angular_acceleration: lift(&base.angular_acceleration),
        gravity: lift(&base.gravity),
    };
    let t = TipLoad {
        force: lift(&tip.force),
        moment: lift(&tip.moment),
    };
    let mut ws = ModalWorkspace::<DualDVec64>::new(link);
    let hx = modal_bias_forces(link, &mut ws, &b, &seeded(x0, 0, n), &constants(xd0), &t)
        .as_slice()
        .to_vec();
    let hv = modal_bias_forces(link, &mut ws, &b, &constants(x0), &seeded(xd0, 0, n), &t)
        .as_slice()
        .to_vec();
    (
        jacobian_of(&hx, n),
        jacobian_of(&hv, n),
        DVector::from_vec(values_of(&hx)),
    )
}

/// DOP853 with tight tolerances, states saved at `times`.
pub fn integrate<O: ODE<f64, Vec<f64>>>(
    ode: &O,
    y0: Vec<f64>,
    times: &[f64],
    rtol: f64,
    atol: f64,
) -> Vec<Vec<f64>> {
    let t0 = times[0];
    let tf = *times.last().unwrap();
    let sol = IVP::ode(ode, t0, tf, y0)
        .t_eval(times)
        .method(ExplicitRungeKutta::dop853().rtol(rtol).atol(atol))
        .solve()
        .expect("integration succeeds");
    assert_eq!(
        sol.y.len(),
        times.len(),
        "one saved state per requested time"
    );
    sol.y
}

/// `n + 1` equally spaced times on [0, tf].
pub fn linspace(tf: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| tf * k as f64 / n as f64).collect()
}

/// The fictive gravity in the link frame, g⁽³⁾ = R_x(ζ_L)ᵀ R_z(θ_b)ᵀ R_x(ζ_A)ᵀ (g − a_b) (`docs/model.md` §1.7),
/// computed here with nalgebra rotations, independently of the model.
pub fn link_frame_gravity(
    roll: f64,
    tilt: f64,
    theta: f64,
    gravity: [f64; 3],
    base_acceleration: &Vector3<f64>,
) -> Vector3<f64> {
    use nalgebra::Rotation3;
    let rx = |a: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), a);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), theta);
    let g_eff = Vector3::from(gravity) - base_acceleration;
    (rx(tilt) * rz * rx(roll)).inverse() * g_eff
}

/// The relative difference between the modal rows of the hub link's inverse dynamics at (x, ẋ, ẍ =
/// [θ̈, 0, …]) and the base-motion component's bias under the motion the hub imposes on the link frame
/// (ω = θ̇n, ω̇ = θ̈n, the link-frame fictive gravity) with the same tip loads (docs/model.md §6.3: the two
/// must be the same rows).
pub fn base_motion_against_hub(
    model: &HubLink,
    x: &[f64],
    xd: &[f64],
    theta_dd: f64,
    input: &HubInput<f64>,
) -> f64 {
    let (link, hub) = (model.link(), model.hub());
    let mut xdd = vec![0.0; model.nq()];
    xdd[0] = theta_dd;
    let mut ws = HubWorkspace::<f64>::new(model);
    let tau = inverse_dynamics(model, &mut ws, x, xd, &xdd, input).as_slice()[1..].to_vec();
    let n = Vector3::from(model.axis());
    let base = BaseMotion {
        angular_velocity: n * xd[0],
        angular_acceleration: n * theta_dd,
        gravity: link_frame_gravity(
            hub.roll,
            hub.tilt,
            x[0],
            hub.gravity,
            &input.base_acceleration,
        ),
    };
    let tip = TipLoad {
        force: input.tip_force,
        moment: input.tip_moment,
    };
    let mut mws = ModalWorkspace::<f64>::new(link);
    let h = modal_bias_forces(link, &mut mws, &base, &x[1..], &xd[1..], &tip)
        .as_slice()
        .to_vec();
    rel_diff(&tau, &h)
}
