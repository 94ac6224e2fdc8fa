//! Inverse dynamics of a chain of flexible links: a recursive Newton-Euler scheme (Boyer & Khalil 1998)
//! written so that it is *exactly* the Lagrange equations of the chain's kinetic energy T = Σ T_b.
//!
//! * Rigid body b: T_b = ½m|v + ω×c|² + ½ωᵀI_cω.
//! * Flexible body b (beam from its frame origin along +x, modal coordinates η = [q; p], and [q; p; r] for a
//!   twisting beam): T_b is the beam's kinetic energy ½∫m|v + ω×r + ṙ|² truncated at second order in the
//!   deflection, r = [x + u, w, v] (docs/model.md §2, §6), plus, for a twisting beam, the sections' spin
//!   energy ½ρI_p∫Ω_x² (§9.2), whose inertia I_pol and relative momentum h_pol add to I_O and h_rel below
//!   ([`flexlink::polar_momentum`]) and whose modal terms are in flexlink's rows, with the coupled modal mass. Its momentum P = ∂T/∂v = m v + ω×R_m + Ṙ_m and angular momentum about the origin
//!   H = ∂T/∂ω = R_m×v + I_O(η)ω + h_rel(η, η̇) use the same truncation:
//!   R_m = ∫m r = [∫m x − ½(qᵀK_m q + pᵀK_m p), eᵀq, eᵀp],
//!   I_O = ∫m(|r|²𝟙 − rrᵀ) = [[qᵀM_t q + pᵀM_t p, −cᵀq, −cᵀp], [·, J_0 − qᵀK_c q − pᵀK_c p + pᵀM_t p, −qᵀM_t p],
//!   [·, ·, J_0 − qᵀK_c q − pᵀK_c p + qᵀM_t q]], h_rel = ∫m r×ṙ = [qᵀM_t ṗ − pᵀM_t q̇, −cᵀṗ, cᵀq̇].
//!   The wrench it needs from its parent is the Euler-Poincaré (Newton-Euler) wrench of that T:
//!   F = m(a − g) + ω̇×R_m + ω×(ω×R_m) + 2ω×Ṙ_m + R̈_m,
//!   M = R_m×(a − g) + I_Oω̇ + ω×(I_Oω) + İ_Oω + ḣ_rel + ω×h_rel;
//!   its modal rows are flexlink's [`flexlink::modal_bias_forces`] with the body's own ω, ω̇ and g − a.
//! * A child mounted on a beam adds (∂v_A/∂η̇)·F + (∂ω_A/∂η̇)·M to the beam's modal rows (its generalised
//!   force through the exact mount map), and the wrench transported to the parent's origin.
//!
//! Because every term derives from the same T and the partial velocities are the exact derivatives of the
//! same kinematic map, the mass matrix is symmetric and energy is conserved exactly (up to round-off).

use crate::algorithm::kinematics::forward_kinematics;
use crate::model::{ChainModel, Motion, Mount};
use crate::spatial::kernels::{
    cmul, cross, cross_cv, cross_vc, dot_c, mul_mv, mul_tvc, quad, scale_c,
};
use crate::workspace::ChainWorkspace;
use flexlink::{BaseMotion, Scalar, TipLoad, modal_bias_forces, polar_momentum};
use nalgebra::{DVector, Matrix3, Vector3};

/// The generalised forces τ(q, q̇, q̈) = M(q)q̈ + h(q, q̇), with gravity (the model's) when `with_gravity`.
/// τ holds joint torques or forces (N·m, N) and modal forces (N); the result is left in `ws.tau`. Includes
/// modal damping, elastic forces, viscous joint friction and reflected rotor inertia. Performs no heap
/// allocation for fixed-size scalars.
pub(crate) fn rnea<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    with_gravity: bool,
) {
    forward_kinematics(model, ws, q, qd, qdd);
    let g_world = if with_gravity {
        model.gravity
    } else {
        Vector3::zeros()
    };
    // Own wrenches and modal rows.
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &mut ws.bodies[bi];
        let g = mul_tvc(&st.rotation_world, &g_world);
        let (w, wd) = (&st.angular_velocity, &st.angular_acceleration);
        let a_g = &st.acceleration - &g;
        // Rigid part.
        let mc = &body.first_moment;
        let mut force = scale_c(&a_g, body.mass) + cross_vc(wd, mc) + cross(w, &cross_vc(w, mc));
        let iw = cmul(&body.inertia, w);
        let mut moment = cross_cv(mc, &a_g) + cmul(&body.inertia, wd) + cross(w, &iw);
        if let Some(f) = &body.flexible {
            let k = f.constants();
            let (nw, nv, n) = (f.modes_w(), f.modes_v(), f.modal_coordinates());
            let o = body.modal_offset;
            let (qw, qv) = (&q[o..o + nw], &q[o + nw..o + nw + nv]);
            let (dw, dv) = (&qd[o..o + nw], &qd[o + nw..o + nw + nv]);
            let (aw, av) = (&qdd[o..o + nw], &qdd[o + nw..o + nw + nv]);
            let (e_w, e_v) = (
                k.w.gravity_coupling.as_slice(),
                k.v.gravity_coupling.as_slice(),
            );
            let (c_w, c_v) = (
                k.w.hub_coupling_translational.as_slice(),
                k.v.hub_coupling_translational.as_slice(),
            );
            let (km_w, km_v) = (&k.w.axial_gravity_stiffness, &k.v.axial_gravity_stiffness);
            let (kc_w, kc_v) = (&k.w.centrifugal_stiffness, &k.v.centrifugal_stiffness);
            let (mt_w, mt_v, mt_wv) = (
                &k.w.mass_translational,
                &k.v.mass_translational,
                &k.mass_translational_wv,
            );
            // R_m, I_O and their rates.
            let (rm, mut io) = beam_inertia(k, qw, qv);
            let rmd = Vector3::new(
                -(quad(km_w, qw, dw) + quad(km_v, qv, dv)),
                dot_c(e_w, dw),
                dot_c(e_v, dv),
            );
            let rmdd = Vector3::new(
                -(quad(km_w, qw, aw)
                    + quad(km_w, dw, dw)
                    + quad(km_v, qv, av)
                    + quad(km_v, dv, dv)),
                dot_c(e_w, aw),
                dot_c(e_v, av),
            );
            force += scale_c(&a_g, k.mass)
                + cross(wd, &rm)
                + cross(w, &cross(w, &rm))
                + scale_c(&cross(w, &rmd), 2.0)
                + rmdd;
            // İ_O, h_rel, ḣ_rel.
            let (mqqd, mppd) = (quad(mt_w, qw, dw) * 2.0, quad(mt_v, qv, dv) * 2.0);
            let kccd = (quad(kc_w, qw, dw) + quad(kc_v, qv, dv)) * 2.0;
            let mqpd = quad(mt_wv, dw, qv) + quad(mt_wv, qw, dv);
            let (cqd, cpd) = (dot_c(c_w, dw), dot_c(c_v, dv));
            let mut iod = sym3(
                mqqd.clone() + &mppd,
                -cqd.clone(),
                -cpd.clone(),
                -kccd.clone() + &mppd,
                -mqpd,
                -kccd + mqqd,
            );
            let mut h_rel = Vector3::new(quad(mt_wv, qw, dv) - quad(mt_wv, dw, qv), -cpd, cqd);
            let mut hd_rel = Vector3::new(
                quad(mt_wv, qw, av) - quad(mt_wv, aw, qv),
                -dot_c(c_v, av),
                dot_c(c_w, aw),
            );
            // Modal rows: M_qq η̈ + h(ω, ω̇, g − a), the body's own base motion. A twisting beam forms
            // them first: the sections' polar momentum, which its wrench takes, is formed from the
            // products its rows form.
            let (eta, eta_d) = (&q[o..o + n], &qd[o..o + n]);
            let twist = f.modes_t() > 0;
            if twist {
                let mws = ws.modal[bi]
                    .as_mut()
                    .expect("flexible bodies have a modal workspace");
                let base = BaseMotion {
                    angular_velocity: w.clone(),
                    angular_acceleration: wd.clone(),
                    gravity: -a_g.clone(),
                };
                modal_bias_forces(f, mws, &base, eta, eta_d, &TipLoad::zero());
                // The sections' polar inertia turning with the twisted, tilted sections (§9.2).
                let pm = polar_momentum(f, mws, eta, eta_d, &qdd[o..o + n]);
                // Kept for the mass matrix of this pose.
                ws.polar_inertia[bi] = pm.inertia;
                io += &ws.polar_inertia[bi];
                iod += pm.inertia_rate;
                h_rel += pm.relative;
                hd_rel += pm.relative_rate;
            }
            let iow = mul_mv(&io, w);
            moment += cross(&rm, &a_g)
                + mul_mv(&io, wd)
                + cross(w, &iow)
                + mul_mv(&iod, w)
                + hd_rel
                + cross(w, &h_rel);
            let mws = ws.modal[bi]
                .as_mut()
                .expect("flexible bodies have a modal workspace");
            if !twist {
                let base = BaseMotion {
                    angular_velocity: w.clone(),
                    angular_acceleration: wd.clone(),
                    gravity: -a_g,
                };
                modal_bias_forces(f, mws, &base, eta, eta_d, &TipLoad::zero());
            }
            let h = &mws.bias;
            if let Some(mc) = f.coupled_modal_mass_entries() {
                // The twist couples the fields' modal mass (§9.5): one full block, of which the
                // nonzero entries, row after row.
                let mut entries = mc.iter().peekable();
                for i in 0..n {
                    let mut r = h[i].clone();
                    while let Some(&(_, j, m)) = entries.next_if(|e| e.0 == i) {
                        r.add_scaled(&qdd[o + j], m);
                    }
                    ws.tau[o + i] = r;
                }
                st.force = force;
                st.moment = moment;
                continue;
            }
            let (mq_w, mq_v) = (&k.w.modal_mass, &k.v.modal_mass);
            for i in 0..nw {
                let mut r = h[i].clone();
                for (j, a) in aw.iter().enumerate() {
                    r.add_scaled(a, mq_w[(i, j)]);
                }
                ws.tau[o + i] = r;
            }
            for i in 0..nv {
                let mut r = h[nw + i].clone();
                for (j, a) in av.iter().enumerate() {
                    r.add_scaled(a, mq_v[(i, j)]);
                }
                ws.tau[o + nw + i] = r;
            }
        }
        st.force = force;
        st.moment = moment;
    }
    // Backward pass: joint forces, beam-mount generalised forces, wrench transport to the parent.
    for bi in (1..model.bodies.len()).rev() {
        let body = &model.bodies[bi];
        let Some(pi) = body.parent else { continue };
        let (head, tail) = ws.bodies.split_at_mut(bi);
        let st = &tail[0];
        if let Some(i) = body.coordinate {
            let along = match body.motion {
                Motion::Revolute => &st.moment,
                _ => &st.force,
            };
            let mut t = along.dot(&body.axis.map(S::from));
            t.add_scaled(&qdd[i], body.rotor_inertia);
            t.add_scaled(&qd[i], body.viscous_friction);
            ws.tau[i] = t;
        }
        let f_par = mul_mv(&st.rotation_parent, &st.force);
        let m_par_origin = mul_mv(&st.rotation_parent, &st.moment);
        if let Mount::Beam(sta) = &body.mount {
            let o = sta.modal_offset;
            // Moment about the mount frame's origin A (a prismatic joint's offset is a lever arm).
            let m_a = &m_par_origin + cross(&(&st.position_parent - &st.mount_parent), &f_par);
            for j in 0..sta.modal_len() {
                ws.tau[o + j] += f_par.dot(&st.mount_velocity_partials[j])
                    + m_a.dot(&st.mount_angular_partials[j]);
            }
        }
        let m_about_parent = m_par_origin + cross(&st.position_parent, &f_par);
        let par = &mut head[pi];
        par.force += f_par;
        par.moment += m_about_parent;
    }
}

/// The beam's first moment R_m = ∫m r and inertia I_O = ∫m(|r|²𝟙 − rrᵀ) about its frame's origin, to second
/// order in the modal coordinates `qw`, `qv` (module docs; kg·m, kg·m²).
pub(crate) fn beam_inertia<S: Scalar>(
    k: &flexlink::ModalConstants,
    qw: &[S],
    qv: &[S],
) -> (Vector3<S>, Matrix3<S>) {
    let (w, v) = (&k.w, &k.v);
    let rm = Vector3::new(
        -(quad(&w.axial_gravity_stiffness, qw, qw) + quad(&v.axial_gravity_stiffness, qv, qv))
            * 0.5
            + k.first_moment,
        dot_c(w.gravity_coupling.as_slice(), qw),
        dot_c(v.gravity_coupling.as_slice(), qv),
    );
    let (mqq, mpp, mqp) = (
        quad(&w.mass_translational, qw, qw),
        quad(&v.mass_translational, qv, qv),
        quad(&k.mass_translational_wv, qw, qv),
    );
    let kcc = quad(&w.centrifugal_stiffness, qw, qw) + quad(&v.centrifugal_stiffness, qv, qv);
    let (cq, cp) = (
        dot_c(w.hub_coupling_translational.as_slice(), qw),
        dot_c(v.hub_coupling_translational.as_slice(), qv),
    );
    let j0 = S::from(k.j0);
    let io = sym3(
        mqq.clone() + &mpp,
        -cq,
        -cp,
        j0.clone() - &kcc + &mpp,
        -mqp,
        j0 - kcc + mqq,
    );
    (rm, io)
}

fn sym3<S: Scalar>(xx: S, xy: S, xz: S, yy: S, yz: S, zz: S) -> Matrix3<S> {
    Matrix3::new(xx, xy.clone(), xz.clone(), xy, yy, yz.clone(), xz, yz, zz)
}

/// Inverse dynamics: the generalised forces τ = M(q)q̈ + h(q, q̇) that produce `qdd` (joint torques or forces
/// in N·m or N, modal forces in N, in the model's coordinate order), with the model's gravity. The result is
/// left in `ws.tau`. Performs no heap allocation for fixed-size scalars.
pub fn inverse_dynamics<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
) -> &'w DVector<S> {
    rnea(model, ws, q, qd, qdd, true);
    &ws.tau
}
