//! The analytical state Jacobians of an all-rigid model: what one dual pass gives,
//! ∂R/∂(q_s, q̇_s) of the residual R = ID − τ_drive for every coordinate row and the outputs' y₀ and
//! ∂y/∂(q_s, q̇_s), from [`inverse_dynamics_derivatives`] (Carpentier & Mansard's O(n·depth) spatial-algebra
//! derivatives) and closed forms, in `f64` and without allocation after the first call.
//!
//! Covered: every drive (torque, voltage with or without a current state, prescribed), every input (their
//! B columns are closed forms in the caller anyway), and the outputs of rigid models (joint angles and
//! rates, angle and rate sensors, link positions). Anything else (a flexible link, a tip force) returns
//! `false` and the caller takes the dual path.

use super::plan::{OutputKind, Plan};
use crate::algorithm::rnea_derivatives::{
    RneaDerivativesWorkspace, inverse_dynamics_derivatives_at,
};
use crate::end_point::end_point_pose;
use crate::linearize::JointDrive;
use crate::model::{ChainModel, Motion, MovingJoint};
use crate::workspace::ChainWorkspace;
use nalgebra::DMatrix;

/// Scratch of the analytical path, built on first use.
pub(super) struct RigidScratch {
    ws: RneaDerivativesWorkspace,
    dtau_dq: DMatrix<f64>,
    dtau_dqd: DMatrix<f64>,
}

/// Whether the analytical path covers this model and plan (no flexible link, no tip force, only rigid
/// outputs).
fn covered(model: &ChainModel, plan: &Plan) -> bool {
    model.bodies.iter().all(|b| b.flexible.is_none())
        && plan.tip_bodies.is_empty()
        && plan.outputs.iter().all(|o| {
            matches!(
                o,
                OutputKind::Angle { .. } | OutputKind::Rate { .. } | OutputKind::Position { .. }
            )
        })
}

/// Fills `jr` (nq × 2n_s: ∂(ID − τ)/∂(q_s, q̇_s), every coordinate row), `jy` and `y0` as the dual pass
/// would, at the operating accelerations `qdd0` and the poses of q in `poses` (the operating point's
/// inverse dynamics left them there: no kinematics pass of its own); returns `false` (touching nothing)
/// when the model or plan is not covered.
#[allow(clippy::too_many_arguments)]
pub(super) fn state_jacobians(
    scratch: &mut Option<RigidScratch>,
    joints: &[MovingJoint],
    plan: &Plan,
    poses: &ChainWorkspace<f64>,
    q: &[f64],
    qd: &[f64],
    model: &ChainModel,
    qdd0: &[f64],
    jr: &mut DMatrix<f64>,
    jy: &mut DMatrix<f64>,
    y0: &mut [f64],
) -> bool {
    if !covered(model, plan) {
        return false;
    }
    let nq = model.nq();
    if scratch.as_ref().is_none_or(|s| s.dtau_dq.nrows() != nq) {
        let Ok(ws) = RneaDerivativesWorkspace::new(model) else {
            return false;
        };
        *scratch = Some(RigidScratch {
            ws,
            dtau_dq: DMatrix::zeros(nq, nq),
            dtau_dqd: DMatrix::zeros(nq, nq),
        });
    }
    let Some(sc) = scratch.as_mut() else {
        return false;
    };
    if inverse_dynamics_derivatives_at(
        model,
        &mut sc.ws,
        poses,
        qd,
        qdd0,
        &mut sc.dtau_dq,
        &mut sc.dtau_dqd,
    )
    .is_err()
    {
        return false;
    }
    let ns = plan.states.len();
    for (s, &c) in plan.states.iter().enumerate() {
        for r in 0..nq {
            jr[(r, s)] = sc.dtau_dq[(r, c)];
            jr[(r, ns + s)] = sc.dtau_dqd[(r, c)];
        }
    }
    // The drive torque's state dependence: the back-EMF of a voltage-driven motor with an algebraic
    // current, τ = N k_t (u − k_t N q̇)/R, so ∂R/∂q̇ = +(N k_t)²/R.
    for (slot, j) in joints.iter().enumerate() {
        if let (JointDrive::Voltage, Some(m), None, Some(s)) = (
            plan.drives[slot],
            j.motor,
            plan.current_of[slot],
            plan.state_of[j.coordinate],
        ) {
            jr[(j.coordinate, ns + s)] += m.back_emf_damping();
        }
    }
    // Outputs: joint angles and rates, and link origins p with ∂p/∂q_c = S_lin + S_ang × p over the
    // moving ancestors c (S the joint's subspace at the root origin), from the poses.
    let bodies = &poses.bodies;
    for (o, kind) in plan.outputs.iter().enumerate() {
        for k in 0..2 * ns {
            jy[(o, k)] = 0.0;
        }
        match kind {
            OutputKind::Angle { coordinate, gain } => {
                y0[o] = q[*coordinate] * gain;
                if let Some(s) = plan.state_of[*coordinate] {
                    jy[(o, s)] = *gain;
                }
            }
            OutputKind::Rate { coordinate, gain } => {
                y0[o] = qd[*coordinate] * gain;
                if let Some(s) = plan.state_of[*coordinate] {
                    jy[(o, ns + s)] = *gain;
                }
            }
            OutputKind::Position { frame, axis } => {
                let p = end_point_pose(poses, frame, q).0;
                y0[o] = p[*axis];
                let mut b = frame.body();
                loop {
                    let bd = &model.bodies[b];
                    if let (Some(c), Some(_)) = (bd.coordinate, bd.parent) {
                        let st = &bodies[b];
                        let n = st.rotation_world * bd.axis;
                        let dp = match bd.motion {
                            Motion::Revolute => n.cross(&(p - st.position_world)),
                            _ => n,
                        };
                        if let Some(s) = plan.state_of[c] {
                            jy[(o, s)] = dp[*axis];
                        }
                    }
                    match bd.parent {
                        Some(par) => b = par,
                        None => break,
                    }
                }
            }
            _ => return false,
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::kinematics::position_kinematics;
    use crate::linearize::{Input, Linearization, OperatingPoint, Output};

    /// The path is taken for the rigid UR5 with end-point outputs and refused for a flexible arm (so the
    /// integration test comparing it with the dual path compares two different computations).
    #[test]
    fn covers_the_rigid_arm_and_refuses_a_flexible_one() {
        for (file, rigid) in [("ur5.urdf", true), ("elbow_roll_arm.urdf", false)] {
            let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
            let robot = crate::from_file(&path).unwrap();
            let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
            let mut lin = Linearization::new(&model);
            let first = lin.joint_names()[0].to_string();
            let last = model.bodies.last().unwrap().name.clone();
            lin.inputs(&[Input::JointTorque(first.clone())]).unwrap();
            lin.outputs(&[
                Output::JointAngle(first),
                Output::EndPointPosition {
                    point: Some(crate::EndPoint::Origin(last)),
                    axis: 2,
                },
            ])
            .unwrap();
            let op = OperatingPoint::rest(&model);
            let plan = lin.plan(&op).unwrap();
            let (nq, ns) = (model.nq(), plan.states.len());
            let mut jr = DMatrix::from_element(nq, 2 * ns, f64::NAN);
            let mut jy = DMatrix::from_element(2, 2 * ns, f64::NAN);
            let mut y0 = [f64::NAN; 2];
            let mut scratch = None;
            let mut poses = ChainWorkspace::new(&model);
            position_kinematics(&model, &mut poses, &op.q);
            let done = state_jacobians(
                &mut scratch,
                lin.joints,
                &plan,
                &poses,
                &op.q,
                &op.qd,
                &model,
                &vec![0.0; nq],
                &mut jr,
                &mut jy,
                &mut y0,
            );
            assert_eq!(done, rigid, "{file}");
            // Every entry written when taken, none when refused.
            assert_eq!(jr.iter().all(|x| x.is_finite()), rigid, "{file}");
            assert_eq!(jy.iter().all(|x| x.is_finite()), rigid, "{file}");
        }
    }
}
