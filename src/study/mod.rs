//! Design studies: tolerance and worst-case sweeps, and dimension selection.
//!
//! The paper's engineering promise is that "inaccuracies in the mechanical construction can be simulated,
//! and worst case situations studied in advance". A [`Design`] is a robot file, the [`Parameter`]s to vary
//! (mounting roll ζ_L, actuator tilt ζ_A, payload, section, length, material), a [`Maneuver`] and the
//! [`Metric`]s; [`Design::sweep`] evaluates a grid or a seeded Latin-hypercube/Monte-Carlo [`Sampling`] in
//! parallel and [`SweepResult::worst`] names the worst case with its parameters. [`smallest_section`]
//! picks the smallest section that meets a required end-point accuracy. [`compare`] runs one maneuver on
//! several designs (the elbow-roll wrist against the conventional one) and tabulates masses, frequencies,
//! end-point errors per axis and peak joint torques.
//!
//! Each sample writes its values into the robot *file* and loads it again, so it passes the same
//! validation as a user's file (see [`Parameter`]).

mod compare;
mod design;
mod error;
mod journal;
mod maneuver_text;
mod metric;
mod parameter;
mod sampling;
mod sizing;
mod target;

pub use chain::EndPoint;
pub use compare::{AxisErrors, Candidate, CompareOptions, Comparison, DesignSummary, compare};
pub use design::{Design, Maneuver, ManeuverDrive, Sample, SweepResult};
pub use error::StudyError;
pub use maneuver_text::{ManeuverText, ManeuverTextError, drive_profile, split_drive};
pub use metric::{Component, METRIC_NAMES, Metric, NOT_SETTLED, plane_normal};
pub use parameter::{Parameter, Quantity, SWEPT};
pub use sampling::Sampling;
pub use sizing::{SectionScale, SizingResult, smallest_section};
