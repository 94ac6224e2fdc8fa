//! The link as a component under arbitrary 3-D base motion (docs/model.md §6): the modal equations of one
//! link whose base frame (3) moves with any angular velocity ω, angular acceleration ω̇ and translational
//! acceleration a_O, the last passed in as the fictive gravity g − a_O. This is the component the chain's
//! recursion calls; for ω = θ̇_b n, ω̇ = θ̈_b n it is exactly the modal rows of [`crate::HubLink`] (but for
//! the payload's third-order angles under the nonlinear curvature, J_p∇g θ̈ of docs/model.md §2.8: here a
//! payload keeps the first-order angle; a chain carries its payloads as child bodies).
//!
//! Galerkin projection of the generalised PDEs (`docs/model.md` §6), with M_t = ∫mφφᵀ, c_t = ∫m(h+x)φ,
//! e = ∫mφ, K_N = F_x S + (ω₂² + ω₃²)K_c + g_x K_m, each plane with its own shapes (M_t^wv = ∫mφ_wφ_vᵀ is
//! n_w × n_v, M_t^vw its transpose; the other matrices and vectors are the row plane's own):
//!
//! ```text
//! M_qq q̈ − 2ω₁M_t ṗ + D_w q̇ + [K_w + K_N − (ω₁² + ω₃²)M_t]q + (ω₂ω₃ − ω̇₁)M_t p
//!        = e g_y − (ω̇₃ + ω₁ω₂)c_t − J_pφ'(L)ω̇₃ + F_yφ(L) + M_zφ'(L)
//! M_qq p̈ + 2ω₁M_t q̇ + D_v ṗ + [K_v + K_N − (ω₁² + ω₂²)M_t]p + (ω₂ω₃ + ω̇₁)M_t q
//!        = e g_z + (ω̇₂ − ω₁ω₃)c_t + J_pφ'(L)ω̇₂ + F_zφ(L) − M_yφ'(L)
//! ```
//!
//! The skew 2ω₁ terms are the gyroscopic coupling of spin about the link axis, −ω₁² its softening, and
//! F_x the axial tip force in the stiffening.
//!
//! **Payload rotary inertia** (diag(J_x, J_p, J_p), axisymmetric about the link axis). The tip section is
//! rotated by Exp(ψ), ψ = [0, −v'(L), w'(L)] (torsion-free), so its angular velocity is
//! Ω = Exp(ψ)ᵀω + J_r(ψ)ψ̇; to second order in the deflection its kinetic energy is
//!
//! ```text
//! T_p = ½J_p(|ω|² + 2ω·ψ̇ + |ψ̇|²) + ½(2J_p − J_x)ω₁(w'v̇' − v'ẇ')
//!     + ½(J_x − J_p)[(ω₁ + ω₂w' + ω₃v')² − ω₁²(w'² + v'²)]        (w', v' at x = L)
//! ```
//!
//! whose Lagrange terms are added to the rows above (the J_p φ'(L) ω̇ terms are its first part).
//!
//! **Twist and offset tip body** (`docs/model.md` §9). A twisting link has the coordinates [q; p; r] and
//! the twist rows M_t r̈ + D_t ṙ + K_t r = M_x χ(L); an offset tip body or the twist adds the Lagrange terms
//! of the coupling form (the sections' polar inertia, the tip body's first moment and parallel-axis inertia,
//! its turning with the twist) to every row, and the modal mass matrix is then the full coupled one.

use crate::constants::PlaneConstants;
use crate::coupling::{SectionProducts, add_section_rows, form_section_products};
use crate::kernels::{block_mul_into, block_mul_transpose_into};
use crate::link::FlexibleLink;
use crate::scalar::Scalar;
use nalgebra::{DVector, Vector3};

/// Motion of the link's base frame (3), expressed in frame (3).
#[derive(Debug, Clone, PartialEq)]
pub struct BaseMotion<S> {
    /// Angular velocity ω = [ω₁, ω₂, ω₃] (rad/s); ω₁ is the spin about the link axis x₃.
    pub angular_velocity: Vector3<S>,
    /// Angular acceleration ω̇ (rad/s²).
    pub angular_acceleration: Vector3<S>,
    /// Fictive gravity g − a_O (m/s²): true gravity minus the acceleration of the frame origin O.
    pub gravity: Vector3<S>,
}

/// Loads applied at the tip, in the undeformed frame (3) (not following the deformed tip).
#[derive(Debug, Clone, PartialEq)]
pub struct TipLoad<S> {
    /// Force [F_x, F_y, F_z] (N).
    pub force: Vector3<S>,
    /// Moment [M_x, M_y, M_z] (N·m), right-handed; M_x twists a twisting link (and does no work on a
    /// torsion-free one).
    pub moment: Vector3<S>,
}

impl<S: Scalar> TipLoad<S> {
    /// No load.
    pub fn zero() -> Self {
        Self {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        }
    }
}

/// Scratch for the modal equations of one [`FlexibleLink`]; sized from the link, reused, no allocation after
/// [`Self::new`].
#[derive(Debug, Clone)]
pub struct ModalWorkspace<S> {
    tmp_w: Vec<S>,
    tmp_v: Vec<S>,
    /// The pair products of the curvature's fourth-order energy (empty without it).
    pairs: Vec<S>,
    /// Scratch of the twist's turn of the principal axes (empty without it).
    twist_bending: Vec<S>,
    /// The sections' row products of the last state (empty without twist), which
    /// [`crate::polar_momentum`] reads.
    pub(crate) sections: SectionProducts<S>,
    /// The modal bias h of M[q̈; p̈; r̈] + h = 0, length n_w + n_v + n_t (N, N·m).
    pub bias: DVector<S>,
    /// The modal accelerations [q̈; p̈; r̈] of the last forward dynamics (m/s², rad/s²).
    pub acceleration: DVector<S>,
}

impl<S: Scalar> ModalWorkspace<S> {
    /// Allocates the workspace for `link`.
    pub fn new(link: &FlexibleLink) -> Self {
        let (nw, nv, n) = (link.modes_w(), link.modes_v(), link.modal_coordinates());
        Self {
            tmp_w: vec![S::zero(); nw],
            tmp_v: vec![S::zero(); nv],
            pairs: vec![S::zero(); link.curvature().map_or(0, |c| c.scratch_len())],
            twist_bending: vec![S::zero(); link.twist_bending().map_or(0, |c| c.scratch_len())],
            sections: SectionProducts::new(link),
            bias: DVector::from_element(n, S::zero()),
            acceleration: DVector::from_element(n, S::zero()),
        }
    }
}

/// The modal bias h(η, η̇; base, tip) of M η̈ + h = 0 under the given base motion (module docs).
/// `qp` = η = [q; p; r] and `qpd` = [q̇; ṗ; ṙ] (m, m/s; rad, rad/s), length n_w + n_v + n_t
/// ([`FlexibleLink::modal_coordinates`]). The result is left in `ws.bias`, and for a twisting link the
/// sections' products of this state, which [`crate::polar_momentum`] reads. Performs no heap allocation.
pub fn modal_bias_forces<'w, S: Scalar>(
    link: &FlexibleLink,
    ws: &'w mut ModalWorkspace<S>,
    base: &BaseMotion<S>,
    qp: &[S],
    qpd: &[S],
    tip: &TipLoad<S>,
) -> &'w DVector<S> {
    let (nw, nv, n) = (link.modes_w(), link.modes_v(), link.modal_coordinates());
    assert_eq!(
        qp.len(),
        n,
        "`qp` has length {}, the link has n_w + n_v + n_t = {}",
        qp.len(),
        n
    );
    assert_eq!(
        qpd.len(),
        n,
        "`qpd` has length {}, the link has n_w + n_v + n_t = {}",
        qpd.len(),
        n
    );
    let k = link.constants();
    let (kw, kv) = (&k.w, &k.v);
    let (q, p) = (&qp[..nw], &qp[nw..nw + nv]);
    let (qd, pd) = (&qpd[..nw], &qpd[nw..nw + nv]);
    let [o1, o2, o3] = [
        &base.angular_velocity[0],
        &base.angular_velocity[1],
        &base.angular_velocity[2],
    ];
    let [do1, do2, do3] = [
        &base.angular_acceleration[0],
        &base.angular_acceleration[1],
        &base.angular_acceleration[2],
    ];
    let [gx, gy, gz] = [&base.gravity[0], &base.gravity[1], &base.gravity[2]];
    let (f, m) = (&tip.force, &tip.moment);
    let (o1s, o2s, o3s) = (o1.clone() * o1, o2.clone() * o2, o3.clone() * o3);
    let spin_tension = o2s.clone() + &o3s; // ω₂² + ω₃², the centrifugal tension factor of N(x)
    let o23 = o2.clone() * o3;
    let (ct_w, ct_v) = (
        kw.hub_coupling_translational.as_slice(),
        kv.hub_coupling_translational.as_slice(),
    );
    let (e_w, e_v) = (
        kw.gravity_coupling.as_slice(),
        kv.gravity_coupling.as_slice(),
    );
    let (phi_w, phi_v) = (kw.tip_value.as_slice(), kv.tip_value.as_slice());
    let (dphi_w, dphi_v) = (kw.tip_slope.as_slice(), kv.tip_slope.as_slice());
    let jp = link.params().payload.inertia;
    let mt_wv = &k.mass_translational_wv;

    // Payload rotary-inertia terms (module docs): tip slopes and their rates.
    let jx = link.params().payload.axial_inertia;
    let (ws_l, vs_l) = (
        crate::kernels::dot_const(dphi_w, q),
        crate::kernels::dot_const(dphi_v, p),
    );
    let (wsd_l, vsd_l) = (
        crate::kernels::dot_const(dphi_w, qd),
        crate::kernels::dot_const(dphi_v, pd),
    );
    let g1 = o1.clone() * (0.5 * (2.0 * jp - jx));
    let g1_dot = do1.clone() * (0.5 * (2.0 * jp - jx));
    let spin_x = o1.clone() + o2.clone() * &ws_l + o3.clone() * &vs_l;
    let dj = jx - jp;
    let tip_w = -(g1.clone() * &vsd_l * 2.0)
        - g1_dot.clone() * &vs_l
        - (spin_x.clone() * o2 - o1s.clone() * &ws_l) * dj;
    let tip_v = g1 * &wsd_l * 2.0 + g1_dot * &ws_l - (spin_x * o3 - o1s.clone() * &vs_l) * dj;

    let (hw, rest) = ws.bias.as_mut_slice().split_at_mut(nw);
    let (hv, _) = rest.split_at_mut(nv);
    // w rows.
    block_mul_into(&kw.stiffness, 0, 0, q, hw);
    block_mul_into(mt_wv, 0, 0, pd, &mut ws.tmp_w); // M_t^wv ṗ
    let c_gyro_w = o1.clone() * -2.0;
    for i in 0..nw {
        hw[i] += c_gyro_w.clone() * &ws.tmp_w[i] + qd[i].clone() * link.damping_w()[i];
    }
    axial_and_spin_terms(
        kw,
        q,
        hw,
        &mut ws.tmp_w,
        &f[0],
        &spin_tension,
        gx,
        &(o1s.clone() + &o3s),
    );
    block_mul_into(mt_wv, 0, 0, p, &mut ws.tmp_w); // M_t^wv p
    let c_wp = o23.clone() - do1;
    let drive_w = do3.clone() + o1.clone() * o2;
    for i in 0..nw {
        hw[i] += c_wp.clone() * &ws.tmp_w[i] - gy.clone() * e_w[i]
            + drive_w.clone() * ct_w[i]
            + do3.clone() * (jp * dphi_w[i])
            - f[1].clone() * phi_w[i]
            - m[2].clone() * dphi_w[i]
            + tip_w.clone() * dphi_w[i];
    }
    // v rows.
    block_mul_into(&kv.stiffness, 0, 0, p, hv);
    block_mul_transpose_into(mt_wv, qd, &mut ws.tmp_v); // M_t^vw q̇
    let c_gyro_v = o1.clone() * 2.0;
    for i in 0..nv {
        hv[i] += c_gyro_v.clone() * &ws.tmp_v[i] + pd[i].clone() * link.damping_v()[i];
    }
    axial_and_spin_terms(
        kv,
        p,
        hv,
        &mut ws.tmp_v,
        &f[0],
        &spin_tension,
        gx,
        &(o1s + &o2s),
    );
    block_mul_transpose_into(mt_wv, q, &mut ws.tmp_v); // M_t^vw q
    let c_vq = o23 + do1;
    let drive_v = do2.clone() - o1.clone() * o3;
    for i in 0..nv {
        hv[i] += c_vq.clone() * &ws.tmp_v[i]
            - gz.clone() * e_v[i]
            - drive_v.clone() * ct_v[i]
            - do2.clone() * (jp * dphi_v[i])
            - f[2].clone() * phi_v[i]
            + m[1].clone() * dphi_v[i]
            + tip_v.clone() * dphi_v[i];
    }
    if let Some(c) = link.curvature() {
        // The curvature's fourth-order strain energy on the bending rows, ∂V₄/∂η (docs/model.md §2.8).
        c.add_gradient(
            &qp[..nw + nv],
            &mut ws.pairs,
            &mut ws.bias.as_mut_slice()[..nw + nv],
        );
    }
    if let Some(form) = link.coupling() {
        if let Some((t, matrices)) = link.sections() {
            let ht = &mut ws.bias.as_mut_slice()[nw + nv..];
            twist_rows(link, &qp[nw + nv..], &qpd[nw + nv..], &m[0], ht);
            // The sections' polar inertia (docs/model.md §9.2), each product formed once.
            form_section_products(link, matrices, qp, qpd, &mut ws.sections);
            add_section_rows(
                link,
                t,
                &ws.sections,
                &base.angular_velocity,
                &base.angular_acceleration,
                ws.bias.as_mut_slice(),
            );
        }
        // The tip body's terms.
        form.add_rows(
            &base.angular_velocity,
            &base.angular_acceleration,
            &base.gravity,
            qp,
            qpd,
            ws.bias.as_mut_slice(),
        );
    }
    if let Some(c) = link.twist_bending() {
        // The twist's turn of the principal axes in the bending energy, ∂V_tb/∂η (docs/model.md §2.8).
        c.add_gradient(qp, &mut ws.twist_bending, ws.bias.as_mut_slice());
    }
    &ws.bias
}

/// The twist's own rows: h_t = K_t r + D_t ṙ − M_x χ(L) (`docs/model.md` §9).
pub(crate) fn twist_rows<S: Scalar>(link: &FlexibleLink, r: &[S], rd: &[S], mx: &S, ht: &mut [S]) {
    let Some(t) = link.twist_constants() else {
        return;
    };
    block_mul_into(&t.stiffness, 0, 0, r, ht);
    let d = link.damping_t();
    for k in 0..ht.len() {
        ht[k] += rd[k].clone() * d[k] - mx.clone() * t.tip_value[k];
    }
}

/// h += [F_x S + (ω₂² + ω₃²)K_c + g_x K_m − softening·M_t] x for one plane.
#[allow(clippy::too_many_arguments)]
fn axial_and_spin_terms<S: Scalar>(
    k: &PlaneConstants,
    x: &[S],
    h: &mut [S],
    tmp: &mut [S],
    fx: &S,
    tension: &S,
    gx: &S,
    softening: &S,
) {
    let terms: [(&nalgebra::DMatrix<f64>, &S, f64); 4] = [
        (&k.slope, fx, 1.0),
        (&k.centrifugal_stiffness, tension, 1.0),
        (&k.axial_gravity_stiffness, gx, 1.0),
        (&k.mass_translational, softening, -1.0),
    ];
    for (mat, factor, sign) in terms {
        block_mul_into(mat, 0, 0, x, tmp);
        for (hi, ti) in h.iter_mut().zip(tmp.iter()) {
            *hi += factor.clone() * ti * sign;
        }
    }
}

/// The modal accelerations η̈ = −M⁻¹h under the given base motion (M, per plane or the coupled one,
/// inverted once at build time). The result is left in `ws.acceleration`. Performs no heap allocation.
pub fn modal_forward_dynamics<'w, S: Scalar>(
    link: &FlexibleLink,
    ws: &'w mut ModalWorkspace<S>,
    base: &BaseMotion<S>,
    qp: &[S],
    qpd: &[S],
    tip: &TipLoad<S>,
) -> &'w DVector<S> {
    modal_bias_forces(link, ws, base, qp, qpd, tip);
    if let Some(inv) = link.inv_coupled_mass() {
        block_mul_into(
            inv,
            0,
            0,
            ws.bias.as_slice(),
            ws.acceleration.as_mut_slice(),
        );
        for a in ws.acceleration.iter_mut() {
            *a = -a.clone();
        }
        return &ws.acceleration;
    }
    let nw = link.modes_w();
    let (hw, hv) = ws.bias.as_slice().split_at(nw);
    let (aw, av) = ws.acceleration.as_mut_slice().split_at_mut(nw);
    block_mul_into(link.inv_mass_w(), 0, 0, hw, aw);
    block_mul_into(link.inv_mass_v(), 0, 0, hv, av);
    for a in ws.acceleration.iter_mut() {
        *a = -a.clone();
    }
    &ws.acceleration
}
