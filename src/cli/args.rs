//! Option values several commands share: gravity on or off, lists of coordinate values, `JOINT=PROFILE`
//! drives, and the command-line rewrite that lets a value list start with a minus sign.

use super::common::{Failure, bad};
use chain::Profile;
use std::ffi::OsString;

/// Gravity along −z of the robot's root frame (9.81 m/s²), or none.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum OnOff {
    /// g = [0, 0, −9.81] m/s² in the root frame (z up).
    On,
    /// No gravity.
    Off,
}

impl OnOff {
    /// The gravity vector (m/s²) in the root frame.
    pub fn vector(self) -> [f64; 3] {
        match self {
            OnOff::On => [0.0, 0.0, -9.81],
            OnOff::Off => [0.0; 3],
        }
    }

    /// `on` or `off`, as the reports print it.
    pub fn word(self) -> &'static str {
        match self {
            OnOff::On => "on",
            OnOff::Off => "off",
        }
    }
}

/// `--gravity on|off`, described one way in every command that takes it.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Gravity {
    /// Gravity along −z of the robot's root frame: on (9.81 m/s²) or off.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub gravity: OnOff,
}

impl Gravity {
    /// The gravity vector (m/s²) in the root frame.
    pub fn vector(self) -> [f64; 3] {
        self.gravity.vector()
    }
}

/// How a command reads its robot files: `--strict` and `--joint-dynamics on|off`, described one way in
/// every command that loads a robot ([`chain::LoadOptions`]).
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Loading {
    /// Make every load warning an error (a non-physical rigid inertia, an element outside URDF, a
    /// <robot> without a name).
    #[arg(long)]
    pub strict: bool,
    /// The joints' standard <dynamics damping friction>: on (in the model) or off (ignored, as standard
    /// rigid-body tools such as Pinocchio do).
    #[arg(long, value_enum, default_value_t = JointDynamics::On)]
    pub joint_dynamics: JointDynamics,
}

/// Whether the joints' standard `<dynamics damping friction>` enter the model.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointDynamics {
    /// Viscous friction in the dynamics, Coulomb friction in the simulation.
    On,
    /// Ignored (the <flex:actuator>'s friction is kept).
    Off,
}

impl Loading {
    /// The library's load options.
    pub fn options(self) -> chain::LoadOptions {
        chain::LoadOptions::default()
            .strict(self.strict)
            .joint_dynamics(self.joint_dynamics == JointDynamics::On)
    }
}

/// Parses a value list (`--q 0.1,0 0.2` or `--q "0.1 0 0.2"`), checking the count against the coordinates.
pub fn values(
    option: &str,
    given: &[String],
    names: &[String],
) -> Result<Option<Vec<f64>>, Failure> {
    if given.is_empty() {
        return Ok(None);
    }
    let mut v = Vec::new();
    for field in given
        .iter()
        .flat_map(|s| s.split(|c: char| c == ',' || c.is_whitespace()))
        .filter(|f| !f.is_empty())
    {
        let x: f64 = field
            .parse()
            .map_err(|_| bad(format!("--{option}: `{field}` is not a number")))?;
        if !x.is_finite() {
            return Err(bad(format!("--{option}: `{field}` is not finite")));
        }
        v.push(x);
    }
    if v.len() != names.len() {
        return Err(bad(format!(
            "--{option} has {} value(s), expected {} (one per coordinate: {})",
            v.len(),
            names.len(),
            names.join(", ")
        )));
    }
    Ok(Some(v))
}

/// [`flexrobot::study::split_drive`], its error as bad input.
pub fn drive_spec<'a>(
    option: &str,
    spec: &'a str,
    example: &str,
) -> Result<(&'a str, &'a str), Failure> {
    flexrobot::study::split_drive(option, spec, example).map_err(|e| bad(e.to_string()))
}

/// [`flexrobot::study::drive_profile`], its error as bad input.
pub fn drive_profile(option: &str, spec: &str, profile: &str) -> Result<Profile, Failure> {
    flexrobot::study::drive_profile(option, spec, profile).map_err(|e| bad(e.to_string()))
}

/// The options that take a list of numbers (`num_args = 1..`).
const VALUE_LISTS: [&str; 6] = ["--q", "--qd", "--qdd", "--tau", "--q0", "--qd0"];

/// A value that starts with a minus sign would look like a flag to clap when its form is not one clap's
/// `allow_negative_numbers` recognises: a list (`--q -0.1,0`), a range (`--bounds -0.5:4`), an infinity or
/// NaN (`--qd0 -inf,0,0`, `--t-end -inf`), a signed exponent (`--atol -1e-3`). Such a value, whose first
/// field reads as a number, is attached to the long option before it (`--qd0=-inf,0,0`), so it
/// reaches the option's own range check; a list option's further values join it. Nothing after `--` is
/// touched.
pub fn attach_negative_lists(args: impl Iterator<Item = OsString>) -> Vec<OsString> {
    let mut out: Vec<OsString> = Vec::new();
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        if a == "--" {
            out.push(a);
            out.extend(args);
            break;
        }
        let is_long_option = a
            .to_str()
            .is_some_and(|s| s.starts_with("--") && s.len() > 2 && !s.contains('='));
        let next_is_negative = args
            .peek()
            .and_then(|n| n.to_str())
            .is_some_and(|n| starts_with_negative_number(n) && !plain_negative(n));
        if is_long_option && next_is_negative {
            let is_list = a.to_str().is_some_and(|s| VALUE_LISTS.contains(&s));
            let mut joined = a.clone();
            joined.push("=");
            joined.push(args.next().unwrap_or_default());
            // An attached value is one value to clap: a list's further values (`--q0 -nan 0 0`), which
            // clap would have taken too, join it, space-separated.
            while is_list
                && let Some(more) = args.next_if(|n| {
                    n.to_str()
                        .is_some_and(|n| !n.starts_with('-') || starts_with_negative_number(n))
                })
            {
                joined.push(" ");
                joined.push(more);
            }
            out.push(joined);
        } else {
            out.push(a);
        }
    }
    out
}

/// `true` for a minus sign and digits with at most one point after the first and at most one exponent
/// mark `e` inside (`-1`, `-2.5`, `-1e3`): the form clap takes as a negative number by itself, which is
/// left as it is (a list option's further values, `--q0 -1 -2`, stay values).
fn plain_negative(arg: &str) -> bool {
    let Some(body) = arg.strip_prefix('-') else {
        return false;
    };
    let (mantissa, exponent) = match body.split_once(['e', 'E']) {
        Some((m, e)) => (m, Some(e)),
        None => (body, None),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let mantissa_ok = match mantissa.split_once('.') {
        Some((whole, fraction)) => digits(whole) && (fraction.is_empty() || digits(fraction)),
        None => digits(mantissa),
    };
    mantissa_ok && exponent.is_none_or(digits)
}

/// `true` for `-1`, `-inf`, `-1e-3`, `-0.1,0`, `-0.5:4`, `-nan 2`: a minus sign, and a first field (up to
/// a comma, a colon or a space) that reads as a number.
fn starts_with_negative_number(arg: &str) -> bool {
    arg.starts_with('-')
        && arg
            .split([',', ':', ' ', '\t'])
            .next()
            .is_some_and(|first| first.trim().parse::<f64>().is_ok())
}
