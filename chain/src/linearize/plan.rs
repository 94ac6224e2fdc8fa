//! The plan of one linearization: the inputs and outputs resolved against the model and the drives, the
//! coordinate states, the free coordinates, the current states and the tip-force bodies.

use super::channels::{Input, JointDrive, Output};
use super::error::LinearizeError;
use super::linearization::Linearization;
use super::operating_point::OperatingPoint;
use crate::end_point::EndFrame;
use crate::model::description::{Face, Sensor};
use crate::model::{DcMotor, Motion, Mount, MovingJoint};
use crate::suggest::nearest;
use flexlink::Plane;
use nalgebra::{Matrix3, Vector3};

/// A resolved input channel.
#[derive(Debug, Clone)]
pub(super) enum InputKind {
    /// Generalised-force direction on a coordinate.
    Torque { coordinate: usize },
    /// Voltage of the joint slot, with the slot's motor.
    Voltage { slot: usize, motor: DcMotor },
    /// Tip force on a body along an axis.
    TipForce { body: usize, axis: usize },
    /// Base acceleration along an axis.
    Base { axis: usize },
    /// Prescribed acceleration of a coordinate.
    Prescribed { coordinate: usize },
}

/// A resolved output channel.
#[derive(Debug, Clone)]
pub(super) enum OutputKind {
    Angle {
        coordinate: usize,
        gain: f64,
    },
    Rate {
        coordinate: usize,
        gain: f64,
    },
    Tip {
        body: usize,
        plane: Plane,
    },
    Twist {
        body: usize,
    },
    EndPoint {
        body: usize,
        hub: usize,
        axis: Vector3<f64>,
    },
    Strain {
        body: usize,
        station: f64,
        y: f64,
        z: f64,
        gain: f64,
    },
    Position {
        frame: Box<EndFrame>,
        axis: usize,
    },
}

/// A prescribed-acceleration input with its coordinate and the state that carries it.
#[derive(Debug, Clone, Copy)]
pub(super) struct PrescribedInput {
    /// Its index among the inputs.
    pub(super) input: usize,
    /// The prescribed coordinate.
    pub(super) coordinate: usize,
    /// The coordinate's index in `states`.
    pub(super) state: usize,
}

/// The layout of one linearization, resolved from the drives, inputs and outputs.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    /// Coordinate states s.
    pub(super) states: Vec<usize>,
    /// Position of each coordinate in `states`.
    pub(super) state_of: Vec<Option<usize>>,
    /// Free coordinates (dynamic rows), in coordinate order.
    pub(super) free: Vec<usize>,
    /// Per free coordinate: its index in `states` (every free coordinate is a state).
    pub(super) free_states: Vec<usize>,
    /// The prescribed-acceleration inputs, in input order, with their states.
    pub(super) prescribed_inputs: Vec<PrescribedInput>,
    /// Slots with a current state, in slot order.
    pub(super) currents: Vec<usize>,
    /// Per current state: the slot's motor (a current state exists only for a motor with inductance).
    pub(super) current_motors: Vec<DcMotor>,
    /// Per slot: its current state's index among the currents.
    pub(super) current_of: Vec<Option<usize>>,
    /// Per slot: the drive.
    pub(super) drives: Vec<JointDrive>,
    pub(super) inputs: Vec<InputKind>,
    pub(super) outputs: Vec<OutputKind>,
    /// Bodies with a tip force (an input, or a nonzero operating value).
    pub(super) tip_bodies: Vec<usize>,
}

impl Linearization<'_> {
    pub(super) fn resolve_input(
        &self,
        i: &Input,
        drives: &[JointDrive],
    ) -> Result<InputKind, LinearizeError> {
        let mismatch = |joint: &str, needs| LinearizeError::DriveMismatch {
            input: i.name(),
            joint: joint.to_string(),
            needs,
        };
        Ok(match i {
            Input::JointTorque(j) => {
                let s = self.slot(j)?;
                if drives[s] == JointDrive::Prescribed {
                    return Err(mismatch(j, "not prescribed"));
                }
                InputKind::Torque {
                    coordinate: self.joints[s].coordinate,
                }
            }
            Input::Voltage(j) => {
                let s = self.slot(j)?;
                match (drives[s], self.joints[s].motor) {
                    (JointDrive::Voltage, Some(motor)) => InputKind::Voltage { slot: s, motor },
                    _ => return Err(mismatch(j, "voltage-driven")),
                }
            }
            Input::PrescribedAcceleration(j) => {
                let s = self.slot(j)?;
                if drives[s] != JointDrive::Prescribed {
                    return Err(mismatch(j, "prescribed"));
                }
                InputKind::Prescribed {
                    coordinate: self.joints[s].coordinate,
                }
            }
            Input::TipForce { link, axis } => {
                if *axis > 2 {
                    return Err(LinearizeError::InvalidOption {
                        option: "tip force axis",
                        value: axis.to_string(),
                        reason: "must be 0, 1 or 2",
                    });
                }
                InputKind::TipForce {
                    body: self.flexible_body(link, "tip force")?,
                    axis: *axis,
                }
            }
            Input::BaseAcceleration(axis) => {
                if *axis > 2 {
                    return Err(LinearizeError::InvalidOption {
                        option: "base acceleration axis",
                        value: axis.to_string(),
                        reason: "must be 0, 1 or 2",
                    });
                }
                InputKind::Base { axis: *axis }
            }
        })
    }

    pub(super) fn resolve_output(&self, o: &Output) -> Result<OutputKind, LinearizeError> {
        let coord = |j: &str| self.slot(j).map(|s| self.joints[s].coordinate);
        Ok(match o {
            Output::JointAngle(j) => OutputKind::Angle {
                coordinate: coord(j)?,
                gain: 1.0,
            },
            Output::JointRate(j) => OutputKind::Rate {
                coordinate: coord(j)?,
                gain: 1.0,
            },
            Output::TipDeflection { link, plane } => OutputKind::Tip {
                body: self.flexible_body(link, "tip deflection")?,
                plane: *plane,
            },
            Output::TipTwist(link) => {
                let body = self.flexible_body(link, "tip twist")?;
                if self.model.bodies[body]
                    .flexible
                    .as_ref()
                    .is_none_or(|f| f.modes_t() == 0)
                {
                    return Err(LinearizeError::NotTwisting { link: link.clone() });
                }
                OutputKind::Twist { body }
            }
            Output::EndPointAngle(link) => {
                let body = self.flexible_body(link, "end-point angle")?;
                let (hub, axis) = self
                    .hub_joint(body)
                    .ok_or_else(|| LinearizeError::NoHubJoint { link: link.clone() })?;
                OutputKind::EndPoint { body, hub, axis }
            }
            Output::EndPointPosition { point, axis } => {
                if *axis > 2 {
                    return Err(LinearizeError::InvalidOption {
                        option: "end-point axis",
                        value: axis.to_string(),
                        reason: "must be 0, 1 or 2",
                    });
                }
                OutputKind::Position {
                    frame: Box::new(
                        point
                            .as_ref()
                            .unwrap_or(&self.end_point)
                            .resolve(self.model)?,
                    ),
                    axis: *axis,
                }
            }
            Output::Sensor(name) => {
                let sensor = self
                    .model
                    .sensors()
                    .iter()
                    .find(|s| s.name() == name)
                    .ok_or_else(|| LinearizeError::UnknownSensor {
                        name: name.clone(),
                        suggestion: nearest(name, self.model.sensors().iter().map(|s| s.name())),
                    })?;
                match sensor {
                    Sensor::StrainGauge {
                        link,
                        station,
                        face,
                        offset,
                        gauge_factor,
                        ..
                    } => {
                        let (y, z) = match face {
                            Face::PlusY => (*offset, 0.0),
                            Face::MinusY => (-offset, 0.0),
                            Face::PlusZ => (0.0, *offset),
                            Face::MinusZ => (0.0, -offset),
                        };
                        OutputKind::Strain {
                            body: self.flexible_body(link, "strain gauge")?,
                            station: *station,
                            y,
                            z,
                            gain: *gauge_factor,
                        }
                    }
                    Sensor::Angle { joint, gain, .. } => OutputKind::Angle {
                        coordinate: coord(joint)?,
                        gain: *gain,
                    },
                    Sensor::Tachometer { joint, gain, .. } => OutputKind::Rate {
                        coordinate: coord(joint)?,
                        gain: *gain,
                    },
                }
            }
        })
    }

    /// The nearest revolute joint above `body` through fixed joints on rigid links: its coordinate and its
    /// axis in `body`'s frame.
    fn hub_joint(&self, body: usize) -> Option<(usize, Vector3<f64>)> {
        let bodies = &self.model.bodies;
        // R maps vectors of the current body's frame into `body`'s frame.
        let mut rot = Matrix3::identity();
        let mut b = body;
        loop {
            let bd = &bodies[b];
            match (bd.motion, bd.coordinate) {
                (Motion::Revolute, Some(c)) => return Some((c, rot * bd.axis)),
                (Motion::Fixed, _) => {}
                _ => return None,
            }
            let p = bd.parent?;
            if matches!(bd.mount, Mount::Beam(_)) {
                return None;
            }
            // The child frame relative to the parent is R_mount; a vector of the parent frame is
            // R_mountᵀ v in the child's.
            rot *= bd.mount_rotation.transpose();
            b = p;
        }
    }

    pub(super) fn plan(&self, op: &OperatingPoint) -> Result<Plan, LinearizeError> {
        let model = self.model;
        let nq = model.nq();
        let inputs = self
            .inputs
            .iter()
            .map(|i| self.resolve_input(i, &self.drives))
            .collect::<Result<Vec<_>, _>>()?;
        let outputs = self
            .outputs
            .iter()
            .map(|o| self.resolve_output(o))
            .collect::<Result<Vec<_>, _>>()?;
        let mut prescribed = vec![false; nq];
        let mut accel_input = vec![false; nq];
        for (s, j) in self.joints.iter().enumerate() {
            prescribed[j.coordinate] = self.drives[s] == JointDrive::Prescribed;
        }
        for i in &inputs {
            if let InputKind::Prescribed { coordinate } = i {
                accel_input[*coordinate] = true;
            }
        }
        let states: Vec<usize> = (0..nq)
            .filter(|&c| !prescribed[c] || accel_input[c])
            .collect();
        let mut state_of = vec![None; nq];
        let (mut free, mut free_states) = (Vec::new(), Vec::new());
        let mut prescribed_inputs = Vec::new();
        for (k, &c) in states.iter().enumerate() {
            state_of[c] = Some(k);
            if !prescribed[c] {
                free.push(c);
                free_states.push(k);
            }
            // A prescribed coordinate is a state exactly when an input gives its acceleration.
            for (input, i) in inputs.iter().enumerate() {
                if matches!(i, InputKind::Prescribed { coordinate } if *coordinate == c) {
                    prescribed_inputs.push(PrescribedInput {
                        input,
                        coordinate: c,
                        state: k,
                    });
                }
            }
        }
        prescribed_inputs.sort_by_key(|p| p.input);
        let mut currents = Vec::new();
        let mut current_motors = Vec::new();
        let mut current_of = vec![None; self.joints.len()];
        for (s, j) in self.joints.iter().enumerate() {
            if self.drives[s] == JointDrive::Voltage
                && let Some(m) = j.motor
                && m.has_inductance()
            {
                current_of[s] = Some(currents.len());
                currents.push(s);
                current_motors.push(m);
            }
        }
        let mut tip_bodies: Vec<usize> = Vec::new();
        for i in &inputs {
            if let InputKind::TipForce { body, .. } = i
                && !tip_bodies.contains(body)
            {
                tip_bodies.push(*body);
            }
        }
        for (i, v) in &op.inputs {
            if let Input::TipForce { link, .. } = i
                && *v != 0.0
            {
                let b = self.flexible_body(link, "tip force")?;
                if !tip_bodies.contains(&b) {
                    tip_bodies.push(b);
                }
            }
        }
        Ok(Plan {
            states,
            state_of,
            free,
            free_states,
            prescribed_inputs,
            currents,
            current_motors,
            current_of,
            drives: self.drives.clone(),
            inputs,
            outputs,
            tip_bodies,
        })
    }
}

pub(super) fn state_name(
    names: &[String],
    plan: &Plan,
    joints: &[MovingJoint],
    k: usize,
) -> String {
    let ns = plan.states.len();
    if k < ns {
        format!("q:{}", names[plan.states[k]])
    } else if k < 2 * ns {
        format!("qd:{}", names[plan.states[k - ns]])
    } else {
        format!("i:{}", joints[plan.currents[k - 2 * ns]].name)
    }
}
