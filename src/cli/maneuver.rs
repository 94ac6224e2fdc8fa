//! The maneuver options the study commands share (`sweep`, `size`), and their study errors' exit
//! codes.

use super::args::Gravity;
use super::common::{Failure, bad, failed};
use flexrobot::study::{EndPoint, Maneuver, ManeuverText, StudyError};

/// The maneuver options shared by `sweep` and `size`.
#[derive(clap::Args, Debug)]
pub struct ManeuverArgs {
    /// Prescribe a joint's motion: JOINT=PROFILE (repeatable; profiles as in `simulate`).
    #[arg(long, value_name = "JOINT=PROFILE")]
    prescribe: Vec<String>,
    /// Drive a joint with a torque (N·m) or force (N): JOINT=PROFILE (repeatable).
    #[arg(long, value_name = "JOINT=PROFILE")]
    torque: Vec<String>,
    /// Drive a DC-motor joint with a voltage (V): JOINT=PROFILE (repeatable).
    #[arg(long, value_name = "JOINT=PROFILE")]
    voltage: Vec<String>,
    /// Duration of each run (s).
    #[arg(long, value_name = "T")]
    t_end: f64,
    /// Residual metrics look at t >= this time (s); default half of --t-end.
    #[arg(long, value_name = "T")]
    residual_from: Option<f64>,
    #[command(flatten)]
    gravity: Gravity,
    /// DOP853 relative tolerance.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Start every run with the flexible links in their static equilibrium under gravity at the joints'
    /// start pose (each sample its own), as `simulate --from-equilibrium`.
    #[arg(long)]
    from_equilibrium: bool,
    /// The point whose accuracy counts: LINK (its tip if flexible, else its origin), tip:LINK,
    /// origin:LINK, LINK@S (the deformed beam section S m along it) or a <flex:frame>'s name [default:
    /// the last link's end].
    #[arg(long, value_name = "SPEC")]
    end_point: Option<String>,
}

impl ManeuverArgs {
    /// The maneuver, or bad input naming the option ([`ManeuverText`]).
    pub fn maneuver(&self) -> Result<Maneuver, Failure> {
        ManeuverText {
            prescribe: self.prescribe.clone(),
            torque: self.torque.clone(),
            voltage: self.voltage.clone(),
            t_end: self.t_end,
            residual_from: self.residual_from,
            gravity: self.gravity.vector(),
            rtol: self.rtol,
            from_equilibrium: self.from_equilibrium,
        }
        .maneuver()
        .map_err(|e| bad(e.to_string()))
    }

    /// `--end-point`, or the default.
    pub fn end_point(&self) -> Result<EndPoint, Failure> {
        match self.end_point.as_deref() {
            None => Ok(EndPoint::Last),
            Some(s) => EndPoint::parse(s).map_err(|e| bad(format!("--end-point: {e}"))),
        }
    }
}

/// A study's set-up errors are bad input (exit 2); failed runs and modal analyses are exit 1.
pub fn study_failure(e: StudyError) -> Failure {
    match e {
        StudyError::Simulation { .. } | StudyError::Modes { .. } => failed(e.to_string()),
        StudyError::EndPoint(_) => bad(format!("--end-point: {e}")),
        StudyError::InvalidOption {
            option,
            value,
            reason,
        } => match flag(option) {
            Some(flag) => bad(format!("{flag} {value}: {reason}")),
            None => bad(e.to_string()),
        },
        _ => bad(e.to_string()),
    }
}

/// The command-line option that sets the study option the library calls `option`, where there is one.
fn flag(option: &str) -> Option<&'static str> {
    Some(match option {
        "t_end" => "--t-end",
        "residual_from" => "--residual-from",
        "samples" => "--samples",
        "rel_tol" => "--tolerance",
        "required" => "--require",
        "frequencies" => "--frequencies",
        "scale bounds" => "--bounds",
        "grid points per axis" | "grid size" => "--grid",
        _ => return None,
    })
}
