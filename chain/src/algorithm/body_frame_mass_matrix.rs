//! The joint-space mass matrix M(q) by the composite-inertia recursion of
//! [`crate::algorithm::mass_matrix`], carried out in **body frames** instead of root coordinates.
//!
//! Same algorithm, same result (to round-off): the composite inertias, the modal columns [E_j; H_j], the
//! mount partial twists Ψ and the unit generalised forces are those of the module docs of
//! [`crate::algorithm::mass_matrix`], but each is kept in its own body's frame at its origin, and moves to
//! the parent's frame with the parent-relative pose (R = R_PC, r = the body's origin in the parent):
//! Ic_p = I_p + Σ_c X_cᵀ Ic_c X_c, and a unit force F ← X_bᵀ F (f_p = R f, n_p = R n + r × f_p) on its way to
//! the root. A body's own inertia, its joint's motion subspace ([0; n] revolute, [n; 0] prismatic) and a
//! rigid mount's pose are then constants of the model, and only the joint rotations and the beam mounts'
//! deformed poses vary with q.
//!
//! Why a second form: the numeric paths (simulation, linearisation) keep the root-coordinate form, where
//! the composites simply add and a unit force needs no transport. For a symbolic scalar the body-frame
//! form is the smaller expression: constants fold into the generated code, and an entry such as the hub-mode coupling b c₁ comes
//! out as it reads in eq. (23), without the cos²θ + sin²θ factors that a transform to the root and back
//! leaves behind (which a hash-consing simplifier cannot cancel). Against the mass matrix built from
//! Newton-Euler columns τ(q, 0, e_j) − τ(q, 0, 0), it does not re-run the bodies beyond a joint once per
//! upstream column: the subtree's inertia is composed once.

use crate::algorithm::kinematics::position_kinematics;
use crate::algorithm::mass_matrix::{own_inertia, set_pair, store_polar_inertias};
use crate::model::{Body, ChainModel, Motion, Mount};
use crate::spatial::{SpatialInertia, wrench_to_outer};
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::{DMatrix, Vector3};

/// c·x for a constant vector c and a generic vector x (entries of c that are zero add nothing).
fn dot_const<S: Scalar>(c: &Vector3<f64>, x: &Vector3<S>) -> S {
    let mut acc = S::zero();
    for i in 0..3 {
        if c[i] != 0.0 {
            acc.add_scaled(&x[i], c[i]);
        }
    }
    acc
}

/// Sₗᵀ[f; n] for the joint of `body`, in its own frame: n·axis (revolute) or f·axis (prismatic).
fn project_on_joint<S: Scalar>(body: &Body, f: &Vector3<S>, n: &Vector3<S>) -> S {
    match body.motion {
        Motion::Revolute => dot_const(&body.axis, n),
        Motion::Prismatic | Motion::Fixed => dot_const(&body.axis, f),
    }
}

/// The wrench I·S of the joint of `body` (own frame): I·[0; n] (revolute) or I·[n; 0] (prismatic).
fn joint_wrench<S: Scalar>(ic: &SpatialInertia<S>, body: &Body) -> (Vector3<S>, Vector3<S>) {
    let axis: Vector3<S> = body.axis.map(S::from);
    match body.motion {
        Motion::Revolute => ic.apply(&Vector3::zeros(), &axis),
        Motion::Prismatic | Motion::Fixed => ic.apply(&axis, &Vector3::zeros()),
    }
}

/// The mass matrix M(q), nq × nq, equal to [`crate::mass_matrix`] (including the reflected rotor
/// inertias), by the composite-inertia recursion in body frames of the module docs: the form whose
/// expressions are smallest for a symbolic scalar. Runs [`position_kinematics`] first. The result is left
/// in `ws.mass`. No heap allocation for fixed-size scalars.
pub fn mass_matrix_body_frames<'w, S: Scalar>(
    model: &ChainModel,
    ws: &'w mut ChainWorkspace<S>,
    q: &[S],
) -> &'w DMatrix<S> {
    position_kinematics(model, ws, q);
    store_polar_inertias(model, ws, q);
    let ChainWorkspace {
        bodies,
        mass,
        composite,
        column_force,
        column_moment,
        mount_twist_linear,
        mount_twist_angular,
        polar_inertia,
        ..
    } = ws;
    mass.as_mut_slice().fill(S::zero());
    // Own inertias I_b, the columns [E_j; H_j] and the blocks M_ηη, each body in its own frame; the mount
    // partial twists Ψ_j = [∂v_A/∂η̇_j + r_A × ∂ω_A/∂η̇_j; ∂ω_A/∂η̇_j] at the parent's origin, parent frame.
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &bodies[bi];
        if let Mount::Beam(_) = &body.mount {
            for (j, (pv, pw)) in st
                .mount_velocity_partials
                .iter()
                .zip(&st.mount_angular_partials)
                .enumerate()
            {
                mount_twist_linear[bi][j] = pv + st.mount_parent.cross(pw);
                mount_twist_angular[bi][j] = pw.clone();
            }
        }
        composite[bi] = own_inertia(body, q, &polar_inertia[bi], mass, |j, f, n| {
            (column_force[j], column_moment[j]) = (f, n);
        });
    }
    // Composite inertias, leaf to root: Ic_p += X_cᵀ Ic_c X_c; a child on a beam adds (X_cᵀIc_cX_c)Ψ_{c,j}
    // to its parent's modal columns and Ψ_{c,m}ᵀ(X_cᵀIc_cX_c)Ψ_{c,j} to the parent's modal block.
    for bi in (1..model.bodies.len()).rev() {
        let body = &model.bodies[bi];
        let Some(pi) = body.parent else { continue };
        let st = &bodies[bi];
        let ic = composite[bi].to_outer_frame(&st.rotation_parent, &st.position_parent);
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
        composite[pi].add(&ic);
    }
    // Columns: each unit generalised force, carried body to body towards the root, against every ancestor
    // coordinate on the way.
    for (k, body) in model.bodies.iter().enumerate() {
        let modes = body.flexible.as_ref().map_or(0..0, |fl| {
            body.modal_offset..body.modal_offset + fl.modal_coordinates()
        });
        let joint = body.coordinate;
        for col in joint.into_iter().chain(modes.clone()) {
            let (mut f, mut n) = if Some(col) == joint {
                let (f, n) = joint_wrench(&composite[k], body);
                mass[(col, col)] = project_on_joint(body, &f, &n) + S::from(body.rotor_inertia);
                (f, n)
            } else {
                (column_force[col].clone(), column_moment[col].clone())
            };
            if let (Some(l), true) = (joint, modes.contains(&col)) {
                set_pair(mass, l, col, project_on_joint(body, &f, &n));
            }
            let mut b = k;
            while let Some(p) = model.bodies[b].parent {
                let st = &bodies[b];
                (f, n) = wrench_to_outer(&st.rotation_parent, &st.position_parent, &f, &n);
                if let Mount::Beam(_) = model.bodies[b].mount {
                    let o = model.bodies[p].modal_offset;
                    let (tl, ta) = (&mount_twist_linear[b], &mount_twist_angular[b]);
                    for m in 0..tl.len() {
                        set_pair(mass, o + m, col, tl[m].dot(&f) + ta[m].dot(&n));
                    }
                }
                if let Some(l) = model.bodies[p].coordinate {
                    set_pair(mass, l, col, project_on_joint(&model.bodies[p], &f, &n));
                }
                b = p;
            }
        }
    }
    &ws.mass
}
