//! The terms of the residual R = ID − τ and the outputs, generic over the scalar (`f64` and [`Jet`]): the
//! drive torques, the generalised force of a tip force, and the value of each output.
//!
//! [`Jet`]: crate::Jet

use super::channels::JointDrive;
use super::operating_point::OpValues;
use super::plan::{OutputKind, Plan};
use crate::algorithm::kinematics::forward_kinematics;
use crate::end_point::end_point_pose;
use crate::model::{ChainModel, MovingJoint};
use crate::workspace::ChainWorkspace;
use flexlink::{Plane, Scalar};
use nalgebra::Vector3;

/// The joint, motor and friction torques τ(q̇, i, u₀) (tip forces apart), generic over the scalar.
#[allow(clippy::too_many_arguments)]
pub(super) fn drive_torques<S: Scalar>(
    joints: &[MovingJoint],
    coulomb_velocity: Option<f64>,
    plan: &Plan,
    values: &OpValues,
    qd: &[S],
    currents: &[f64],
    tau: &mut [S],
) {
    for t in tau.iter_mut() {
        *t = S::zero();
    }
    for (s, j) in joints.iter().enumerate() {
        let c = j.coordinate;
        let mut t = S::from(values.torque[s]);
        if plan.drives[s] == JointDrive::Voltage
            && let Some(m) = j.motor
        {
            let i = match plan.current_of[s] {
                Some(k) => S::from(currents[k]),
                None => m.algebraic_current(values.voltage[s], &qd[c]),
            };
            t += m.torque(i);
        }
        if let (Some(w), Some(f)) = (coulomb_velocity, &j.coulomb) {
            t += f.torque(&qd[c], w);
        }
        tau[c] = t;
    }
}

/// The value of one output from q, q̇ and the kinematics in `ws`.
pub(super) fn output_value<S: Scalar>(
    model: &ChainModel,
    ws: &ChainWorkspace<S>,
    q: &[S],
    qd: &[S],
    kind: &OutputKind,
) -> S {
    let modal = |body: usize| {
        let b = &model.bodies[body];
        let f = b
            .flexible
            .as_ref()
            .expect("resolved outputs are on flexible links");
        (
            f,
            &q[b.modal_offset..b.modal_offset + f.modal_coordinates()],
        )
    };
    match kind {
        OutputKind::Angle { coordinate, gain } => q[*coordinate].clone() * *gain,
        OutputKind::Rate { coordinate, gain } => qd[*coordinate].clone() * *gain,
        OutputKind::Tip { body, plane } => {
            let (f, qp) = modal(*body);
            let [w, v] = flexlink::tip_deflection(f, qp);
            match plane {
                Plane::W => w,
                Plane::V => v,
            }
        }
        OutputKind::Twist { body } => {
            let (f, qp) = modal(*body);
            flexlink::tip_twist(f, qp)
        }
        OutputKind::EndPoint { body, hub, axis } => {
            let (f, qp) = modal(*body);
            let [ws_, vs] = flexlink::tip_slope(f, qp);
            // ψ = [0, −v'(L), w'(L)], θ_e = θ_b + n·ψ.
            q[*hub].clone() + ws_ * axis[2] - vs * axis[1]
        }
        OutputKind::Strain {
            body,
            station,
            y,
            z,
            gain,
        } => {
            let (f, qp) = modal(*body);
            flexlink::strain(f, qp, *station, *y, *z) * *gain
        }
        OutputKind::Position { frame, axis } => end_point_pose(ws, frame, q).0[*axis].clone(),
    }
}

/// Adds the generalised force J_Pᵀ F of a force `f` (link frame) at the deformed tip P of flexible body
/// `body` to `tau`: Q_c = F·∂v_P/∂q̇_c, with v_P = v + ω×r_P + ṙ_P in the link frame and
/// r_P = [L + u(L), w(L), v(L)], from one velocity pass per coordinate (`unit` is scratch, `zeros` zero).
#[allow(clippy::too_many_arguments)]
pub(super) fn add_tip_force<S: Scalar>(
    model: &ChainModel,
    ws: &mut ChainWorkspace<S>,
    q: &[S],
    body: usize,
    f: &Vector3<S>,
    unit: &mut [S],
    zeros: &[S],
    tau: &mut [S],
) {
    let b = &model.bodies[body];
    let Some(fl) = &b.flexible else { return };
    let o = b.modal_offset;
    let n = fl.modes_w() + fl.modes_v();
    let qp = &q[o..o + n];
    let [w, v] = flexlink::tip_deflection(fl, qp);
    let r = Vector3::new(
        flexlink::tip_foreshortening(fl, qp) + fl.params().length,
        w,
        v,
    );
    for c in 0..model.nq() {
        for (k, x) in unit.iter_mut().enumerate() {
            *x = if k == c { S::one() } else { S::zero() };
        }
        forward_kinematics(model, ws, q, unit, zeros);
        let st = &ws.bodies[body];
        let mut vp = &st.velocity + st.angular_velocity.cross(&r);
        if (o..o + n).contains(&c) {
            // ṙ_P with q̇ = e_c: [u̇, ẇ, v̇] = [−(Sη)_j, φ_j(L), 0] or [−(Sη)_j, 0, φ_j(L)].
            let k = fl.constants();
            let j = c - o;
            let (nw, plane_w) = (fl.modes_w(), c - o < fl.modes_w());
            let (jj, off) = if plane_w { (j, 0) } else { (j - nw, nw) };
            let len = if plane_w { nw } else { fl.modes_v() };
            let pk = if plane_w { &k.w } else { &k.v };
            let mut su = S::zero();
            for m in 0..len {
                su.add_scaled(&qp[off + m], pk.slope[(jj, m)]);
            }
            vp[0] -= su;
            if plane_w {
                vp[1] += pk.tip_value[jj];
            } else {
                vp[2] += pk.tip_value[jj];
            }
        }
        tau[c] += vp.dot(f);
    }
    for x in unit.iter_mut() {
        *x = S::zero();
    }
}
