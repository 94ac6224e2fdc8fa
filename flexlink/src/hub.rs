//! [`HubLink`]: one flexible link on its actuated hub joint, the paper's system (docs/model.md §4).
//!
//! Generalised coordinates x = [θ_b, q₁…q_{n_w}, p₁…p_{n_v}] (rad, m, m); the equations of motion are
//! M(x)ẍ + h(x, ẋ, t) = Q(x, u), the Lagrange equations of the second-order reduced Lagrangian
//!
//! T = ½J(q,p)θ̇² + θ̇ cᵀ(bq̇ − aṗ) + ½q̇ᵀM_qq q̇ + ½ṗᵀM_qq ṗ,
//! J(q,p) = J_h + J_0 + yᵀ(∫mφφᵀ)y − qᵀK_c q − pᵀK_c p + (J_x − J_p)(a w'_L + b v'_L)²,   y = bq − ap,
//! V = ½qᵀK_w q + ½pᵀK_v p − g⁽³⁾·∫m r dx,
//!
//! with a = sin ζ_L, b = cos ζ_L (eq. 8), M_qq = ∫mφφᵀ + J_p φ'(L)φ'(L)ᵀ, c = ∫m(h+x)φ + J_p φ'(L) (the
//! payload's rotary inertia diag(J_x, J_p, J_p), exact to second order; see `base_motion`). Dividing the q and p rows by μ gives the corrected eqs. (23)-(24).
//! M is symmetric and, for small deflections, positive definite; its lower-right block is constant, so
//! forward dynamics is a Schur-complement solve with a constant, pre-inverted block (no pivoting, no
//! value-dependent branch).
//!
//! **Twist and offset tip body** (`docs/model.md` §9). A twisting link appends the twist coordinates r to
//! x = [θ_b, q, p, r]; the twist, or a tip body whose centre of mass is off the tip point, adds the coupling
//! form at ω = θ̇_b n: T ∋ θ̇_b c̃(η)ᵀη̇ with c̃(η) = b(n) + B(n)η, so the hub row of M depends (linearly) on the
//! state, J gains nᵀT₀n + 2k(n)ᵀη + ηᵀK(n)η and the modal block becomes the full coupled (still constant)
//! mass matrix.
//!
//! **Nonlinear curvature** (`docs/model.md` §2.8). The payload's coupling J_p θ̇ n·ψ̇ takes the sections'
//! third-order angles, which adds J_p∇g(W, V) to the hub row of M and J_p η̇ᵀ∇²g η̇ to h_θ ([`PayloadAngle`]).

use crate::coupling::AxisForm;
use crate::error::ParamError;
use crate::kernels::{block_mul_into, block_mul_transpose_into, dot, dot_const};
use crate::link::FlexibleLink;
use crate::params::HubParams;
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The payload's third-order angles of `link` ([`PayloadAngle`]), if it keeps the nonlinear curvature and
/// its payload has a rotary inertia.
fn payload_angle(link: &FlexibleLink) -> Option<PayloadAngle> {
    let params = link.params();
    let jp = params.payload.inertia;
    if !params.nonlinear_curvature || jp == 0.0 {
        return None;
    }
    let (nw, nv, n) = (link.modes_w(), link.modes_v(), link.modal_coordinates());
    let k = link.constants();
    let solve = |rhs: DVector<f64>| -> Vec<f64> {
        match link.inv_coupled_mass() {
            Some(inv) => (inv * rhs).iter().copied().collect(),
            None => {
                let zw = link.inv_mass_w() * rhs.rows(0, nw);
                let zv = link.inv_mass_v() * rhs.rows(nw, nv);
                zw.iter().chain(zv.iter()).copied().collect()
            }
        }
    };
    let mut rw = DVector::zeros(n);
    rw.rows_mut(0, nw).copy_from(&k.w.tip_slope);
    let mut rv = DVector::zeros(n);
    rv.rows_mut(nw, nv).copy_from(&k.v.tip_slope);
    Some(PayloadAngle {
        inertia: jp,
        inv_slope_w: solve(rw),
        inv_slope_v: solve(rv),
    })
}

/// A flexible link driven by a hub joint about the actuator axis n; validated and immutable.
#[derive(Debug, Clone)]
pub struct HubLink {
    link: FlexibleLink,
    hub: HubParams,
    /// a = sin ζ_L.
    pub(crate) a: f64,
    /// b = cos ζ_L.
    pub(crate) b: f64,
    /// R_x(ζ_A)ᵀ: frame (1) → the tilted actuator frame before the θ_b rotation.
    pub(crate) tilt_t: Matrix3<f64>,
    /// c̃ = [b c_w; −a c_v] (+ b(n) with coupling terms), the constant part of the hub row of M off the
    /// diagonal (kg·m).
    pub(crate) coupling: Vec<f64>,
    /// z = M_b⁻¹ c̃ with M_b = blockdiag(M_qq^ww, M_qq^vv), or the coupled modal mass (m⁻¹… per unit θ̈).
    pub(crate) schur_z: Vec<f64>,
    /// s₀ = c̃ᵀM_b⁻¹c̃ (kg·m²).
    pub(crate) schur_s0: f64,
    /// The coupling form at the axis, and M_b⁻¹B(n), when the link twists or its tip body is offset.
    pub(crate) axis_form: Option<AxisForm>,
    pub(crate) schur_gyro: Option<DMatrix<f64>>,
    /// The payload's third-order angles, with the nonlinear curvature and a payload with rotary inertia.
    pub(crate) payload_angle: Option<PayloadAngle>,
}

/// The payload's rotation with the sections' third-order angles (docs/model.md §2.8, §4.1): the hub-row
/// coupling J_p θ̇ n·ψ̇ takes ψ = [0, β, α] with α = W + W³/6 + WV²/2, β = −(V + V³/6) (W = w'(L),
/// V = v'(L)) in place of [0, −V, W], so T gains J_p θ̇ ġ with
///
/// g(W, V) = b(W³/6 + WV²/2) − aV³/6,
///
/// the third-order part of the exact payload energy that the angles change. The hub row of M gains
/// J_p(g_W φ'(L), g_V φ'(L)) and h_θ gains J_p(g_WW Ẇ² + 2g_WV ẆV̇ + g_VV V̇²); the term is a total time
/// derivative times θ̇, so the modal rows gain only the symmetric column, no bias.
#[derive(Debug, Clone)]
pub(crate) struct PayloadAngle {
    /// J_p (kg·m²).
    pub(crate) inertia: f64,
    /// M_b⁻¹[φ'(L); 0; 0] and M_b⁻¹[0; φ'(L); 0] (length n_w + n_v + n_t), for the Schur solve.
    pub(crate) inv_slope_w: Vec<f64>,
    pub(crate) inv_slope_v: Vec<f64>,
}

/// The partials (g_W, g_V) of the payload angle's cubic g (see [`PayloadAngle`]) at the tip slopes (W, V).
pub(crate) fn payload_angle_gradient<S: Scalar>(model: &HubLink, w: &S, v: &S) -> (S, S) {
    let (a, b) = (model.a, model.b);
    let (w2, v2) = (w.clone() * w, v.clone() * v);
    let gw = (w2 + &v2) * (0.5 * b);
    let gv = w.clone() * v * b - v2 * (0.5 * a);
    (gw, gv)
}

impl HubLink {
    /// Builds the single-link system from a link and its hub.
    ///
    /// # Errors
    /// [`ParamError`] naming the hub field for negative inertia or friction, or a non-finite angle.
    pub fn new(link: FlexibleLink, hub: HubParams) -> Result<Self, ParamError> {
        hub.validate()?;
        let (a, b) = hub.roll.sin_cos();
        let (nw, nv) = (link.modes_w(), link.modes_v());
        let (cw, cv) = (
            &link.constants().w.hub_coupling,
            &link.constants().v.hub_coupling,
        );
        let mut coupling = Vec::with_capacity(link.modal_coordinates());
        coupling.extend((0..nw).map(|i| b * cw[i]));
        coupling.extend((0..nv).map(|i| -a * cv[i]));
        let (st, ct) = hub.tilt.sin_cos();
        let tilt_t = Matrix3::new(1.0, 0.0, 0.0, 0.0, ct, st, 0.0, -st, ct);
        let (axis_form, schur_gyro, schur_z) = match (link.coupling(), link.inv_coupled_mass()) {
            (Some(form), Some(inv)) => {
                let axis = form.at_axis(&Vector3::new(0.0, a, b));
                coupling.resize(link.modal_coordinates(), 0.0);
                for (c, r) in coupling.iter_mut().zip(axis.rate.iter()) {
                    *c += r;
                }
                let z = inv * DVector::from_column_slice(&coupling);
                let gyro = inv * &axis.gyro;
                (Some(axis), Some(gyro), z.iter().copied().collect())
            }
            _ => {
                let zw = link.inv_mass_w() * DVector::from_column_slice(&coupling[..nw]);
                let zv = link.inv_mass_v() * DVector::from_column_slice(&coupling[nw..]);
                (None, None, zw.iter().chain(zv.iter()).copied().collect())
            }
        };
        let schur_s0 = coupling.iter().zip(&schur_z).map(|(c, z)| c * z).sum();
        let payload_angle = payload_angle(&link);
        Ok(Self {
            link,
            hub,
            a,
            b,
            tilt_t,
            coupling,
            schur_z,
            schur_s0,
            axis_form,
            schur_gyro,
            payload_angle,
        })
    }

    /// `true` if the hub row of M depends on the state (a coupling form or the payload's third-order
    /// angles), so that solves take it from the workspace.
    pub(crate) fn hub_row_varies(&self) -> bool {
        self.axis_form.is_some() || self.payload_angle.is_some()
    }

    /// J_x − J_p of the payload (kg·m²): zero for a payload with equal inertia about every axis.
    pub(crate) fn axial_payload_excess(&self) -> f64 {
        let p = self.link.params().payload;
        p.axial_inertia - p.inertia
    }

    /// The link.
    pub fn link(&self) -> &FlexibleLink {
        &self.link
    }
    /// The hub parameters.
    pub fn hub(&self) -> &HubParams {
        &self.hub
    }
    /// Number of generalised coordinates 1 + n_w + n_v + n_t.
    pub fn nq(&self) -> usize {
        1 + self.link.modal_coordinates()
    }
    /// The actuator axis in the link frame, n⁽³⁾ = [0, sin ζ_L, cos ζ_L] (eq. 8).
    pub fn axis(&self) -> [f64; 3] {
        [0.0, self.a, self.b]
    }

    /// Coordinate names, `theta_b`, `q1`…, `p1`…, `r1`… (the layout of x).
    pub fn coordinate_names(&self) -> Vec<String> {
        let mut v = vec!["theta_b".to_string()];
        v.extend((1..=self.link.modes_w()).map(|i| format!("q{i}")));
        v.extend((1..=self.link.modes_v()).map(|i| format!("p{i}")));
        v.extend((1..=self.link.modes_t()).map(|i| format!("r{i}")));
        v
    }

    /// A zero input: no torque, fixed base, no tip loads.
    pub fn zero_input<S: Scalar>(&self) -> HubInput<S> {
        HubInput::zero()
    }

    #[track_caller]
    pub(crate) fn check_len(&self, what: &str, len: usize) {
        assert_eq!(
            len,
            self.nq(),
            "`{what}` has length {len}, the model has nq = {}",
            self.nq()
        );
    }
}

/// Inputs of the single-link system at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct HubInput<S> {
    /// Actuator torque T_ext about the axis n (N·m).
    pub torque: S,
    /// Base translational acceleration a_b⁽⁰⁾ = r̈_b (m/s²) in the inertial frame; enters as the fictive
    /// gravity g_eff = g − a_b (eq. 11).
    pub base_acceleration: Vector3<S>,
    /// Tip force F = [F_x, F_y, F_z] (N) in the undeformed link frame (3).
    pub tip_force: Vector3<S>,
    /// Tip moment M = [M_x, M_y, M_z] (N·m) in frame (3), right-handed (the paper's M_ye = −M_y). M_x twists
    /// a twisting link and does no work on a torsion-free one.
    pub tip_moment: Vector3<S>,
}

impl<S: Scalar> HubInput<S> {
    /// No torque, fixed base, no tip loads.
    pub fn zero() -> Self {
        Self {
            torque: S::zero(),
            base_acceleration: Vector3::zeros(),
            tip_force: Vector3::zeros(),
            tip_moment: Vector3::zeros(),
        }
    }
    /// A pure torque input.
    pub fn torque(torque: S) -> Self {
        Self {
            torque,
            ..Self::zero()
        }
    }
}

/// Per-evaluation scratch of a [`HubLink`], sized from the model and reused; no allocation after [`Self::new`].
#[derive(Debug, Clone)]
pub struct HubWorkspace<S> {
    /// The w rows of (∫mφφᵀ)y = b M_t q − a M_t p (kg·m), length n_w: b M_t^ww q − a M_t^wv p.
    pub(crate) my_w: Vec<S>,
    /// Its v rows, length n_v: b M_t^vw q − a M_t^vv p.
    pub(crate) my_v: Vec<S>,
    /// K_c q, length n_w; K_c p, length n_v (kg·m²).
    pub(crate) kc_q: Vec<S>,
    pub(crate) kc_p: Vec<S>,
    /// K_m q and K_m p (kg·m).
    pub(crate) km_q: Vec<S>,
    pub(crate) km_p: Vec<S>,
    /// S q and S p (dimensionless).
    pub(crate) s_q: Vec<S>,
    pub(crate) s_p: Vec<S>,
    /// Scratch of length max(n_w, n_v).
    pub(crate) tmp: Vec<S>,
    /// Scratch of length n_w + n_v + n_t, twice (coupling terms only).
    pub(crate) tmp_n: Vec<S>,
    pub(crate) tmp_n2: Vec<S>,
    /// The pair products of the curvature's fourth-order energy (empty without it).
    pub(crate) pairs: Vec<S>,
    /// Scratch of the twist's turn of the principal axes (empty without it).
    pub(crate) twist_bending: Vec<S>,
    /// Fictive gravity g⁽³⁾ (m/s²) at the last evaluation.
    pub(crate) gravity: Vector3<S>,
    /// J(q, p) (kg·m²) at the last evaluation.
    pub(crate) j: S,
    /// s = a w'(L) + b v'(L) = Ω_x/θ̇, the payload's spin about the link axis per unit hub rate (rad).
    pub(crate) axial_slope: S,
    /// (g_W, g_V) of the payload's third-order angles at the last evaluation ([`PayloadAngle`]; zero
    /// without them).
    pub(crate) angle_gradient: [S; 2],
    /// The mass matrix M, nq × nq (kg·m², kg·m, kg).
    pub mass: DMatrix<S>,
    /// The bias vector h, length nq (N·m, N).
    pub bias: DVector<S>,
    /// The generalised input forces Q, length nq (N·m, N).
    pub forces: DVector<S>,
    /// The accelerations ẍ of the last forward dynamics, length nq (rad/s², m/s²).
    pub acceleration: DVector<S>,
    /// The generalised forces of the last inverse dynamics, length nq (N·m, N).
    pub tau: DVector<S>,
    /// Scratch right-hand side Q − h, length nq.
    pub(crate) rhs: DVector<S>,
}

impl<S: Scalar> HubWorkspace<S> {
    /// Allocates the workspace for `model`; the constant blocks of M are filled here.
    pub fn new(model: &HubLink) -> Self {
        let (nw, nv) = (model.link.modes_w(), model.link.modes_v());
        let nq = model.nq();
        let z = || vec![S::zero(); nw];
        let zv = || vec![S::zero(); nv];
        let (mw, mv) = (
            &model.link.constants().w.modal_mass,
            &model.link.constants().v.modal_mass,
        );
        let mut mass = DMatrix::from_element(nq, nq, S::zero());
        for i in 0..nq - 1 {
            mass[(0, 1 + i)] = S::from(model.coupling[i]);
            mass[(1 + i, 0)] = S::from(model.coupling[i]);
        }
        if let Some(full) = model.link.coupled_modal_mass() {
            for i in 0..nq - 1 {
                for k in 0..nq - 1 {
                    mass[(1 + i, 1 + k)] = S::from(full[(i, k)]);
                }
            }
        } else {
            for i in 0..nw {
                for k in 0..nw {
                    mass[(1 + i, 1 + k)] = S::from(mw[(i, k)]);
                }
            }
            for i in 0..nv {
                for k in 0..nv {
                    mass[(1 + nw + i, 1 + nw + k)] = S::from(mv[(i, k)]);
                }
            }
        }
        Self {
            my_w: z(),
            my_v: zv(),
            kc_q: z(),
            kc_p: zv(),
            km_q: z(),
            km_p: zv(),
            s_q: z(),
            s_p: zv(),
            tmp: vec![S::zero(); nw.max(nv)],
            tmp_n: vec![S::zero(); nq - 1],
            tmp_n2: vec![S::zero(); nq - 1],
            pairs: vec![S::zero(); model.link.curvature().map_or(0, |c| c.scratch_len())],
            twist_bending: vec![
                S::zero();
                model.link.twist_bending().map_or(0, |c| c.scratch_len())
            ],
            gravity: Vector3::zeros(),
            j: S::zero(),
            axial_slope: S::zero(),
            angle_gradient: [S::zero(), S::zero()],
            mass,
            bias: DVector::from_element(nq, S::zero()),
            forces: DVector::from_element(nq, S::zero()),
            acceleration: DVector::from_element(nq, S::zero()),
            tau: DVector::from_element(nq, S::zero()),
            rhs: DVector::from_element(nq, S::zero()),
        }
    }

    /// `true` if the workspace was made for a model of this size.
    pub fn is_compatible(&self, model: &HubLink) -> bool {
        self.bias.len() == model.nq()
            && self.my_w.len() == model.link.modes_w()
            && self.my_v.len() == model.link.modes_v()
            && self.kc_q.len() == model.link.modes_w()
            && self.kc_p.len() == model.link.modes_v()
    }
}

/// Fictive gravity in the link frame, g⁽³⁾ = R_x(ζ_L)ᵀ R_z(θ_b)ᵀ R_x(ζ_A)ᵀ (g − a_b) (docs/model.md §1, eq. 11-12).
pub(crate) fn link_gravity<S: Scalar>(
    model: &HubLink,
    theta: &S,
    base_acceleration: &Vector3<S>,
) -> Vector3<S> {
    let g = model.hub.gravity;
    let ge = [
        -base_acceleration[0].clone() + g[0],
        -base_acceleration[1].clone() + g[1],
        -base_acceleration[2].clone() + g[2],
    ];
    let t = &model.tilt_t;
    let u: [S; 3] = std::array::from_fn(|r| {
        ge[0].clone() * t[(r, 0)] + ge[1].clone() * t[(r, 1)] + ge[2].clone() * t[(r, 2)]
    });
    let (s, c) = theta.sin_cos();
    let v0 = c.clone() * &u[0] + s.clone() * &u[1];
    let v1 = c * &u[1] - s * &u[0];
    let v2 = u[2].clone();
    let (a, b) = (model.a, model.b);
    Vector3::new(v0, v1.clone() * b + v2.clone() * a, v2 * b - v1 * a)
}

/// Updates the state-dependent entry M[0,0] = J(q, p) and the intermediates it needs
/// ((∫mφφᵀ)y by plane, K_c q, K_c p). Performs no heap allocation.
pub(crate) fn update_mass<S: Scalar>(model: &HubLink, ws: &mut HubWorkspace<S>, x: &[S]) {
    model.check_len("x", x.len());
    debug_assert!(
        ws.is_compatible(model),
        "workspace was made for another model"
    );
    let k = model.link.constants();
    let (nw, nv) = (model.link.modes_w(), model.link.modes_v());
    let (a, b) = (model.a, model.b);
    let (q, p) = (&x[1..1 + nw], &x[1 + nw..1 + nw + nv]);
    // my = b M_t q − a M_t p, w rows then v rows.
    block_mul_into(&k.w.mass_translational, 0, 0, q, &mut ws.my_w);
    block_mul_into(&k.mass_translational_wv, 0, 0, p, &mut ws.tmp[..nw]);
    for (m, t) in ws.my_w.iter_mut().zip(&ws.tmp) {
        *m *= b;
        m.add_scaled(t, -a);
    }
    block_mul_transpose_into(&k.mass_translational_wv, q, &mut ws.my_v);
    block_mul_into(&k.v.mass_translational, 0, 0, p, &mut ws.tmp[..nv]);
    for (m, t) in ws.my_v.iter_mut().zip(&ws.tmp) {
        *m *= b;
        m.add_scaled(t, -a);
    }
    block_mul_into(&k.w.centrifugal_stiffness, 0, 0, q, &mut ws.kc_q);
    block_mul_into(&k.v.centrifugal_stiffness, 0, 0, p, &mut ws.kc_p);
    // J(q,p) = J_h + J_0 + yᵀ(∫mφφᵀ)y − qᵀK_c q − pᵀK_c p (docs/model.md §4)
    //        + (J_x − J_p)s², s = a w'(L) + b v'(L): the tilted tip section spins an axisymmetric payload
    //          about its own axis at Ω_x = sθ̇ (zero for J_x = J_p).
    let s = dot_const(k.w.tip_slope.as_slice(), q) * a + dot_const(k.v.tip_slope.as_slice(), p) * b;
    let y_my = dot(q, &ws.my_w) * b - dot(p, &ws.my_v) * a;
    let j = y_my - dot(q, &ws.kc_q) - dot(p, &ws.kc_p)
        + s.clone() * &s * model.axial_payload_excess()
        + (model.hub.inertia + k.j0);
    ws.mass[(0, 0)] = j.clone();
    ws.j = j;
    ws.axial_slope = s;
    if let Some(axis) = &model.axis_form {
        update_coupled_mass(model, axis, ws, &x[1..]);
    }
    if let Some(angle) = &model.payload_angle {
        update_payload_angle_mass(model, angle, ws, q, p);
    }
}

/// The payload's third-order angles' share of M ([`PayloadAngle`]): J_p(g_W φ'(L), g_V φ'(L)) added to the
/// hub row and column; leaves (g_W, g_V) in the workspace.
fn update_payload_angle_mass<S: Scalar>(
    model: &HubLink,
    angle: &PayloadAngle,
    ws: &mut HubWorkspace<S>,
    q: &[S],
    p: &[S],
) {
    let k = model.link.constants();
    let (dphi_w, dphi_v) = (k.w.tip_slope.as_slice(), k.v.tip_slope.as_slice());
    let (gw, gv) = payload_angle_gradient(model, &dot_const(dphi_w, q), &dot_const(dphi_v, p));
    let jp = angle.inertia;
    let slopes = dphi_w
        .iter()
        .map(|d| (d, &gw))
        .chain(dphi_v.iter().map(|d| (d, &gv)));
    for (i, (d, g)) in slopes.enumerate() {
        let base = if model.axis_form.is_some() {
            ws.mass[(0, 1 + i)].clone()
        } else {
            S::from(model.coupling[i])
        };
        let c = base + g.clone() * (jp * d);
        ws.mass[(0, 1 + i)] = c.clone();
        ws.mass[(1 + i, 0)] = c;
    }
    ws.angle_gradient = [gw, gv];
}

/// The coupling form's share of M (module docs): c̃(η) = c̃₀ + B(n)η in the hub row and column, and
/// nᵀT₀n + 2k(n)ᵀη + ηᵀK(n)η added to J. Leaves K(n)η in `ws.tmp_n2`.
fn update_coupled_mass<S: Scalar>(
    model: &HubLink,
    axis: &AxisForm,
    ws: &mut HubWorkspace<S>,
    eta: &[S],
) {
    block_mul_into(&axis.gyro, 0, 0, eta, &mut ws.tmp_n);
    for i in 0..eta.len() {
        let c = ws.tmp_n[i].clone() + model.coupling[i];
        ws.mass[(0, 1 + i)] = c.clone();
        ws.mass[(1 + i, 0)] = c;
    }
    block_mul_into(&axis.stiff, 0, 0, eta, &mut ws.tmp_n2);
    let mut extra = S::from(axis.rigid);
    for i in 0..eta.len() {
        extra += (ws.tmp_n2[i].clone() + axis.force[i] * 2.0) * &eta[i];
    }
    ws.j += extra;
    ws.mass[(0, 0)] = ws.j.clone();
}

/// Fills the state-dependent intermediates, J, M[0,0], h and Q into the workspace.
///
/// h (bias): Coriolis/centrifugal, elastic, modal damping, hub friction and (fictive) gravity;
/// Q: actuator torque and tip loads. Performs no heap allocation.
pub(crate) fn evaluate<S: Scalar>(
    model: &HubLink,
    ws: &mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    input: &HubInput<S>,
) {
    model.check_len("xd", xd.len());
    update_mass(model, ws, x);
    let link = &model.link;
    let k = link.constants();
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (a, b) = (model.a, model.b);
    let (theta, q, p) = (&x[0], &x[1..1 + nw], &x[1 + nw..1 + nw + nv]);
    let (w, qd, pd) = (&xd[0], &xd[1..1 + nw], &xd[1 + nw..1 + nw + nv]);

    block_mul_into(&k.w.axial_gravity_stiffness, 0, 0, q, &mut ws.km_q);
    block_mul_into(&k.v.axial_gravity_stiffness, 0, 0, p, &mut ws.km_p);
    block_mul_into(&k.w.slope, 0, 0, q, &mut ws.s_q);
    block_mul_into(&k.v.slope, 0, 0, p, &mut ws.s_p);

    let g3 = link_gravity(model, theta, &input.base_acceleration);
    let (gx, gy, gz) = (&g3[0], &g3[1], &g3[2]);
    let (e_w, e_v) = (
        k.w.gravity_coupling.as_slice(),
        k.v.gravity_coupling.as_slice(),
    );
    let w2 = w.clone() * w;

    // h_θ = θ̇ J̇ + B_h θ̇ + T_c tanh(θ̇/ω_c) + ∂V/∂θ_b, with ½J̇ = ẏᵀ(∫mφφᵀ)y − q̇ᵀK_c q − ṗᵀK_c p.
    let (dphi_w, dphi_v) = (k.w.tip_slope.as_slice(), k.v.tip_slope.as_slice());
    let dj = model.axial_payload_excess();
    let s_dot = dot_const(dphi_w, qd) * a + dot_const(dphi_v, pd) * b;
    let half_jdot =
        dot(qd, &ws.my_w) * b - dot(pd, &ws.my_v) * a - dot(qd, &ws.kc_q) - dot(pd, &ws.kc_p)
            + s_dot * &ws.axial_slope * dj;
    // −½θ̇² ∂[(J_x − J_p)s²]/∂(q, p) = −θ̇²(J_x − J_p) s (a, b) φ'(L).
    let spin = w2.clone() * &ws.axial_slope * dj;
    // ∂V/∂θ_b = −R_m·(g⁽³⁾ × n), R_m = ∫m r = [∫m(h+x) − ½qᵀK_m q − ½pᵀK_m p, eᵀq, eᵀp].
    let r_x = -(dot(q, &ws.km_q) + dot(p, &ws.km_p)) * 0.5 + k.first_moment;
    let r_y = dot_const(e_w, q);
    let r_z = dot_const(e_v, p);
    let g_cross_n = [
        gy.clone() * b - gz.clone() * a,
        -gx.clone() * b,
        gx.clone() * a,
    ];
    let dv_dtheta = -(r_x * &g_cross_n[0] + r_y * &g_cross_n[1] + r_z * &g_cross_n[2]);
    let friction = w.clone() * model.hub.viscous_friction
        + (w.clone() / model.hub.coulomb_velocity).tanh() * model.hub.coulomb_friction;
    ws.bias[0] = w.clone() * half_jdot * 2.0 + friction + dv_dtheta;

    // h_q = −θ̇²[b(∫mφφᵀy)_w − K_c q] + K_w q + D_w q̇ + g_x K_m q − g_y e   (corrected eq. 23 × μ).
    let kw = &k.w.stiffness;
    let dw = link.damping_w();
    for i in 0..nw {
        let mut el = S::zero();
        for (jj, qj) in q.iter().enumerate() {
            el.add_scaled(qj, kw[(i, jj)]);
        }
        ws.bias[1 + i] = -(ws.my_w[i].clone() * b - &ws.kc_q[i]) * &w2
            + el
            + qd[i].clone() * dw[i]
            + gx.clone() * &ws.km_q[i]
            - gy.clone() * e_w[i]
            - spin.clone() * (a * dphi_w[i]);
    }
    // h_p = −θ̇²[−a(∫mφφᵀy)_v − K_c p] + K_v p + D_v ṗ + g_x K_m p − g_z e   (corrected eq. 24 × μ).
    let kv = &k.v.stiffness;
    let dv = link.damping_v();
    for i in 0..nv {
        let mut el = S::zero();
        for (jj, pj) in p.iter().enumerate() {
            el.add_scaled(pj, kv[(i, jj)]);
        }
        ws.bias[1 + nw + i] = (ws.my_v[i].clone() * a + &ws.kc_p[i]) * &w2
            + el
            + pd[i].clone() * dv[i]
            + gx.clone() * &ws.km_p[i]
            - gz.clone() * e_v[i]
            - spin.clone() * (b * dphi_v[i]);
    }
    if let Some(c) = link.curvature() {
        // The curvature's fourth-order strain energy, ∂V₄/∂η (docs/model.md §2.8).
        c.add_gradient(
            &x[1..1 + nw + nv],
            &mut ws.pairs,
            &mut ws.bias.as_mut_slice()[1..1 + nw + nv],
        );
    }

    // Q: torque and tip loads by virtual work, δW = T δθ + F·δr_L + M_z δw'(L) − M_y δv'(L) (eq. 14 completed):
    // Q_θ = T + n·(r_L × F + M), r_L = [h + L + u_L, w_L, v_L], u_L = −½(qᵀSq + pᵀSp);
    // Q_q = F_y φ(L) + M_z φ'(L) − F_x S q;  Q_p = F_z φ(L) − M_y φ'(L) − F_x S p.
    let (f, m) = (&input.tip_force, &input.tip_moment);
    let (phi_w, phi_v) = (k.w.tip_value.as_slice(), k.v.tip_value.as_slice());
    let u_l = -(dot(q, &ws.s_q) + dot(p, &ws.s_p)) * 0.5;
    let w_l = dot_const(phi_w, q);
    let v_l = dot_const(phi_v, p);
    let arm = u_l + (link.params().hub_offset + link.params().length);
    ws.forces[0] = input.torque.clone()
        + arm * (f[1].clone() * b - f[2].clone() * a)
        + f[0].clone() * (v_l * a - w_l * b)
        + m[1].clone() * a
        + m[2].clone() * b;
    for i in 0..nw {
        ws.forces[1 + i] =
            f[1].clone() * phi_w[i] + m[2].clone() * dphi_w[i] - f[0].clone() * &ws.s_q[i];
    }
    for i in 0..nv {
        ws.forces[1 + nw + i] =
            f[2].clone() * phi_v[i] - m[1].clone() * dphi_v[i] - f[0].clone() * &ws.s_p[i];
    }
    if let Some(axis) = &model.axis_form {
        evaluate_coupled(model, axis, ws, x, xd, &g3, &m[0]);
    }
    if let Some(c) = link.twist_bending() {
        // The twist's turn of the principal axes in the bending energy, ∂V_tb/∂η (docs/model.md §2.8);
        // after the twist rows, which `evaluate_coupled` sets.
        c.add_gradient(
            &x[1..],
            &mut ws.twist_bending,
            &mut ws.bias.as_mut_slice()[1..],
        );
    }
    if let Some(angle) = &model.payload_angle {
        // The payload's third-order angles: h_θ += J_p(g_WW Ẇ² + 2g_WV ẆV̇ + g_VV V̇²) with g_WW = bW,
        // g_WV = bV, g_VV = bW − aV ([`PayloadAngle`]).
        let (tw, tv) = (dot_const(dphi_w, q), dot_const(dphi_v, p));
        let (twd, tvd) = (dot_const(dphi_w, qd), dot_const(dphi_v, pd));
        let quad = tw.clone() * &(twd.clone() * &twd) * b
            + tv.clone() * &(twd * &tvd) * (2.0 * b)
            + (tw * b - tv * a) * &(tvd.clone() * &tvd);
        ws.bias[0] += quad * angle.inertia;
    }
    ws.gravity = g3;
}

/// The twist rows and the coupling form's Lagrange terms at ω = θ̇_b n (module docs), added to h and Q;
/// `update_mass` must have run (it leaves K(n)η in `ws.tmp_n2`).
///
/// h_θ += θ̇_b J̇_c + η̇ᵀB(n)η̇ − (g × n)·σ(η),  J̇_c = 2[k(n) + K(n)η]ᵀη̇;
/// h_η += θ̇_b[B(n) − B(n)ᵀ]η̇ − θ̇_b²[k(n) + K(n)η] − Σᵢgᵢ(G₁,ᵢ + G₂,ᵢη);  twist rows K_t r + D_t ṙ;
/// Q_r = M_x χ(L).
fn evaluate_coupled<S: Scalar>(
    model: &HubLink,
    axis: &AxisForm,
    ws: &mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    g3: &Vector3<S>,
    mx: &S,
) {
    let link = &model.link;
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let n = link.modal_coordinates();
    let (eta, eta_d, w) = (&x[1..], &xd[1..], &xd[0]);
    let Some(form) = link.coupling() else {
        return;
    };
    // The twist's own rows and the tip torque (these rows start here).
    let o = 1 + nw + nv;
    let (r, rd) = (&x[o..], &xd[o..]);
    if let Some(t) = link.twist_constants() {
        block_mul_into(&t.stiffness, 0, 0, r, &mut ws.tmp_n[..r.len()]);
        let d = link.damping_t();
        for k in 0..r.len() {
            ws.bias[o + k] = ws.tmp_n[k].clone() + rd[k].clone() * d[k];
            ws.forces[o + k] = mx.clone() * t.tip_value[k];
        }
    }
    let w2 = w.clone() * w;
    // Hub row: θ̇J̇_c + η̇ᵀB(n)η̇.
    let mut jdot_half = S::zero();
    for i in 0..n {
        jdot_half += (ws.tmp_n2[i].clone() + axis.force[i]) * &eta_d[i];
    }
    block_mul_into(&axis.gyro, 0, 0, eta_d, &mut ws.tmp_n);
    let gyro_power = dot(eta_d, &ws.tmp_n);
    ws.bias[0] += w.clone() * jdot_half * 2.0 + gyro_power;
    // Modal rows: θ̇[B − Bᵀ]η̇ − θ̇²[k + Kη].
    block_mul_into(&axis.skew, 0, 0, eta_d, &mut ws.tmp_n);
    for i in 0..n {
        ws.bias[1 + i] += ws.tmp_n[i].clone() * w - (ws.tmp_n2[i].clone() + axis.force[i]) * &w2;
    }
    // Gravity on the tip body's first moment: −g·σ(η).
    if form.has_moment {
        let sigma = form.first_moment(eta, &mut ws.tmp_n);
        let (a, b) = (model.a, model.b);
        let g_cross_n = Vector3::new(
            g3[1].clone() * b - g3[2].clone() * a,
            -g3[0].clone() * b,
            g3[0].clone() * a,
        );
        ws.bias[0] -= sigma.dot(&g_cross_n);
        for i in 0..3 {
            block_mul_into(&form.moment2[i], 0, 0, eta, &mut ws.tmp_n);
            for k in 0..n {
                ws.bias[1 + k] -= (ws.tmp_n[k].clone() + form.moment1[i][k]) * &g3[i];
            }
        }
    }
}
