//! A study's maneuver as the command line writes it: `JOINT=PROFILE` drives given to `--prescribe`,
//! `--torque` and `--voltage`, and the run's settings. The commands `sweep`, `size` and `compare` and the
//! Python package read it here, so that the same text gives the same [`Maneuver`] and the same messages.

use crate::study::design::{Maneuver, ManeuverDrive};
use chain::Profile;

/// Why a maneuver's text is not usable; each message names the option as the command line spells it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ManeuverTextError {
    /// A drive without `=`.
    #[error("--{option} `{spec}`: expected JOINT=PROFILE, e.g. {example}")]
    Drive {
        /// The option (`prescribe`, `torque`, `voltage`).
        option: String,
        /// The text as given.
        spec: String,
        /// A well-formed drive, for the message.
        example: String,
    },
    /// A drive whose profile does not parse.
    #[error("--{option} {spec}: {reason}")]
    Profile {
        /// The option (`prescribe`, `torque`, `voltage`).
        option: String,
        /// The drive as given.
        spec: String,
        /// The profile parser's message.
        reason: String,
    },
    /// The run's duration is not positive and finite.
    #[error("--t-end {0}: must be positive and finite (s)")]
    EndTime(f64),
    /// No joint is driven.
    #[error("no maneuver: give --prescribe JOINT=PROFILE (or --torque / --voltage)")]
    NoDrive,
}

/// Splits a drive `JOINT=PROFILE` given to `--option` into the trimmed joint name and the profile text;
/// `example` completes the usage message.
///
/// # Errors
/// [`ManeuverTextError::Drive`] without `=`.
pub fn split_drive<'a>(
    option: &str,
    spec: &'a str,
    example: &str,
) -> Result<(&'a str, &'a str), ManeuverTextError> {
    let (joint, profile) = spec
        .split_once('=')
        .ok_or_else(|| ManeuverTextError::Drive {
            option: option.to_string(),
            spec: spec.to_string(),
            example: example.to_string(),
        })?;
    Ok((joint.trim(), profile))
}

/// Parses the profile of the drive `spec` given to `--option`.
///
/// # Errors
/// [`ManeuverTextError::Profile`] with the parser's message.
pub fn drive_profile(
    option: &str,
    spec: &str,
    profile: &str,
) -> Result<Profile, ManeuverTextError> {
    Profile::parse(profile).map_err(|e| ManeuverTextError::Profile {
        option: option.to_string(),
        spec: spec.to_string(),
        reason: e.to_string(),
    })
}

/// The maneuver options of the study commands, as text and numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverText {
    /// `--prescribe JOINT=PROFILE` (rad or m).
    pub prescribe: Vec<String>,
    /// `--torque JOINT=PROFILE` (N·m or N).
    pub torque: Vec<String>,
    /// `--voltage JOINT=PROFILE` (V).
    pub voltage: Vec<String>,
    /// `--t-end` (s).
    pub t_end: f64,
    /// `--residual-from` (s); none: half the run.
    pub residual_from: Option<f64>,
    /// Gravity in the root frame (m/s²).
    pub gravity: [f64; 3],
    /// `--rtol`; the absolute tolerance is 1 % of it.
    pub rtol: f64,
    /// `--from-equilibrium`.
    pub from_equilibrium: bool,
}

impl ManeuverText {
    /// The maneuver.
    ///
    /// # Errors
    /// [`ManeuverTextError`] naming the option.
    pub fn maneuver(&self) -> Result<Maneuver, ManeuverTextError> {
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return Err(ManeuverTextError::EndTime(self.t_end));
        }
        let mut drives = Vec::new();
        for (option, specs) in [
            ("prescribe", &self.prescribe),
            ("torque", &self.torque),
            ("voltage", &self.voltage),
        ] {
            for spec in specs {
                let (joint, profile) = split_drive(option, spec, "motor=cycloidal:0.3,1")?;
                let p = drive_profile(option, spec, profile)?;
                let drive = match option {
                    "prescribe" => ManeuverDrive::Prescribed(p),
                    "torque" => ManeuverDrive::Torque(p),
                    _ => ManeuverDrive::Voltage(p),
                };
                drives.push((joint.to_string(), drive));
            }
        }
        if drives.is_empty() {
            return Err(ManeuverTextError::NoDrive);
        }
        let mut m = Maneuver::new(self.t_end, drives);
        m.residual_from = self.residual_from;
        m.gravity = self.gravity;
        m.rtol = self.rtol;
        m.atol = self.rtol * 1e-2;
        m.from_equilibrium = self.from_equilibrium;
        Ok(m)
    }
}
