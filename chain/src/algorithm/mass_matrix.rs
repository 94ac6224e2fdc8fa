//! The joint-space mass matrix M(q) of a chain by a composite-inertia recursion for flexible trees, and the
//! bias vector h(q, q̇).
//!
//! # The composite-inertia algorithm for flexible trees
//!
//! This is Featherstone's composite-rigid-body algorithm (Rigid Body Dynamics Algorithms, 2008, ch. 6)
//! extended to bodies with modal coordinates (docs/model.md §6). It is position-level only: it reads the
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
//! I_b). A twisting beam (η = [q; p; r]) adds its sections' polar inertia I_pol to I_O and ∂h_pol/∂η̇ to H
//! (docs/model.md §9.6: ρI_p(S_wv p)_j on a w column, ρI_p[∫χ_k, (C_wᵀq)_k, (C_vᵀp)_k] on a twist column,
//! whose E is zero), and M_ηη is its coupled modal mass. This is exactly what inverse dynamics implies at zero velocity and gravity: its wrench is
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
//! different branches are zero, and M is filled by symmetry.
//!
//! **In root coordinates.** The code does all of this in the root frame at the root origin (spatial algebra
//! is coordinate-free, so any one frame serves: Featherstone 2008, ch. 2): every I_b, [E_j; H_j], S_i and Ψ_{c,j} is
//! transformed once to the root (body → root: R = R_world, r = the body's origin in the root frame), so the
//! composites simply add, Ic_p = I_p + Σ_c Ic_c, a unit force needs no transport, and each M_ij is one
//! 6-vector product. The cost is one spatial transform per body and per mount partial plus O(nq·depth) dot
//! products, against nq + 1 full Newton-Euler passes for the columns τ(q, 0, e_i) − τ(q, 0, 0) before.
//! (An exact zero such as the rig's ∂M/∂θ_hub is then reproduced to round-off of |M|, not bit-exactly.)

use crate::algorithm::inverse_dynamics::{beam_inertia, rnea};
use crate::algorithm::kinematics::position_kinematics;
use crate::model::{Body, ChainModel, Motion, Mount};
use crate::spatial::SpatialInertia;
use crate::spatial::kernels::{cscale, lift};
use crate::spatial::wrench_to_outer;
use crate::workspace::ChainWorkspace;
use flexlink::{Scalar, polar_inertia, polar_rate_column};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The joint's motion subspace S = [linear; angular] in root coordinates (Plücker, at the root origin) for
/// a body with pose (`rot`, `pos`) in the root frame: [p × n; n] (revolute), [n; 0] (prismatic).
fn motion_subspace<S: Scalar>(
    body: &Body,
    rot: &Matrix3<S>,
    pos: &Vector3<S>,
) -> (Vector3<S>, Vector3<S>) {
    let axis = rot * cscale(&body.axis, &S::one());
    match body.motion {
        Motion::Revolute => (pos.cross(&axis), axis),
        Motion::Prismatic | Motion::Fixed => (axis, Vector3::zeros()),
    }
}

/// Sets M_ij = M_ji = `value`.
pub(crate) fn set_pair<S: Scalar>(mass: &mut DMatrix<S>, i: usize, j: usize, value: S) {
    mass[(j, i)] = value.clone();
    mass[(i, j)] = value;
}

/// A body's own spatial inertia about its origin, in its frame, at `q`: the rigid part plus, for a beam,
/// its mass and the beam_inertia terms. A beam also writes its modal mass block M_ηη into `mass` and hands
/// each modal coordinate j's unit-acceleration wrench [E_j; H_j] (its frame, at its origin) to
/// `column(j, f, n)`, with j the coordinate index; a twisting beam adds its sections' polar inertia
/// `polar` (I_pol at `q`, [`store_polar_inertias`]). Shared by both composite-inertia recursions, so the
/// root-frame and body-frame mass matrices start from the same body blocks. Always inlined: as a call it
/// made the rig's mass matrix about 20 % slower (criterion, side by side).
#[inline(always)]
pub(crate) fn own_inertia<S: Scalar>(
    body: &Body,
    q: &[S],
    polar: &Matrix3<S>,
    mass: &mut DMatrix<S>,
    mut column: impl FnMut(usize, Vector3<S>, Vector3<S>),
) -> SpatialInertia<S> {
    let mut own = SpatialInertia {
        mass: S::from(body.mass),
        first_moment: body.first_moment.map(S::from),
        inertia: lift(&body.inertia),
    };
    let Some(fl) = &body.flexible else {
        return own;
    };
    let k = fl.constants();
    let (nw, nv, n) = (fl.modes_w(), fl.modes_v(), fl.modal_coordinates());
    let o = body.modal_offset;
    let eta = &q[o..o + n];
    let (qw, qv) = (&eta[..nw], &eta[nw..nw + nv]);
    let (rm, io) = beam_inertia(k, qw, qv);
    own.mass += S::from(k.mass);
    own.first_moment += rm;
    own.inertia += io;
    // A twisting beam's sections add their polar inertia I_pol to I_O and ∂h_pol/∂η̇_j to H_j
    // (docs/model.md §9.2), and its modal mass is the coupled one (§9.5).
    let twist = fl.modes_t() > 0;
    if twist {
        own.inertia += polar;
    }
    for j in 0..n {
        let (e, h) = beam_column(k, qw, qv, j);
        // A v column's ∂h_pol/∂η̇_j is zero ([`polar_rate_column`]): a structural zero, skipped.
        if twist && !(nw..nw + nv).contains(&j) {
            column(o + j, e, h + polar_rate_column(fl, eta, j));
        } else {
            column(o + j, e, h);
        }
    }
    if let Some(mc) = fl.coupled_modal_mass_entries() {
        // The nonzero entries of the coupled modal mass; `mass` starts at zero.
        for &(i, j, m) in mc {
            mass[(o + i, o + j)] = S::from(m);
        }
    } else {
        for (b, m) in [(0, &k.w.modal_mass), (nw, &k.v.modal_mass)] {
            for j in 0..m.ncols() {
                for i in 0..m.nrows() {
                    mass[(o + b + i, o + b + j)] = S::from(m[(i, j)]);
                }
            }
        }
    }
    own
}

/// Modal coordinate j's unit-acceleration wrench [E_j; H_j] of the bending beam (module docs; its frame,
/// at its origin): a w column, a v column, or zero for a twist column (the sections have no first moment,
/// and their H part is [`polar_rate_column`]).
#[inline(always)]
fn beam_column<S: Scalar>(
    k: &flexlink::ModalConstants,
    qw: &[S],
    qv: &[S],
    j: usize,
) -> (Vector3<S>, Vector3<S>) {
    let (nw, nv) = (qw.len(), qv.len());
    let (pw, pv) = (&k.w, &k.v);
    let mt = &k.mass_translational_wv;
    let z = S::zero;
    if j < nw {
        let (mut kq, mut mp) = (S::zero(), S::zero());
        for (i, x) in qw.iter().enumerate() {
            kq.add_scaled(x, pw.axial_gravity_stiffness[(i, j)]);
        }
        for (i, x) in qv.iter().enumerate() {
            mp.add_scaled(x, mt[(j, i)]);
        }
        (
            Vector3::new(-kq, S::from(pw.gravity_coupling[j]), z()),
            Vector3::new(-mp, z(), S::from(pw.hub_coupling_translational[j])),
        )
    } else if j < nw + nv {
        let j = j - nw;
        let (mut kp, mut mqw) = (S::zero(), S::zero());
        for (i, x) in qv.iter().enumerate() {
            kp.add_scaled(x, pv.axial_gravity_stiffness[(i, j)]);
        }
        for (i, x) in qw.iter().enumerate() {
            mqw.add_scaled(x, mt[(i, j)]);
        }
        (
            Vector3::new(-kp, z(), S::from(pv.gravity_coupling[j])),
            Vector3::new(mqw, S::from(-pv.hub_coupling_translational[j]), z()),
        )
    } else {
        (Vector3::zeros(), Vector3::zeros())
    }
}

/// Every twisting beam's sections' polar inertia I_pol at `q` into `ws.polar_inertia`, for a mass matrix
/// that follows no Newton-Euler pass at `q` (which leaves them there). No heap allocation.
pub(crate) fn store_polar_inertias<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
) {
    for (bi, body) in model.bodies.iter().enumerate() {
        if let Some(fl) = body.flexible.as_ref().filter(|fl| fl.modes_t() > 0) {
            let o = body.modal_offset;
            ws.polar_inertia[bi] = polar_inertia(fl, &q[o..o + fl.modal_coordinates()]);
        }
    }
}

/// M(q) from the poses and mount partials already in `ws.bodies` and the polar inertias in
/// `ws.polar_inertia` for these `q` (by a Newton-Euler pass, or by [`position_kinematics`] and
/// [`store_polar_inertias`]): the composite-inertia recursion of the module docs, in root coordinates. The
/// result is left in `ws.mass`. No heap allocation.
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
        subspace_linear,
        subspace_angular,
        mount_twist_linear,
        mount_twist_angular,
        polar_inertia,
        ..
    } = ws;
    mass.as_mut_slice().fill(S::zero());
    // Own inertias I_b, the columns [E_j; H_j] and the blocks M_ηη; motion subspaces and mount twists;
    // all in root coordinates.
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &bodies[bi];
        let (rot, pos) = (&st.rotation_world, &st.position_world);
        if let Some(i) = body.coordinate {
            (subspace_linear[i], subspace_angular[i]) = motion_subspace(body, rot, pos);
        }
        if let (Mount::Beam(_), Some(pi)) = (&body.mount, body.parent) {
            // Ψ_j = [R_p ∂v_A/∂η̇_j + p_A × ω_j; ω_j], ω_j = R_p ∂ω_A/∂η̇_j, p_A the mount point.
            let par = &bodies[pi];
            let p_a = &par.position_world + &par.rotation_world * &st.mount_parent;
            for (j, (pv, pw)) in st
                .mount_velocity_partials
                .iter()
                .zip(&st.mount_angular_partials)
                .enumerate()
            {
                let w = &par.rotation_world * pw;
                mount_twist_linear[bi][j] = &par.rotation_world * pv + p_a.cross(&w);
                mount_twist_angular[bi][j] = w;
            }
        }
        let own = own_inertia(body, q, &polar_inertia[bi], mass, |j, f, n| {
            (column_force[j], column_moment[j]) = wrench_to_outer(rot, pos, &f, &n);
        });
        composite[bi] = own.to_outer_frame(rot, pos);
    }
    // Composite inertias, leaf to root (in root coordinates they simply add); a child on a beam adds
    // Ic_cΨ_{c,j} to its parent's modal columns and Ψ_{c,m}ᵀIc_cΨ_{c,j} to the parent's modal block.
    for bi in (1..model.bodies.len()).rev() {
        let body = &model.bodies[bi];
        let Some(pi) = body.parent else { continue };
        let (head, tail) = composite.split_at_mut(bi);
        let ic = &tail[0];
        if let Mount::Beam(_) = body.mount {
            let o = model.bodies[pi].modal_offset;
            let (tl, ta) = (&mount_twist_linear[bi], &mount_twist_angular[bi]);
            for j in 0..tl.len() {
                let (f, m) = ic.apply(&tl[j], &ta[j]);
                for i in 0..tl.len() {
                    mass[(o + i, o + j)] += tl[i].dot(&f) + ta[i].dot(&m);
                }
                column_force[o + j] += f;
                column_moment[o + j] += m;
            }
        }
        head[pi].add(ic);
    }
    // Columns: each unit generalised force against every ancestor coordinate, one 6-vector dot each.
    for (k, body) in model.bodies.iter().enumerate() {
        let modes = body.flexible.as_ref().map_or(0..0, |fl| {
            body.modal_offset..body.modal_offset + fl.modal_coordinates()
        });
        let joint = body.coordinate;
        let columns = joint.into_iter().chain(modes.clone());
        for col in columns {
            let (f, n) = if Some(col) == joint {
                let (f, n) = composite[k].apply(&subspace_linear[col], &subspace_angular[col]);
                mass[(col, col)] = subspace_linear[col].dot(&f)
                    + subspace_angular[col].dot(&n)
                    + S::from(body.rotor_inertia);
                (f, n)
            } else {
                (column_force[col].clone(), column_moment[col].clone())
            };
            if let (Some(l), true) = (joint, modes.contains(&col)) {
                set_pair(
                    mass,
                    l,
                    col,
                    subspace_linear[l].dot(&f) + subspace_angular[l].dot(&n),
                );
            }
            let mut b = k;
            while let Some(p) = model.bodies[b].parent {
                if let Mount::Beam(_) = model.bodies[b].mount {
                    let o = model.bodies[p].modal_offset;
                    let (tl, ta) = (&mount_twist_linear[b], &mount_twist_angular[b]);
                    for m in 0..tl.len() {
                        set_pair(mass, o + m, col, tl[m].dot(&f) + ta[m].dot(&n));
                    }
                }
                if let Some(l) = model.bodies[p].coordinate {
                    set_pair(
                        mass,
                        l,
                        col,
                        subspace_linear[l].dot(&f) + subspace_angular[l].dot(&n),
                    );
                }
                b = p;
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
    store_polar_inertias(model, ws, q);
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
