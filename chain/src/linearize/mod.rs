//! Exact linearization of a chain about any operating point: continuous A, B, C, D with named states,
//! inputs and outputs, the second-order form (M, D, K, B), zero-order-hold discretization and state
//! truncation.
//!
//! # The nonlinear system
//!
//! Each moving joint has a [`JointDrive`]: a torque source (the default), its DC motor fed with a voltage, or
//! prescribed motion. With the free coordinates F (every modal coordinate and the joints that are not
//! prescribed) the equations of motion are the free rows of the inverse dynamics,
//!
//! R_F(q, q̇, q̈) = ID_F(q, q̇, q̈) − τ_F(q, q̇, i, u) = 0,
//!
//! where ID = M(q)q̈ + h(q, q̇) ([`crate::inverse_dynamics`]: Coriolis, centrifugal, gravity, elastic,
//! modal-damping and viscous-friction terms, reflected rotor inertia) and τ holds the joint torques, the
//! motor torques N k_t i with L di/dt = u − R i − k_t N θ̇ (the current is algebraic, i = (u − k_t N θ̇)/R,
//! when L = 0), the generalised forces J_Pᵀ F of tip forces, and optionally the smooth Coulomb law
//! −T_c tanh(θ̇/ω_c) (omitted by default: at θ̇ = 0 its slope T_c/ω_c is an artefact of the smoothing scale).
//! A base translational acceleration a enters as the fictive gravity g − a (model-notes §6, paper eqs.
//! (11)-(12)). A prescribed joint P follows its operating motion; its acceleration can be an input
//! ([`Input::PrescribedAcceleration`]), and then q_P and q̇_P are states with q̈_P = u.
//!
//! # The state and its ordering
//!
//! x = [q_s; q̇_s; i]: the coordinate states s in coordinate order (free coordinates and prescribed joints
//! with an acceleration input), then their rates, then the currents of voltage-driven motors with L > 0.
//! Names: `q:<coordinate>`, `qd:<coordinate>`, `i:<joint>` (e.g. `q:motor`, `qd:beam.w1`, `i:motor`).
//! Units: rad or m, rad/s or m/s, A. Inputs and outputs are named by [`Input::name`] and [`Output::name`];
//! A is in 1/s (and the unit ratios of the states it connects), B in state-rate units per input unit.
//!
//! # How the Jacobians are computed
//!
//! By the implicit-function theorem on R_F = 0: ∂q̈_F/∂z = −M_FF⁻¹ ∂R_F/∂z with ∂R_F/∂q̈ = M (the inverse
//! dynamics is linear in q̈). The operating accelerations q̈_F0 come from an `f64` forward-dynamics solve
//! (M(q₀) by [`crate::mass_matrix`], Cholesky); then ∂R_F/∂(q_s, q̇_s) and the outputs' ∂y/∂(q_s, q̇_s) come
//! from the inverse dynamics evaluated once on vectorized forward-mode duals ([`Jet`], all 2·n_s directions
//! in one pass up to 32, in chunks of 32 beyond, the narrowest of 4, 8, …, 24, 26, 28, 32 that fits: 26 is the
//! elbow-roll arm's 2·13), on dual
//! workspaces built once per [`Linearization`]; no pass allocates. The terms that are linear in the
//! inputs and currents (∂τ/∂u, ∂τ/∂i, the motor equation, J_Pᵀ, the gravity map) and the Coulomb law's
//! slope are exact closed forms in `f64`. [`Jet`] replaces num-dual's `DualSVec64` here for speed (its
//! module documentation gives the measurements); the two agree to round-off.

// Index loops over several coordinate-indexed arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::algorithm::inverse_dynamics::rnea;
use crate::algorithm::kinematics::forward_kinematics;
use crate::algorithm::mass_matrix::mass_matrix;
use crate::description::{Face, RobotDescription, Sensor};
use crate::drives::{JointData, moving_joints};
use crate::graph::CoordinateKind;
use crate::model::{ChainModel, Motion, Mount};
use crate::suggest::{Suggestion, nearest};
use crate::workspace::ChainWorkspace;
use control::{ControlError, zoh};
use flexlink::{Plane, Scalar};
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::borrow::Cow;
use std::fmt;
use thiserror::Error;

mod jet;
mod rigid;
pub use jet::Jet;

/// Why a linearization could not be set up or computed. Each variant names the joint, link, sensor,
/// input, output, coordinate or state at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LinearizeError {
    /// No moving joint has this name.
    #[error("no moving joint `{name}`{suggestion}; the joints are {known}")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The nearest joint name, if any.
        suggestion: Suggestion,
        /// The moving joints, comma-separated.
        known: String,
    },
    /// No link has this name.
    #[error("no link `{name}`{suggestion}")]
    UnknownLink {
        /// The name given.
        name: String,
        /// The nearest link name, if any.
        suggestion: Suggestion,
    },
    /// No sensor has this name.
    #[error("no sensor `{name}`{suggestion}")]
    UnknownSensor {
        /// The name given.
        name: String,
        /// The nearest sensor name, if any.
        suggestion: Suggestion,
    },
    /// No coordinate has this name.
    #[error("no coordinate `{name}`{suggestion}; the coordinates are {known}")]
    UnknownCoordinate {
        /// The name given.
        name: String,
        /// The nearest coordinate name, if any.
        suggestion: Suggestion,
        /// The coordinates, comma-separated.
        known: String,
    },
    /// An input or output name that does not parse.
    #[error("unknown {what} `{name}`{suggestion}; {expected}")]
    UnknownChannel {
        /// `input` or `output`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The nearest valid name, if any.
        suggestion: Suggestion,
        /// The accepted forms.
        expected: &'static str,
    },
    /// An input or output selected twice.
    #[error("{what} `{name}` is selected twice")]
    Duplicate {
        /// `input` or `output`.
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A tip quantity asked of a rigid link.
    #[error("link `{link}` is not flexible (it has no `<flex:beam>`), so it has no {what}")]
    NotFlexible {
        /// The link.
        link: String,
        /// What was asked (tip deflection, tip force, end-point angle).
        what: &'static str,
    },
    /// A voltage on a joint without a DC motor.
    #[error(
        "joint `{joint}` has no DC motor (`<flex:actuator type=\"dc_motor\">`), so it cannot be driven by a voltage"
    )]
    NoMotor {
        /// The joint.
        joint: String,
    },
    /// An input that does not fit the joint's drive.
    #[error("input `{input}` needs joint `{joint}` to be {needs}")]
    DriveMismatch {
        /// The input.
        input: String,
        /// The joint.
        joint: String,
        /// The drive it needs (`voltage-driven`, `prescribed`, `not prescribed`).
        needs: &'static str,
    },
    /// The end-point angle of a link without a moving revolute joint reached through fixed joints on rigid
    /// links.
    #[error(
        "link `{link}` has no revolute joint above it reached through fixed joints on rigid links, so its end-point angle is undefined"
    )]
    NoHubJoint {
        /// The link.
        link: String,
    },
    /// An operating-point vector of the wrong length.
    #[error("operating-point `{what}` has {given} values, the model has {expected} ({names})")]
    OperatingPoint {
        /// `q` or `qd`.
        what: &'static str,
        /// Values expected.
        expected: usize,
        /// Values given.
        given: usize,
        /// The coordinate names, comma-separated.
        names: String,
    },
    /// A non-finite value at the operating point (given, or of the dynamics there).
    #[error("non-finite {quantity} of `{name}` at the operating point")]
    NonFinite {
        /// The coordinate, state, input or output.
        name: String,
        /// What is non-finite.
        quantity: &'static str,
    },
    /// The mass-matrix block of the free coordinates is not positive definite at the operating point: the
    /// Cholesky pivot of this state is not positive (a free coordinate without inertia, or deflections
    /// outside the small-deflection range).
    #[error(
        "the mass matrix of the free coordinates is not positive definite at the operating point: pivot of state `{state}` is {pivot:e} (a free coordinate without inertia, or deflections outside the small-deflection range)"
    )]
    NotPositiveDefinite {
        /// The state whose pivot failed (`qd:<coordinate>`).
        state: String,
        /// The pivot.
        pivot: f64,
    },
    /// The robot description does not contain a joint of the model.
    #[error(
        "the robot description has no joint `{joint}` of the model (built from another robot?)"
    )]
    ModelMismatch {
        /// The joint.
        joint: String,
    },
    /// No state has this name (state selection).
    #[error("no state `{name}`{suggestion}")]
    UnknownState {
        /// The name given.
        name: String,
        /// The nearest state name.
        suggestion: Suggestion,
    },
    /// An option out of range.
    #[error("option `{option}` = {value} {reason}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// The value.
        value: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The discretization failed.
    #[error("discretization: {0}")]
    Discretize(#[from] ControlError),
}

/// How a moving joint is driven in the linearization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum JointDrive {
    /// A torque (or force) source: the joint torque is its operating value plus any
    /// [`Input::JointTorque`].
    #[default]
    Torque,
    /// The joint's DC motor fed with a voltage ([`Input::Voltage`]); back-EMF damping included, the current
    /// a state when the motor has inductance.
    Voltage,
    /// Prescribed motion: q, q̇ of the operating point, q̈ its [`Input::PrescribedAcceleration`] value.
    Prescribed,
}

/// An input channel. Names ([`Input::name`], [`Input::parse`]): `tau:<joint>`, `u:<joint>`,
/// `f_x:<link>` / `f_y:<link>` / `f_z:<link>`, `a_base:x` / `a_base:y` / `a_base:z`, `qdd:<joint>`.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Input {
    /// Torque (N·m) or force (N) at a joint, added to its drive.
    JointTorque(String),
    /// Armature voltage (V) of a voltage-driven joint's DC motor.
    Voltage(String),
    /// Force (N) at the tip of a flexible link along axis 0, 1, 2 = x, y, z of the link frame (the frame
    /// at the clamp, which moves with the joints but not with the deflection; y and z are the principal
    /// axes of the section, so `f_y` drives w and `f_z` drives v).
    TipForce {
        /// The flexible link.
        link: String,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// Translational acceleration (m/s²) of the root along axis 0, 1, 2 of the root frame: a disturbance
    /// that enters as the fictive gravity g − a.
    BaseAcceleration(usize),
    /// Acceleration (rad/s² or m/s²) of a prescribed joint.
    PrescribedAcceleration(String),
}

const AXES: [&str; 3] = ["x", "y", "z"];
const INPUT_FORMS: &str =
    "inputs are tau:JOINT, u:JOINT, f_x:LINK, f_y:LINK, f_z:LINK, a_base:x|y|z, qdd:JOINT";
const OUTPUT_FORMS: &str = "outputs are q:JOINT, qd:JOINT, tip_w:LINK, tip_v:LINK, theta_e:LINK, \
     sensor:NAME (or a sensor's bare name), ee_x:LINK, ee_y:LINK, ee_z:LINK";

impl Input {
    /// The channel's name.
    pub fn name(&self) -> String {
        match self {
            Input::JointTorque(j) => format!("tau:{j}"),
            Input::Voltage(j) => format!("u:{j}"),
            Input::TipForce { link, axis } => format!("f_{}:{link}", AXES[*axis]),
            Input::BaseAcceleration(a) => format!("a_base:{}", AXES[*a]),
            Input::PrescribedAcceleration(j) => format!("qdd:{j}"),
        }
    }

    /// Parses a channel name (see [`Input`]); names of joints and links are checked when the
    /// linearization is set up.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownChannel`].
    pub fn parse(name: &str) -> Result<Self, LinearizeError> {
        let err = || LinearizeError::UnknownChannel {
            what: "input",
            name: name.to_string(),
            suggestion: nearest(
                name.split(':').next().unwrap_or(""),
                ["tau", "u", "f_x", "f_y", "f_z", "a_base", "qdd"],
            ),
            expected: INPUT_FORMS,
        };
        let (kind, arg) = name.split_once(':').ok_or_else(err)?;
        if arg.is_empty() {
            return Err(err());
        }
        Ok(match kind {
            "tau" => Input::JointTorque(arg.into()),
            "u" => Input::Voltage(arg.into()),
            "qdd" => Input::PrescribedAcceleration(arg.into()),
            "f_x" | "f_y" | "f_z" => Input::TipForce {
                link: arg.into(),
                axis: axis_index(&kind[2..]).ok_or_else(err)?,
            },
            "a_base" => Input::BaseAcceleration(axis_index(arg).ok_or_else(err)?),
            _ => return Err(err()),
        })
    }
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

fn axis_index(s: &str) -> Option<usize> {
    AXES.iter().position(|a| *a == s)
}

/// An output channel. Every output is a function of the state (D = 0). Names ([`Output::name`],
/// [`Output::parse`]): `q:<joint>`, `qd:<joint>`, `tip_w:<link>`, `tip_v:<link>`, `theta_e:<link>`,
/// `sensor:<name>`, `ee_x:<link>` / `ee_y:<link>` / `ee_z:<link>`.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Output {
    /// Joint angle (rad) or position (m). For a prescribed joint without an acceleration input the
    /// deviation is identically zero (a zero row).
    JointAngle(String),
    /// Joint rate (rad/s or m/s).
    JointRate(String),
    /// Tip deflection of a flexible link (m): w(L) = φ(L)ᵀq along the link's y axis ([`Plane::W`]) or
    /// v(L) = φ(L)ᵀp along z ([`Plane::V`]).
    TipDeflection {
        /// The flexible link.
        link: String,
        /// The plane.
        plane: Plane,
    },
    /// End-point angle θ_e = θ_b + n·ψ(L) (rad) of a flexible link: its hub joint's angle θ_b plus the tip
    /// section's rotation ψ = [0, −v'(L), w'(L)] about the hub axis n (in the link frame). For the paper's
    /// rig, n = [0, sin ζ_L, cos ζ_L] and this is eq. (26) generalised to ζ_L ≠ 0 (model-notes §4):
    /// θ_e = θ_b + cos ζ_L w'(L) − sin ζ_L v'(L).
    EndPointAngle(String),
    /// A sensor of the robot file by name: a strain gauge's ΔR/R = gauge_factor·ε (ε = −y w''(x) on a ±y
    /// face, −z v''(x) on a ±z face, docs/urdf-extension.md), an angle sensor's gain·θ, a tachometer's
    /// gain·θ̇.
    Sensor(String),
    /// Position (m) along axis 0, 1, 2 of the root frame of a link's origin, or of a flexible link's
    /// deformed tip r(L) = [L + u(L), w(L), v(L)].
    EndEffector {
        /// The link.
        link: String,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
}

impl Output {
    /// The channel's name.
    pub fn name(&self) -> String {
        match self {
            Output::JointAngle(j) => format!("q:{j}"),
            Output::JointRate(j) => format!("qd:{j}"),
            Output::TipDeflection { link, plane } => match plane {
                Plane::W => format!("tip_w:{link}"),
                Plane::V => format!("tip_v:{link}"),
            },
            Output::EndPointAngle(l) => format!("theta_e:{l}"),
            Output::Sensor(s) => format!("sensor:{s}"),
            Output::EndEffector { link, axis } => format!("ee_{}:{link}", AXES[*axis]),
        }
    }

    /// Parses a channel name (see [`Output`]); a name without a `kind:` prefix is a sensor's name.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownChannel`].
    pub fn parse(name: &str) -> Result<Self, LinearizeError> {
        let err = || LinearizeError::UnknownChannel {
            what: "output",
            name: name.to_string(),
            suggestion: nearest(
                name.split(':').next().unwrap_or(""),
                [
                    "q", "qd", "tip_w", "tip_v", "theta_e", "sensor", "ee_x", "ee_y", "ee_z",
                ],
            ),
            expected: OUTPUT_FORMS,
        };
        let Some((kind, arg)) = name.split_once(':') else {
            return if name.is_empty() {
                Err(err())
            } else {
                Ok(Output::Sensor(name.into()))
            };
        };
        if arg.is_empty() {
            return Err(err());
        }
        Ok(match kind {
            "q" => Output::JointAngle(arg.into()),
            "qd" => Output::JointRate(arg.into()),
            "tip_w" => Output::TipDeflection {
                link: arg.into(),
                plane: Plane::W,
            },
            "tip_v" => Output::TipDeflection {
                link: arg.into(),
                plane: Plane::V,
            },
            "theta_e" => Output::EndPointAngle(arg.into()),
            "sensor" => Output::Sensor(arg.into()),
            "ee_x" | "ee_y" | "ee_z" => Output::EndEffector {
                link: arg.into(),
                axis: axis_index(&kind[3..]).ok_or_else(err)?,
            },
            _ => return Err(err()),
        })
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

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

/// What a coordinate state is, for reports (which link and plane a mode lives in).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CoordinateRole {
    /// A joint coordinate.
    Joint {
        /// The joint.
        joint: String,
    },
    /// A modal coordinate of a flexible link.
    Modal {
        /// The link.
        link: String,
        /// The plane (w along y, v along z of the link frame).
        plane: Plane,
        /// 1-based mode number.
        mode: usize,
    },
}

/// The second-order form over the coordinate states s: M q̈_s + D q̇_s + K q_s = B u + G i (deviations from
/// the operating point; for a prescribed joint with an acceleration input its row is q̈_P = u).
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderForm {
    /// The coordinate names of s.
    pub coordinates: Vec<String>,
    /// Mass M (kg, kg·m, kg·m²), rows of free coordinates = ∂R/∂q̈.
    pub mass: DMatrix<f64>,
    /// Damping D = ∂R/∂q̇ (modal damping, friction, back-EMF, gyroscopic terms).
    pub damping: DMatrix<f64>,
    /// Stiffness K = ∂R/∂q (elastic, geometric, gravity, centrifugal terms).
    pub stiffness: DMatrix<f64>,
    /// Input matrix B (columns: the inputs).
    pub input: DMatrix<f64>,
    /// Current coupling G (columns: the current states; N k_t on the motor's joint row).
    pub current: DMatrix<f64>,
    /// The symmetric mass matrix M(q₀) restricted to s (for kinetic energies; equals `mass` when no
    /// joint is prescribed).
    pub kinetic_mass: DMatrix<f64>,
}

/// The linearized system ẋ = A x + B u, y = C x + D u in deviations from the operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// Robot name.
    pub robot: String,
    /// A, n × n.
    pub a: DMatrix<f64>,
    /// B, n × m.
    pub b: DMatrix<f64>,
    /// C, p × n.
    pub c: DMatrix<f64>,
    /// D, p × m (zero: every output is a function of the state).
    pub d: DMatrix<f64>,
    /// State names (`q:<coordinate>`, `qd:<coordinate>`, `i:<joint>`).
    pub state_names: Vec<String>,
    /// Input names ([`Input::name`]).
    pub input_names: Vec<String>,
    /// Output names ([`Output::name`]).
    pub output_names: Vec<String>,
    /// The role of each coordinate state (the first `coordinates.len()` states are their q, the next their
    /// q̇).
    pub coordinates: Vec<CoordinateRole>,
    /// x₀.
    pub state0: Vec<f64>,
    /// u₀.
    pub input0: Vec<f64>,
    /// y₀.
    pub output0: Vec<f64>,
    /// f(x₀, u₀) = ẋ at the operating point (zero at an equilibrium).
    pub state_derivative0: Vec<f64>,
    /// The second-order form of the coordinate states.
    pub second_order: SecondOrderForm,
}

/// A zero-order-hold discretization x_{k+1} = Φ x_k + Γ u_k, y_k = C x_k + D u_k.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteSystem {
    /// Sample time (s).
    pub sample_time: f64,
    /// Φ = e^{AT}.
    pub phi: DMatrix<f64>,
    /// Γ = ∫₀ᵀ e^{As} ds B.
    pub gamma: DMatrix<f64>,
    /// C.
    pub c: DMatrix<f64>,
    /// D.
    pub d: DMatrix<f64>,
    /// State names.
    pub state_names: Vec<String>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
}

impl LinearSystem {
    /// Number of states.
    pub fn nx(&self) -> usize {
        self.state_names.len()
    }

    /// The index of state `name`.
    pub fn state(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|n| n == name)
    }

    /// Zero-order-hold discretization with sample time `dt` (s) ([`control::zoh`]).
    ///
    /// # Errors
    /// [`LinearizeError::Discretize`] for a non-positive `dt` or a matrix exponential that overflows.
    pub fn discretize(&self, dt: f64) -> Result<DiscreteSystem, LinearizeError> {
        let (phi, gamma) = zoh(&self.a, &self.b, dt)?;
        Ok(DiscreteSystem {
            sample_time: dt,
            phi,
            gamma,
            c: self.c.clone(),
            d: self.d.clone(),
            state_names: self.state_names.clone(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
        })
    }

    /// Truncation to the states named in `keep` (in the system's order): the other states are held at zero
    /// (direct truncation of the assumed-modes basis: dropping `q:beam.v1` and `qd:beam.v1` removes that
    /// mode). The second-order form keeps the coordinates whose q and q̇ are both kept.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownState`] (with a suggestion).
    pub fn select_states(&self, keep: &[&str]) -> Result<LinearSystem, LinearizeError> {
        for k in keep {
            if self.state(k).is_none() {
                return Err(LinearizeError::UnknownState {
                    name: k.to_string(),
                    suggestion: nearest(k, self.state_names.iter().map(String::as_str)),
                });
            }
        }
        let idx: Vec<usize> = (0..self.nx())
            .filter(|&i| keep.contains(&self.state_names[i].as_str()))
            .collect();
        let ns = self.coordinates.len();
        let kept_coordinates: Vec<usize> = (0..ns)
            .filter(|&c| idx.contains(&c) && idx.contains(&(ns + c)))
            .collect();
        let n_i = self.second_order.current.ncols();
        let kept_currents: Vec<usize> = (0..n_i).filter(|&k| idx.contains(&(2 * ns + k))).collect();
        let so = &self.second_order;
        let sub = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| {
            DMatrix::from_fn(r.len(), c.len(), |i, j| m[(r[i], c[j])])
        };
        let all_u: Vec<usize> = (0..self.b.ncols()).collect();
        let all_y: Vec<usize> = (0..self.c.nrows()).collect();
        Ok(LinearSystem {
            robot: self.robot.clone(),
            a: sub(&self.a, &idx, &idx),
            b: sub(&self.b, &idx, &all_u),
            c: sub(&self.c, &all_y, &idx),
            d: self.d.clone(),
            state_names: idx.iter().map(|&i| self.state_names[i].clone()).collect(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
            coordinates: kept_coordinates
                .iter()
                .map(|&c| self.coordinates[c].clone())
                .collect(),
            state0: idx.iter().map(|&i| self.state0[i]).collect(),
            input0: self.input0.clone(),
            output0: self.output0.clone(),
            state_derivative0: idx.iter().map(|&i| self.state_derivative0[i]).collect(),
            second_order: SecondOrderForm {
                coordinates: kept_coordinates
                    .iter()
                    .map(|&c| so.coordinates[c].clone())
                    .collect(),
                mass: sub(&so.mass, &kept_coordinates, &kept_coordinates),
                damping: sub(&so.damping, &kept_coordinates, &kept_coordinates),
                stiffness: sub(&so.stiffness, &kept_coordinates, &kept_coordinates),
                input: sub(&so.input, &kept_coordinates, &all_u),
                current: sub(&so.current, &kept_coordinates, &kept_currents),
                kinetic_mass: sub(&so.kinetic_mass, &kept_coordinates, &kept_coordinates),
            },
        })
    }

    /// Truncation to the named coordinates (their q and q̇ states) and every current state.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownState`] for a coordinate that is not a state.
    pub fn keep_coordinates(&self, coordinates: &[&str]) -> Result<LinearSystem, LinearizeError> {
        let mut names = Vec::new();
        for c in coordinates {
            names.push(format!("q:{c}"));
            names.push(format!("qd:{c}"));
        }
        names.extend(
            self.state_names
                .iter()
                .filter(|n| n.starts_with("i:"))
                .cloned(),
        );
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        self.select_states(&refs)
    }
}

/// A resolved input channel.
#[derive(Debug, Clone)]
enum InputKind {
    /// Generalised-force direction on a coordinate.
    Torque { coordinate: usize },
    /// Voltage of the joint slot.
    Voltage { slot: usize },
    /// Tip force on a body along an axis.
    TipForce { body: usize, axis: usize },
    /// Base acceleration along an axis.
    Base { axis: usize },
    /// Prescribed acceleration of a coordinate.
    Prescribed { coordinate: usize },
}

/// A resolved output channel.
#[derive(Debug, Clone)]
enum OutputKind {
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
        body: usize,
        axis: usize,
    },
}

/// The layout of one linearization, resolved from the drives, inputs and outputs.
#[derive(Debug, Clone)]
struct Plan {
    /// Coordinate states s.
    states: Vec<usize>,
    /// Position of each coordinate in `states`.
    state_of: Vec<Option<usize>>,
    /// Free coordinates (dynamic rows), in coordinate order.
    free: Vec<usize>,
    /// Slots with a current state, in slot order.
    currents: Vec<usize>,
    /// Per slot: its current state's index among the currents.
    current_of: Vec<Option<usize>>,
    /// Per slot: the drive.
    drives: Vec<JointDrive>,
    inputs: Vec<InputKind>,
    outputs: Vec<OutputKind>,
    /// Bodies with a tip force (an input, or a nonzero operating value).
    tip_bodies: Vec<usize>,
}

/// Per-pass dual scratch, built once per [`Linearization`] and width.
struct DualScratch<const N: usize> {
    ws: ChainWorkspace<Jet<N>>,
    q: Vec<Jet<N>>,
    qd: Vec<Jet<N>>,
    qdd: Vec<Jet<N>>,
    tau: Vec<Jet<N>>,
    unit: Vec<Jet<N>>,
    zeros: Vec<Jet<N>>,
    y: Vec<Jet<N>>,
}

impl<const N: usize> DualScratch<N> {
    fn new(model: &ChainModel, outputs: usize) -> Self {
        let nq = model.nq();
        let z = |n| vec![Jet::<N>::from(0.0); n];
        Self {
            ws: ChainWorkspace::new(model),
            q: z(nq),
            qd: z(nq),
            qdd: z(nq),
            tau: z(nq),
            unit: z(nq),
            zeros: z(nq),
            y: z(outputs),
        }
    }
}

/// The dual scratch of each jet width, built on first use.
#[derive(Default)]
struct Duals {
    w4: Option<DualScratch<4>>,
    w8: Option<DualScratch<8>>,
    w12: Option<DualScratch<12>>,
    w16: Option<DualScratch<16>>,
    w20: Option<DualScratch<20>>,
    w24: Option<DualScratch<24>>,
    w26: Option<DualScratch<26>>,
    w28: Option<DualScratch<28>>,
    w32: Option<DualScratch<32>>,
}

/// The `f64` scratch.
struct Scratch {
    ws: ChainWorkspace<f64>,
    unit: Vec<f64>,
    zeros: Vec<f64>,
    tau: Vec<f64>,
}

/// A linearization set-up: the model, a drive per joint, the inputs and outputs, and the Coulomb option.
/// Compute with [`Linearization::linearize`]; the scratch (including the dual workspaces) is built on the
/// first call and reused.
///
/// ```
/// use chain::{ChainModel, Input, JointDrive, Linearization, OperatingPoint, Output};
/// let robot = chain::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper_rig_roll0.urdf"))?;
/// let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
/// let mut lin = Linearization::new(&robot, &model)?;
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
    robot: &'m RobotDescription,
    model: &'m ChainModel,
    joints: Vec<JointData>,
    drives: Vec<JointDrive>,
    inputs: Vec<Input>,
    outputs: Vec<Output>,
    coulomb_velocity: Option<f64>,
    scratch: Option<Scratch>,
    duals: Duals,
    /// The analytical state Jacobians of all-rigid models ([`rigid`]): on unless switched off.
    analytical: bool,
    rigid: Option<rigid::RigidScratch>,
    names: Option<Names>,
}

/// The names of a result, kept from the last linearization with the same states and currents (the
/// setters of inputs, outputs and drives clear them).
struct Names {
    states: Vec<usize>,
    currents: Vec<usize>,
    state: Vec<String>,
    input: Vec<String>,
    output: Vec<String>,
    coordinates: Vec<CoordinateRole>,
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
    /// A set-up of `model` (built from `robot`, which supplies the motors, friction and sensors) with every
    /// joint torque-driven, no inputs and no outputs.
    ///
    /// # Errors
    /// [`LinearizeError::ModelMismatch`] if `robot` lacks a joint of `model`.
    pub fn new(robot: &'m RobotDescription, model: &'m ChainModel) -> Result<Self, LinearizeError> {
        let joints =
            moving_joints(robot, model).map_err(|joint| LinearizeError::ModelMismatch { joint })?;
        Ok(Self {
            robot,
            model,
            drives: vec![JointDrive::Torque; joints.len()],
            joints,
            inputs: Vec::new(),
            outputs: Vec::new(),
            coulomb_velocity: None,
            scratch: None,
            duals: Duals::default(),
            analytical: true,
            rigid: None,
            names: None,
        })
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
    fn forget_plan(&mut self) {
        self.names = None;
        self.scratch = None;
    }

    fn slot(&self, joint: &str) -> Result<usize, LinearizeError> {
        self.joints
            .iter()
            .position(|j| j.name == joint)
            .ok_or_else(|| LinearizeError::UnknownJoint {
                name: joint.to_string(),
                suggestion: nearest(joint, self.joints.iter().map(|j| j.name.as_str())),
                known: self
                    .joints
                    .iter()
                    .map(|j| format!("`{}`", j.name))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    fn body(&self, link: &str) -> Result<usize, LinearizeError> {
        let bodies = &self.model.bodies;
        bodies
            .iter()
            .position(|b| b.name == link)
            .ok_or_else(|| LinearizeError::UnknownLink {
                name: link.to_string(),
                suggestion: nearest(link, bodies.iter().map(|b| b.name.as_str())),
            })
    }

    fn flexible_body(&self, link: &str, what: &'static str) -> Result<usize, LinearizeError> {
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
        self.duals = Duals::default(); // sized by the output count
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

    fn resolve_input(&self, i: &Input, drives: &[JointDrive]) -> Result<InputKind, LinearizeError> {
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
                if drives[s] != JointDrive::Voltage {
                    return Err(mismatch(j, "voltage-driven"));
                }
                InputKind::Voltage { slot: s }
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

    fn resolve_output(&self, o: &Output) -> Result<OutputKind, LinearizeError> {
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
            Output::EndPointAngle(link) => {
                let body = self.flexible_body(link, "end-point angle")?;
                let (hub, axis) = self
                    .hub_joint(body)
                    .ok_or_else(|| LinearizeError::NoHubJoint { link: link.clone() })?;
                OutputKind::EndPoint { body, hub, axis }
            }
            Output::EndEffector { link, axis } => {
                if *axis > 2 {
                    return Err(LinearizeError::InvalidOption {
                        option: "end-effector axis",
                        value: axis.to_string(),
                        reason: "must be 0, 1 or 2",
                    });
                }
                OutputKind::Position {
                    body: self.body(link)?,
                    axis: *axis,
                }
            }
            Output::Sensor(name) => {
                let sensor = self
                    .robot
                    .sensors
                    .iter()
                    .find(|s| s.name() == name)
                    .ok_or_else(|| LinearizeError::UnknownSensor {
                        name: name.clone(),
                        suggestion: nearest(name, self.robot.sensors.iter().map(|s| s.name())),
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

    fn plan(&self, op: &OperatingPoint) -> Result<Plan, LinearizeError> {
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
        let free: Vec<usize> = (0..nq).filter(|&c| !prescribed[c]).collect();
        let states: Vec<usize> = (0..nq)
            .filter(|&c| !prescribed[c] || accel_input[c])
            .collect();
        let mut state_of = vec![None; nq];
        for (k, &c) in states.iter().enumerate() {
            state_of[c] = Some(k);
        }
        let mut currents = Vec::new();
        let mut current_of = vec![None; self.joints.len()];
        for (s, j) in self.joints.iter().enumerate() {
            if self.drives[s] == JointDrive::Voltage
                && let Some(m) = j.motor
                && m.inductance > 0.0
            {
                current_of[s] = Some(currents.len());
                currents.push(s);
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
            currents,
            current_of,
            drives: self.drives.clone(),
            inputs,
            outputs,
            tip_bodies,
        })
    }

    /// Checks the operating point and returns the effective gravity g − a₀ and the currents.
    fn check_operating_point(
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
                    quantity: if what == "q" { "position" } else { "velocity" },
                });
            }
        }
        let mut base = Vector3::zeros();
        for (i, v) in &op.inputs {
            if !v.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: i.name(),
                    quantity: "input value",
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
        for &s in &plan.currents {
            let j = &self.joints[s];
            let m = j.motor.expect("current states belong to motors");
            let given = op.currents.iter().find(|(n, _)| *n == j.name).map(|c| c.1);
            let u = op.input(&Input::Voltage(j.name.clone()));
            let i = given.unwrap_or(
                (u - m.torque_constant * m.gear_ratio * op.qd[j.coordinate]) / m.resistance,
            );
            if !i.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: format!("i:{}", j.name),
                    quantity: "current",
                });
            }
            currents.push(i);
        }
        Ok((model.gravity - base, currents))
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
        let ns = plan.states.len();
        let nf = plan.free.len();
        let ni = plan.currents.len();
        let nx = 2 * ns + ni;
        let nu = plan.inputs.len();
        let ny = plan.outputs.len();
        let values = self.operating_values(&plan, op);
        let mut sc = self.scratch.take().unwrap_or_else(|| Scratch {
            ws: ChainWorkspace::new(model),
            unit: vec![0.0; nq],
            zeros: vec![0.0; nq],
            tau: vec![0.0; nq],
        });
        let result = self.linearize_with(
            model,
            &plan,
            op,
            &values,
            &currents,
            &mut sc,
            (nq, ns, nf, ni, nx, nu, ny),
        );
        self.scratch = Some(sc);
        result
    }

    /// The operating values of the drive channels, resolved once per linearization (one pass over the
    /// given channels; the first value of a channel listed twice counts, as in [`OperatingPoint::input`]).
    fn operating_values(&self, plan: &Plan, op: &OperatingPoint) -> OpValues {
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

    #[allow(clippy::too_many_arguments)]
    fn linearize_with(
        &mut self,
        model: &ChainModel,
        plan: &Plan,
        op: &OperatingPoint,
        values: &OpValues,
        currents: &[f64],
        sc: &mut Scratch,
        dims: (usize, usize, usize, usize, usize, usize, usize),
    ) -> Result<LinearSystem, LinearizeError> {
        let (nq, ns, nf, ni, nx, nu, ny) = dims;
        let names = &model.coordinate_names;
        // 1. f64: τ₀, M(q₀), h(q₀, q̇₀) and the operating accelerations q̈_F0.
        let mut qdd0 = vec![0.0; nq];
        for (s, j) in self.joints.iter().enumerate() {
            if plan.drives[s] == JointDrive::Prescribed {
                qdd0[j.coordinate] = values.acceleration[s];
            }
        }
        drive_torques(
            &self.joints,
            self.coulomb_velocity,
            plan,
            values,
            &op.qd,
            currents,
            &mut sc.tau,
        );
        for (t, &b) in plan.tip_bodies.iter().enumerate() {
            let f = values.tip[t];
            if f != Vector3::zeros() {
                add_tip_force(
                    model,
                    &mut sc.ws,
                    &op.q,
                    b,
                    &f,
                    &mut sc.unit,
                    &sc.zeros,
                    &mut sc.tau,
                );
            }
        }
        let m = mass_matrix(model, &mut sc.ws, &op.q).clone();
        // r = τ − ID(q, q̇, q̈ with q̈_F = 0).
        rnea(model, &mut sc.ws, &op.q, &op.qd, &qdd0, true);
        let mut r = vec![0.0; nf];
        for (a, &c) in plan.free.iter().enumerate() {
            r[a] = sc.tau[c] - sc.ws.tau[c];
            if !r[a].is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: names[c].clone(),
                    quantity: "generalised force",
                });
            }
        }
        let mff = DMatrix::from_fn(nf, nf, |i, j| m[(plan.free[i], plan.free[j])]);
        let chol = cholesky(&mff).map_err(|(k, pivot)| LinearizeError::NotPositiveDefinite {
            state: format!("qd:{}", names[plan.free[k]]),
            pivot,
        })?;
        let acc_f = chol_solve(&chol, &r);
        for (a, &c) in plan.free.iter().enumerate() {
            qdd0[c] = acc_f[a];
        }
        // 2. Duals: ∂R_F/∂(q_s, q̇_s) and ∂y/∂(q_s, q̇_s).
        let width = 2 * ns;
        let mut jr = DMatrix::<f64>::zeros(nq, width); // rows: every coordinate of R (free used)
        let mut jy = DMatrix::<f64>::zeros(ny, width);
        let mut y0 = vec![0.0; ny];
        // All-rigid models: the analytical derivatives instead of the dual passes.
        let analytical = self.analytical
            && rigid::state_jacobians(
                &mut self.rigid,
                &self.joints,
                plan,
                &op.q,
                &op.qd,
                model,
                &qdd0,
                &mut jr,
                &mut jy,
                &mut y0,
            );
        let mut start = 0;
        // At least one pass (it also evaluates the outputs), unless the analytical path did it all.
        loop {
            if analytical {
                break;
            }
            let left = width - start;
            // The narrowest jet that holds the remaining directions (passes of 32 beyond).
            macro_rules! pass {
                ($field:ident, $n:literal) => {{
                    let d = self
                        .duals
                        .$field
                        .get_or_insert_with(|| DualScratch::new(model, ny));
                    dual_pass(
                        &self.joints,
                        plan,
                        op,
                        values,
                        model,
                        currents,
                        &qdd0,
                        d,
                        start,
                        &mut jr,
                        &mut jy,
                        &mut y0,
                    );
                    start += $n;
                }};
            }
            match left {
                0..=4 => pass!(w4, 4),
                5..=8 => pass!(w8, 8),
                9..=12 => pass!(w12, 12),
                13..=16 => pass!(w16, 16),
                17..=20 => pass!(w20, 20),
                21..=24 => pass!(w24, 24),
                25..=26 => pass!(w26, 26),
                27..=28 => pass!(w28, 28),
                _ => pass!(w32, 32),
            }
            if start >= width {
                break;
            }
        }
        // The smooth Coulomb law's slope: ∂R/∂q̇ = +(T_c/ω_c)(1 − tanh²(q̇/ω_c)).
        if let Some(w) = self.coulomb_velocity {
            for j in &self.joints {
                if let (true, Some(s)) = (j.coulomb > 0.0, plan.state_of[j.coordinate]) {
                    let t = (op.qd[j.coordinate] / w).tanh();
                    jr[(j.coordinate, ns + s)] += j.coulomb / w * (1.0 - t * t);
                }
            }
        }
        for (k, v) in y0.iter().enumerate() {
            if !v.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: self.outputs[k].name(),
                    quantity: "output",
                });
            }
        }
        // 3. ∂R_F/∂u and ∂R_F/∂i in closed form (f64); the motor rows.
        let mut ru = DMatrix::<f64>::zeros(nf, nu); // ∂R_F/∂u
        let mut bi = DMatrix::<f64>::zeros(ni, nu); // ∂(di/dt)/∂u
        let mut qdd_p_input = DMatrix::<f64>::zeros(ns, nu); // q̈_P = u rows
        let mut mass_cols_p: Vec<(usize, usize)> = Vec::new(); // (input, coordinate) of prescribed inputs
        for (k, inp) in plan.inputs.iter().enumerate() {
            match inp {
                InputKind::Torque { coordinate } => {
                    if let Some(a) = plan.free.iter().position(|c| c == coordinate) {
                        ru[(a, k)] = -1.0;
                    }
                }
                InputKind::Voltage { slot } => {
                    let j = &self.joints[*slot];
                    let mo = j.motor.expect("voltage inputs are checked to have a motor");
                    match plan.current_of[*slot] {
                        Some(ci) => bi[(ci, k)] = 1.0 / mo.inductance,
                        None => {
                            if let Some(a) = plan.free.iter().position(|c| *c == j.coordinate) {
                                ru[(a, k)] = -mo.gear_ratio * mo.torque_constant / mo.resistance;
                            }
                        }
                    }
                }
                InputKind::TipForce { body, axis } => {
                    let mut f = Vector3::zeros();
                    f[*axis] = 1.0;
                    sc.tau.iter_mut().for_each(|t| *t = 0.0);
                    add_tip_force(
                        model,
                        &mut sc.ws,
                        &op.q,
                        *body,
                        &f,
                        &mut sc.unit,
                        &sc.zeros,
                        &mut sc.tau,
                    );
                    for (a, &c) in plan.free.iter().enumerate() {
                        ru[(a, k)] = -sc.tau[c];
                    }
                }
                InputKind::Base { axis } => {
                    // ID is affine in the gravity: ∂ID/∂g_k = ID(g = e_k) − ID(g = 0) at (q₀, 0, 0), and
                    // g_eff = g − a, so ∂R/∂a_k = −∂ID/∂g_k.
                    let mut mk = model.clone();
                    mk.gravity = Vector3::zeros();
                    mk.gravity[*axis] = 1.0;
                    rnea(&mk, &mut sc.ws, &op.q, &sc.zeros, &sc.zeros, false);
                    let without: Vec<f64> = sc.ws.tau.iter().copied().collect();
                    rnea(&mk, &mut sc.ws, &op.q, &sc.zeros, &sc.zeros, true);
                    for (a, &c) in plan.free.iter().enumerate() {
                        ru[(a, k)] = -(sc.ws.tau[c] - without[c]);
                    }
                }
                InputKind::Prescribed { coordinate } => {
                    for (a, &c) in plan.free.iter().enumerate() {
                        ru[(a, k)] = m[(c, *coordinate)];
                    }
                    let s = plan.state_of[*coordinate].expect("prescribed inputs are states");
                    qdd_p_input[(s, k)] = 1.0;
                    mass_cols_p.push((k, *coordinate));
                }
            }
        }
        // ∂R_F/∂i = −N k_t on the motor's row.
        let mut r_i = DMatrix::<f64>::zeros(nf, ni);
        for (ci, &s) in plan.currents.iter().enumerate() {
            let j = &self.joints[s];
            let mo = j.motor.expect("current states belong to motors");
            if let Some(a) = plan.free.iter().position(|c| *c == j.coordinate) {
                r_i[(a, ci)] = -mo.gear_ratio * mo.torque_constant;
            }
        }
        // 4. Assemble.
        let jr_f = DMatrix::from_fn(nf, width, |i, j| jr[(plan.free[i], j)]);
        let acc_x = chol_solve_negated(&chol, &jr_f); // ∂q̈_F/∂(q_s, q̇_s)
        let acc_i = chol_solve_negated(&chol, &r_i);
        let acc_u = chol_solve_negated(&chol, &ru);
        let mut a = DMatrix::<f64>::zeros(nx, nx);
        let mut b = DMatrix::<f64>::zeros(nx, nu);
        for k in 0..ns {
            a[(k, ns + k)] = 1.0;
        }
        for (fa, &c) in plan.free.iter().enumerate() {
            let row = ns + plan.state_of[c].expect("free coordinates are states");
            for j in 0..width {
                a[(row, j)] = acc_x[(fa, j)];
            }
            for ci in 0..ni {
                a[(row, 2 * ns + ci)] = acc_i[(fa, ci)];
            }
            for k in 0..nu {
                b[(row, k)] = acc_u[(fa, k)];
            }
        }
        for s in 0..ns {
            for k in 0..nu {
                if qdd_p_input[(s, k)] != 0.0 {
                    b[(ns + s, k)] = qdd_p_input[(s, k)];
                }
            }
        }
        let mut xdot0 = vec![0.0; nx];
        for (k, &c) in plan.states.iter().enumerate() {
            xdot0[k] = op.qd[c];
            xdot0[ns + k] = qdd0[c];
        }
        for (ci, &s) in plan.currents.iter().enumerate() {
            let j = &self.joints[s];
            let mo = j.motor.expect("current states belong to motors");
            let row = 2 * ns + ci;
            a[(row, row)] = -mo.resistance / mo.inductance;
            if let Some(st) = plan.state_of[j.coordinate] {
                a[(row, ns + st)] = -mo.torque_constant * mo.gear_ratio / mo.inductance;
            }
            for k in 0..nu {
                b[(row, k)] = bi[(ci, k)];
            }
            let u = op.input(&Input::Voltage(j.name.clone()));
            xdot0[row] = (u
                - mo.resistance * currents[ci]
                - mo.torque_constant * mo.gear_ratio * op.qd[j.coordinate])
                / mo.inductance;
        }
        if let Some(k) = a.iter().position(|v| !v.is_finite()) {
            return Err(LinearizeError::NonFinite {
                name: state_name(names, plan, &self.joints, k % nx),
                quantity: "Jacobian entry",
            });
        }
        let mut c = DMatrix::<f64>::zeros(ny, nx);
        for o in 0..ny {
            for j in 0..width {
                c[(o, j)] = jy[(o, j)];
            }
        }
        // Second-order form over s.
        let mut so_m = DMatrix::<f64>::zeros(ns, ns);
        let mut so_d = DMatrix::<f64>::zeros(ns, ns);
        let mut so_k = DMatrix::<f64>::zeros(ns, ns);
        let mut so_b = DMatrix::<f64>::zeros(ns, nu);
        let mut so_g = DMatrix::<f64>::zeros(ns, ni);
        for (fa, &cf) in plan.free.iter().enumerate() {
            let row = plan.state_of[cf].expect("free coordinates are states");
            for (s2, &c2) in plan.states.iter().enumerate() {
                so_m[(row, s2)] = m[(cf, c2)];
                so_k[(row, s2)] = jr_f[(fa, s2)];
                so_d[(row, s2)] = jr_f[(fa, ns + s2)];
            }
            for k in 0..nu {
                so_b[(row, k)] = -ru[(fa, k)];
            }
            for &(k, _) in &mass_cols_p {
                so_b[(row, k)] = 0.0; // M_FP q̈_P sits in the mass columns
            }
            for ci in 0..ni {
                so_g[(row, ci)] = -r_i[(fa, ci)];
            }
        }
        for &(k, cp) in &mass_cols_p {
            let s = plan.state_of[cp].expect("prescribed inputs are states");
            so_m[(s, s)] = 1.0;
            so_b[(s, k)] = 1.0;
        }
        let kinetic_mass = DMatrix::from_fn(ns, ns, |i, j| m[(plan.states[i], plan.states[j])]);
        let mut state0 = vec![0.0; nx];
        for (k, &cc) in plan.states.iter().enumerate() {
            state0[k] = op.q[cc];
            state0[ns + k] = op.qd[cc];
        }
        state0[2 * ns..].copy_from_slice(currents);
        if !self
            .names
            .as_ref()
            .is_some_and(|n| n.states == plan.states && n.currents == plan.currents)
        {
            self.names = Some(Names {
                states: plan.states.clone(),
                currents: plan.currents.clone(),
                state: (0..nx)
                    .map(|k| state_name(names, plan, &self.joints, k))
                    .collect(),
                input: self.inputs.iter().map(Input::name).collect(),
                output: self.outputs.iter().map(Output::name).collect(),
                coordinates: plan.states.iter().map(|&cc| self.role(cc)).collect(),
            });
        }
        let cached = self.names.as_ref().expect("names set above");
        Ok(LinearSystem {
            robot: model.name.clone(),
            a,
            b,
            c,
            d: DMatrix::zeros(ny, nu),
            state_names: cached.state.clone(),
            input_names: cached.input.clone(),
            output_names: cached.output.clone(),
            coordinates: cached.coordinates.clone(),
            state0,
            input0: self.inputs.iter().map(|i| op.input(i)).collect(),
            output0: y0,
            state_derivative0: xdot0,
            second_order: SecondOrderForm {
                coordinates: plan.states.iter().map(|&cc| names[cc].clone()).collect(),
                mass: so_m,
                damping: so_d,
                stiffness: so_k,
                input: so_b,
                current: so_g,
                kinetic_mass,
            },
        })
    }

    fn role(&self, c: usize) -> CoordinateRole {
        match self.robot.graph.coordinates()[c].kind {
            CoordinateKind::Joint { joint } => CoordinateRole::Joint {
                joint: self.robot.joints[joint].name.clone(),
            },
            CoordinateKind::Modal { link, plane, mode } => CoordinateRole::Modal {
                link: self.robot.links[link].name.clone(),
                plane,
                mode: mode + 1,
            },
        }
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

fn state_name(names: &[String], plan: &Plan, joints: &[JointData], k: usize) -> String {
    let ns = plan.states.len();
    if k < ns {
        format!("q:{}", names[plan.states[k]])
    } else if k < 2 * ns {
        format!("qd:{}", names[plan.states[k - ns]])
    } else {
        format!("i:{}", joints[plan.currents[k - 2 * ns]].name)
    }
}

/// The operating values of the drive channels: per joint slot, and per tip-force body of the plan.
struct OpValues {
    torque: Vec<f64>,
    voltage: Vec<f64>,
    acceleration: Vec<f64>,
    tip: Vec<Vector3<f64>>,
}

/// The joint, motor and friction torques τ(q̇, i, u₀) (tip forces apart), generic over the scalar.
#[allow(clippy::too_many_arguments)]
fn drive_torques<S: Scalar>(
    joints: &[JointData],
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
                None => {
                    (qd[c].clone() * (-m.torque_constant * m.gear_ratio) + values.voltage[s])
                        / m.resistance
                }
            };
            t += i * (m.gear_ratio * m.torque_constant);
        }
        if let Some(w) = coulomb_velocity
            && j.coulomb > 0.0
        {
            t -= (qd[c].clone() / w).tanh() * j.coulomb;
        }
        tau[c] = t;
    }
}

/// One dual pass over directions `start .. start + N` of (q_s, q̇_s): the columns of ∂ID/∂z − ∂τ/∂z (all
/// coordinate rows) into `jr` and of ∂y/∂z into `jy`; y₀ into `y0`. No allocation.
#[allow(clippy::too_many_arguments)]
fn dual_pass<const N: usize>(
    joints: &[JointData],
    plan: &Plan,
    op: &OperatingPoint,
    values: &OpValues,
    model: &ChainModel,
    currents: &[f64],
    qdd0: &[f64],
    d: &mut DualScratch<N>,
    start: usize,
    jr: &mut DMatrix<f64>,
    jy: &mut DMatrix<f64>,
    y0: &mut [f64],
) {
    let nq = model.nq();
    let ns = plan.states.len();
    let seed = |value: f64, direction: usize| -> Jet<N> {
        if direction >= start && direction < start + N {
            Jet::seeded(value, direction - start)
        } else {
            Jet::from(value)
        }
    };
    for c in 0..nq {
        match plan.state_of[c] {
            Some(s) => {
                d.q[c] = seed(op.q[c], s);
                d.qd[c] = seed(op.qd[c], ns + s);
            }
            None => {
                d.q[c] = Jet::from(op.q[c]);
                d.qd[c] = Jet::from(op.qd[c]);
            }
        }
        d.qdd[c] = Jet::from(qdd0[c]);
    }
    // τ(q, q̇) in duals; the Coulomb law's slope is added in closed form by the caller (num-dual's tanh
    // overflows to NaN for |θ̇/ω_c| ≳ 700).
    drive_torques(joints, None, plan, values, &d.qd, currents, &mut d.tau);
    for (t, &b) in plan.tip_bodies.iter().enumerate() {
        let f0 = values.tip[t];
        if f0 == Vector3::zeros() {
            continue; // no state dependence at zero force (its B column is in f64)
        }
        let f = f0.map(Jet::<N>::from);
        add_tip_force(
            model,
            &mut d.ws,
            &d.q,
            b,
            &f,
            &mut d.unit,
            &d.zeros,
            &mut d.tau,
        );
    }
    rnea(model, &mut d.ws, &d.q, &d.qd, &d.qdd, true);
    let width = 2 * ns;
    let cols = N.min(width - start);
    for c in 0..nq {
        let r = d.ws.tau[c] - d.tau[c];
        for k in 0..cols {
            jr[(c, start + k)] = r.eps[k];
        }
    }
    // Outputs, from the kinematics the inverse dynamics left in the workspace.
    for (o, kind) in plan.outputs.iter().enumerate() {
        d.y[o] = output_value(model, &d.ws, &d.q, &d.qd, kind);
        y0[o] = d.y[o].re;
        for k in 0..cols {
            jy[(o, start + k)] = d.y[o].eps[k];
        }
    }
}

/// The value of one output from q, q̇ and the kinematics in `ws`.
fn output_value<S: Scalar>(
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
            &q[b.modal_offset..b.modal_offset + f.modes_w() + f.modes_v()],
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
        OutputKind::Position { body, axis } => {
            let st = &ws.bodies[*body];
            let b = &model.bodies[*body];
            match &b.flexible {
                None => st.position_world[*axis].clone(),
                Some(f) => {
                    let qp = &q[b.modal_offset..b.modal_offset + f.modes_w() + f.modes_v()];
                    let [w, v] = flexlink::tip_deflection(f, qp);
                    let u = flexlink::tip_foreshortening(f, qp) + f.params().length;
                    let r = Vector3::new(u, w, v);
                    (&st.position_world + &st.rotation_world * r)[*axis].clone()
                }
            }
        }
    }
}

/// Adds the generalised force J_Pᵀ F of a force `f` (link frame) at the deformed tip P of flexible body
/// `body` to `tau`: Q_c = F·∂v_P/∂q̇_c, with v_P = v + ω×r_P + ṙ_P in the link frame and
/// r_P = [L + u(L), w(L), v(L)], from one velocity pass per coordinate (`unit` is scratch, `zeros` zero).
#[allow(clippy::too_many_arguments)]
fn add_tip_force<S: Scalar>(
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

/// Cholesky factor (lower) of a symmetric matrix; the failing pivot's index and value otherwise.
pub(crate) fn cholesky(m: &DMatrix<f64>) -> Result<DMatrix<f64>, (usize, f64)> {
    let n = m.nrows();
    let mut l = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err((j, d));
        }
        let ljj = d.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    Ok(l)
}

/// Solves L Lᵀ x = r in place (`x` holds r on entry); `l` is column-major n × n.
fn chol_solve_in_place(l: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[i + k * n] * x[k];
        }
        x[i] = s / l[i + i * n];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        let col = &l[i * n..(i + 1) * n];
        for k in i + 1..n {
            s -= col[k] * x[k];
        }
        x[i] = s / col[i];
    }
}

fn chol_solve(l: &DMatrix<f64>, r: &[f64]) -> Vec<f64> {
    let mut x = r.to_vec();
    chol_solve_in_place(l.as_slice(), l.nrows(), &mut x);
    x
}

/// −(L Lᵀ)⁻¹ r for every column of `r` at once: the substitutions of [`chol_solve_in_place`], each
/// column's operations in the same order (so the same results), run across the columns (rows of the
/// transposed right-hand side), which vectorises.
fn chol_solve_negated(l: &DMatrix<f64>, r: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = r.shape();
    if n == 0 || m == 0 {
        return -r;
    }
    let mut xt = -r.transpose(); // m × n: column i is row i of −r
    let x = xt.as_mut_slice();
    let step = |x: &mut [f64], i: usize, k: usize, lik: f64| {
        let (lo, hi) = (i.min(k), i.max(k));
        let (head, tail) = x.split_at_mut(hi * m);
        let (xi, xk) = if i < k {
            (&mut head[lo * m..(lo + 1) * m], &tail[..m])
        } else {
            (&mut tail[..m], &head[lo * m..(lo + 1) * m])
        };
        for (a, b) in xi.iter_mut().zip(xk) {
            *a -= lik * b;
        }
    };
    for i in 0..n {
        for k in 0..i {
            step(x, i, k, l[(i, k)]);
        }
        let d = l[(i, i)];
        for a in &mut x[i * m..(i + 1) * m] {
            *a /= d;
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            step(x, i, k, l[(k, i)]);
        }
        let d = l[(i, i)];
        for a in &mut x[i * m..(i + 1) * m] {
            *a /= d;
        }
    }
    xt.transpose()
}
