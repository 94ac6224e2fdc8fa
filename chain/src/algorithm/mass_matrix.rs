//! The joint-space mass matrix M(q) of a chain by a composite-inertia recursion for flexible trees, and the
//! bias vector h(q, q̇).
//!
//! # The composite-inertia algorithm for flexible trees
//!
//! This is Featherstone's composite-rigid-body algorithm (Rigid Body Dynamics Algorithms, 2008, ch. 6)
//! extended to bodies with modal coordinates (model-notes §6). It is position-level only: it reads the
//! poses and the beam-mount partial velocities of [`crate::algorithm::kinematics::position_kinematics`].
//!
//! **Body inertias.** Every body b's kinetic energy ([`crate::algorithm::inverse_dynamics`]) is a quadratic
//! form T_b = ½ ξ̃_bᵀ 𝕄_b(η_b) ξ̃_b in ξ̃_b = [v_b; ω_b; η̇_b], the body-frame twist at its origin plus its own
//! modal rates, with
//!
//! ```text
//! 𝕄_b = ⎡ m𝟙      −[R_m]×   E    ⎤      E = ∂Ṙ_m/∂η̇:  E_wj = [−(K_m q)_j, e_j, 0],  E_vj = [−(K_m p)_j, 0, e_j]
//!       ⎢ [R_m]×   I_O      H    ⎥      H = ∂h_rel/∂η̇: H_wj = [−(M_t p)_j, 0, c_j], H_vj = [(M_t q)_j, −c_j, 0]
//!       ⎣ Eᵀ       Hᵀ       M_ηη ⎦
//! ```
//!
//! (m, R_m and I_O include the body's rigid inertia; rigid bodies have only the 6×6 block, a spatial inertia
//! I_b). This is exactly what inverse dynamics implies at zero velocity and gravity: its wrench is
//! F = m a + ω̇×R_m + Eη̈, M = R_m×a + I_Oω̇ + Hη̈, and the modal rows of
//! [`flexlink::modal_bias_forces`] at ω = 0, g − a_O = −a reduce to M_ηη η̈ + Eᵀa + Hᵀω̇ (the e g, K_m g_x,
//! c_t ω̇₃, c_t ω̇₂ and M_t ω̇₁ terms; the chain's beams carry no payload, whose J_p terms would add to H).
//!
//! **Kinematics at zero velocity.** A child c of parent p moves with ξ_c = X_c ξ_p + Σ_j Ψ_{c,j} η̇_{p,j} +
//! S_c θ̇_c, where X_c is the motion transform from p's origin to c's origin through the (deformed) mount
//! (rotation R = R_PC, position r of c's origin in p), Ψ_{c,j} = [∂v_A/∂η̇_j − ∂ω_A/∂η̇_j × r_A;
//! ∂ω_A/∂η̇_j] is the beam mount's partial twist at p's origin in p's frame (so the child's is X_cΨ_{c,j}),
//! and S_c is the joint's motion subspace, [0; n] (revolute) or [n; 0] (prismatic).
//!
//! **Composite inertias.** Ic_b = I_b + Σ_c X_cᵀ Ic_c X_c, leaf to root, is the inertia of the subtree at b
//! with every internal rate zero. In (mass, first moment h, inertia I) form, X_cᵀ Ic X_c is
//! (m, Rh + m r, R I Rᵀ + 2(r·Rh)𝟙 − Rh rᵀ − r (Rh)ᵀ + m(|r|²𝟙 − r rᵀ)).
//!
//! **Columns.** Each coordinate i has a root body k and a unit generalised force F_i, a wrench at k's
//! origin in k's frame: the sum over the bodies it moves of their inertia times its partial twist:
//!
//! * joint i of k: F_i = Ic_k S_i, and M_ii = S_iᵀF_i + N²J_r (the reflected rotor inertia);
//! * modal coordinate j of a flexible k: F_j = [E_j; H_j] + Σ_c X_cᵀIc_cX_c Ψ_{c,j}, and against the
//!   same body's modes M_mj = (M_ηη)_mj + Σ_c Ψ_{c,m}ᵀ X_cᵀIc_cX_c Ψ_{c,j}, against k's own joint l
//!   M_lj = S_lᵀF_j.
//!
//! The wrench is then carried to the root (F ← X_bᵀF, f_p = R f, n_p = R n + r×f_p), reading off M_ij
//! against every ancestor coordinate on the way: a joint l of body a, M_li = S_lᵀF_a; a mode m of a
//! flexible ancestor a whose child on the path is b, M_mi = Ψ_{b,m}ᵀ(X_bᵀF_b). Pairs of coordinates on
//! different branches are zero, and M is filled by symmetry. The cost is O(n_b) spatial transforms for the
//! composites plus O(nq·depth) wrench transports, against nq + 1 full Newton-Euler passes before.

use crate::algorithm::inverse_dynamics::{beam_inertia, rnea};
use crate::algorithm::kernels::{cscale, lift};
use crate::algorithm::kinematics::position_kinematics;
use crate::model::{Body, ChainModel, Motion, Mount};
use crate::workspace::{BodyState, ChainWorkspace};
use flexlink::Scalar;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A spatial inertia in (mass, first moment, inertia about the origin) form, body frame.
#[derive(Debug, Clone)]
pub(crate) struct SpatialInertia<S> {
    /// Mass (kg).
    pub mass: S,
    /// First moment h = ∫ρ dm (kg·m).
    pub first_moment: Vector3<S>,
    /// Inertia about the origin (kg·m²).
    pub inertia: Matrix3<S>,
}

impl<S: Scalar> SpatialInertia<S> {
    pub(crate) fn zero() -> Self {
        Self {
            mass: S::zero(),
            first_moment: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The wrench I·[v; ω] = [m v + ω×h; h×v + I ω].
    fn apply(&self, v: &Vector3<S>, w: &Vector3<S>) -> (Vector3<S>, Vector3<S>) {
        (
            v * self.mass.clone() + w.cross(&self.first_moment),
            self.first_moment.cross(v) + &self.inertia * w,
        )
    }

    /// Xᵀ I X: this inertia expressed at the parent's origin in the parent's frame, for a body at position
    /// `r` with rotation `rot` (body → parent).
    fn to_parent(&self, rot: &Matrix3<S>, r: &Vector3<S>) -> Self {
        let h = rot * &self.first_moment;
        let i_rot = rot * &self.inertia * rot.transpose();
        let rh2 = r.dot(&h) * 2.0;
        let mr = r * self.mass.clone();
        let mrr = r.dot(&mr);
        let inertia = Matrix3::from_fn(|a, b| {
            let mut x = i_rot[(a, b)].clone() - h[a].clone() * &r[b] - r[a].clone() * &h[b]
                + -(mr[a].clone() * &r[b]);
            if a == b {
                x += rh2.clone() + &mrr;
            }
            x
        });
        Self {
            mass: self.mass.clone(),
            first_moment: h + mr,
            inertia,
        }
    }

    fn add(&mut self, other: &Self) {
        self.mass += other.mass.clone();
        self.first_moment += &other.first_moment;
        self.inertia += &other.inertia;
    }
}

/// The joint's motion subspace S = [linear; angular] in the body frame.
fn motion_subspace<S: Scalar>(body: &Body) -> (Vector3<S>, Vector3<S>) {
    let axis = cscale(&body.axis, &S::one());
    match body.motion {
        Motion::Revolute => (Vector3::zeros(), axis),
        Motion::Prismatic | Motion::Fixed => (axis, Vector3::zeros()),
    }
}

/// Sets M_ij = M_ji = `value`.
fn set_pair<S: Scalar>(mass: &mut DMatrix<S>, i: usize, j: usize, value: S) {
    mass[(j, i)] = value.clone();
    mass[(i, j)] = value;
}

/// Carries the unit generalised force (f, n) of coordinate `col`, a wrench at body `b`'s origin in its
/// frame, to the root, writing M against every ancestor coordinate (module docs).
fn carry_to_root<S: Scalar>(
    model: &ChainModel,
    bodies: &[BodyState<S>],
    mass: &mut DMatrix<S>,
    mut b: usize,
    col: usize,
    mut f: Vector3<S>,
    mut n: Vector3<S>,
) {
    while let Some(p) = model.bodies[b].parent {
        let st = &bodies[b];
        let fp = &st.rotation_parent * &f;
        let np = &st.rotation_parent * &n + st.position_parent.cross(&fp);
        if let Mount::Beam(_) = model.bodies[b].mount {
            // Ψ_mᵀ[f; n] = ∂v_A/∂η̇_m · f + ∂ω_A/∂η̇_m · (n − r_A × f).
            let n_a = &np - st.mount_parent.cross(&fp);
            let o = model.bodies[p].modal_offset;
            for (m, (pv, pw)) in st
                .mount_velocity_partials
                .iter()
                .zip(&st.mount_angular_partials)
                .enumerate()
            {
                set_pair(mass, o + m, col, pv.dot(&fp) + pw.dot(&n_a));
            }
        }
        let parent = &model.bodies[p];
        if let Some(l) = parent.coordinate {
            let (sv, sw) = motion_subspace::<S>(parent);
            set_pair(mass, l, col, sv.dot(&fp) + sw.dot(&np));
        }
        b = p;
        f = fp;
        n = np;
    }
}

/// M(q) from the poses and mount partials already in `ws.bodies` for these `q` (by
/// [`position_kinematics`] or [`crate::forward_kinematics`]): the composite-inertia recursion of the
/// module docs. The result is left in `ws.mass`. No heap allocation.
pub(crate) fn composite_mass_matrix<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
) {
    let ChainWorkspace {
        bodies,
        mass,
        composite,
        column_force,
        column_moment,
        partial_linear,
        partial_angular,
        ..
    } = ws;
    mass.fill(S::zero());
    // Own inertias I_b, the columns [E_j; H_j] and the blocks M_ηη.
    for (bi, body) in model.bodies.iter().enumerate() {
        let ic = &mut composite[bi];
        ic.mass = S::from(body.mass);
        ic.first_moment = body.first_moment.map(S::from);
        ic.inertia = lift(&body.inertia);
        let Some(fl) = &body.flexible else { continue };
        let k = fl.constants();
        let (nw, nv) = (fl.modes_w(), fl.modes_v());
        let o = body.modal_offset;
        let (qw, qv) = (&q[o..o + nw], &q[o + nw..o + nw + nv]);
        let (rm, io) = beam_inertia(k, qw, qv);
        ic.mass += S::from(k.mass);
        ic.first_moment += rm;
        ic.inertia += io;
        let (e, c) = (
            k.gravity_coupling.as_slice(),
            k.hub_coupling_translational.as_slice(),
        );
        let (km, mt, mq) = (
            &k.axial_gravity_stiffness,
            &k.mass_translational,
            &k.modal_mass,
        );
        let z = S::zero;
        for j in 0..nw {
            let (mut kq, mut mp) = (S::zero(), S::zero());
            for (i, x) in qw.iter().enumerate() {
                kq.add_scaled(x, km[(i, j)]);
            }
            for (i, x) in qv.iter().enumerate() {
                mp.add_scaled(x, mt[(j, i)]);
            }
            column_force[o + j] = Vector3::new(-kq, S::from(e[j]), z());
            column_moment[o + j] = Vector3::new(-mp, z(), S::from(c[j]));
            for i in 0..nw {
                mass[(o + i, o + j)] = S::from(mq[(i, j)]);
            }
        }
        for j in 0..nv {
            let (mut kp, mut mqw) = (S::zero(), S::zero());
            for (i, x) in qv.iter().enumerate() {
                kp.add_scaled(x, km[(i, j)]);
            }
            for (i, x) in qw.iter().enumerate() {
                mqw.add_scaled(x, mt[(i, j)]);
            }
            column_force[o + nw + j] = Vector3::new(-kp, z(), S::from(e[j]));
            column_moment[o + nw + j] = Vector3::new(mqw, S::from(-c[j]), z());
            for i in 0..nv {
                mass[(o + nw + i, o + nw + j)] = S::from(mq[(i, j)]);
            }
        }
    }
    // Composite inertias, leaf to root; a child on a beam adds X_cᵀIc_cX_cΨ_{c,j} to its parent's modal
    // columns and Ψ_{c,m}ᵀX_cᵀIc_cX_cΨ_{c,j} to the parent's modal block.
    for bi in (1..model.bodies.len()).rev() {
        let body = &model.bodies[bi];
        let Some(pi) = body.parent else { continue };
        let st = &bodies[bi];
        let icp = composite[bi].to_parent(&st.rotation_parent, &st.position_parent);
        if let Mount::Beam(_) = body.mount {
            let o = model.bodies[pi].modal_offset;
            let n = st.mount_velocity_partials.len();
            for j in 0..n {
                let pw = &st.mount_angular_partials[j];
                partial_linear[j] = &st.mount_velocity_partials[j] - pw.cross(&st.mount_parent);
                partial_angular[j] = pw.clone();
            }
            for j in 0..n {
                let (f, m) = icp.apply(&partial_linear[j], &partial_angular[j]);
                for i in 0..n {
                    mass[(o + i, o + j)] += partial_linear[i].dot(&f) + partial_angular[i].dot(&m);
                }
                column_force[o + j] += f;
                column_moment[o + j] += m;
            }
        }
        composite[pi].add(&icp);
    }
    // Columns, carried to the root.
    for (k, body) in model.bodies.iter().enumerate() {
        if let Some(i) = body.coordinate {
            let (sv, sw) = motion_subspace::<S>(body);
            let (f, n) = composite[k].apply(&sv, &sw);
            mass[(i, i)] = sv.dot(&f) + sw.dot(&n) + S::from(body.rotor_inertia);
            carry_to_root(model, bodies, mass, k, i, f, n);
        }
        if let Some(fl) = &body.flexible {
            let o = body.modal_offset;
            let own = body.coordinate.map(|l| (l, motion_subspace::<S>(body)));
            for j in o..o + fl.modes_w() + fl.modes_v() {
                let (f, n) = (column_force[j].clone(), column_moment[j].clone());
                if let Some((l, (sv, sw))) = &own {
                    set_pair(mass, *l, j, sv.dot(&f) + sw.dot(&n));
                }
                carry_to_root(model, bodies, mass, k, j, f, n);
            }
        }
    }
}

/// The mass matrix M(q), nq × nq, symmetric positive definite for small deflections, so that the kinetic
/// energy is T = ½q̇ᵀM q̇ (kg, kg·m, kg·m²). Includes the reflected rotor inertias. By the composite-inertia
/// recursion of the module docs, after [`position_kinematics`] (velocities and accelerations in
/// `ws.bodies` are not touched, nor are `ws.tau` and `ws.bias`). The result is left in `ws.mass`. No heap
/// allocation for fixed-size scalars.
pub fn mass_matrix<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
) -> &'w DMatrix<S> {
    position_kinematics(model, ws, q);
    composite_mass_matrix(model, ws, q);
    &ws.mass
}

/// The bias vector h(q, q̇) = τ(q, q̇, 0): Coriolis and centrifugal forces, gravity, elastic forces, modal
/// damping and joint friction, so that M q̈ + h = τ. The result is left in `ws.bias` (and `ws.tau`), and the
/// kinematics of (q, q̇, 0) in `ws.bodies`. No heap allocation for fixed-size scalars.
pub fn bias_forces<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
) -> &'w DVector<S> {
    let zeros = std::mem::replace(&mut ws.zeros, DVector::zeros(0));
    rnea(model, ws, q, qd, zeros.as_slice(), true);
    ws.zeros = zeros;
    for i in 0..model.nq() {
        ws.bias[i] = ws.tau[i].clone();
    }
    &ws.bias
}
