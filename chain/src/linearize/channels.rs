//! The public names of what a linearization is about: each joint's drive ([`JointDrive`]), the input
//! channels ([`Input`]) and the output channels ([`Output`]), with their parsers.

use super::error::LinearizeError;
use crate::end_point::EndPoint;
use crate::suggest::{Suggestion, nearest};
use flexlink::Plane;
use std::fmt;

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
const OUTPUT_FORMS: &str = "outputs are q:JOINT, qd:JOINT, tip_w:LINK, tip_v:LINK, twist:LINK, \
     theta_e:LINK, sensor:NAME (or a sensor's bare name), ee_x, ee_y, ee_z (the end point) or \
     ee_x:SPEC, ee_y:SPEC, ee_z:SPEC (SPEC an end point: LINK, FRAME, tip:LINK, origin:LINK, LINK@S)";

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
            suggestion: suggest_input(name),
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

/// The input kinds, the part of a name before `:`.
const INPUT_KINDS: [&str; 7] = ["tau", "u", "f_x", "f_y", "f_z", "a_base", "qdd"];

/// What to suggest for an input name that does not parse: the nearest kind with the argument given, or
/// with the kind's form where the argument cannot be right (no argument; an axis other than x, y, z).
fn suggest_input(name: &str) -> Suggestion {
    let (kind, arg) = name.split_once(':').unwrap_or((name, ""));
    let Suggestion(best) = nearest(kind, INPUT_KINDS);
    Suggestion(best.map(|k| {
        let arg = match k.as_str() {
            "a_base" if axis_index(arg).is_none() => "x|y|z",
            "tau" | "u" | "qdd" if arg.is_empty() => "JOINT",
            "f_x" | "f_y" | "f_z" if arg.is_empty() => "LINK",
            _ => arg,
        };
        format!("{k}:{arg}")
    }))
}

fn axis_index(s: &str) -> Option<usize> {
    AXES.iter().position(|a| *a == s)
}

/// An output channel. Every output is a function of the state (D = 0). Names ([`Output::name`],
/// [`Output::parse`]): `q:<joint>`, `qd:<joint>`, `tip_w:<link>`, `tip_v:<link>`, `twist:<link>`,
/// `theta_e:<link>`, `sensor:<name>`, `ee_x` / `ee_y` / `ee_z`, `ee_x:<end point>` / ….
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
    /// Tip twist θ_t(L) = χ(L)ᵀr of a twisting link (rad, about the link's deformed axis; docs/model.md
    /// §9.3).
    TipTwist(String),
    /// End-point angle θ_e = θ_b + n·ψ(L) (rad) of a flexible link: its hub joint's angle θ_b plus the tip
    /// section's rotation ψ = [0, −v'(L), w'(L)] about the hub axis n (in the link frame). For the paper's
    /// rig, n = [0, sin ζ_L, cos ζ_L] and this is eq. (26) generalised to ζ_L ≠ 0 (docs/model.md §4):
    /// θ_e = θ_b + cos ζ_L w'(L) − sin ζ_L v'(L).
    EndPointAngle(String),
    /// A sensor of the robot file by name: a strain gauge's ΔR/R = gauge_factor·ε (ε = −y w''(x) on a ±y
    /// face, −z v''(x) on a ±z face, docs/urdf-extension.md), an angle sensor's gain·θ, a tachometer's
    /// gain·θ̇.
    Sensor(String),
    /// Position (m) along axis 0, 1, 2 of the world frame of an end point ([`EndPoint`]): `ee_x` the
    /// linearization's ([`Linearization::end_point`](crate::Linearization::end_point)), `ee_x:SPEC`
    /// the one SPEC names (`ee_x:LINK` the link's end: its deformed tip r(L) = [L + u(L), w(L), v(L)]
    /// if it is flexible, else its origin).
    EndPointPosition {
        /// The end point, `None` for the linearization's.
        point: Option<EndPoint>,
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
            Output::TipTwist(l) => format!("twist:{l}"),
            Output::EndPointAngle(l) => format!("theta_e:{l}"),
            Output::Sensor(s) => format!("sensor:{s}"),
            Output::EndPointPosition { point, axis } => match point {
                None => format!("ee_{}", AXES[*axis]),
                Some(p) => format!("ee_{}:{p}", AXES[*axis]),
            },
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
                    "q", "qd", "tip_w", "tip_v", "twist", "theta_e", "sensor", "ee_x", "ee_y",
                    "ee_z",
                ],
            ),
            expected: OUTPUT_FORMS,
        };
        if let Some(axis) = name.strip_prefix("ee_").and_then(axis_index) {
            return Ok(Output::EndPointPosition { point: None, axis });
        }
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
            "twist" => Output::TipTwist(arg.into()),
            "theta_e" => Output::EndPointAngle(arg.into()),
            "sensor" => Output::Sensor(arg.into()),
            "ee_x" | "ee_y" | "ee_z" => Output::EndPointPosition {
                point: Some(EndPoint::parse(arg).map_err(LinearizeError::EndPoint)?),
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
