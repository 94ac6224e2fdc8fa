//! The integrator of a simulation: the named methods, a fixed step, and the rule of `auto`
//! (measured in BENCHMARKS.md, "Stiff integration").

use chain::{ChainModel, Method};

/// The adaptive integrator of `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Integrator {
    /// DOP853: explicit, order 8; the fastest for non-stiff runs at tight tolerances.
    Dop853,
    /// RODAS4: a Rosenbrock method, order 4, L-stable; for stiff runs (a motor current with inductance,
    /// stiff modes not excited) at loose tolerances.
    Rodas,
    /// EXPRB43: an exponential Rosenbrock method, order 4; integrates each step's linearisation exactly,
    /// so lightly damped modes ringing for the whole run do not limit its step (long runs of flexible
    /// links, prescribed or slowly varying hub motion).
    #[cfg_attr(feature = "cli", value(alias = "exprb43"))]
    Exponential,
    /// ROS34PW2: a Rosenbrock-W method, order 3, L-stable, with the model's structured Jacobian (mass
    /// matrix, constant modal stiffness and damping) reused across steps; for arms with many shapes at
    /// loose to moderate tolerances.
    #[cfg_attr(feature = "cli", value(alias = "ros34pw2"))]
    Rosw,
    /// Generalized-α (Chung & Hulbert): implicit, second order, at the fixed step --fixed-step, damping
    /// the modes the step does not resolve by --rho-inf; for sampled loops and many shapes.
    #[cfg_attr(feature = "cli", value(alias = "generalized-alpha"))]
    Galpha,
    /// Chosen from the run: with --fixed-step, generalized-α; else DOP853 if t_end·ω_max/3.3 < 1000, or
    /// < 3000 at --rtol ≤ 1e-7 (ω_max the highest basis frequency of the flexible links, 3.3/ω_max about
    /// DOP853's stable step);
    /// else RODAS4 if a --voltage drive feeds a motor with inductance (its current is stiff, and
    /// ROS34PW2 treats currents explicitly); else ROS34PW2.
    Auto,
}

impl Integrator {
    /// The name `--method` takes.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Dop853 => "dop853",
            Integrator::Rodas => "rodas",
            Integrator::Exponential => "exponential",
            Integrator::Rosw => "rosw",
            Integrator::Galpha => "galpha",
            Integrator::Auto => "auto",
        }
    }

    /// The integrator of a name or alias `--method` takes (`None` for an unknown name).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "dop853" => Integrator::Dop853,
            "rodas" => Integrator::Rodas,
            "exponential" | "exprb43" => Integrator::Exponential,
            "rosw" | "ros34pw2" => Integrator::Rosw,
            "galpha" | "generalized-alpha" => Integrator::Galpha,
            "auto" => Integrator::Auto,
            _ => return None,
        })
    }
}

/// The DOP853 step bound below which `--method auto` keeps the explicit method: t_end·ω_max/3.3 steps.
const AUTO_EXPLICIT_STEPS: f64 = 1000.0;

/// The bound of [`AUTO_EXPLICIT_STEPS`] at tight tolerances (rtol ≤ [`AUTO_TIGHT_RTOL`]), where ROS34PW2's
/// order 3 costs it more steps than DOP853's stability bound (BENCHMARKS.md, "Stiff integration").
const AUTO_EXPLICIT_STEPS_TIGHT: f64 = 3000.0;

/// The relative tolerance at and below which [`AUTO_EXPLICIT_STEPS_TIGHT`] applies.
const AUTO_TIGHT_RTOL: f64 = 1e-7;

/// The highest basis frequency of the model's flexible links (rad/s; 0 without any).
pub fn highest_frequency(model: &ChainModel) -> f64 {
    model
        .bodies()
        .iter()
        .filter_map(|b| b.flexible.as_ref())
        .flat_map(|f| {
            [flexlink::Plane::W, flexlink::Plane::V]
                .into_iter()
                .flat_map(|p| f.basis_frequencies(p))
        })
        .fold(0.0, f64::max)
}

/// What the integrator of a run is chosen from.
#[derive(Debug, Clone, Copy)]
pub struct MethodRequest<'a> {
    /// The method asked for (`None`: DOP853, or RK4 with a fixed step).
    pub method: Option<Integrator>,
    /// The fixed step (s): of RK4 without a method, of generalized-α with `galpha` or `auto`.
    pub fixed_step: Option<f64>,
    /// Relative tolerance of an adaptive method.
    pub rtol: f64,
    /// Absolute tolerance of an adaptive method.
    pub atol: f64,
    /// Generalized-α's spectral radius at ωh → ∞.
    pub rho_inf: f64,
    /// The run's end time (s).
    pub t_end: f64,
    /// The joints fed with a voltage, as named in the drives.
    pub voltage_joints: &'a [&'a str],
}

/// What `auto` chose, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutoChoice {
    /// The chosen adaptive method.
    pub chosen: Integrator,
    /// t_end·ω_max/3.3, DOP853's step count at its stability bound.
    pub bound: f64,
    /// Whether a voltage drive feeds a motor with inductance.
    pub inductive: bool,
}

/// The integrator of a run, and the choice of `auto` when it made one.
#[derive(Debug, Clone)]
pub struct MethodChoice {
    /// The library's method.
    pub method: Method,
    /// `Some` when `auto` chose an adaptive method.
    pub auto: Option<AutoChoice>,
}

/// A method that does not go with the step given (or not given).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MethodError {
    /// A fixed step with an adaptive method.
    #[error(
        "method {} is adaptive (a fixed step applies to RK4, without a method, and to galpha or auto)",
        .0.name()
    )]
    FixedStepAdaptive(Integrator),
    /// Generalized-α without a fixed step.
    #[error("generalized-α runs at a fixed step; give it")]
    GalphaWithoutStep,
}

impl MethodRequest<'_> {
    /// The integrator of the request (the rule of `auto` in [`Integrator::Auto`]).
    ///
    /// # Errors
    /// [`MethodError`] for a method that does not go with the step.
    pub fn choose(&self, model: &ChainModel) -> Result<MethodChoice, MethodError> {
        let adaptive = |m: Integrator| match m {
            Integrator::Rodas => Method::rodas(self.rtol, self.atol),
            Integrator::Exponential => Method::exponential(self.rtol, self.atol),
            Integrator::Rosw => Method::rosenbrock_w(self.rtol, self.atol),
            _ => Method::dop853(self.rtol, self.atol),
        };
        let plain = |method| MethodChoice { method, auto: None };
        Ok(match (self.fixed_step, self.method) {
            (Some(h), None) => plain(Method::rk4(h)),
            (Some(h), Some(Integrator::Galpha | Integrator::Auto)) => {
                plain(Method::generalized_alpha(h, self.rho_inf))
            }
            (Some(_), Some(m)) => return Err(MethodError::FixedStepAdaptive(m)),
            (None, Some(Integrator::Galpha)) => return Err(MethodError::GalphaWithoutStep),
            (None, Some(Integrator::Auto)) => {
                let bound = self.t_end * highest_frequency(model) / 3.3;
                let inductive = model.moving_joints().iter().any(|j| {
                    j.motor().is_some_and(|m| m.has_inductance())
                        && self.voltage_joints.contains(&j.name())
                });
                let explicit_steps = if self.rtol <= AUTO_TIGHT_RTOL {
                    AUTO_EXPLICIT_STEPS_TIGHT
                } else {
                    AUTO_EXPLICIT_STEPS
                };
                let chosen = if bound < explicit_steps {
                    Integrator::Dop853
                } else if inductive {
                    Integrator::Rodas
                } else {
                    Integrator::Rosw
                };
                MethodChoice {
                    method: adaptive(chosen),
                    auto: Some(AutoChoice {
                        chosen,
                        bound,
                        inductive,
                    }),
                }
            }
            (None, m) => plain(adaptive(m.unwrap_or(Integrator::Dop853))),
        })
    }
}
