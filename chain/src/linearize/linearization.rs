//! [`Linearization`]: a set-up (drives, inputs, outputs, the Coulomb option) and its results.

use super::assemble::Scratch;
use super::channels::{Input, JointDrive, Output};
use super::dual::DualScratches;
use super::error::LinearizeError;
use super::operating_point::OperatingPoint;
use super::rigid;
use super::system::LinearSystem;
use crate::autodiff::width::ByWidth;
use crate::end_point::EndPoint;
use crate::model::{ChainModel, CoordinateRole, MovingJoint};
use crate::suggest::{nearest, position};
use crate::workspace::ChainWorkspace;
use std::borrow::Cow;
use std::fmt;

/// A linearization set-up: the model, a drive per joint, the inputs and outputs, and the Coulomb option.
/// Compute with [`Linearization::linearize`]; the scratch (including the dual workspaces) is built on the
/// first call and reused.
///
/// ```
/// use chain::{ChainModel, Input, JointDrive, Linearization, OperatingPoint, Output};
/// let robot = chain::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper_rig_roll0.urdf"))?;
/// let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
/// let mut lin = Linearization::new(&model);
/// lin.drive("motor", JointDrive::Voltage)?
///     .inputs(&[Input::Voltage("motor".into())])?
///     .outputs(&[Output::JointAngle("motor".into()), Output::EndPointAngle("beam".into())])?;
/// let sys = lin.linearize(&OperatingPoint::rest(&model))?;
/// assert_eq!(sys.state_names[0], "q:motor");
/// assert_eq!(sys.state_names.last().unwrap(), "i:motor"); // the motor has inductance
/// assert_eq!((sys.b.ncols(), sys.c.nrows()), (1, 2));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Linearization<'m> {
    pub(super) model: &'m ChainModel,
    pub(super) joints: &'m [MovingJoint],
    pub(super) drives: Vec<JointDrive>,
    pub(super) inputs: Vec<Input>,
    pub(super) outputs: Vec<Output>,
    pub(super) coulomb_velocity: Option<f64>,
    pub(super) scratch: Option<Scratch>,
    pub(super) duals: ByWidth<DualScratches>,
    /// The analytical state Jacobians of all-rigid models ([`rigid`]): on unless switched off.
    pub(super) analytical: bool,
    pub(super) rigid: Option<rigid::RigidScratch>,
    pub(super) names: Option<Names>,
    /// The end point of the `ee_x`, `ee_y`, `ee_z` outputs.
    pub(super) end_point: EndPoint,
}

/// The names of a result, kept from the last linearization with the same states and currents (the
/// setters of inputs, outputs and drives clear them).
pub(super) struct Names {
    pub(super) states: Vec<usize>,
    pub(super) currents: Vec<usize>,
    pub(super) state: Vec<String>,
    pub(super) input: Vec<String>,
    pub(super) output: Vec<String>,
    pub(super) coordinates: Vec<CoordinateRole>,
}

impl fmt::Debug for Linearization<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Linearization")
            .field("robot", &self.model.name)
            .field("drives", &self.drives)
            .field("inputs", &self.inputs)
            .field("outputs", &self.outputs)
            .field("coulomb_velocity", &self.coulomb_velocity)
            .finish_non_exhaustive()
    }
}

impl<'m> Linearization<'m> {
    /// A set-up of `model` (which holds the motors, friction and sensors) with every joint torque-driven,
    /// no inputs and no outputs.
    pub fn new(model: &'m ChainModel) -> Self {
        let joints = model.moving_joints();
        Self {
            model,
            drives: vec![JointDrive::Torque; joints.len()],
            joints,
            inputs: Vec::new(),
            outputs: Vec::new(),
            coulomb_velocity: None,
            scratch: None,
            duals: ByWidth::default(),
            analytical: true,
            rigid: None,
            names: None,
            end_point: EndPoint::Last,
        }
    }

    /// The end point of the outputs `ee_x`, `ee_y`, `ee_z` ([`EndPoint::Last`] unless set).
    ///
    /// # Errors
    /// [`LinearizeError::EndPoint`] if `point` names no link or frame of the model.
    pub fn end_point(&mut self, point: EndPoint) -> Result<&mut Self, LinearizeError> {
        point.resolve(self.model)?;
        self.end_point = point;
        self.forget_plan();
        Ok(self)
    }

    /// Whether the state Jacobians of an all-rigid model come from the analytical inverse-dynamics
    /// derivatives ([`crate::inverse_dynamics_derivatives`], the default) or from the dual-number pass
    /// used for flexible models (the two agree to round-off; `chain/tests/rnea_derivatives.rs`).
    pub fn analytical_rigid_derivatives(&mut self, enabled: bool) -> &mut Self {
        self.analytical = enabled;
        self
    }

    /// The moving joints, in coordinate order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Drops what was sized and named for the previous drives, inputs and outputs (the scratch buffers and
    /// the cached result names); the next linearization rebuilds them.
    pub(super) fn forget_plan(&mut self) {
        self.names = None;
        self.scratch = None;
    }

    pub(super) fn slot(&self, joint: &str) -> Result<usize, LinearizeError> {
        position(joint, self.joints.iter().map(|j| j.name.as_str())).map_err(|u| {
            LinearizeError::UnknownJoint {
                name: u.name,
                suggestion: u.suggestion,
                known: u.known,
            }
        })
    }

    pub(super) fn body(&self, link: &str) -> Result<usize, LinearizeError> {
        let bodies = &self.model.bodies;
        bodies
            .iter()
            .position(|b| b.name == link)
            .ok_or_else(|| LinearizeError::UnknownLink {
                name: link.to_string(),
                suggestion: nearest(link, bodies.iter().map(|b| b.name.as_str())),
            })
    }

    pub(super) fn flexible_body(
        &self,
        link: &str,
        what: &'static str,
    ) -> Result<usize, LinearizeError> {
        let b = self.body(link)?;
        if self.model.bodies[b].flexible.is_none() {
            return Err(LinearizeError::NotFlexible {
                link: link.to_string(),
                what,
            });
        }
        Ok(b)
    }

    /// Sets the drive of `joint`.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownJoint`] (with a suggestion), [`LinearizeError::NoMotor`] for a voltage
    /// drive on a joint without a DC motor.
    pub fn drive(&mut self, joint: &str, drive: JointDrive) -> Result<&mut Self, LinearizeError> {
        let s = self.slot(joint)?;
        if drive == JointDrive::Voltage && self.joints[s].motor.is_none() {
            return Err(LinearizeError::NoMotor {
                joint: joint.to_string(),
            });
        }
        self.drives[s] = drive;
        self.forget_plan();
        Ok(self)
    }

    /// Selects the inputs (the columns of B), replacing any earlier selection. Each is checked against
    /// the model and the drives set so far.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownJoint`], [`LinearizeError::UnknownLink`], [`LinearizeError::NotFlexible`],
    /// [`LinearizeError::DriveMismatch`], [`LinearizeError::Duplicate`].
    pub fn inputs(&mut self, inputs: &[Input]) -> Result<&mut Self, LinearizeError> {
        for (k, i) in inputs.iter().enumerate() {
            if inputs[..k].contains(i) {
                return Err(LinearizeError::Duplicate {
                    what: "input",
                    name: i.name(),
                });
            }
            self.resolve_input(i, &self.drives)?;
        }
        self.inputs = inputs.to_vec();
        self.forget_plan();
        Ok(self)
    }

    /// Selects the outputs (the rows of C), replacing any earlier selection.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownJoint`], [`LinearizeError::UnknownLink`],
    /// [`LinearizeError::UnknownSensor`], [`LinearizeError::NotFlexible`], [`LinearizeError::NoHubJoint`],
    /// [`LinearizeError::Duplicate`].
    pub fn outputs(&mut self, outputs: &[Output]) -> Result<&mut Self, LinearizeError> {
        for (k, o) in outputs.iter().enumerate() {
            if outputs[..k].contains(o) {
                return Err(LinearizeError::Duplicate {
                    what: "output",
                    name: o.name(),
                });
            }
            self.resolve_output(o)?;
        }
        self.outputs = outputs.to_vec();
        self.forget_plan();
        self.duals = ByWidth::default(); // sized by the output count
        Ok(self)
    }

    /// Includes the smooth Coulomb law −T_c tanh(θ̇/ω_c) with velocity scale `omega_c` (rad/s or m/s), as
    /// the simulator does (`None`, the default, omits it: at θ̇ = 0 its slope T_c/ω_c is an artefact of the
    /// smoothing).
    ///
    /// # Errors
    /// [`LinearizeError::InvalidOption`] for a non-positive ω_c.
    pub fn coulomb_friction(&mut self, omega_c: Option<f64>) -> Result<&mut Self, LinearizeError> {
        if let Some(w) = omega_c
            && !(w.is_finite() && w > 0.0)
        {
            return Err(LinearizeError::InvalidOption {
                option: "coulomb_velocity",
                value: w.to_string(),
                reason: "must be positive and finite",
            });
        }
        self.coulomb_velocity = omega_c;
        Ok(self)
    }

    /// Linearizes about `op`.
    ///
    /// # Errors
    /// Set-up errors ([`LinearizeError::DriveMismatch`] …), [`LinearizeError::OperatingPoint`] and
    /// [`LinearizeError::NonFinite`] for a bad operating point, [`LinearizeError::NotPositiveDefinite`]
    /// naming the state whose mass-matrix pivot fails.
    pub fn linearize(&mut self, op: &OperatingPoint) -> Result<LinearSystem, LinearizeError> {
        let plan = self.plan(op)?;
        let (gravity, currents) = self.check_operating_point(&plan, op)?;
        let model: Cow<'_, ChainModel> = if gravity == self.model.gravity {
            Cow::Borrowed(self.model)
        } else {
            let mut m = self.model.clone();
            m.gravity = gravity;
            Cow::Owned(m)
        };
        let model = model.as_ref();
        let nq = model.nq();
        let values = self.operating_values(&plan, op);
        let mut sc = self.scratch.take().unwrap_or_else(|| Scratch {
            ws: ChainWorkspace::new(model),
            unit: vec![0.0; nq],
            zeros: vec![0.0; nq],
            tau: vec![0.0; nq],
        });
        let result = self.linearize_with(model, &plan, op, &values, &currents, &mut sc);
        self.scratch = Some(sc);
        result
    }

    pub(super) fn role(&self, c: usize) -> CoordinateRole {
        self.model.role(c).clone()
    }

    /// The nonlinear state derivative ẋ = f(x, u) and outputs y = g(x, u) in `f64` for the current set-up,
    /// with the states and inputs ordered as in [`Linearization::linearize`]'s result at `op` (coordinates
    /// that are not states, and input channels that are not selected, keep their values in `op`). For
    /// checks (finite differences) and simulation of the design model; allocates.
    ///
    /// # Errors
    /// As [`Linearization::linearize`], and [`LinearizeError::OperatingPoint`] for `x` or `u` of the wrong
    /// length.
    pub fn evaluate(
        &mut self,
        op: &OperatingPoint,
        x: &[f64],
        u: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), LinearizeError> {
        let plan = self.plan(op)?;
        let ns = plan.states.len();
        let ni = plan.currents.len();
        if x.len() != 2 * ns + ni || u.len() != plan.inputs.len() {
            return Err(LinearizeError::OperatingPoint {
                what: if x.len() != 2 * ns + ni { "x" } else { "u" },
                expected: if x.len() != 2 * ns + ni {
                    2 * ns + ni
                } else {
                    plan.inputs.len()
                },
                given: if x.len() != 2 * ns + ni {
                    x.len()
                } else {
                    u.len()
                },
                names: String::new(),
            });
        }
        // The operating point moved to (x, u).
        let mut p = op.clone();
        for (k, &c) in plan.states.iter().enumerate() {
            p.q[c] = x[k];
            p.qd[c] = x[ns + k];
        }
        for (k, i) in self.inputs.clone().iter().enumerate() {
            p = p.with_input(i.clone(), u[k]);
        }
        p.currents = plan
            .currents
            .iter()
            .enumerate()
            .map(|(k, &s)| (self.joints[s].name.clone(), x[2 * ns + k]))
            .collect();
        let sys = self.linearize(&p)?;
        Ok((sys.state_derivative0, sys.output0))
    }
}
