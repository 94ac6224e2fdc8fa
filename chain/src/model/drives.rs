//! The moving joints of a model with their drive physics, resolved once from the robot description when
//! the model is built: the smooth Coulomb friction law and the DC motor, each with its partial
//! derivatives, for the simulator, the linearization and the studies alike.

use crate::model::Body;
use crate::model::description::Actuator;
use crate::model::robot::RobotDescription;
use flexlink::Scalar;

/// A DC motor with a backlash-free gear (docs/urdf-extension.md): L di/dt = u − R i − k_t N θ̇ and joint
/// torque T = N k_t i; with L = 0 the current is algebraic, i = (u − k_t N θ̇)/R.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// k_t (N·m/A, = the back-EMF constant in V·s/rad).
    pub(crate) torque_constant: f64,
    /// R (Ω).
    pub(crate) resistance: f64,
    /// L (H); 0 makes the current algebraic.
    pub(crate) inductance: f64,
    /// N (motor angle per joint angle).
    pub(crate) gear_ratio: f64,
}

impl DcMotor {
    /// N k_t: joint torque per ampere (N·m/A), and back-EMF per joint rate (V·s/rad).
    pub fn gain(&self) -> f64 {
        self.gear_ratio * self.torque_constant
    }

    /// Whether the current is a state (L > 0).
    pub fn has_inductance(&self) -> bool {
        self.inductance > 0.0
    }

    /// The joint torque N k_t i of current `current` (N·m).
    pub fn torque<S: Scalar>(&self, current: S) -> S {
        current * self.gain()
    }

    /// The algebraic current (u − N k_t θ̇)/R at voltage `voltage` and joint rate `rate` (A).
    pub fn algebraic_current<S: Scalar>(&self, voltage: f64, rate: &S) -> S {
        (rate.clone() * (-self.gain()) + voltage) / self.resistance
    }

    /// di/dt = (u − R i − N k_t θ̇)/L (A/s).
    pub fn current_rate(&self, voltage: f64, current: f64, rate: f64) -> f64 {
        (voltage - self.resistance * current - self.gain() * rate) / self.inductance
    }

    /// ∂(di/dt)/∂i = −R/L (1/s).
    pub fn current_rate_per_current(&self) -> f64 {
        -self.resistance / self.inductance
    }

    /// ∂(di/dt)/∂θ̇ = −N k_t/L (A/rad).
    pub fn current_rate_per_rate(&self) -> f64 {
        -self.gain() / self.inductance
    }

    /// ∂(di/dt)/∂u = 1/L (A/(V·s)).
    pub fn current_rate_per_voltage(&self) -> f64 {
        1.0 / self.inductance
    }

    /// ∂T/∂u = N k_t/R of the algebraic current (N·m/V).
    pub fn voltage_gain(&self) -> f64 {
        self.gain() / self.resistance
    }

    /// The back-EMF damping (N k_t)²/R = −∂T/∂θ̇ of the algebraic current (N·m·s/rad).
    pub fn back_emf_damping(&self) -> f64 {
        let nk = self.gain();
        nk * nk / self.resistance
    }
}

/// Coulomb friction T_c smoothed as T = −T_c tanh(θ̇/ω_c), with the velocity scale ω_c chosen by the
/// caller (a simulation or linearization option): no branch on the rate's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombFriction {
    /// T_c (N·m or N), positive.
    pub(crate) torque: f64,
}

impl CoulombFriction {
    /// T_c (N·m or N).
    pub fn level(&self) -> f64 {
        self.torque
    }

    /// The friction torque −T_c tanh(θ̇/ω_c) at rate `rate` (N·m or N).
    pub fn torque<S: Scalar>(&self, rate: &S, omega_c: f64) -> S {
        (rate.clone() / omega_c).tanh() * (-self.torque)
    }

    /// Its damping −∂T/∂θ̇ = (T_c/ω_c)(1 − tanh²(θ̇/ω_c)).
    pub fn damping(&self, rate: f64, omega_c: f64) -> f64 {
        let t = (rate / omega_c).tanh();
        self.torque / omega_c * (1.0 - t * t)
    }
}

/// A moving joint of the model and its drive physics.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingJoint {
    /// Joint name.
    pub(crate) name: String,
    /// Its coordinate index.
    pub(crate) coordinate: usize,
    /// Coulomb friction, if T_c > 0.
    pub(crate) coulomb: Option<CoulombFriction>,
    /// The DC motor, if the joint has one.
    pub(crate) motor: Option<DcMotor>,
}

impl MovingJoint {
    /// The joint's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Its coordinate index in q.
    pub fn coordinate(&self) -> usize {
        self.coordinate
    }
    /// Its Coulomb friction, if any.
    pub fn coulomb(&self) -> Option<&CoulombFriction> {
        self.coulomb.as_ref()
    }
    /// Its DC motor, if any.
    pub fn motor(&self) -> Option<&DcMotor> {
        self.motor.as_ref()
    }
}

/// The moving joints of `bodies` in coordinate order, with their drive data from `robot` (which the
/// bodies were built from, so every joint is found).
pub(crate) fn moving_joints(robot: &RobotDescription, bodies: &[Body]) -> Vec<MovingJoint> {
    let mut joints: Vec<MovingJoint> = bodies
        .iter()
        .filter_map(|b| {
            let c = b.coordinate?;
            let jd = robot.joint(&b.joint)?;
            let motor = match jd.actuator {
                Some(Actuator::DcMotor {
                    torque_constant,
                    resistance,
                    inductance,
                    gear_ratio,
                    ..
                }) => Some(DcMotor {
                    torque_constant,
                    resistance,
                    inductance,
                    gear_ratio,
                }),
                _ => None,
            };
            Some(MovingJoint {
                name: b.joint.clone(),
                coordinate: c,
                coulomb: (jd.coulomb_friction > 0.0).then_some(CoulombFriction {
                    torque: jd.coulomb_friction,
                }),
                motor,
            })
        })
        .collect();
    joints.sort_by_key(|j| j.coordinate);
    joints
}

#[cfg(test)]
mod tests {
    use super::CoulombFriction;
    use num_dual::{Dual64, first_derivative};

    /// The smooth Coulomb law in dual numbers stays finite far beyond the band |θ̇| < ω_c. Reference:
    /// T = −T_c tanh(θ̇/ω_c) with slope −(T_c/ω_c)(1 − tanh²), which `damping` gives in closed form.
    #[test]
    fn coulomb_torque_in_duals_is_finite_at_any_rate() {
        let friction = CoulombFriction { torque: 0.3 };
        let omega_c = 1e-3;
        for &rate in &[-50.0, -2.0, -1e-4, 0.0, 5e-4, 0.71, 2.0, 50.0] {
            let (t, slope) = first_derivative(|r: Dual64| friction.torque(&r, omega_c), rate);
            assert!(
                t.is_finite() && slope.is_finite(),
                "rate {rate}: {t}, {slope}"
            );
            approx::assert_relative_eq!(t, -0.3 * (rate / omega_c).tanh(), max_relative = 1e-15);
            approx::assert_relative_eq!(
                -slope,
                friction.damping(rate, omega_c),
                epsilon = 1e-12,
                max_relative = 1e-12
            );
        }
    }
}
