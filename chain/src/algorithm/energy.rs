//! Kinetic and potential energy of a chain.

use crate::algorithm::kinematics::forward_kinematics;
use crate::algorithm::mass_matrix::mass_matrix;
use crate::model::ChainModel;
use crate::spatial::kernels::{dot_c, quad};
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::{DVector, Vector3};

/// Kinetic energy T = ½q̇ᵀM(q)q̇ (J). No heap allocation for fixed-size scalars.
pub fn kinetic_energy<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
) -> S {
    let m = mass_matrix(model, ws, q);
    let mut t = S::zero();
    for i in 0..qd.len() {
        let mut row = S::zero();
        for (j, v) in qd.iter().enumerate() {
            row += m[(i, j)].clone() * v;
        }
        t += row * &qd[i];
    }
    t * 0.5
}

/// Potential energy V (J): bending (and twist) strain energy ½ηᵀKη of every beam (and the curvature's
/// fourth-order part V₄ with the twist's turn of the principal axes V_tb, docs/model.md §2.8) plus the potential −g·Σ m r of gravity,
/// with each beam's first moment R_m = [∫m x − ½(qᵀK_m q + pᵀK_m p), eᵀq, eᵀp] (the truncation of the
/// equations of motion). No heap allocation for fixed-size scalars.
pub fn potential_energy<S: Scalar>(model: &ChainModel, ws: &mut ChainWorkspace<S>, q: &[S]) -> S {
    let zeros = std::mem::replace(&mut ws.zeros, DVector::zeros(0));
    forward_kinematics(model, ws, q, zeros.as_slice(), zeros.as_slice());
    ws.zeros = zeros;
    let g = model.gravity.map(S::from);
    let mut v = S::zero();
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &ws.bodies[bi];
        let mut first_moment: Vector3<S> = &st.position_world * S::from(body.mass)
            + &st.rotation_world * body.first_moment.map(S::from);
        if let Some(f) = &body.flexible {
            let k = f.constants();
            let (nw, nv) = (f.modes_w(), f.modes_v());
            let o = body.modal_offset;
            let (qw, qv) = (&q[o..o + nw], &q[o + nw..o + nw + nv]);
            v += (quad(&k.w.stiffness, qw, qw) + quad(&k.v.stiffness, qv, qv)) * 0.5
                + f.curvature_energy(&q[o..o + nw + nv]);
            if let Some(t) = f.twist_constants() {
                // St-Venant torsion energy ½rᵀK_t r (docs/model.md §9.3).
                let qr = &q[o + nw + nv..o + nw + nv + t.len()];
                v += quad(&t.stiffness, qr, qr) * 0.5;
            }
            if let Some(tb) = f.twist_bending_energy(&q[o..o + f.modal_coordinates()]) {
                // The twist's turn of the principal axes in the bending energy (docs/model.md §2.8).
                v += tb;
            }
            let rm = Vector3::new(
                -(quad(&k.w.axial_gravity_stiffness, qw, qw)
                    + quad(&k.v.axial_gravity_stiffness, qv, qv))
                    * 0.5
                    + k.first_moment,
                dot_c(k.w.gravity_coupling.as_slice(), qw),
                dot_c(k.v.gravity_coupling.as_slice(), qv),
            );
            first_moment += &st.position_world * S::from(k.mass) + &st.rotation_world * rm;
        }
        v -= g.dot(&first_moment);
    }
    v
}
