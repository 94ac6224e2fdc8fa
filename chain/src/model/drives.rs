//! The moving joints of a model with their drive data (Coulomb friction, DC motor), resolved once from the
//! robot description; shared by [`crate::Simulation`] and [`crate::Linearization`].

use crate::model::ChainModel;
use crate::model::description::Actuator;
use crate::model::robot::RobotDescription;

/// DC motor data of a joint (docs/urdf-extension.md): L di/dt = u − R i − k_t N θ̇, T = N k_t i.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motor {
    /// k_t (N·m/A, = the back-EMF constant in V·s/rad).
    pub(crate) torque_constant: f64,
    /// R (Ω).
    pub(crate) resistance: f64,
    /// L (H); 0 makes the current algebraic.
    pub(crate) inductance: f64,
    /// N (motor angle per joint angle).
    pub(crate) gear_ratio: f64,
}

/// A moving joint of the model.
#[derive(Debug, Clone)]
pub(crate) struct JointData {
    /// Joint name.
    pub(crate) name: String,
    /// Its coordinate index.
    pub(crate) coordinate: usize,
    /// Coulomb friction T_c (N·m or N).
    pub(crate) coulomb: f64,
    /// The DC motor, if the joint has one.
    pub(crate) motor: Option<Motor>,
}

/// The moving joints of `model` in coordinate order, with their data from `robot`.
///
/// # Errors
/// The name of a joint of `model` that `robot` lacks.
pub(crate) fn moving_joints(
    robot: &RobotDescription,
    model: &ChainModel,
) -> Result<Vec<JointData>, String> {
    let mut joints = Vec::new();
    for b in &model.bodies {
        let Some(c) = b.coordinate else { continue };
        let jd = robot.joint(&b.joint).ok_or_else(|| b.joint.clone())?;
        let motor = match jd.actuator {
            Some(Actuator::DcMotor {
                torque_constant,
                resistance,
                inductance,
                gear_ratio,
                ..
            }) => Some(Motor {
                torque_constant,
                resistance,
                inductance,
                gear_ratio,
            }),
            _ => None,
        };
        joints.push(JointData {
            name: b.joint.clone(),
            coordinate: c,
            coulomb: jd.coulomb_friction,
            motor,
        });
    }
    joints.sort_by_key(|j| j.coordinate);
    Ok(joints)
}
