//! The operating point ([`OperatingPoint`]), its checks, and the operating values of the drive channels.

use super::channels::Input;
use super::error::{LinearizeError, NonFiniteQuantity};
use super::linearization::Linearization;
use super::plan::Plan;
use crate::model::ChainModel;
use crate::suggest::nearest;
use nalgebra::Vector3;

/// The operating point: coordinates, rates, the values of input channels and motor currents. Built by
/// [`OperatingPoint::rest`] and the builder methods. Prescribed joints follow q, q̇ given here.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// Coordinates (rad, m), length nq, in the model's coordinate order.
    pub q: Vec<f64>,
    /// Rates (rad/s, m/s), length nq.
    pub qd: Vec<f64>,
    /// Values of input channels (selected or not): joint torques, voltages, tip forces, base
    /// accelerations, prescribed accelerations. Channels not listed are zero.
    pub inputs: Vec<(Input, f64)>,
    /// Currents (A) of voltage-driven motors with inductance, by joint; a motor not listed carries its
    /// steady current (u − k_t N θ̇)/R.
    pub currents: Vec<(String, f64)>,
}

impl OperatingPoint {
    /// Rest: q = q̇ = 0, every input zero.
    pub fn rest(model: &ChainModel) -> Self {
        Self {
            q: vec![0.0; model.nq()],
            qd: vec![0.0; model.nq()],
            inputs: Vec::new(),
            currents: Vec::new(),
        }
    }

    /// Sets the coordinate `name` and its rate.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownCoordinate`] (with a suggestion).
    pub fn with_coordinate(
        mut self,
        model: &ChainModel,
        name: &str,
        q: f64,
        qd: f64,
    ) -> Result<Self, LinearizeError> {
        let c = coordinate_index(model, name)?;
        self.q[c] = q;
        self.qd[c] = qd;
        Ok(self)
    }

    /// The index of coordinate `name` in q and q̇.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownCoordinate`] (with a suggestion).
    pub fn coordinate(model: &ChainModel, name: &str) -> Result<usize, LinearizeError> {
        coordinate_index(model, name)
    }

    /// Sets the value of an input channel (replacing an earlier value).
    pub fn with_input(mut self, input: Input, value: f64) -> Self {
        self.inputs.retain(|(i, _)| *i != input);
        self.inputs.push((input, value));
        self
    }

    /// The value of an input channel (0 if not set).
    pub fn input(&self, input: &Input) -> f64 {
        self.inputs
            .iter()
            .find(|(i, _)| i == input)
            .map_or(0.0, |(_, v)| *v)
    }
}

fn coordinate_index(model: &ChainModel, name: &str) -> Result<usize, LinearizeError> {
    model
        .coordinate_names
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| LinearizeError::UnknownCoordinate {
            name: name.to_string(),
            suggestion: nearest(name, model.coordinate_names.iter().map(String::as_str)),
            known: model.coordinate_names.join(", "),
        })
}

/// The operating values of the drive channels: per joint slot, and per tip-force body of the plan.
pub(super) struct OpValues {
    pub(super) torque: Vec<f64>,
    pub(super) voltage: Vec<f64>,
    pub(super) acceleration: Vec<f64>,
    pub(super) tip: Vec<Vector3<f64>>,
}

impl Linearization<'_> {
    /// Checks the operating point and returns the effective gravity g − a₀ and the currents.
    pub(super) fn check_operating_point(
        &self,
        plan: &Plan,
        op: &OperatingPoint,
    ) -> Result<(Vector3<f64>, Vec<f64>), LinearizeError> {
        let model = self.model;
        let nq = model.nq();
        for (what, v) in [("q", &op.q), ("qd", &op.qd)] {
            if v.len() != nq {
                return Err(LinearizeError::OperatingPoint {
                    what,
                    expected: nq,
                    given: v.len(),
                    names: model.coordinate_names.join(", "),
                });
            }
            if let Some(c) = v.iter().position(|x| !x.is_finite()) {
                return Err(LinearizeError::NonFinite {
                    name: model.coordinate_names[c].clone(),
                    quantity: if what == "q" {
                        NonFiniteQuantity::Position
                    } else {
                        NonFiniteQuantity::Velocity
                    },
                });
            }
        }
        let mut base = Vector3::zeros();
        for (i, v) in &op.inputs {
            if !v.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: i.name(),
                    quantity: NonFiniteQuantity::InputValue,
                });
            }
            // Every channel with a value must exist (drives are not required for unselected channels).
            match i {
                Input::JointTorque(j) | Input::Voltage(j) | Input::PrescribedAcceleration(j) => {
                    self.slot(j)?;
                }
                Input::TipForce { link, .. } => {
                    self.flexible_body(link, "tip force")?;
                }
                Input::BaseAcceleration(a) => {
                    if *a > 2 {
                        return Err(LinearizeError::InvalidOption {
                            option: "base acceleration axis",
                            value: a.to_string(),
                            reason: "must be 0, 1 or 2",
                        });
                    }
                    base[*a] = *v;
                }
            }
        }
        let mut currents = Vec::with_capacity(plan.currents.len());
        for (&s, m) in plan.currents.iter().zip(&plan.current_motors) {
            let j = &self.joints[s];
            let given = op.currents.iter().find(|(n, _)| *n == j.name).map(|c| c.1);
            let u = op.input(&Input::Voltage(j.name.clone()));
            let i = given.unwrap_or(m.algebraic_current(u, &op.qd[j.coordinate]));
            if !i.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: format!("i:{}", j.name),
                    quantity: NonFiniteQuantity::Current,
                });
            }
            currents.push(i);
        }
        Ok((model.gravity - base, currents))
    }

    /// The operating values of the drive channels, resolved once per linearization (one pass over the
    /// given channels; the first value of a channel listed twice counts, as in [`OperatingPoint::input`]).
    pub(super) fn operating_values(&self, plan: &Plan, op: &OperatingPoint) -> OpValues {
        let nj = self.joints.len();
        let mut v = OpValues {
            torque: vec![0.0; nj],
            voltage: vec![0.0; nj],
            acceleration: vec![0.0; nj],
            tip: vec![Vector3::zeros(); plan.tip_bodies.len()],
        };
        let slot = |name: &str| self.joints.iter().position(|j| j.name == name);
        for (input, value) in op.inputs.iter().rev() {
            match input {
                Input::JointTorque(j) => {
                    if let Some(s) = slot(j) {
                        v.torque[s] = *value;
                    }
                }
                Input::Voltage(j) => {
                    if let Some(s) = slot(j) {
                        v.voltage[s] = *value;
                    }
                }
                Input::PrescribedAcceleration(j) => {
                    if let Some(s) = slot(j) {
                        v.acceleration[s] = *value;
                    }
                }
                Input::TipForce { link, axis } => {
                    let t = plan
                        .tip_bodies
                        .iter()
                        .position(|&b| self.model.bodies[b].name == *link);
                    if let (Some(t), true) = (t, *axis < 3) {
                        v.tip[t][*axis] = *value;
                    }
                }
                Input::BaseAcceleration(_) => {}
            }
        }
        v
    }
}
