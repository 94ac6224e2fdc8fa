//! Forward kinematics: poses, velocities and accelerations of every body, including bodies mounted on a
//! deformed beam (docs/model.md §6, with the exact mount map of [`crate::Mount`]).

use crate::model::{ChainModel, Motion, Mount, Station};
use crate::spatial::kernels::{
    cross, cross_vc, cscale, dot_c, lift, mul_cm, mul_ctv, mul_cv, mul_mm, mul_mv, mul_tv, quad,
};
use crate::workspace::{BodyState, ChainWorkspace};
use flexlink::Scalar;
use nalgebra::{Matrix3, Vector3};

/// Rotation by angle `theta` about the unit axis `a`: I + sin θ [a]× + (1 − cos θ)[a]×².
fn axis_rotation<S: Scalar>(a: &Vector3<f64>, theta: &S) -> Matrix3<S> {
    let (s, c) = theta.sin_cos();
    let k = a.cross_matrix();
    let k2 = k * k;
    let one_minus_c = -c + 1.0;
    Matrix3::from_fn(|r, col| {
        let id = if r == col { 1.0 } else { 0.0 };
        s.clone() * k[(r, col)] + one_minus_c.clone() * k2[(r, col)] + id
    })
}

/// The deformed beam's mount frame at a station, at position level (docs/model.md §6, [`crate::model`]).
pub(crate) struct BeamMount<S> {
    /// Position of the mount frame's origin in the parent frame, r(s) + R_ψ d (m).
    pub position: Vector3<S>,
    /// R_ψ = R_z(α) R_y(β) R_x(θ_t), α = w'(s), β = −v'(s), θ_t = χ(s)ᵀr (no R_x without twist).
    pub rotation: Matrix3<S>,
    /// R_z(α) e_y, the axis of the β rotation.
    pub e2: Vector3<S>,
    /// R_z(α) R_y(β) e_x, the deformed axis, about which the twist turns (zero without twist).
    pub e3: Vector3<S>,
    /// R_ψ d, the joint origin's offset from the deformed axis (parent frame, m).
    pub offset: Vector3<S>,
}

/// The section's angles (α, β) of R_z(α)R_y(β) from the slopes a = w'(s), b = v'(s): (a, −b), or with
/// [`Station::nonlinear_angles`] the angles of the tangent t = r' to third order, α = a + a³/6 + ab²/2,
/// β = −(b + b³/6) (R_z(α)R_y(β)e_x = t for the inextensible beam, docs/model.md §2.8).
fn section_angles<S: Scalar>(sta: &Station, a: S, b: S) -> (S, S) {
    if !sta.nonlinear_angles {
        return (a, -b);
    }
    let (a2, b2) = (a.clone() * &a, b.clone() * &b);
    let al = a.clone() * (S::one() + a2 / 6.0 + b2.clone() * 0.5);
    let be = -(b * (S::one() + b2 / 6.0));
    (al, be)
}

/// The partials of the section's angles (module docs of [`section_angles`]): (∂α/∂a, ∂α/∂b, ∂β/∂b) at the
/// slopes (a, b); ∂β/∂a = 0.
fn angle_partials<S: Scalar>(sta: &Station, a: &S, b: &S) -> (S, S, S) {
    if !sta.nonlinear_angles {
        return (S::one(), S::zero(), -S::one());
    }
    let (a2, b2) = (a.clone() * a, b.clone() * b);
    (
        S::one() + a2 * 0.5 + b2.clone() * 0.5,
        a.clone() * b,
        -(S::one() + b2 * 0.5),
    )
}

/// The rates (α̇, β̇, α̈, β̈) of the section's angles ([`section_angles`]) from the modal coordinates, rates
/// and accelerations (w plane, v plane).
fn angle_rates<S: Scalar>(
    sta: &Station,
    dphi_w: &[f64],
    dphi_v: &[f64],
    q: (&[S], &[S]),
    qd: (&[S], &[S]),
    qdd: (&[S], &[S]),
) -> (S, S, S, S) {
    let (ad, bd) = (dot_c(dphi_w, qd.0), dot_c(dphi_v, qd.1));
    let (add, bdd) = (dot_c(dphi_w, qdd.0), dot_c(dphi_v, qdd.1));
    if !sta.nonlinear_angles {
        return (ad, -bd, add, -bdd);
    }
    let (a, b) = (dot_c(dphi_w, q.0), dot_c(dphi_v, q.1));
    let (al_a, al_b, be_b) = angle_partials(sta, &a, &b);
    // α̈ = α_a ä + α_b b̈ + α_aa ȧ² + 2α_ab ȧḃ + α_bb ḃ² with α_aa = a, α_ab = b, α_bb = a;
    // β̈ = β_b b̈ + β_bb ḃ² with β_bb = −b.
    let ald = al_a.clone() * &ad + al_b.clone() * &bd;
    let bed = be_b.clone() * &bd;
    let aldd = al_a * &add
        + al_b * &bdd
        + a.clone() * &(ad.clone() * &ad)
        + b.clone() * &(ad * &bd) * 2.0
        + a * &(bd.clone() * &bd);
    let bedd = be_b * &bdd - b * &(bd.clone() * &bd);
    (ald, bed, aldd, bedd)
}

/// The section's turn about the deformed axis e3 beyond R_z(α)R_y(β): a twisting beam's θ_t = χᵀr
/// (docs/model.md §9.1, §9.6) plus, with the nonlinear angles, the turn γ = −qᵀΓ(s)p of the frame of a
/// section without twist strain (§2.8); `None` when the section does not turn.
fn section_turn<S: Scalar>(sta: &Station, qw: &[S], qv: &[S], qr: &[S]) -> Option<S> {
    let twist = (!sta.chi.is_empty()).then(|| dot_c(sta.chi.as_slice(), qr));
    if sta.frame_turn.is_empty() {
        return twist;
    }
    let gamma = -quad(&sta.frame_turn, qw, qv);
    Some(match twist {
        Some(t) => t + gamma,
        None => gamma,
    })
}

/// The rates (θ̇, θ̈) of the section's turn [`section_turn`], or `None` when it does not turn.
fn section_turn_rates<S: Scalar>(
    sta: &Station,
    (nw, nv): (usize, usize),
    q: &[S],
    qd: &[S],
    qdd: &[S],
) -> Option<(S, S)> {
    let (nb, chi) = (nw + nv, sta.chi.as_slice());
    let twist = (!chi.is_empty()).then(|| {
        (
            dot_c(chi, &qd[nb..nb + chi.len()]),
            dot_c(chi, &qdd[nb..nb + chi.len()]),
        )
    });
    if sta.frame_turn.is_empty() {
        return twist;
    }
    let g = &sta.frame_turn;
    let (qw, qv) = (&q[..nw], &q[nw..nb]);
    let (dw, dv) = (&qd[..nw], &qd[nw..nb]);
    let (aw, av) = (&qdd[..nw], &qdd[nw..nb]);
    // γ = −qᵀΓp: γ̇ = −(q̇ᵀΓp + qᵀΓṗ), γ̈ = −(q̈ᵀΓp + 2q̇ᵀΓṗ + qᵀΓp̈).
    let gd = -(quad(g, dw, qv) + quad(g, qw, dv));
    let gdd = -(quad(g, aw, qv) + quad(g, dw, dv) * 2.0 + quad(g, qw, av));
    Some(match twist {
        Some((td, tdd)) => (td + gd, tdd + gdd),
        None => (gd, gdd),
    })
}

/// Pose of the deformed section frame at station `sta` for the parent's modal coordinates `eta` =
/// [q; p; r] (`nw` w modes first, then the v modes and the twist modes), offset by `sta.offset` in that
/// section's axes: the one mount map, shared by joints on a beam and by the end-point frames
/// ([`crate::EndPoint`]).
pub(crate) fn section_frame<S: Scalar>(sta: &Station, nw: usize, eta: &[S]) -> BeamMount<S> {
    let nv = sta.phi_v.len();
    let (qw, rest) = eta.split_at(nw);
    let (qv, qr) = rest.split_at(nv);
    let (phi_w, phi_v) = (sta.phi_w.as_slice(), sta.phi_v.as_slice());
    let (dphi_w, dphi_v) = (sta.dphi_w.as_slice(), sta.dphi_v.as_slice());
    let (s_w, s_v) = (&sta.slope_integral_w, &sta.slope_integral_v);
    // Deflection and slopes at the station; foreshortening u(s) = −½(qᵀS_w(s)q + pᵀS_v(s)p).
    let (w, v) = (dot_c(phi_w, qw), dot_c(phi_v, qv));
    let (al, be) = section_angles(sta, dot_c(dphi_w, qw), dot_c(dphi_v, qv));
    let u = -(quad(s_w, qw, qw) + quad(s_v, qv, qv)) * 0.5;
    let (sa, ca) = al.sin_cos();
    let (sb, cb) = be.sin_cos();
    let z0 = S::zero();
    let o1 = S::one();
    let rz = Matrix3::new(
        ca.clone(),
        -sa.clone(),
        z0.clone(),
        sa.clone(),
        ca.clone(),
        z0.clone(),
        z0.clone(),
        z0.clone(),
        o1.clone(),
    );
    let ry = Matrix3::new(
        cb.clone(),
        z0.clone(),
        sb.clone(),
        z0.clone(),
        o1,
        z0.clone(),
        -sb,
        z0.clone(),
        cb,
    );
    let bend = mul_mm(&rz, &ry);
    let e2 = Vector3::new(-sa, ca, z0.clone());
    let (rotation, e3) = match section_turn(sta, qw, qv, qr) {
        None => (bend, Vector3::zeros()),
        Some(turn) => {
            let (st_, ct) = turn.sin_cos();
            let rx = Matrix3::new(
                S::one(),
                z0.clone(),
                z0.clone(),
                z0.clone(),
                ct.clone(),
                -st_.clone(),
                z0.clone(),
                st_,
                ct,
            );
            let e3 = Vector3::new(
                bend[(0, 0)].clone(),
                bend[(1, 0)].clone(),
                bend[(2, 0)].clone(),
            );
            (mul_mm(&bend, &rx), e3)
        }
    };
    let offset = mul_mv(&rotation, &sta.offset.map(S::from));
    let position = Vector3::new(u + sta.x, w, v) + &offset;
    BeamMount {
        position,
        rotation,
        e2,
        e3,
        offset,
    }
}

/// Pose of the mount frame on the beam at station `sta` ([`section_frame`]) and the partial velocities
/// ∂v_A/∂η̇_j, ∂ω_A/∂η̇_j of its origin, written to `st.mount_velocity_partials` and
/// `st.mount_angular_partials` (parent frame).
pub(crate) fn beam_mount<S: Scalar>(
    sta: &Station,
    nw: usize,
    eta: &[S],
    st: &mut BodyState<S>,
) -> BeamMount<S> {
    let g = section_frame(sta, nw, eta);
    let nv = sta.phi_v.len();
    let (qw, rest) = eta.split_at(nw);
    let qv = &rest[..nv];
    let (dphi_w, dphi_v) = (sta.dphi_w.as_slice(), sta.dphi_v.as_slice());
    let (e2, e3, offset) = (&g.e2, &g.e3, &g.offset);
    if sta.nonlinear_angles {
        // ∂ω/∂η̇_j = (∂α/∂η_j) e_z + (∂β/∂η_j) e2 with α(a, b), β(b) of the slopes.
        let (a, b) = (dot_c(dphi_w, qw), dot_c(dphi_v, qv));
        let (al_a, al_b, be_b) = angle_partials(sta, &a, &b);
        let gm = &sta.frame_turn;
        if gm.is_empty() {
            write_mount_partials(
                sta,
                (qw, qv),
                (e3, offset),
                st,
                |j| cscale(&Vector3::z(), &(al_a.clone() * dphi_w[j])),
                |j| {
                    cscale(&Vector3::z(), &(al_b.clone() * dphi_v[j]))
                        + e2 * (be_b.clone() * dphi_v[j])
                },
            );
        } else {
            // The frame's turn γ = −qᵀΓp about e3 (§2.8): ∂γ/∂q_j = −(Γp)_j, ∂γ/∂p_j = −(Γᵀq)_j.
            write_mount_partials(
                sta,
                (qw, qv),
                (e3, offset),
                st,
                |j| {
                    cscale(&Vector3::z(), &(al_a.clone() * dphi_w[j]))
                        + e3 * turn_partial(qv, |k| gm[(j, k)])
                },
                |j| {
                    cscale(&Vector3::z(), &(al_b.clone() * dphi_v[j]))
                        + e2 * (be_b.clone() * dphi_v[j])
                        + e3 * turn_partial(qw, |k| gm[(k, j)])
                },
            );
        }
    } else {
        write_mount_partials(
            sta,
            (qw, qv),
            (e3, offset),
            st,
            |j| cscale(&Vector3::z(), &S::from(dphi_w[j])),
            |j| e2 * S::from(-dphi_v[j]),
        );
    }
    g
}

/// −Σ_k c(k) x_k, a partial of the frame's turn γ = −qᵀΓp ([`section_turn`]).
fn turn_partial<S: Scalar>(x: &[S], c: impl Fn(usize) -> f64) -> S {
    let mut t = S::zero();
    for (k, xk) in x.iter().enumerate() {
        t.add_scaled(xk, -c(k));
    }
    t
}

/// The partial velocities of a beam mount (`st.mount_velocity_partials`, `st.mount_angular_partials`): for
/// each w shape j the angular partial `w_angular(j)`, for each v shape `v_angular(j)`, each twist shape
/// turning about e3; the velocity partials add the foreshortening's −(S η)_j along the axis and the
/// deflection φ_j(s), and carry the offset.
fn write_mount_partials<S: Scalar>(
    sta: &Station,
    (qw, qv): (&[S], &[S]),
    (e3, offset): (&Vector3<S>, &Vector3<S>),
    st: &mut BodyState<S>,
    w_angular: impl Fn(usize) -> Vector3<S>,
    v_angular: impl Fn(usize) -> Vector3<S>,
) {
    let (nw, nv) = (qw.len(), qv.len());
    let (phi_w, phi_v) = (sta.phi_w.as_slice(), sta.phi_v.as_slice());
    let (s_w, s_v) = (&sta.slope_integral_w, &sta.slope_integral_v);
    for j in 0..nw {
        let dwj = w_angular(j);
        let mut sq = S::zero();
        for (k, qk) in qw.iter().enumerate() {
            sq.add_scaled(qk, s_w[(j, k)]);
        }
        st.mount_velocity_partials[j] =
            Vector3::new(-sq, S::from(phi_w[j]), S::zero()) + cross(&dwj, offset);
        st.mount_angular_partials[j] = dwj;
    }
    for j in 0..nv {
        let dwj = v_angular(j);
        let mut sp = S::zero();
        for (k, pk) in qv.iter().enumerate() {
            sp.add_scaled(pk, s_v[(j, k)]);
        }
        st.mount_velocity_partials[nw + j] =
            Vector3::new(-sp, S::zero(), S::from(phi_v[j])) + cross(&dwj, offset);
        st.mount_angular_partials[nw + j] = dwj;
    }
    for (k, chi) in sta.chi.iter().enumerate() {
        let dwk = e3 * S::from(*chi);
        st.mount_velocity_partials[nw + nv + k] = cross(&dwk, offset);
        st.mount_angular_partials[nw + nv + k] = dwk;
    }
}

/// Position kinematics only: every body's pose (`rotation_parent`, `position_parent`, `mount_parent`,
/// `rotation_world`, `position_world`) and the partial velocities of beam mounts, for coordinates `q`
/// (length nq). What the mass matrix needs; velocities and accelerations in `ws.bodies` are left as
/// they were. Performs no heap allocation.
pub fn position_kinematics<S: Scalar>(model: &ChainModel, ws: &mut ChainWorkspace<S>, q: &[S]) {
    let nq = model.nq();
    assert!(q.len() == nq, "q must have length nq = {nq}");
    for (bi, body) in model.bodies.iter().enumerate() {
        let Some(pi) = body.parent else {
            let st = &mut ws.bodies[bi];
            st.rotation_world = Matrix3::identity();
            st.position_world = Vector3::zeros();
            continue;
        };
        let (head, tail) = ws.bodies.split_at_mut(bi);
        let par = &head[pi];
        let st = &mut tail[0];
        let (p_rel, r_a) = match &body.mount {
            Mount::Rigid { translation } => {
                (translation.map(S::from), lift::<S>(&body.mount_rotation))
            }
            Mount::Beam(sta) => {
                let (nw, o) = (sta.phi_w.len(), sta.modal_offset);
                let g = beam_mount(sta, nw, &q[o..o + sta.modal_len()], st);
                (
                    g.position,
                    mul_mm(&g.rotation, &lift::<S>(&body.mount_rotation)),
                )
            }
        };
        let th = match body.coordinate {
            Some(i) => q[i].clone(),
            None => S::zero(),
        };
        st.mount_parent = p_rel.clone();
        match body.motion {
            Motion::Revolute => {
                st.rotation_parent = mul_mm(&r_a, &axis_rotation(&body.axis, &th));
                st.position_parent = p_rel;
            }
            Motion::Prismatic | Motion::Fixed => {
                st.position_parent = p_rel + mul_mv(&r_a, &cscale(&body.axis, &th));
                st.rotation_parent = r_a;
            }
        }
        st.position_world = &par.position_world + mul_mv(&par.rotation_world, &st.position_parent);
        st.rotation_world = mul_mm(&par.rotation_world, &st.rotation_parent);
    }
}

/// The rotation R_A of a mount frame: a rigid mount's constant (products with it are dual×f64), or a beam
/// mount's, which depends on the deflection.
enum MountRotation<'a, S> {
    Constant(&'a Matrix3<f64>),
    Varying(Matrix3<S>),
}

impl<S: Scalar> MountRotation<'_, S> {
    /// R_A m.
    fn times(&self, m: &Matrix3<S>) -> Matrix3<S> {
        match self {
            Self::Constant(c) => mul_cm(c, m),
            Self::Varying(r) => mul_mm(r, m),
        }
    }
    /// R_A v.
    fn times_vector(&self, v: &Vector3<S>) -> Vector3<S> {
        match self {
            Self::Constant(c) => mul_cv(c, v),
            Self::Varying(r) => mul_mv(r, v),
        }
    }
    /// R_Aᵀ v.
    fn transpose_times(&self, v: &Vector3<S>) -> Vector3<S> {
        match self {
            Self::Constant(c) => mul_ctv(c, v),
            Self::Varying(r) => mul_tv(r, v),
        }
    }
    fn into_matrix(self) -> Matrix3<S> {
        match self {
            Self::Constant(c) => lift(c),
            Self::Varying(r) => r,
        }
    }
}

/// Computes every body's pose, velocity and acceleration for coordinates `q`, rates `qd` and accelerations
/// `qdd` (length nq each; rad or m, modal coordinates m). Results in `ws.bodies`. Performs no heap
/// allocation.
pub fn forward_kinematics<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
) {
    let nq = model.nq();
    assert!(
        q.len() == nq && qd.len() == nq && qdd.len() == nq,
        "q, qd, qdd must have length nq = {nq}"
    );
    for (bi, body) in model.bodies.iter().enumerate() {
        let Some(pi) = body.parent else {
            let st = &mut ws.bodies[bi];
            st.rotation_world = Matrix3::identity();
            st.position_world = Vector3::zeros();
            st.velocity = Vector3::zeros();
            st.angular_velocity = Vector3::zeros();
            st.acceleration = Vector3::zeros();
            st.angular_acceleration = Vector3::zeros();
            continue;
        };
        let (head, tail) = ws.bodies.split_at_mut(bi);
        let par = &head[pi];
        let st = &mut tail[0];
        // Mount frame A relative to the parent: position, rotation, and the absolute motion of the mount
        // frame (parent frame). A rigid mount's translation and rotation are constants, and it has no
        // relative motion.
        let (vp, wp, ap, wdp) = (
            &par.velocity,
            &par.angular_velocity,
            &par.acceleration,
            &par.angular_acceleration,
        );
        let (p_rel, r_a, v_a, w_a, a_a, wd_a) = match &body.mount {
            Mount::Rigid { translation } => {
                let wp_x_p = cross_vc(wp, translation);
                let v_a = vp + &wp_x_p;
                let a_a = ap + cross_vc(wdp, translation) + cross(wp, &wp_x_p);
                (
                    translation.map(S::from),
                    MountRotation::Constant(&body.mount_rotation),
                    v_a,
                    wp.clone(),
                    a_a,
                    wdp.clone(),
                )
            }
            Mount::Beam(sta) => {
                let ((nw, nv), o) = (sta.shapes(), sta.modal_offset);
                let g = beam_mount(sta, nw, &q[o..o + sta.modal_len()], st);
                let (dw, dv) = (&qd[o..o + nw], &qd[o + nw..o + nw + nv]);
                let (aw, av) = (&qdd[o..o + nw], &qdd[o + nw..o + nw + nv]);
                let (qw, qv) = (&q[o..o + nw], &q[o + nw..o + nw + nv]);
                let (phi_w, phi_v) = (sta.phi_w.as_slice(), sta.phi_v.as_slice());
                let (dphi_w, dphi_v) = (sta.dphi_w.as_slice(), sta.dphi_v.as_slice());
                let (s_w, s_v) = (&sta.slope_integral_w, &sta.slope_integral_v);
                // Rates of the deflection, slopes and foreshortening u(s) = −½(qᵀS_w q + pᵀS_v p).
                let (wd, vd) = (dot_c(phi_w, dw), dot_c(phi_v, dv));
                let (wdd, vdd) = (dot_c(phi_w, aw), dot_c(phi_v, av));
                let (ald, bed, aldd, bedd) =
                    angle_rates(sta, dphi_w, dphi_v, (qw, qv), (dw, dv), (aw, av));
                let ud = -(quad(s_w, qw, dw) + quad(s_v, qv, dv));
                let udd = -(quad(s_w, qw, aw)
                    + quad(s_w, dw, dw)
                    + quad(s_v, qv, av)
                    + quad(s_v, dv, dv));
                // ω_ψ = α̇ e_z + β̇ R_z(α)e_y, and its rate.
                let e2d = Vector3::new(-g.e2[1].clone(), g.e2[0].clone(), S::zero());
                let mut w_psi = cscale(&Vector3::z(), &ald) + &g.e2 * bed.clone();
                let mut wd_psi = cscale(&Vector3::z(), &aldd) + &g.e2 * bedd + e2d * (bed * &ald);
                let n = sta.modal_len();
                if let Some((thd, thdd)) =
                    section_turn_rates(sta, (nw, nv), &q[o..o + n], &qd[o..o + n], &qdd[o..o + n])
                {
                    // The section turns about e3 at θ̇ (the twist, the frame's turn); e3 itself turns
                    // with the bending rate ω_ψ.
                    let e3d = cross(&w_psi, &g.e3);
                    w_psi += &g.e3 * thd.clone();
                    wd_psi += &g.e3 * thdd + e3d * thd;
                }
                let w_x_dd = cross(&w_psi, &g.offset);
                let pd_rel = Vector3::new(ud, wd, vd) + &w_x_dd;
                let pdd_rel = Vector3::new(udd, wdd, vdd)
                    + cross(&wd_psi, &g.offset)
                    + cross(&w_psi, &w_x_dd);
                let r_a = mul_mm(&g.rotation, &lift::<S>(&body.mount_rotation));
                let (p_rel, w_rel, wd_rel) = (g.position, w_psi, wd_psi);
                let wp_x_p = cross(wp, &p_rel);
                let v_a = vp + &wp_x_p + &pd_rel;
                let w_a = wp + &w_rel;
                let a_a = ap
                    + cross(wdp, &p_rel)
                    + cross(wp, &wp_x_p)
                    + cross(wp, &pd_rel) * S::from(2.0)
                    + pdd_rel;
                let wd_a = wdp + wd_rel + cross(wp, &w_rel);
                (p_rel, MountRotation::Varying(r_a), v_a, w_a, a_a, wd_a)
            }
        };
        // The joint.
        let coord = body.coordinate;
        let (th, thd, thdd) = match coord {
            Some(i) => (q[i].clone(), qd[i].clone(), qdd[i].clone()),
            None => (S::zero(), S::zero(), S::zero()),
        };
        let axis = &body.axis;
        st.mount_parent = p_rel.clone();
        match body.motion {
            Motion::Revolute => {
                let r_pc = r_a.times(&axis_rotation(axis, &th));
                let w_in = mul_tv(&r_pc, &w_a);
                let ax_thd = cscale(axis, &thd);
                st.angular_acceleration =
                    mul_tv(&r_pc, &wd_a) + cscale(axis, &thdd) + cross(&w_in, &ax_thd);
                st.angular_velocity = w_in + ax_thd;
                st.velocity = mul_tv(&r_pc, &v_a);
                st.acceleration = mul_tv(&r_pc, &a_a);
                st.position_parent = p_rel;
                st.rotation_parent = r_pc;
            }
            Motion::Prismatic | Motion::Fixed => {
                let w_c = r_a.transpose_times(&w_a);
                let wd_c = r_a.transpose_times(&wd_a);
                let off = cscale(axis, &th);
                let offd = cscale(axis, &thd);
                let w_x_off = cross(&w_c, &off);
                st.velocity = r_a.transpose_times(&v_a) + &w_x_off + &offd;
                st.acceleration = r_a.transpose_times(&a_a)
                    + cross(&wd_c, &off)
                    + cross(&w_c, &w_x_off)
                    + cross(&w_c, &offd) * S::from(2.0)
                    + cscale(axis, &thdd);
                st.angular_velocity = w_c;
                st.angular_acceleration = wd_c;
                st.position_parent = p_rel + r_a.times_vector(&off);
                st.rotation_parent = r_a.into_matrix();
            }
        }
        st.position_world = &par.position_world + mul_mv(&par.rotation_world, &st.position_parent);
        st.rotation_world = mul_mm(&par.rotation_world, &st.rotation_parent);
    }
}
