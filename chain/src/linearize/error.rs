//! Why a linearization could not be set up or computed ([`LinearizeError`]).

use crate::suggest::Suggestion;
use control::ControlError;
use thiserror::Error;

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
    /// A bad end point (`ee_x:SPEC`, [`crate::Linearization::end_point`]).
    #[error(transparent)]
    EndPoint(#[from] crate::end_point::EndPointError),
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
    /// A twist asked of a flexible link without twist modes.
    #[error(
        "link `{link}` does not twist (its <flex:beam> has no modes_t), so it has no tip twist"
    )]
    NotTwisting {
        /// The link.
        link: String,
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
        quantity: NonFiniteQuantity,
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

/// What [`LinearizeError::NonFinite`] found non-finite: a value given at the operating point, or one the
/// dynamics computed there. Displayed in words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum NonFiniteQuantity {
    /// A given coordinate value q.
    Position,
    /// A given coordinate rate q̇.
    Velocity,
    /// A given input value.
    InputValue,
    /// A given motor current.
    Current,
    /// A generalised force of the dynamics at the operating point.
    GeneralisedForce,
    /// An output at the operating point.
    Output,
    /// An entry of the Jacobians.
    JacobianEntry,
}

impl NonFiniteQuantity {
    /// `true` for a value given at the operating point (bad input), `false` for one the dynamics computed.
    pub fn is_given(self) -> bool {
        matches!(
            self,
            Self::Position | Self::Velocity | Self::InputValue | Self::Current
        )
    }
}

impl std::fmt::Display for NonFiniteQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Position => "position",
            Self::Velocity => "velocity",
            Self::InputValue => "input value",
            Self::Current => "current",
            Self::GeneralisedForce => "generalised force",
            Self::Output => "output",
            Self::JacobianEntry => "Jacobian entry",
        })
    }
}
