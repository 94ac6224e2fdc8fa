//! Prescribed-motion and input profiles θ(t) with exact derivatives θ̇(t), θ̈(t).
//!
//! A [`Profile`] is a function of time with closed-form first and second derivatives. It is used for
//! prescribed joint motion (position, rate and acceleration all matter) and as an input signal (torque or
//! voltage, where only the value matters; see [`crate::simulate`]). Every profile is at rest before t = 0.
//!
//! | kind | CLI syntax | θ(t) |
//! |---|---|---|
//! | constant | `const:VALUE` | VALUE for every t |
//! | step | `step:VALUE,T0` | 0 for t < T0, VALUE from t = T0 (`step:VALUE`: T0 = 0) |
//! | cycloidal | `cycloidal:ANGLE,DURATION` | A(τ − sin(2πτ)/(2π)), τ = t/T, held at A after T |
//! | quintic | `quintic:ANGLE,DURATION` | A(10τ³ − 15τ⁴ + 6τ⁵), held at A after T |
//! | spin-up | `spinup:OMEGA,DURATION` | (ω_s/T)[t²/2 + (T/2π)²(cos(2πt/T) − 1)] for t < T, ω_s(t − T/2) after |
//! | tabulated | `csv:FILE` | natural cubic spline through the (t, θ) rows of FILE, held outside them |
//!
//! The cycloidal and quintic profiles are rest-to-rest: θ̇ and θ̈ vanish at both ends (the quintic's θ̈ too,
//! the cycloidal's θ̈ as sin(2πτ)). The spin-up profile is the hub manoeuvre of Kane, Ryan & Banerjee,
//! "Dynamics of a cantilever beam attached to a moving base", J. Guidance 10(2), 1987, eq. (57): the rate
//! rises smoothly from 0 to ω_s in T, θ̇ = (ω_s/T)[t − (T/2π) sin(2πt/T)], θ̈ = (ω_s/T)[1 − cos(2πt/T)],
//! and the profile is C² at t = T.
//!
//! `step:VALUE` jumps at t = 0, where a run starts: in a run it is `const:VALUE` (the two differ only
//! before t = 0). `step:VALUE,T0` jumps at T0 ≥ 0. A step's θ̇ and θ̈ are 0 everywhere: the jump is not a
//! motion (a prescribed step moves the joint instantly, with no driving torque for the jump).
//!
//! A tabulated profile interpolates its rows with a natural cubic spline (θ̈ = 0 at the first and last
//! row), with the spline's own rate and acceleration from the first row to the last, both included (so a
//! table that starts at t = 0 gives the rate there by its spline). Outside the rows it holds the nearest
//! row's value at rest (θ̇ = θ̈ = 0), never extrapolating: a table that does not end at rest has a jump in
//! its rate at its last row.
//!
//! ```
//! use chain::Profile;
//! let p: Profile = "cycloidal:1.5,2".parse()?;
//! let s = p.sample(1.0);
//! assert!((s.position - 0.75).abs() < 1e-15);
//! assert!((s.velocity - 1.5).abs() < 1e-15); // peak rate A/T·(1 − cos π) = 2A/T
//! assert_eq!(p.sample(3.0).position, 1.5);
//! # Ok::<(), chain::ProfileError>(())
//! ```

use crate::suggest::{Suggestion, nearest};
use std::f64::consts::TAU;
use std::fmt;
use std::path::Path;
use std::str::FromStr;
use thiserror::Error;

/// The names the profile parser accepts (aliases after the canonical names).
const KINDS: [&str; 6] = ["const", "step", "cycloidal", "quintic", "spinup", "csv"];

/// Why a profile could not be built or parsed. Each variant names the profile kind and the parameter,
/// or the file, line and column.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ProfileError {
    /// The specification is empty.
    #[error("empty profile; expected KIND:ARGUMENTS, one of {}", usage_list())]
    Empty,
    /// The specification has no `:` after the kind.
    #[error("profile `{spec}` has no arguments; expected {usage}")]
    MissingArguments {
        /// The specification as given.
        spec: String,
        /// The expected syntax.
        usage: &'static str,
    },
    /// The kind is not one of the known kinds.
    #[error(
        "unknown profile kind `{kind}`{suggestion}; expected one of {}",
        usage_list()
    )]
    UnknownKind {
        /// The kind as given.
        kind: String,
        /// The nearest known kind, if any.
        suggestion: Suggestion,
    },
    /// Wrong number of comma-separated arguments.
    #[error("profile `{kind}` takes {expected} argument(s), got {given}; expected {usage}")]
    ArgumentCount {
        /// The profile kind.
        kind: &'static str,
        /// Arguments expected.
        expected: usize,
        /// Arguments given.
        given: usize,
        /// The expected syntax.
        usage: &'static str,
    },
    /// An argument is not a number.
    #[error("profile `{kind}`: {parameter} `{text}` is not a number; expected {usage}")]
    NotANumber {
        /// The profile kind.
        kind: &'static str,
        /// The parameter (`angle`, `duration`, …).
        parameter: &'static str,
        /// The text given.
        text: String,
        /// The expected syntax.
        usage: &'static str,
    },
    /// An argument is out of range (a non-positive duration, a non-finite value).
    #[error("profile `{kind}`: {parameter} = {value} {reason}")]
    NonPhysical {
        /// The profile kind.
        kind: &'static str,
        /// The parameter.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// What is wrong (`must be positive and finite`).
        reason: &'static str,
    },
    /// A malformed row of a tabulated profile.
    #[error("{source_name}: line {line}, column {column}: {reason}")]
    Csv {
        /// The file (or the name given to [`Profile::from_csv_str`]).
        source_name: String,
        /// Line number (1-based).
        line: usize,
        /// Column number (1-based: 1 = t, 2 = θ).
        column: usize,
        /// What is wrong.
        reason: String,
    },
    /// A tabulated profile with fewer than two rows.
    #[error("{source_name}: a tabulated profile needs at least 2 rows (t, θ), found {rows}")]
    CsvTooShort {
        /// The file.
        source_name: String,
        /// Data rows found.
        rows: usize,
    },
    /// The file of a tabulated profile cannot be read.
    #[error("cannot read profile file {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

fn usage_list() -> String {
    USAGES.join(", ")
}

const USAGE_CONST: &str = "const:VALUE";
const USAGE_STEP: &str = "step:VALUE[,T0]";
const USAGE_CYCLOIDAL: &str = "cycloidal:ANGLE,DURATION";
const USAGE_QUINTIC: &str = "quintic:ANGLE,DURATION";
const USAGE_SPINUP: &str = "spinup:OMEGA,DURATION";
const USAGE_CSV: &str = "csv:FILE";
const USAGES: [&str; 6] = [
    USAGE_CONST,
    USAGE_STEP,
    USAGE_CYCLOIDAL,
    USAGE_QUINTIC,
    USAGE_SPINUP,
    USAGE_CSV,
];

/// θ, θ̇ and θ̈ of a profile at one time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfileSample {
    /// θ(t) (rad or m; for an input signal, its value).
    pub position: f64,
    /// θ̇(t).
    pub velocity: f64,
    /// θ̈(t).
    pub acceleration: f64,
}

/// A natural cubic spline through strictly increasing knots, held at the end values outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots (zero at both ends).
    m: Vec<f64>,
}

impl Spline {
    /// The natural cubic spline through (t_i, y_i). `t` must be strictly increasing and finite, with at
    /// least two knots (checked by the callers in this module).
    fn natural(t: Vec<f64>, y: Vec<f64>) -> Self {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for the interior second derivatives (Thomas algorithm; diagonally dominant).
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut upper = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for i in 0..k {
                let h0 = t[i + 1] - t[i];
                let h1 = t[i + 2] - t[i + 1];
                diag[i] = 2.0 * (h0 + h1);
                upper[i] = h1;
                rhs[i] = 6.0 * ((y[i + 2] - y[i + 1]) / h1 - (y[i + 1] - y[i]) / h0);
            }
            for i in 1..k {
                let lower = t[i + 1] - t[i];
                let w = lower / diag[i - 1];
                diag[i] -= w * upper[i - 1];
                rhs[i] -= w * rhs[i - 1];
            }
            m[k] = rhs[k - 1] / diag[k - 1];
            for i in (0..k - 1).rev() {
                m[i + 1] = (rhs[i] - upper[i] * m[i + 2]) / diag[i];
            }
        }
        Self { t, y, m }
    }

    /// The knot times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The knot values.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    fn sample(&self, t: f64) -> ProfileSample {
        let n = self.t.len();
        let hold = |position: f64| ProfileSample {
            position,
            velocity: 0.0,
            acceleration: 0.0,
        };
        if t < self.t[0] {
            return hold(self.y[0]);
        }
        if t > self.t[n - 1] {
            return hold(self.y[n - 1]);
        }
        // The interval [t_i, t_{i+1}) holding t.
        let i = self
            .t
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(n - 2);
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let h = t1 - t0;
        let a = (t1 - t) / h;
        let b = (t - t0) / h;
        ProfileSample {
            position: a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            velocity: (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0
                + (3.0 * b * b - 1.0) / 6.0 * h * m1,
            acceleration: a * m0 + b * m1,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Constant(f64),
    Step {
        value: f64,
        at: f64,
    },
    Cycloidal {
        angle: f64,
        duration: f64,
    },
    Quintic {
        angle: f64,
        duration: f64,
    },
    SpinUp {
        omega: f64,
        duration: f64,
    },
    Tabulated {
        spline: Spline,
        source: String,
    },
    /// `base` started from `offset`: θ = offset + θ_base(t), the rates unchanged.
    Shifted {
        base: Box<Profile>,
        offset: f64,
    },
}

/// A profile θ(t) with exact θ̇(t) and θ̈(t); see the [module documentation](self) for the kinds and their
/// closed forms. Built by the validating constructors or parsed from the CLI syntax ([`Profile::parse`],
/// [`FromStr`]); immutable.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile(Kind);

fn finite(kind: &'static str, parameter: &'static str, value: f64) -> Result<f64, ProfileError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ProfileError::NonPhysical {
            kind,
            parameter,
            value,
            reason: "must be finite",
        })
    }
}

fn positive(kind: &'static str, parameter: &'static str, value: f64) -> Result<f64, ProfileError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ProfileError::NonPhysical {
            kind,
            parameter,
            value,
            reason: "must be positive and finite",
        })
    }
}

impl Profile {
    /// θ(t) = `value` for every t.
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite value.
    pub fn constant(value: f64) -> Result<Self, ProfileError> {
        Ok(Self(Kind::Constant(finite("const", "value", value)?)))
    }

    /// θ(t) = 0 for t < 0 and `value` from t = 0 on (θ̇ = θ̈ = 0 everywhere; the jump is not a motion). A
    /// run starts at t = 0, so there it is [`Profile::constant`].
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite value.
    pub fn step(value: f64) -> Result<Self, ProfileError> {
        Self::step_at(value, 0.0)
    }

    /// θ(t) = 0 for t < `at` and `value` from t = `at` on (θ̇ = θ̈ = 0 everywhere).
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite value or a negative or non-finite time.
    pub fn step_at(value: f64, at: f64) -> Result<Self, ProfileError> {
        let value = finite("step", "value", value)?;
        if !(at.is_finite() && at >= 0.0) {
            return Err(ProfileError::NonPhysical {
                kind: "step",
                parameter: "time",
                value: at,
                reason: "must be non-negative and finite (a run starts at t = 0)",
            });
        }
        Ok(Self(Kind::Step { value, at }))
    }

    /// Cycloidal rest-to-rest motion through `angle` in `duration`: θ = A(τ − sin(2πτ)/(2π)), τ = t/T, for
    /// 0 ≤ t ≤ T; 0 before and A after.
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite angle or a non-positive duration.
    pub fn cycloidal(angle: f64, duration: f64) -> Result<Self, ProfileError> {
        Ok(Self(Kind::Cycloidal {
            angle: finite("cycloidal", "angle", angle)?,
            duration: positive("cycloidal", "duration", duration)?,
        }))
    }

    /// Quintic rest-to-rest motion through `angle` in `duration`: θ = A(10τ³ − 15τ⁴ + 6τ⁵), τ = t/T.
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite angle or a non-positive duration.
    pub fn quintic(angle: f64, duration: f64) -> Result<Self, ProfileError> {
        Ok(Self(Kind::Quintic {
            angle: finite("quintic", "angle", angle)?,
            duration: positive("quintic", "duration", duration)?,
        }))
    }

    /// The spin-up manoeuvre of Kane, Ryan & Banerjee (1987): the rate rises from 0 to `omega` (rad/s) in
    /// `duration` T, θ = (ω_s/T)[t²/2 + (T/2π)²(cos(2πt/T) − 1)] for 0 ≤ t < T, ω_s(t − T/2) after.
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite rate or a non-positive duration.
    pub fn spin_up(omega: f64, duration: f64) -> Result<Self, ProfileError> {
        Ok(Self(Kind::SpinUp {
            omega: finite("spinup", "omega", omega)?,
            duration: positive("spinup", "duration", duration)?,
        }))
    }

    /// A natural cubic spline through the points (t_i, θ_i).
    ///
    /// # Errors
    /// [`ProfileError::CsvTooShort`] for fewer than two points, [`ProfileError::Csv`] (line = point number)
    /// for a non-finite value or times that do not strictly increase, or slices of different lengths.
    pub fn tabulated(times: &[f64], values: &[f64]) -> Result<Self, ProfileError> {
        let source = "table".to_string();
        if times.len() != values.len() {
            return Err(ProfileError::Csv {
                source_name: source,
                line: times.len().min(values.len()) + 1,
                column: if times.len() < values.len() { 1 } else { 2 },
                reason: format!("{} times but {} values", times.len(), values.len()),
            });
        }
        let lines: Vec<usize> = (1..=times.len()).collect();
        Self::from_points(times.to_vec(), values.to_vec(), &lines, source)
    }

    fn from_points(
        t: Vec<f64>,
        y: Vec<f64>,
        lines: &[usize],
        source: String,
    ) -> Result<Self, ProfileError> {
        if t.len() < 2 {
            return Err(ProfileError::CsvTooShort {
                source_name: source,
                rows: t.len(),
            });
        }
        for i in 0..t.len() {
            for (column, v) in [(1, t[i]), (2, y[i])] {
                if !v.is_finite() {
                    return Err(ProfileError::Csv {
                        source_name: source,
                        line: lines[i],
                        column,
                        reason: format!("{v} is not finite"),
                    });
                }
            }
            if i > 0 && t[i] <= t[i - 1] {
                return Err(ProfileError::Csv {
                    source_name: source,
                    line: lines[i],
                    column: 1,
                    reason: format!(
                        "time {} does not increase (the previous row has {})",
                        t[i],
                        t[i - 1]
                    ),
                });
            }
        }
        Ok(Self(Kind::Tabulated {
            spline: Spline::natural(t, y),
            source,
        }))
    }

    /// A tabulated profile from CSV text: one row `t, θ` per line (comma-separated, or whitespace-separated
    /// without commas); blank lines and lines starting with `#` are skipped, and the first row may be a
    /// header (`t,theta`) if its first field is not a number. `source_name` names the text in errors.
    ///
    /// # Errors
    /// [`ProfileError::Csv`] naming the line and column of a malformed row (a missing or extra column, a
    /// field that is not a number, a non-finite value, a time that does not increase);
    /// [`ProfileError::CsvTooShort`] for fewer than two rows.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, ProfileError> {
        let mut t = Vec::new();
        let mut y = Vec::new();
        let mut lines = Vec::new();
        let mut first = true;
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let s = raw.trim();
            if s.is_empty() || s.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = if s.contains(',') {
                s.split(',').map(str::trim).collect()
            } else {
                s.split_whitespace().collect()
            };
            let is_header = first && fields[0].parse::<f64>().is_err();
            first = false;
            if is_header {
                continue;
            }
            let err = |column: usize, reason: String| ProfileError::Csv {
                source_name: source_name.to_string(),
                line,
                column,
                reason,
            };
            if fields.len() != 2 {
                let column = if fields.len() < 2 { 2 } else { 3 };
                return Err(err(
                    column,
                    format!("expected 2 columns (t, θ), found {}", fields.len()),
                ));
            }
            let mut row = [0.0; 2];
            for (c, f) in fields.iter().enumerate() {
                row[c] = f.parse::<f64>().map_err(|_| {
                    err(
                        c + 1,
                        if f.is_empty() {
                            "empty field, expected a number".to_string()
                        } else {
                            format!("`{f}` is not a number")
                        },
                    )
                })?;
            }
            t.push(row[0]);
            y.push(row[1]);
            lines.push(line);
        }
        Self::from_points(t, y, &lines, source_name.to_string())
    }

    /// A tabulated profile read from a CSV file (format of [`Profile::from_csv_str`]).
    ///
    /// # Errors
    /// [`ProfileError::Io`] if the file cannot be read, else those of [`Profile::from_csv_str`].
    pub fn from_csv_file(path: impl AsRef<Path>) -> Result<Self, ProfileError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ProfileError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Parses the CLI syntax: `const:VALUE`, `step:VALUE`, `cycloidal:ANGLE,DURATION`,
    /// `quintic:ANGLE,DURATION`, `spinup:OMEGA,DURATION`, `csv:FILE` (the kind is case-insensitive;
    /// `constant` and `spin-up` are accepted too). `csv:` reads the file now.
    ///
    /// # Errors
    /// A [`ProfileError`] naming the kind and the argument at fault.
    pub fn parse(spec: &str) -> Result<Self, ProfileError> {
        let spec = spec.trim();
        if spec.is_empty() {
            return Err(ProfileError::Empty);
        }
        let Some((kind, args)) = spec.split_once(':') else {
            let kind = spec.to_ascii_lowercase();
            return Err(match canonical(&kind) {
                Some(k) => ProfileError::MissingArguments {
                    spec: spec.to_string(),
                    usage: usage(k),
                },
                None => ProfileError::UnknownKind {
                    kind: spec.to_string(),
                    suggestion: nearest(&kind, KINDS),
                },
            });
        };
        let lower = kind.trim().to_ascii_lowercase();
        let Some(kind) = canonical(&lower) else {
            return Err(ProfileError::UnknownKind {
                kind: kind.trim().to_string(),
                suggestion: nearest(&lower, KINDS),
            });
        };
        if kind == "csv" {
            let path = args.trim();
            if path.is_empty() {
                return Err(ProfileError::ArgumentCount {
                    kind,
                    expected: 1,
                    given: 0,
                    usage: USAGE_CSV,
                });
            }
            return Self::from_csv_file(path);
        }
        let fields: Vec<&str> = args.split(',').map(str::trim).collect();
        let (params, usage): (&[&'static str], _) = match kind {
            "const" => (&["value"], usage(kind)),
            // `step:VALUE` or `step:VALUE,T0`.
            "step" if fields.len() < 2 => (&["value"], usage(kind)),
            "step" => (&["value", "time"], usage(kind)),
            "spinup" => (&["omega", "duration"], USAGE_SPINUP),
            _ => (&["angle", "duration"], usage(kind)),
        };
        let given = if args.trim().is_empty() {
            0
        } else {
            fields.len()
        };
        if given != params.len() {
            return Err(ProfileError::ArgumentCount {
                kind,
                expected: params.len(),
                given,
                usage,
            });
        }
        let mut v = [0.0; 2];
        for (i, (f, p)) in fields.iter().zip(params).enumerate() {
            v[i] = f.parse::<f64>().map_err(|_| ProfileError::NotANumber {
                kind,
                parameter: p,
                text: f.to_string(),
                usage,
            })?;
        }
        match kind {
            "const" => Self::constant(v[0]),
            "step" if given == 1 => Self::step(v[0]),
            "step" => Self::step_at(v[0], v[1]),
            "cycloidal" => Self::cycloidal(v[0], v[1]),
            "quintic" => Self::quintic(v[0], v[1]),
            _ => Self::spin_up(v[0], v[1]),
        }
    }

    /// θ, θ̇ and θ̈ at time `t` (s), exact (closed forms; for a table, the spline's own derivatives).
    pub fn sample(&self, t: f64) -> ProfileSample {
        let rest = |position: f64| ProfileSample {
            position,
            velocity: 0.0,
            acceleration: 0.0,
        };
        match &self.0 {
            Kind::Constant(v) => rest(*v),
            Kind::Step { value, at } => rest(if t < *at { 0.0 } else { *value }),
            Kind::Cycloidal { angle, duration } => {
                let (a, d) = (*angle, *duration);
                if t <= 0.0 {
                    return rest(0.0);
                }
                if t >= d {
                    return rest(a);
                }
                let tau = t / d;
                let (s, c) = (TAU * tau).sin_cos();
                ProfileSample {
                    position: a * (tau - s / TAU),
                    velocity: a / d * (1.0 - c),
                    acceleration: a * TAU / (d * d) * s,
                }
            }
            Kind::Quintic { angle, duration } => {
                let (a, d) = (*angle, *duration);
                if t <= 0.0 {
                    return rest(0.0);
                }
                if t >= d {
                    return rest(a);
                }
                let u = t / d;
                let u2 = u * u;
                ProfileSample {
                    position: a * u2 * u * (10.0 - 15.0 * u + 6.0 * u2),
                    velocity: a / d * 30.0 * u2 * (1.0 - 2.0 * u + u2),
                    acceleration: a / (d * d) * 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2),
                }
            }
            Kind::SpinUp { omega, duration } => {
                let (w, d) = (*omega, *duration);
                if t <= 0.0 {
                    return rest(0.0);
                }
                if t >= d {
                    return ProfileSample {
                        position: w * (t - d / 2.0),
                        velocity: w,
                        acceleration: 0.0,
                    };
                }
                let k = d / TAU;
                let (s, c) = (t / k).sin_cos();
                // (T/2π)²(cos x − 1) = −2(T/2π)² sin²(x/2): no cancellation for small t.
                let half = (t / (2.0 * k)).sin();
                ProfileSample {
                    position: w / d * (t * t / 2.0 - 2.0 * k * k * half * half),
                    velocity: w / d * (t - k * s),
                    acceleration: w / d * (1.0 - c),
                }
            }
            Kind::Tabulated { spline, .. } => spline.sample(t),
            Kind::Shifted { base, offset } => {
                let s = base.sample(t);
                ProfileSample {
                    position: offset + s.position,
                    ..s
                }
            }
        }
    }

    /// This profile started from `offset` (rad or m): θ(t) = `offset` + θ_self(t), with the same rates.
    /// A study that varies a prescribed joint's start pose moves its profile so (the motion is then taken
    /// from the start pose); an offset of zero returns the profile unchanged.
    ///
    /// # Errors
    /// [`ProfileError::NonPhysical`] for a non-finite offset.
    pub fn shifted(&self, offset: f64) -> Result<Self, ProfileError> {
        let offset = finite("shifted", "offset", offset)?;
        if offset == 0.0 {
            return Ok(self.clone());
        }
        Ok(match &self.0 {
            Kind::Shifted { base, offset: o } => Self(Kind::Shifted {
                base: base.clone(),
                offset: o + offset,
            }),
            _ => Self(Kind::Shifted {
                base: Box::new(self.clone()),
                offset,
            }),
        })
    }

    /// θ(t).
    pub fn position(&self, t: f64) -> f64 {
        self.sample(t).position
    }

    /// θ̇(t).
    pub fn velocity(&self, t: f64) -> f64 {
        self.sample(t).velocity
    }

    /// θ̈(t).
    pub fn acceleration(&self, t: f64) -> f64 {
        self.sample(t).acceleration
    }

    /// The spline of a tabulated profile (of a shifted one: its base's, without the offset), `None` for a
    /// closed-form one.
    pub fn spline(&self) -> Option<&Spline> {
        match &self.0 {
            Kind::Tabulated { spline, .. } => Some(spline),
            Kind::Shifted { base, .. } => base.spline(),
            _ => None,
        }
    }
}

fn canonical(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "const" | "constant" => "const",
        "step" => "step",
        "cycloidal" => "cycloidal",
        "quintic" => "quintic",
        "spinup" | "spin-up" | "spin_up" => "spinup",
        "csv" => "csv",
        _ => return None,
    })
}

fn usage(kind: &str) -> &'static str {
    match kind {
        "const" => USAGE_CONST,
        "step" => USAGE_STEP,
        "cycloidal" => USAGE_CYCLOIDAL,
        "quintic" => USAGE_QUINTIC,
        "spinup" => USAGE_SPINUP,
        _ => USAGE_CSV,
    }
}

impl FromStr for Profile {
    type Err = ProfileError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

impl fmt::Display for Profile {
    /// The CLI syntax of the profile (`cycloidal:1.5,2`; `csv:FILE` for a table read from a file); a
    /// [shifted](Profile::shifted) one as `cycloidal:1.5,2 from 0.3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Kind::Constant(v) => write!(f, "const:{v}"),
            Kind::Step { value, at } if *at == 0.0 => write!(f, "step:{value}"),
            Kind::Step { value, at } => write!(f, "step:{value},{at}"),
            Kind::Cycloidal { angle, duration } => write!(f, "cycloidal:{angle},{duration}"),
            Kind::Quintic { angle, duration } => write!(f, "quintic:{angle},{duration}"),
            Kind::SpinUp { omega, duration } => write!(f, "spinup:{omega},{duration}"),
            Kind::Tabulated { source, .. } => write!(f, "csv:{source}"),
            Kind::Shifted { base, offset } => write!(f, "{base} from {offset}"),
        }
    }
}
