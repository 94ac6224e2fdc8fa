//! Why a run could not be set up or did not finish ([`SimulationError`]), and the failures an evaluation
//! records for the driver ([`Fault`]).

use crate::algorithm::static_equilibrium::StaticEquilibriumError;
use crate::suggest::Suggestion;
use thiserror::Error;

/// An option of a run ([`crate::simulate::SimulationOptions`], [`crate::simulate::Controller`]), as
/// [`SimulationError::InvalidOption`] names it; displayed as its field name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SimulationOption {
    /// `t_end`: the end time.
    TEnd,
    /// `coulomb_velocity`: ω_c of the smooth Coulomb friction.
    CoulombVelocity,
    /// `deflection_limit`: the small-deflection bound.
    DeflectionLimit,
    /// `rtol`: the relative tolerance of an adaptive method.
    Rtol,
    /// `atol`: the absolute tolerance of an adaptive method.
    Atol,
    /// `max_steps`: the step budget of an adaptive method.
    MaxSteps,
    /// `step`: the step of a fixed-step method.
    Step,
    /// `rho_infinity`: generalized-α's spectral radius at infinity.
    RhoInfinity,
    /// `dt`: the spacing of evenly spaced output times.
    Dt,
    /// `output time`: one of the listed output times.
    OutputTime,
    /// `sample_time`: the controller's sample time.
    SampleTime,
    /// `method`: the integration method.
    Method,
}

impl SimulationOption {
    /// The field name.
    pub fn name(self) -> &'static str {
        match self {
            Self::TEnd => "t_end",
            Self::CoulombVelocity => "coulomb_velocity",
            Self::DeflectionLimit => "deflection_limit",
            Self::Rtol => "rtol",
            Self::Atol => "atol",
            Self::MaxSteps => "max_steps",
            Self::Step => "step",
            Self::RhoInfinity => "rho_infinity",
            Self::Dt => "dt",
            Self::OutputTime => "output time",
            Self::SampleTime => "sample_time",
            Self::Method => "method",
        }
    }
}

impl std::fmt::Display for SimulationOption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a simulation could not be set up or did not finish. Each variant names the joint, coordinate,
/// option or time at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// A non-finite value: of the state at an accepted step, of an input (signal, profile, controller
    /// output) or of the dynamics (bias force, acceleration) at an evaluation.
    #[error("non-finite {quantity} of `{coordinate}` at t = {time} s")]
    NonFinite {
        /// Time (s).
        time: f64,
        /// The coordinate (or joint, for inputs and currents) it belongs to.
        coordinate: String,
        /// What is non-finite: `position`, `velocity`, `current`, `torque input`, `voltage input`,
        /// `prescribed motion`, `controller output`, `bias force`, `mass matrix`, `acceleration`,
        /// `integrand`, `integral`, `state Jacobian`.
        quantity: &'static str,
    },
    /// The mass-matrix block M_FF of the free coordinates is not positive definite: the deflections are
    /// outside the model's small-deflection range (or a free coordinate has no inertia).
    #[error(
        "the mass matrix of the free coordinates is not positive definite at t = {time} s (Cholesky pivot \
         {pivot:.3e} of its diagonal entry at `{coordinate}`): deflections outside the small-deflection \
         range, or a free coordinate without inertia"
    )]
    NotPositiveDefinite {
        /// Time (s).
        time: f64,
        /// The free coordinate at whose pivot the factorisation M_FF = L Lᵀ (in coordinate order) fails.
        coordinate: String,
        /// That pivot relative to its diagonal entry, d_j / M_jj: ≤ 0, or not finite.
        pivot: f64,
    },
    /// A flexible link's tip deflection exceeded the limit ([`SimulationOptions::deflection_limit`](super::SimulationOptions::deflection_limit) times
    /// its length): the small-deflection model no longer applies (or the motion diverges).
    #[error(
        "the tip deflection of `{link}` reached {deflection:.4e} m at t = {time} s, over the limit {limit} m \
         ({ratio} × its length): outside the small-deflection model, or diverging"
    )]
    DeflectionLimit {
        /// Time (s).
        time: f64,
        /// The flexible link.
        link: String,
        /// |[w(L), v(L)]| (m).
        deflection: f64,
        /// The limit (m).
        limit: f64,
        /// The limit as a fraction of the link's length.
        ratio: f64,
    },
    /// The integrator could not go on from the accepted state at `time`: its step size collapsed (it could
    /// not meet the tolerance), or an implicit step did not converge. In a diverging run the accelerations
    /// grow without bound as M_FF approaches a loss of definiteness, so the error names the free coordinate
    /// with the largest acceleration there and M_FF's smallest relative Cholesky pivot d_j / M_jj with its
    /// coordinate (1 for an uncoupled coordinate; near 0 in front of a loss of definiteness).
    #[error(
        "{cause}, from the state at t = {time} s; there `{coordinate}` has the largest acceleration, {acceleration:.3e}, and \
         the mass matrix's smallest relative Cholesky pivot is {pivot:.3e}, at `{pivot_coordinate}` (near 0: \
         the deflections approach the end of the small-deflection range)"
    )]
    StepSizeCollapse {
        /// Time (s) of the last accepted state.
        time: f64,
        /// What failed: `the step size collapsed (...)` or the implicit method's message.
        cause: String,
        /// The free coordinate with the largest |q̈| at that state.
        coordinate: String,
        /// Its acceleration (rad/s², m/s², or the modal coordinate's unit per s²).
        acceleration: f64,
        /// The free coordinate at M_FF's smallest relative Cholesky pivot.
        pivot_coordinate: String,
        /// That pivot, d_j / M_jj.
        pivot: f64,
    },
    /// The step budget was exhausted. The free coordinate with the largest acceleration at the last
    /// accepted state is named (the fastest motion, which sets the step), when there is one.
    #[error(
        "the maximum number of steps was reached at t = {time} s{}; raise max_steps or loosen rtol",
        match coordinate {
            Some(c) => format!(" (there `{c}` has the largest acceleration, {acceleration:.3e})"),
            None => String::new(),
        }
    )]
    MaxSteps {
        /// Time (s).
        time: f64,
        /// The free coordinate with the largest |q̈| at that state (`None` without free coordinates, or
        /// when the dynamics cannot be evaluated there).
        coordinate: Option<String>,
        /// Its acceleration (0 without a coordinate).
        acceleration: f64,
    },
    /// The caller's stop check ([`Simulation::stop_when`](super::Simulation::stop_when)) asked the run to
    /// stop; the rows before it have gone to the sink ([`Simulation::run`](super::Simulation::run) drops
    /// them).
    #[error("stopped on request at t = {time} s")]
    Cancelled {
        /// The time reached (s).
        time: f64,
    },
    /// The row sink ([`Simulation::run_into`](super::Simulation::run_into)) could not take a row: a write
    /// failed (a full disk, a closed pipe).
    #[error("cannot take the output row at t = {time} s: {message}")]
    Output {
        /// The row's time (s).
        time: f64,
        /// The kind of the sink's I/O error.
        kind: std::io::ErrorKind,
        /// The sink's error, as text.
        message: String,
    },
    /// Another error of the integrator.
    #[error("integrator: {message}")]
    Integrator {
        /// The integrator's message.
        message: String,
    },
    /// No joint with a coordinate has this name.
    #[error("no moving joint `{name}`{suggestion}; the joints are {known}")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The nearest joint name, if any.
        suggestion: Suggestion,
        /// The joint names, comma-separated.
        known: String,
    },
    /// The end point names no link or frame of the robot, or a tip or station it cannot have.
    #[error(transparent)]
    EndPoint(#[from] crate::end_point::EndPointError),
    /// A voltage drive on a joint without a DC motor.
    #[error(
        "joint `{joint}` has no DC motor (`<flex:actuator type=\"dc_motor\">`), so it cannot be driven by a voltage"
    )]
    NoMotor {
        /// The joint.
        joint: String,
    },
    /// An option out of range.
    #[error("option `{option}` = {value} {reason}")]
    InvalidOption {
        /// The option.
        option: SimulationOption,
        /// The value given.
        value: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The robot has no generalised coordinate (no moving joint, no flexible link): there is no motion to
    /// integrate.
    #[error(
        "robot `{robot}` has nothing to simulate: no moving joint and no flexible link, so no coordinate"
    )]
    NothingToSimulate {
        /// The robot's name.
        robot: String,
    },
    /// An initial state of the wrong length.
    #[error("initial `{what}` has {given} values, the model has {expected} coordinates ({names})")]
    InitialState {
        /// `q0` or `qd0`.
        what: &'static str,
        /// Values expected (nq).
        expected: usize,
        /// Values given.
        given: usize,
        /// The coordinate names, comma-separated.
        names: String,
    },
    /// The controller is misconfigured or returned the wrong number of outputs.
    #[error("controller: {reason}")]
    Controller {
        /// What is wrong.
        reason: String,
    },
    /// A state vector or Jacobian of the wrong size for a [`StateFunction`](super::StateFunction).
    #[error(
        "{what} has {given} entries, expected {expected} (the state length, see StateFunction::state_names)"
    )]
    StateDimension {
        /// `y`, `dydt`, `Jacobian rows` or `Jacobian columns`.
        what: &'static str,
        /// The state length.
        expected: usize,
        /// The size given.
        given: usize,
    },
    /// No static equilibrium for the initial state ([`SimulationOptions::from_static_equilibrium`](super::SimulationOptions::from_static_equilibrium)).
    #[error("initial static equilibrium: {source}")]
    StaticEquilibrium {
        /// Why the equilibrium was not found (names the coordinate).
        source: StaticEquilibriumError,
    },
}

/// A failure found inside an evaluation (which cannot return errors to the integrator).
#[derive(Debug, Clone)]
pub(super) enum Fault {
    /// A non-finite input: deterministic, fatal at once.
    Input(SimulationError),
    /// A failure of the dynamics at a trial state: fatal if it persists.
    Dynamics(SimulationError),
}

impl SimulationError {
    /// The simulated time the error names (s): where a run stopped (`None` for a set-up error).
    pub fn time(&self) -> Option<f64> {
        use SimulationError as E;
        match self {
            E::NonFinite { time, .. }
            | E::NotPositiveDefinite { time, .. }
            | E::DeflectionLimit { time, .. }
            | E::StepSizeCollapse { time, .. }
            | E::MaxSteps { time, .. }
            | E::Cancelled { time }
            | E::Output { time, .. } => Some(*time),
            _ => None,
        }
    }

    /// The coordinate (or, for inputs and currents, the joint) the error names, if any.
    pub fn coordinate(&self) -> Option<&str> {
        use SimulationError as E;
        match self {
            E::NonFinite { coordinate, .. }
            | E::NotPositiveDefinite { coordinate, .. }
            | E::StepSizeCollapse { coordinate, .. } => Some(coordinate),
            E::MaxSteps { coordinate, .. } => coordinate.as_deref(),
            _ => None,
        }
    }

    /// [`SimulationError::Output`] for the sink's error `e` at time `t`.
    pub(super) fn output(time: f64, e: &std::io::Error) -> Self {
        SimulationError::Output {
            time,
            kind: e.kind(),
            message: e.to_string(),
        }
    }
}

impl Fault {
    pub(super) fn error(self) -> SimulationError {
        match self {
            Fault::Input(e) | Fault::Dynamics(e) => e,
        }
    }
}

pub(super) fn non_finite(time: f64, coordinate: &str, quantity: &'static str) -> SimulationError {
    SimulationError::NonFinite {
        time,
        coordinate: coordinate.to_string(),
        quantity,
    }
}
