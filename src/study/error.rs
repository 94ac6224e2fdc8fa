//! [`StudyError`]: why a study could not be set up or a sample could not be evaluated.

use chain::{LoadError, SimulationError, Suggestion};

/// Why a study failed. Set-up errors (syntax, unknown names, ranges, targets) are the user's input;
/// per-sample errors name the sample's parameter values. The wrapped errors are boxed: they are large and
/// cold.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A parameter, maneuver or metric specification does not parse.
    #[error("`{spec}`: {reason}")]
    Syntax {
        /// The text as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// No parameter has this name.
    #[error(
        "unknown parameter `{name}`{suggestion}; known: zeta_L, zeta_A, payload, width, thickness, length, E, density"
    )]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The nearest known name.
        suggestion: Suggestion,
    },
    /// A parameter name that could name either of two parameters (`m_p`).
    #[error(transparent)]
    ParameterName(chain::ParameterNameError),
    /// No metric has this name.
    #[error(
        "unknown metric `{name}`{suggestion}; known: {}",
        crate::study::METRIC_NAMES
    )]
    UnknownMetric {
        /// The name given.
        name: String,
        /// The nearest known name.
        suggestion: Suggestion,
    },
    /// The end point names no link or frame of the robot, or a tip or station it cannot have.
    #[error(transparent)]
    EndPoint(#[from] chain::EndPointError),
    /// A parameter's interval is not usable.
    #[error("parameter {parameter}: interval [{from}, {to}]: {reason}")]
    Range {
        /// The parameter.
        parameter: String,
        /// Lower bound.
        from: f64,
        /// Upper bound.
        to: f64,
        /// What is wrong.
        reason: String,
    },
    /// The parameter's joint or link cannot be found or does not have what the parameter changes.
    #[error("parameter {parameter}: {reason}")]
    Target {
        /// The parameter.
        parameter: String,
        /// What is missing or ambiguous.
        reason: String,
    },
    /// Two parameters change the same attribute.
    #[error("parameters {first} and {second} change the same attribute")]
    Conflict {
        /// One parameter.
        first: String,
        /// The other.
        second: String,
    },
    /// An option of the study is not usable (sample count, tolerance, band…).
    #[error("{option} = {value}: {reason}")]
    InvalidOption {
        /// The option's name.
        option: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The robot file itself is not well-formed XML.
    #[error("robot file: {reason}")]
    Source {
        /// The parser's message.
        reason: String,
    },
    /// The robot with the sample's values does not load (a non-physical combination, for example).
    #[error("sample {sample}: {source}")]
    Load {
        /// The sample's parameter values, `name = value` joined.
        sample: String,
        /// The loader's error (element, attribute and line of the edited file).
        source: Box<LoadError>,
    },
    /// The maneuver does not fit the robot (an unknown joint, a voltage on a joint without a motor…).
    #[error("maneuver: {source}")]
    Maneuver {
        /// The simulation set-up's error (naming the joint, with a suggestion).
        source: Box<SimulationError>,
    },
    /// A joint of the maneuver, or one to leave free, is in none of the compared designs.
    #[error("{option} `{joint}`: no design has this joint{suggestion}")]
    NoDesignHas {
        /// The option that names it (`maneuver`, `free`).
        option: &'static str,
        /// The joint named.
        joint: String,
        /// The nearest joint of any design.
        suggestion: Suggestion,
    },
    /// The sample's simulation failed (set-up, divergence, step-size collapse…).
    #[error("sample {sample}: {source}")]
    Simulation {
        /// The sample's parameter values.
        sample: String,
        /// The simulation's error (naming time and coordinate).
        source: Box<SimulationError>,
    },
    /// A sample's start pose (its `q:JOINT` parameters) cannot be set.
    #[error("sample {sample}: start pose: {reason}")]
    StartPose {
        /// The sample's parameter values.
        sample: String,
        /// Why (an unknown joint coordinate, a start position that overflows the profile).
        reason: String,
    },
    /// The linearised structure at rest has a non-finite or singular mass or stiffness matrix.
    #[error("sample {sample}: natural frequencies: {reason}")]
    Modes {
        /// The sample's parameter values.
        sample: String,
        /// What went wrong.
        reason: String,
    },
    /// A sample given to resume a sweep does not belong to it.
    #[error("resumed sample {index}: {reason}")]
    Resume {
        /// Its index in the sampling.
        index: usize,
        /// What does not match.
        reason: String,
    },
    /// A sweep's journal does not belong to the study or does not parse.
    #[error("journal line {line}: {reason}")]
    Journal {
        /// The line (from 1).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A stop was requested ([`crate::interrupt`]) before the study finished.
    #[error(transparent)]
    Interrupted(#[from] crate::interrupt::Interrupted),
    /// Dimension selection found no section in the bounds that meets the requirement.
    #[error(
        "no section between scale {lo} and {hi} meets {metric} {} {required}: {reason}",
        if *at_least { "≥" } else { "≤" }
    )]
    Infeasible {
        /// The metric.
        metric: String,
        /// The requirement is a lower bound (a frequency), not an upper one (an error, a time).
        at_least: bool,
        /// The requirement.
        required: f64,
        /// Smallest scale tried.
        lo: f64,
        /// Largest scale tried.
        hi: f64,
        /// What was found.
        reason: String,
    },
}
