//! Time simulation of a [`ChainModel`] in `f64`: drives, prescribed motion, DC motors, a sampled controller,
//! and the [`Trajectory`] with its CSV writer.
//!
//! # Equations
//!
//! The model's equations are M(q)q̈ + h(q, q̇) = τ ([`mass_matrix`](crate::mass_matrix), [`bias_forces`]; h holds Coriolis,
//! centrifugal, gravity, elastic, modal-damping and viscous-friction terms, M the reflected rotor inertias).
//! The simulator adds, per joint,
//!
//! * the drive ([`Drive`]): nothing ([`Drive::Free`], the default), a torque or force signal
//!   ([`Drive::Torque`]), prescribed motion ([`Drive::Prescribed`]), or a DC motor fed with a voltage
//!   ([`Drive::Voltage`], the joint's `<flex:actuator type="dc_motor">` data): L di/dt = u − R i − k_t N θ̇,
//!   joint torque T = N k_t i; with L = 0 the current is algebraic, i = (u − k_t N θ̇)/R, and only motors
//!   with L > 0 add a current state (initially 0 A);
//! * Coulomb friction −T_c·tanh(θ̇/ω_c) with the joint's `coulomb_friction` T_c and the velocity scale ω_c
//!   of [`SimulationOptions::coulomb_velocity`] (default 1e-3 rad/s or m/s): a smooth law, so the
//!   right-hand side stays differentiable (with ω_c = 1e-3 it is steep near θ̇ = 0, which costs small steps
//!   at velocity reversals);
//! * the output of an optional [`Controller`], sampled every `sample_time` and held (zero-order hold):
//!   added to the joint's torque (free and torque-driven joints) or voltage (voltage-driven joints).
//!
//! Modal forces are zero (free modes). With prescribed joints P (the rest F, including every modal
//! coordinate) the dynamics is partitioned: M_FF q̈_F = τ_F − h_F − M_FP q̈_P, with q_P, q̇_P, q̈_P exact
//! from the profiles, and the driving torque each prescribed joint's actuator must supply is
//! τ_P = M_PF q̈_F + M_PP q̈_P + h_P + T_c tanh(q̇_P/ω_c) (it overcomes the joint's friction too). M_FF is
//! factorised by Cholesky at every evaluation.
//!
//! # Integration
//!
//! [`Method::Adaptive`] is the error-controlled DOP853 of the `differential-equations` crate with its
//! 7th-order dense output at the requested times ([`OutputTimes`]); [`Method::Rodas`] is the L-stable
//! Rosenbrock method RODAS4 ([`ode::rodas`]), for stiff runs (a motor current with a small inductance, a
//! steep Coulomb law): its step is set by accuracy alone, but at its order 4 it needs more steps than DOP853
//! wherever the lightly damped modes ring above the tolerance, as on the rig; [`Method::Exponential`] is
//! the exponential Rosenbrock method EXPRB43 ([`ode::exprb`]), which integrates each step's
//! linearisation exactly, ringing included, and so takes steps set by the nonlinearity alone; [`Method::FixedRk4`] is the classical
//! fixed-step Runge-Kutta method (for comparison with sampled control loops; output by cubic Hermite
//! interpolation). With a controller the run is split at the sample times and the integrator restarts at
//! each (the input jumps there). The state is [q_F, q̇_F, motor currents, integrals]: prescribed joints
//! have no state. RODAS4 and EXPRB43 use the exact state Jacobian ∂f/∂y ([`StateFunction`], also public
//! for stability analysis), counted in [`RunStats::jacobians`].
//!
//! A run starts at q0, q̇0 ([`SimulationOptions::initial_state`], default rest in the undeflected shape),
//! or, with [`SimulationOptions::from_static_equilibrium`], with the flexible links in their static
//! equilibrium under gravity ([`static_equilibrium`](crate::static_equilibrium)), so that the release does
//! not set every mode ringing.
//!
//! Every accepted step's state is checked for non-finite values, and so is every input (signals, profiles,
//! controller outputs) and every evaluation of the dynamics; a failure is a [`SimulationError`] naming the
//! coordinate and the time. A tip deflection beyond a fraction of the link's length
//! ([`SimulationOptions::deflection_limit`], default 1) stops the run too: the model is a small-deflection
//! one, and a diverging run would otherwise grind on with ever smaller steps. The simulator never panics
//! on a run.
//!
//! ```
//! use chain::{ChainModel, Drive, OutputTimes, Profile, Simulation, SimulationOptions};
//! let robot = chain::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper_rig_roll15.urdf"))?;
//! let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
//! let mut sim = Simulation::new(&model);
//! sim.drive("motor", Drive::Prescribed(Profile::cycloidal(1.0, 0.5)?))?;
//! let run = sim.run(&SimulationOptions::new(0.5).output(OutputTimes::Even(0.1)))?;
//! assert_eq!(run.times.len(), 6);
//! assert!((run.q[5][0] - 1.0).abs() < 1e-12); // the motor ends at its target
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::algorithm::inverse_dynamics::inverse_dynamics;
use crate::algorithm::kinematics::forward_kinematics;
use crate::algorithm::mass_matrix::{bias_forces, composite_mass_matrix};
use crate::algorithm::static_equilibrium::{
    EquilibriumOptions, StaticEquilibriumError, modal_coordinates, static_equilibrium,
};
use crate::autodiff::Jet;
use crate::autodiff::width::{ByWidth, Pass};
use crate::autodiff::{JetPass, JetPasses};
use crate::linalg::{cholesky, cholesky_solve};
use crate::model::ChainModel;
use crate::model::{CoulombFriction, DcMotor};
use crate::profile::Profile;
use crate::suggest::{Suggestion, nearest};
use crate::workspace::ChainWorkspace;
use differential_equations::error::Error as OdeError;
use differential_equations::interpolate::Interpolation;
use differential_equations::linalg::Matrix;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Fixed, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;
use nalgebra::DMatrix;
use ode::exprb::Exprb43;
use ode::rodas::Rodas4;
use std::cell::RefCell;
use std::fmt;
use std::io::Write;
use std::ops::IndexMut;
use std::sync::Arc;
use thiserror::Error;

/// Default velocity scale ω_c of the smooth Coulomb friction law T_c·tanh(θ̇/ω_c) (rad/s or m/s).
pub const DEFAULT_COULOMB_VELOCITY: f64 = 1e-3;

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
    /// The mass-matrix block of the free coordinates is not positive definite: the deflections are outside
    /// the model's small-deflection range (or a free coordinate has no inertia).
    #[error(
        "the mass matrix of the free coordinates is not positive definite at t = {time} s (deflections outside \
         the small-deflection range, or a free coordinate without inertia)"
    )]
    NotPositiveDefinite {
        /// Time (s).
        time: f64,
    },
    /// A flexible link's tip deflection exceeded the limit ([`SimulationOptions::deflection_limit`] times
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
    /// The adaptive step size collapsed (the integrator could not meet the tolerance).
    #[error(
        "the step size collapsed at t = {time} s (a stiff or discontinuous input, or tolerances too tight)"
    )]
    StepSizeCollapse {
        /// Time (s).
        time: f64,
    },
    /// The step budget was exhausted.
    #[error(
        "the maximum number of steps was reached at t = {time} s; raise max_steps or loosen rtol"
    )]
    MaxSteps {
        /// Time (s).
        time: f64,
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
    /// No link has this name.
    #[error("no link `{name}`{suggestion}")]
    UnknownLink {
        /// The name given.
        name: String,
        /// The nearest link name, if any.
        suggestion: Suggestion,
    },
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
        /// The option (`t_end`, `rtol`, `dt`, …).
        option: &'static str,
        /// The value given.
        value: String,
        /// What is wrong.
        reason: &'static str,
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
    /// A state vector or Jacobian of the wrong size for a [`StateFunction`].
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
    /// No static equilibrium for the initial state ([`SimulationOptions::from_static_equilibrium`]).
    #[error("initial static equilibrium: {source}")]
    StaticEquilibrium {
        /// Why the equilibrium was not found (names the coordinate).
        source: StaticEquilibriumError,
    },
}

/// A scalar input signal u(t): a torque (N·m or N) or a voltage (V).
#[derive(Clone)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// A profile's value θ(t).
    Profile(Profile),
    /// Any function of time.
    Function(Arc<dyn Fn(f64) -> f64 + Send + Sync>),
}

impl Signal {
    /// A signal from a function of time (s).
    pub fn function(f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        Signal::Function(Arc::new(f))
    }

    /// The value at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Profile(p) => p.position(t),
            Signal::Function(f) => f(t),
        }
    }
}

impl fmt::Debug for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Signal::Constant(v) => write!(f, "Constant({v})"),
            Signal::Profile(p) => write!(f, "Profile({p})"),
            Signal::Function(_) => write!(f, "Function(..)"),
        }
    }
}

impl From<Profile> for Signal {
    fn from(p: Profile) -> Self {
        Signal::Profile(p)
    }
}

impl From<f64> for Signal {
    fn from(v: f64) -> Self {
        Signal::Constant(v)
    }
}

/// How a joint is driven.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Drive {
    /// No drive: only friction (and a controller's output, if the joint is controlled).
    Free,
    /// A torque (revolute, N·m) or force (prescribed, N) signal.
    Torque(Signal),
    /// Prescribed motion θ(t), θ̇(t), θ̈(t); the driving torque is computed and reported.
    Prescribed(Profile),
    /// The joint's DC motor, fed with a voltage signal (V).
    Voltage(Signal),
}

/// A controller or observer called every `sample_time` with (t, q, q̇) (full coordinate vectors, prescribed
/// joints at their profile values); its outputs, one per controlled joint, are held until the next sample
/// (zero-order hold) and added to each joint's torque (free or torque-driven joints) or voltage
/// (voltage-driven joints). Prescribed joints cannot be controlled.
pub struct Controller<'c> {
    sample_time: f64,
    joints: Vec<String>,
    law: ControlLaw<'c>,
}

/// A control law (t, q, q̇) ↦ outputs.
type ControlLaw<'c> = Box<dyn FnMut(f64, &[f64], &[f64]) -> Vec<f64> + 'c>;

impl<'c> Controller<'c> {
    /// A controller of `joints`: `law(t, q, q̇)` returns one output per joint, in that order.
    pub fn new(
        sample_time: f64,
        joints: &[&str],
        law: impl FnMut(f64, &[f64], &[f64]) -> Vec<f64> + 'c,
    ) -> Self {
        Self {
            sample_time,
            joints: joints.iter().map(|s| s.to_string()).collect(),
            law: Box::new(law),
        }
    }

    /// An observer: called every `sample_time` with (t, q, q̇), it controls nothing.
    pub fn observer(sample_time: f64, mut observe: impl FnMut(f64, &[f64], &[f64]) + 'c) -> Self {
        Self::new(sample_time, &[], move |t, q, qd| {
            observe(t, q, qd);
            Vec::new()
        })
    }
}

impl fmt::Debug for Controller<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Controller")
            .field("sample_time", &self.sample_time)
            .field("joints", &self.joints)
            .finish_non_exhaustive()
    }
}

/// What an integrand sees at one evaluation (every slice has length nq, in the model's coordinate order).
#[derive(Debug, Clone, Copy)]
pub struct IntegrandInput<'a> {
    /// Time (s).
    pub t: f64,
    /// Coordinates.
    pub q: &'a [f64],
    /// Rates.
    pub qd: &'a [f64],
    /// Accelerations.
    pub qdd: &'a [f64],
    /// Generalised forces of the drives: torque signals, motor torques, controller outputs and the driving
    /// torques of prescribed joints (zero on modal coordinates).
    pub drive: &'a [f64],
    /// Coulomb friction forces −T_c·tanh(q̇/ω_c) (zero where there is none).
    pub friction: &'a [f64],
}

/// An integrand g whose integral ∫₀ᵗ g dt is carried as an extra state (for example an input work or a
/// dissipated energy) and reported in [`Trajectory::integrals`].
pub type Integrand<'a> = Box<dyn Fn(&IntegrandInput<'_>) -> f64 + 'a>;

/// The integration method.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Method {
    /// Error-controlled DOP853 (order 8, dense output of order 7). The error per step is kept below
    /// atol + rtol·|y| componentwise.
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (rad, m, A …).
        atol: f64,
        /// Step budget (accepted and rejected), per integration segment.
        max_steps: usize,
    },
    /// Error-controlled RODAS4 ([`ode::rodas`]: a stiffly accurate, L-stable Rosenbrock method of order 4,
    /// dense output of order 3), for stiff runs: its step is limited by accuracy only, not by the fastest
    /// mode. The error per step is kept below atol + rtol·|y| componentwise.
    Rodas {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (rad, m, A …).
        atol: f64,
        /// Step budget (accepted and rejected), per integration segment.
        max_steps: usize,
    },
    /// Error-controlled EXPRB43 ([`ode::exprb`]: an exponential Rosenbrock method of order 4, dense
    /// output of order 4), for long runs of lightly damped flexible structures: the linearisation at each
    /// step is integrated exactly, so ringing modes, fast or slow, do not limit the step; only the change
    /// of the nonlinear remainder does. The error per step is kept below atol + rtol·|y| componentwise.
    Exponential {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (rad, m, A …).
        atol: f64,
        /// Step budget (accepted and rejected), per integration segment.
        max_steps: usize,
    },
    /// Classical fixed-step RK4 with step `step` (s); with a controller, each sample interval is split
    /// into equal steps no longer than `step`.
    FixedRk4 {
        /// Step (s).
        step: f64,
    },
}

impl Method {
    /// DOP853 with the given tolerances and a budget of 10⁷ steps (per integration segment: the whole run,
    /// or one controller sample interval).
    pub fn dop853(rtol: f64, atol: f64) -> Self {
        Method::Adaptive {
            rtol,
            atol,
            max_steps: 10_000_000,
        }
    }

    /// RODAS4 with the given tolerances and a budget of 10⁷ steps per integration segment.
    pub fn rodas(rtol: f64, atol: f64) -> Self {
        Method::Rodas {
            rtol,
            atol,
            max_steps: 10_000_000,
        }
    }

    /// EXPRB43 with the given tolerances and a budget of 10⁷ steps per integration segment.
    pub fn exponential(rtol: f64, atol: f64) -> Self {
        Method::Exponential {
            rtol,
            atol,
            max_steps: 10_000_000,
        }
    }

    /// Fixed-step RK4.
    pub fn rk4(step: f64) -> Self {
        Method::FixedRk4 { step }
    }
}

/// The output times.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum OutputTimes {
    /// 0, dt, 2dt, … up to t_end (and t_end itself if it is not a multiple of dt).
    Even(f64),
    /// These times (s), each in [0, t_end]; sorted, duplicates removed.
    Times(Vec<f64>),
}

/// Options of one run. Built by [`SimulationOptions::new`] and the builder methods.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SimulationOptions {
    /// End time (s); the run starts at t = 0.
    pub t_end: f64,
    /// Integration method (default DOP853, rtol 1e-8, atol 1e-10).
    pub method: Method,
    /// Output times (default 101 even samples).
    pub output: OutputTimes,
    /// ω_c of the smooth Coulomb law (default [`DEFAULT_COULOMB_VELOCITY`]).
    pub coulomb_velocity: f64,
    /// Stop with [`SimulationError::DeflectionLimit`] when a flexible link's tip deflection |[w(L), v(L)]|
    /// exceeds this fraction of its length (checked at every accepted step; default 1.0, `None` for no
    /// limit). A deflection comparable with the length is far outside the model's range, and a diverging
    /// run would otherwise grind on with ever smaller steps.
    pub deflection_limit: Option<f64>,
    /// Initial coordinates (length nq; prescribed entries are replaced by the profiles), default zero.
    pub q0: Option<Vec<f64>>,
    /// Initial rates (length nq), default zero.
    pub qd0: Option<Vec<f64>>,
    /// Start the flexible links from their static equilibrium under gravity (default false): the modal
    /// coordinates of q0 are replaced by [`static_equilibrium`](crate::static_equilibrium)'s for the joint
    /// coordinates at t = 0 (prescribed joints at their profile's θ(0), the others at q0), with q0's modal
    /// entries as the Newton start. The equilibrium is a static one: it is a state of rest only with zero
    /// rates, so leave q̇0 zero (the default) for the modal coordinates and the joints (q̇0 is used as given;
    /// joint rates at t = 0 would add centrifugal loads the equilibrium does not hold).
    pub from_static_equilibrium: bool,
}

impl SimulationOptions {
    /// Defaults for a run from 0 to `t_end` (s).
    pub fn new(t_end: f64) -> Self {
        Self {
            t_end,
            method: Method::dop853(1e-8, 1e-10),
            output: OutputTimes::Even(t_end / 100.0),
            coulomb_velocity: DEFAULT_COULOMB_VELOCITY,
            deflection_limit: Some(1.0),
            q0: None,
            qd0: None,
            from_static_equilibrium: false,
        }
    }

    /// Starts the flexible links from their static equilibrium under gravity (see
    /// [`SimulationOptions::from_static_equilibrium`](#structfield.from_static_equilibrium)).
    pub fn from_static_equilibrium(mut self, enabled: bool) -> Self {
        self.from_static_equilibrium = enabled;
        self
    }

    /// Sets the method.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Sets the output times.
    pub fn output(mut self, output: OutputTimes) -> Self {
        self.output = output;
        self
    }

    /// Sets ω_c of the Coulomb law.
    pub fn coulomb_velocity(mut self, omega_c: f64) -> Self {
        self.coulomb_velocity = omega_c;
        self
    }

    /// Sets the tip-deflection limit as a fraction of each flexible link's length (`None`: no limit).
    pub fn deflection_limit(mut self, ratio: Option<f64>) -> Self {
        self.deflection_limit = ratio;
        self
    }

    /// Sets the initial coordinates and rates (each of length nq).
    pub fn initial_state(mut self, q0: Vec<f64>, qd0: Vec<f64>) -> Self {
        self.q0 = Some(q0);
        self.qd0 = Some(qd0);
        self
    }
}

/// Integrator statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations f(t, y), including the one inside each state Jacobian (and, with
    /// integrands, the Jacobian's central differences of the integral rows).
    pub evaluations: usize,
    /// State Jacobians ∂f/∂y ([`Method::Rodas`], [`Method::Exponential`]: one per step, kept after a
    /// rejection), exact ([`StateFunction::jacobian`]). Beyond its evaluation each costs a jet pass of the
    /// inverse dynamics over 2·n_F directions: on the rig about 2.7 evaluations with the hub prescribed
    /// (8 states) and 4.9 with it free (10 states), against n = 8 and 10 for the forward differences used
    /// before (`benches/simulate.rs`, group `rig_state_jacobian`).
    pub jacobians: usize,
}

/// The result of a run, sampled at the output times. Per-time rows are indexed `[k][…]` with k the output
/// index.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Robot name.
    pub robot: String,
    /// The generalised coordinates' names (the columns of `q`, `qd`, `qdd`).
    pub coordinate_names: Vec<String>,
    /// The moving joints, in coordinate order (the columns of `joint_torques`).
    pub joints: Vec<String>,
    /// Each joint's coordinate index.
    pub joint_coordinates: Vec<usize>,
    /// Whether each joint's motion is prescribed.
    pub prescribed: Vec<bool>,
    /// The voltage-driven joints (the columns of `motor_currents`).
    pub motors: Vec<String>,
    /// The flexible links (the columns of `tip_deflections`).
    pub flexible_links: Vec<String>,
    /// The link whose origin is reported in `end_effector_positions`.
    pub end_effector: String,
    /// Output times (s).
    pub times: Vec<f64>,
    /// Coordinates.
    pub q: Vec<Vec<f64>>,
    /// Rates.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations. At a controller's sample instant t_k > 0 this and `joint_torques` are the values just
    /// before the held output is updated (the end of the previous sample interval).
    pub qdd: Vec<Vec<f64>>,
    /// Drive torque of each joint (N·m or N): for a prescribed joint the driving torque its actuator
    /// supplies, for a torque drive its signal plus any controller output, for a motor N k_t i, for a free
    /// joint the controller output or 0.
    pub joint_torques: Vec<Vec<f64>>,
    /// Current of each voltage-driven motor (A).
    pub motor_currents: Vec<Vec<f64>>,
    /// Tip deflection [w(L), v(L)] = [φ(L)ᵀq, φ(L)ᵀp] of each flexible link (m, link frame).
    pub tip_deflections: Vec<Vec<[f64; 2]>>,
    /// Position of the end-effector link's origin in the root frame (m).
    pub end_effector_positions: Vec<[f64; 3]>,
    /// Values of the integrals added with [`Simulation::integrand`], in the order added.
    pub integrals: Vec<Vec<f64>>,
    /// Integrator statistics.
    pub stats: RunStats,
}

impl Trajectory {
    /// Number of output times.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` if there are no output times.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The index of the coordinate called `name`.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinate_names.iter().position(|n| n == name)
    }

    /// The driving torque of the prescribed joint `joint` at every output time (`None` if it is not a
    /// prescribed joint).
    pub fn driving_torque(&self, joint: &str) -> Option<Vec<f64>> {
        let j = self.joints.iter().position(|n| n == joint)?;
        self.prescribed[j].then(|| self.joint_torques.iter().map(|r| r[j]).collect())
    }

    fn modal_coordinates(&self) -> Vec<usize> {
        (0..self.coordinate_names.len())
            .filter(|c| !self.joint_coordinates.contains(c))
            .collect()
    }

    /// The CSV header: `t`; `q:<joint>` for each joint; `qd:<joint>` for each joint; `tip_w:<link>`,
    /// `tip_v:<link>` for each flexible link; each modal coordinate by name (`beam.w1` …); `ee_x`, `ee_y`,
    /// `ee_z`; then `tau:<joint>` (the drive torque) for each joint and `i:<joint>` for each voltage-driven
    /// motor.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h = vec!["t".to_string()];
        h.extend(self.joints.iter().map(|j| format!("q:{j}")));
        h.extend(self.joints.iter().map(|j| format!("qd:{j}")));
        for l in &self.flexible_links {
            h.push(format!("tip_w:{l}"));
            h.push(format!("tip_v:{l}"));
        }
        h.extend(
            self.modal_coordinates()
                .into_iter()
                .map(|c| self.coordinate_names[c].clone()),
        );
        h.extend(["ee_x", "ee_y", "ee_z"].map(String::from));
        h.extend(self.joints.iter().map(|j| format!("tau:{j}")));
        h.extend(self.motors.iter().map(|j| format!("i:{j}")));
        h
    }

    /// The CSV row of output `k`, in the order of [`Trajectory::csv_header`].
    pub fn csv_row(&self, k: usize) -> Vec<f64> {
        let mut r = vec![self.times[k]];
        r.extend(self.joint_coordinates.iter().map(|&c| self.q[k][c]));
        r.extend(self.joint_coordinates.iter().map(|&c| self.qd[k][c]));
        for d in &self.tip_deflections[k] {
            r.extend(d);
        }
        r.extend(self.modal_coordinates().into_iter().map(|c| self.q[k][c]));
        r.extend(self.end_effector_positions[k]);
        r.extend(&self.joint_torques[k]);
        r.extend(&self.motor_currents[k]);
        r
    }

    /// The time series of the CSV column `name` (see [`Trajectory::csv_header`]).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.csv_header().iter().position(|h| h == name)?;
        Some((0..self.len()).map(|k| self.csv_row(k)[i]).collect())
    }

    /// Writes the trajectory as CSV ([`Trajectory::csv_header`], then one row per output time; numbers in
    /// Rust's shortest round-trip form).
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_csv_to(&self, mut w: impl Write) -> std::io::Result<()> {
        writeln!(w, "{}", self.csv_header().join(","))?;
        for k in 0..self.len() {
            let row: Vec<String> = self.csv_row(k).iter().map(|v| v.to_string()).collect();
            writeln!(w, "{}", row.join(","))?;
        }
        w.flush()
    }
}

/// The state equations ẏ = f(t, y) of a [`Simulation`] set-up and their exact Jacobian ∂f/∂y, for the
/// stability analysis of a run (the eigenvalues of J along it) or another integrator. Built by
/// [`Simulation::state_function`]; its scratch is built once, and [`StateFunction::derivative`] and
/// [`StateFunction::jacobian`] perform no heap allocation.
///
/// The state is y = [q_F, q̇_F, i, ∫g]: the free coordinates (all but the prescribed joints', in coordinate
/// order; rad, m), their rates, the currents of the voltage-driven motors with inductance (A, in joint
/// order) and the integrals of [`Simulation::integrand`]; [`StateFunction::state_names`] names them. A
/// controller's outputs are zero here (in a run they are constants held over each sample interval, so they
/// do not enter ∂f/∂y).
///
/// ```
/// use chain::{ChainModel, Drive, Profile, Simulation, SimulationOptions};
/// let robot = chain::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper_rig_roll15.urdf"))?;
/// let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
/// let mut sim = Simulation::new(&model);
/// sim.drive("motor", Drive::Prescribed(Profile::spin_up(1.0, 2.0)?))?;
/// let f = sim.state_function(&SimulationOptions::new(1.0))?;
/// let n = f.state_names().len(); // the beam's four modal coordinates and their rates
/// assert_eq!(n, 8);
/// let mut j = nalgebra::DMatrix::zeros(n, n);
/// f.jacobian(0.5, &vec![0.0; n], &mut j)?;
/// assert_eq!(j[(0, 4)], 1.0); // d(q_F)/dt = q̇_F
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct StateFunction<'a, 'm> {
    rhs: Rhs<'a, 'm>,
}

impl fmt::Debug for StateFunction<'_, '_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StateFunction")
            .field("robot", &self.rhs.model.name)
            .field("states", &self.rhs.plan.len)
            .finish_non_exhaustive()
    }
}

impl StateFunction<'_, '_> {
    /// The states' names, in order: `q:<coordinate>`, `qd:<coordinate>`, `i:<joint>`, `integral:<k>`.
    pub fn state_names(&self) -> Vec<String> {
        let plan = &self.rhs.plan;
        let nf = plan.free.len();
        (0..plan.len)
            .map(|k| {
                let prefix = if k < nf {
                    "q:"
                } else if k < 2 * nf {
                    "qd:"
                } else if k < plan.integrals {
                    "i:"
                } else {
                    return format!("integral:{}", k - plan.integrals);
                };
                format!("{prefix}{}", self.rhs.state_owner(k))
            })
            .collect()
    }

    fn check_len(&self, what: &'static str, given: usize) -> Result<(), SimulationError> {
        let expected = self.rhs.plan.len;
        if given == expected {
            Ok(())
        } else {
            Err(SimulationError::StateDimension {
                what,
                expected,
                given,
            })
        }
    }

    /// f(t, y) into `dydt` (t in s).
    ///
    /// # Errors
    /// [`SimulationError::StateDimension`] for slices of the wrong length; the evaluation's errors
    /// ([`SimulationError::NonFinite`], [`SimulationError::NotPositiveDefinite`]).
    pub fn derivative(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), SimulationError> {
        self.check_len("y", y.len())?;
        self.check_len("dydt", dydt.len())?;
        let mut s = self.rhs.scratch.borrow_mut();
        self.rhs
            .derivative(t, y, &mut s, dydt)
            .map_err(Fault::error)
    }

    /// The Jacobian ∂f/∂y at (t, y) into `j` (n × n): exact (dual numbers and closed forms) except the
    /// integrals' rows, which are central differences of the integrands (the simulator's integrators use
    /// the same J).
    ///
    /// # Errors
    /// As [`StateFunction::derivative`]; [`SimulationError::NonFinite`] (`state Jacobian`) for a
    /// non-finite entry.
    pub fn jacobian(&self, t: f64, y: &[f64], j: &mut DMatrix<f64>) -> Result<(), SimulationError> {
        self.check_len("y", y.len())?;
        self.check_len("Jacobian rows", j.nrows())?;
        self.check_len("Jacobian columns", j.ncols())?;
        let mut s = self.rhs.scratch.borrow_mut();
        self.rhs
            .state_jacobian(t, y, &mut s, j)
            .map_err(Fault::error)
    }
}

#[derive(Debug, Clone)]
struct JointSlot {
    name: String,
    coordinate: usize,
    coulomb: Option<CoulombFriction>,
    motor: Option<DcMotor>,
    drive: Drive,
}

/// A simulation set-up: the model, one drive per joint, an optional controller, integrands, progress
/// reporting and the end-effector link. Run it with [`Simulation::run`].
pub struct Simulation<'m> {
    model: &'m ChainModel,
    joints: Vec<JointSlot>,
    controller: Option<Controller<'m>>,
    progress: Option<Box<dyn FnMut(f64) + 'm>>,
    integrands: Vec<Integrand<'m>>,
    end_effector: usize,
}

impl fmt::Debug for Simulation<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Simulation")
            .field("robot", &self.model.name)
            .field("joints", &self.joints)
            .field("controller", &self.controller)
            .field("integrands", &self.integrands.len())
            .field("end_effector", &self.model.bodies[self.end_effector].name)
            .finish_non_exhaustive()
    }
}

impl<'m> Simulation<'m> {
    /// A set-up of `model` (which holds the joints' Coulomb friction and motor data) with every joint free
    /// and the end effector at the last body of the depth-first order.
    pub fn new(model: &'m ChainModel) -> Self {
        let joints = model
            .moving_joints()
            .iter()
            .map(|j| JointSlot {
                name: j.name.clone(),
                coordinate: j.coordinate,
                coulomb: j.coulomb,
                motor: j.motor,
                drive: Drive::Free,
            })
            .collect();
        Self {
            model,
            joints,
            controller: None,
            progress: None,
            integrands: Vec::new(),
            end_effector: model.bodies.len().saturating_sub(1),
        }
    }

    fn slot(&self, joint: &str) -> Result<usize, SimulationError> {
        self.joints
            .iter()
            .position(|j| j.name == joint)
            .ok_or_else(|| SimulationError::UnknownJoint {
                name: joint.to_string(),
                suggestion: nearest(joint, self.joints.iter().map(|j| j.name.as_str())),
                known: self
                    .joints
                    .iter()
                    .map(|j| format!("`{}`", j.name))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The moving joints, in coordinate order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Sets the drive of `joint`.
    ///
    /// # Errors
    /// [`SimulationError::UnknownJoint`] (with a suggestion) or [`SimulationError::NoMotor`] for a voltage
    /// drive on a joint without a DC motor.
    pub fn drive(&mut self, joint: &str, drive: Drive) -> Result<&mut Self, SimulationError> {
        let i = self.slot(joint)?;
        if matches!(drive, Drive::Voltage(_)) && self.joints[i].motor.is_none() {
            return Err(SimulationError::NoMotor {
                joint: joint.to_string(),
            });
        }
        self.joints[i].drive = drive;
        Ok(self)
    }

    /// Installs a controller (or observer), replacing any previous one.
    ///
    /// # Errors
    /// [`SimulationError::UnknownJoint`] for a controlled joint that does not exist,
    /// [`SimulationError::InvalidOption`] for a non-positive sample time.
    pub fn controller(&mut self, controller: Controller<'m>) -> Result<&mut Self, SimulationError> {
        if !(controller.sample_time.is_finite() && controller.sample_time > 0.0) {
            return Err(SimulationError::InvalidOption {
                option: "sample_time",
                value: controller.sample_time.to_string(),
                reason: "must be positive and finite",
            });
        }
        for j in &controller.joints {
            self.slot(j)?;
        }
        self.controller = Some(controller);
        Ok(self)
    }

    /// Adds an integrand; its integral from 0 is reported in [`Trajectory::integrals`].
    pub fn integrand(&mut self, g: impl Fn(&IntegrandInput<'_>) -> f64 + 'm) -> &mut Self {
        self.integrands.push(Box::new(g));
        self
    }

    /// Reports progress: `report(fraction)` with the fraction of [0, t_end] done, after accepted steps
    /// (at most once per 0.1 %) and with 1.0 at the end.
    pub fn on_progress(&mut self, report: impl FnMut(f64) + 'm) -> &mut Self {
        self.progress = Some(Box::new(report));
        self
    }

    /// Reports the origin of link `link` as the end effector.
    ///
    /// # Errors
    /// [`SimulationError::UnknownLink`] (with a suggestion).
    pub fn end_effector(&mut self, link: &str) -> Result<&mut Self, SimulationError> {
        let bodies = &self.model.bodies;
        self.end_effector = bodies.iter().position(|b| b.name == link).ok_or_else(|| {
            SimulationError::UnknownLink {
                name: link.to_string(),
                suggestion: nearest(link, bodies.iter().map(|b| b.name.as_str())),
            }
        })?;
        Ok(self)
    }

    /// Runs the simulation from t = 0 to `options.t_end`.
    ///
    /// # Errors
    /// [`SimulationError::InvalidOption`], [`SimulationError::InitialState`] or
    /// [`SimulationError::Controller`] for a bad set-up; [`SimulationError::NonFinite`],
    /// [`SimulationError::NotPositiveDefinite`], [`SimulationError::StepSizeCollapse`],
    /// [`SimulationError::MaxSteps`] or [`SimulationError::Integrator`] during the run.
    pub fn run(&mut self, options: &SimulationOptions) -> Result<Trajectory, SimulationError> {
        let outputs = validate(options)?;
        let model = self.model;
        let nq = model.nq();
        let names = || model.coordinate_names.join(", ");
        let mut q0 = options.q0.clone().unwrap_or_else(|| vec![0.0; nq]);
        let qd0 = options.qd0.clone().unwrap_or_else(|| vec![0.0; nq]);
        for (what, v) in [("q0", &q0), ("qd0", &qd0)] {
            if v.len() != nq {
                return Err(SimulationError::InitialState {
                    what,
                    expected: nq,
                    given: v.len(),
                    names: names(),
                });
            }
        }
        if options.from_static_equilibrium {
            q0 = self.static_start(&q0)?;
        }
        // The controller's joints, as slots; prescribed joints cannot be controlled.
        let mut controlled = Vec::new();
        if let Some(c) = &self.controller {
            for j in &c.joints {
                let s = self.slot(j)?;
                if matches!(self.joints[s].drive, Drive::Prescribed(_)) {
                    return Err(SimulationError::Controller {
                        reason: format!("joint `{j}` is prescribed and cannot be controlled"),
                    });
                }
                controlled.push(s);
            }
        }
        let plan = Plan::new(model, &self.joints, self.integrands.len(), options);
        let mut trajectory = self.empty_trajectory(&plan);
        let rhs = Rhs::new(model, &self.joints, &self.integrands, plan);
        let plan = &rhs.plan;
        // Initial state y = [q_F, q̇_F, currents, integrals].
        let nf = plan.free.len();
        let mut y = vec![0.0; plan.len];
        for (k, &c) in plan.free.iter().enumerate() {
            y[k] = q0[c];
            y[nf + k] = qd0[c];
        }
        let mut driver = Driver {
            rhs: &rhs,
            outputs: &outputs,
            next_output: 0,
            t_end: options.t_end,
            progress: self.progress.as_deref_mut(),
            last_progress: -1.0,
            stats: RunStats::default(),
            trajectory: &mut trajectory,
            end_effector: self.end_effector,
        };
        // The segments: the controller's sample intervals, or the whole run.
        let bounds: Vec<f64> = match &self.controller {
            Some(c) => {
                let n = (options.t_end / c.sample_time - 1e-9).ceil().max(1.0) as usize;
                (0..=n)
                    .map(|k| (k as f64 * c.sample_time).min(options.t_end))
                    .collect()
            }
            None => vec![0.0, options.t_end],
        };
        // The evaluations one exact Jacobian makes (`Rhs::state_jacobian`): one of f, and two per column of
        // (q_F, q̇_F, i) for the integral rows if there are integrands. Its jet pass is counted apart, in
        // `RunStats::jacobians`.
        let jacobian_cost = Some(if plan.len > plan.integrals {
            1 + 2 * plan.integrals
        } else {
            1
        });
        let mut controller = self.controller.as_mut();
        for seg in bounds.windows(2) {
            let (ta, tb) = (seg[0], seg[1]);
            if let Some(c) = controller.as_deref_mut() {
                rhs.sample_controller(c, &controlled, ta, &y)?;
            }
            if ta == 0.0 {
                driver.emit_until(0.0, 0.0, 0.0, &y, None::<&mut Rk4>)?;
            }
            y = match &options.method {
                Method::Adaptive {
                    rtol,
                    atol,
                    max_steps,
                } => {
                    let mut m: Dop853 = ExplicitRungeKutta::dop853()
                        .rtol(*rtol)
                        .atol(*atol)
                        .max_steps(*max_steps);
                    driver.segment(&mut m, ta, tb, &y, true)?
                }
                Method::Rodas {
                    rtol,
                    atol,
                    max_steps,
                } => {
                    let mut m = Rodas4::new(*rtol, *atol);
                    m.max_steps = *max_steps;
                    m.jacobian_cost = jacobian_cost;
                    driver.segment(&mut m, ta, tb, &y, true)?
                }
                Method::Exponential {
                    rtol,
                    atol,
                    max_steps,
                } => {
                    let mut m = Exprb43::new(*rtol, *atol);
                    m.max_steps = *max_steps;
                    m.jacobian_cost = jacobian_cost;
                    driver.segment(&mut m, ta, tb, &y, true)?
                }
                Method::FixedRk4 { step } => {
                    let n = ((tb - ta) / step - 1e-9).ceil().max(1.0);
                    let mut m: Rk4 = ExplicitRungeKutta::rk4((tb - ta) / n);
                    m.max_steps = usize::MAX;
                    driver.segment(&mut m, ta, tb, &y, false)?
                }
            };
        }
        if let Some(p) = driver.progress.as_mut() {
            p(1.0);
        }
        trajectory.stats = driver.stats;
        Ok(trajectory)
    }

    /// q0 with its modal coordinates at the static equilibrium for the joint coordinates at t = 0
    /// (prescribed joints at their profile's θ(0)).
    fn static_start(&self, q0: &[f64]) -> Result<Vec<f64>, SimulationError> {
        let mut q = q0.to_vec();
        for j in &self.joints {
            if let Drive::Prescribed(p) = &j.drive {
                let theta = p.sample(0.0).position;
                if !theta.is_finite() {
                    return Err(SimulationError::NonFinite {
                        time: 0.0,
                        coordinate: j.name.clone(),
                        quantity: "prescribed motion",
                    });
                }
                q[j.coordinate] = theta;
            }
        }
        let eq = static_equilibrium(self.model, &q, &EquilibriumOptions::default())
            .map_err(|source| SimulationError::StaticEquilibrium { source })?;
        // Only the modal coordinates change (prescribed joints take their profiles' values in the run).
        let mut start = q0.to_vec();
        for c in modal_coordinates(self.model) {
            start[c] = eq.q[c];
        }
        Ok(start)
    }

    /// The state equations ẏ = f(t, y) this set-up integrates with `options` (its Coulomb velocity and
    /// integrands), with their exact Jacobian: see [`StateFunction`]. A controller's outputs are taken as
    /// zero.
    ///
    /// # Errors
    /// [`SimulationError::InvalidOption`] as for [`Simulation::run`].
    pub fn state_function(
        &self,
        options: &SimulationOptions,
    ) -> Result<StateFunction<'_, 'm>, SimulationError> {
        validate(options)?;
        let plan = Plan::new(self.model, &self.joints, self.integrands.len(), options);
        Ok(StateFunction {
            rhs: Rhs::new(self.model, &self.joints, &self.integrands, plan),
        })
    }

    fn empty_trajectory(&self, plan: &Plan) -> Trajectory {
        let model = self.model;
        Trajectory {
            robot: model.name.clone(),
            coordinate_names: model.coordinate_names.clone(),
            joints: self.joints.iter().map(|j| j.name.clone()).collect(),
            joint_coordinates: self.joints.iter().map(|j| j.coordinate).collect(),
            prescribed: self
                .joints
                .iter()
                .map(|j| matches!(j.drive, Drive::Prescribed(_)))
                .collect(),
            motors: plan
                .motors
                .iter()
                .map(|&s| self.joints[s].name.clone())
                .collect(),
            flexible_links: plan
                .flexible
                .iter()
                .map(|&b| model.bodies[b].name.clone())
                .collect(),
            end_effector: model.bodies[self.end_effector].name.clone(),
            times: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            joint_torques: Vec::new(),
            motor_currents: Vec::new(),
            tip_deflections: Vec::new(),
            end_effector_positions: Vec::new(),
            integrals: Vec::new(),
            stats: RunStats::default(),
        }
    }
}

fn invalid(option: &'static str, value: f64, reason: &'static str) -> SimulationError {
    SimulationError::InvalidOption {
        option,
        value: value.to_string(),
        reason,
    }
}

/// Checks the options and returns the sorted output times.
fn validate(o: &SimulationOptions) -> Result<Vec<f64>, SimulationError> {
    let pos = "must be positive and finite";
    if !(o.t_end.is_finite() && o.t_end > 0.0) {
        return Err(invalid("t_end", o.t_end, pos));
    }
    if !(o.coulomb_velocity.is_finite() && o.coulomb_velocity > 0.0) {
        return Err(invalid("coulomb_velocity", o.coulomb_velocity, pos));
    }
    if let Some(r) = o.deflection_limit
        && !(r.is_finite() && r > 0.0)
    {
        return Err(invalid("deflection_limit", r, pos));
    }
    match o.method {
        Method::Adaptive {
            rtol,
            atol,
            max_steps,
        }
        | Method::Rodas {
            rtol,
            atol,
            max_steps,
        }
        | Method::Exponential {
            rtol,
            atol,
            max_steps,
        } => {
            if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
                return Err(invalid("rtol", rtol, "must be in (0, 1)"));
            }
            if !(atol.is_finite() && atol > 0.0) {
                return Err(invalid("atol", atol, pos));
            }
            if max_steps == 0 {
                return Err(invalid("max_steps", 0.0, "must be at least 1"));
            }
        }
        Method::FixedRk4 { step } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(invalid("step", step, pos));
            }
        }
    }
    let mut times = match &o.output {
        OutputTimes::Even(dt) => {
            if !(dt.is_finite() && *dt > 0.0) {
                return Err(invalid("dt", *dt, pos));
            }
            let n = (o.t_end / dt + 1e-9).floor();
            if n > 1e8 {
                return Err(invalid("dt", *dt, "gives more than 1e8 output times"));
            }
            let mut v: Vec<f64> = (0..=n as usize).map(|k| k as f64 * dt).collect();
            if o.t_end - v[v.len() - 1] > 1e-9 * dt {
                v.push(o.t_end);
            }
            let last = v.len() - 1;
            v[last] = v[last].min(o.t_end);
            v
        }
        OutputTimes::Times(t) => {
            if let Some(&bad) = t
                .iter()
                .find(|t| !(t.is_finite() && **t >= 0.0 && **t <= o.t_end))
            {
                return Err(invalid("output time", bad, "must lie in [0, t_end]"));
            }
            t.clone()
        }
    };
    times.sort_by(f64::total_cmp);
    times.dedup();
    Ok(times)
}

/// The layout of the state and what each joint contributes.
struct Plan {
    /// Free coordinates (not prescribed), in coordinate order.
    free: Vec<usize>,
    /// Per coordinate: its index among the free ones (`None` if prescribed).
    free_index: Vec<Option<usize>>,
    /// (slot, coordinate, profile) of each prescribed joint.
    prescribed: Vec<(usize, usize, Profile)>,
    /// Voltage-driven slots.
    motors: Vec<usize>,
    /// Per slot: the state index of its current (motors with L > 0).
    current_state: Vec<Option<usize>>,
    /// Start of the integrals in the state.
    integrals: usize,
    /// State length.
    len: usize,
    /// Flexible bodies.
    flexible: Vec<usize>,
    /// ω_c.
    coulomb_velocity: f64,
    /// Tip-deflection limit (fraction of the length).
    deflection_limit: Option<f64>,
}

impl Plan {
    fn new(
        model: &ChainModel,
        joints: &[JointSlot],
        integrands: usize,
        o: &SimulationOptions,
    ) -> Self {
        let mut prescribed = Vec::new();
        let mut is_prescribed = vec![false; model.nq()];
        for (s, j) in joints.iter().enumerate() {
            if let Drive::Prescribed(p) = &j.drive {
                prescribed.push((s, j.coordinate, p.clone()));
                is_prescribed[j.coordinate] = true;
            }
        }
        let free: Vec<usize> = (0..model.nq()).filter(|&c| !is_prescribed[c]).collect();
        let mut free_index = vec![None; model.nq()];
        for (a, &c) in free.iter().enumerate() {
            free_index[c] = Some(a);
        }
        let mut next = 2 * free.len();
        let mut motors = Vec::new();
        let mut current_state = vec![None; joints.len()];
        for (s, j) in joints.iter().enumerate() {
            if let (Drive::Voltage(_), Some(m)) = (&j.drive, j.motor) {
                motors.push(s);
                if m.has_inductance() {
                    current_state[s] = Some(next);
                    next += 1;
                }
            }
        }
        let flexible = (0..model.bodies.len())
            .filter(|&b| model.bodies[b].flexible.is_some())
            .collect();
        Self {
            free,
            free_index,
            prescribed,
            motors,
            current_state,
            integrals: next,
            len: next + integrands,
            flexible,
            coulomb_velocity: o.coulomb_velocity,
            deflection_limit: o.deflection_limit,
        }
    }
}

/// Per-evaluation scratch, allocated once per run.
struct Scratch {
    ws: ChainWorkspace<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    drive: Vec<f64>,
    friction: Vec<f64>,
    /// Per slot: motor current (A).
    current: Vec<f64>,
    /// dy/dt of the current states, indexed like the state.
    current_rate: Vec<f64>,
    /// Cholesky factor of M_FF (lower, row-major, nf × nf).
    chol: Vec<f64>,
    /// Right-hand side / solution of the free rows.
    rhs: Vec<f64>,
    /// Integrand values.
    values: Vec<f64>,
    /// The state Jacobian's scratch.
    jac: JacobianScratch,
}

impl Scratch {
    fn new(model: &ChainModel, plan: &Plan, slots: usize) -> Self {
        let nq = model.nq();
        let nf = plan.free.len();
        Self {
            ws: ChainWorkspace::new(model),
            q: vec![0.0; nq],
            qd: vec![0.0; nq],
            qdd: vec![0.0; nq],
            drive: vec![0.0; nq],
            friction: vec![0.0; nq],
            current: vec![0.0; slots],
            current_rate: vec![0.0; plan.len],
            chol: vec![0.0; nf * nf],
            rhs: vec![0.0; nf],
            values: vec![0.0; plan.len - plan.integrals],
            jac: JacobianScratch::new(model, plan),
        }
    }
}

/// Scratch of the state Jacobian: the jet passes of each width, built once per run.
struct JacobianScratch {
    passes: ByWidth<JetPasses>,
    /// ∂ID_F/∂(q_F, q̇_F), column-major (n_F × 2n_F).
    id_x: Vec<f64>,
    /// ∂(τ_drive + friction)_c/∂q̇_c of each free coordinate (the drives' only dependence on (q_F, q̇_F)).
    drive_qd: Vec<f64>,
    /// A perturbed state and the integrands at y + h e_k (central differences of the integral rows).
    y: Vec<f64>,
    values: Vec<f64>,
}

impl JacobianScratch {
    fn new(model: &ChainModel, plan: &Plan) -> Self {
        let nf = plan.free.len();
        let mut s = Self {
            passes: ByWidth::default(),
            id_x: vec![0.0; 2 * nf * nf],
            drive_qd: vec![0.0; nf],
            y: vec![0.0; plan.len],
            values: vec![0.0; plan.len - plan.integrals],
        };
        let mut pass = StateDerivatives {
            model,
            plan,
            state: (&[], &[], &[]),
            id_x: &mut [],
        };
        s.passes.prepare(2 * nf, &mut pass);
        s
    }
}

/// The jet passes of ∂ID_F/∂(q_F, q̇_F) at the state `state` = (q, q̇, q̈), into `id_x`.
struct StateDerivatives<'a> {
    model: &'a ChainModel,
    plan: &'a Plan,
    state: (&'a [f64], &'a [f64], &'a [f64]),
    id_x: &'a mut [f64],
}

impl Pass<JetPasses> for StateDerivatives<'_> {
    fn build<const N: usize>(&mut self) -> JetPass<N> {
        JetPass::new(self.model)
    }
    fn run<const N: usize>(&mut self, d: &mut JetPass<N>, start: usize) {
        inverse_dynamics_state_derivatives(self.model, self.plan, d, self.state, start, self.id_x);
    }
}

/// One jet pass of the inverse dynamics ID(q, q̇, q̈) = M q̈ + h ([`inverse_dynamics`]) at the full q̈ held
/// fixed, seeded along the directions `start .. start + N` of x = (q_F, q̇_F) (direction a < n_F is q_F[a],
/// n_F + a is q̇_F[a]): the columns of ∂ID_F/∂x into `id_x` (column-major, n_F rows). No allocation.
fn inverse_dynamics_state_derivatives<const N: usize>(
    model: &ChainModel,
    plan: &Plan,
    d: &mut JetPass<N>,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    start: usize,
    id_x: &mut [f64],
) {
    let nf = plan.free.len();
    let seed = |value: f64, direction: usize| -> Jet<N> {
        if (start..start + N).contains(&direction) {
            Jet::seeded(value, direction - start)
        } else {
            Jet::from(value)
        }
    };
    for c in 0..model.nq() {
        match plan.free_index[c] {
            Some(a) => {
                d.q[c] = seed(q[c], a);
                d.qd[c] = seed(qd[c], nf + a);
            }
            None => {
                d.q[c] = Jet::from(q[c]);
                d.qd[c] = Jet::from(qd[c]);
            }
        }
        d.qdd[c] = Jet::from(qdd[c]);
    }
    let tau = inverse_dynamics(model, &mut d.ws, &d.q, &d.qd, &d.qdd);
    let cols = N.min(2 * nf - start);
    for (a, &c) in plan.free.iter().enumerate() {
        for k in 0..cols {
            id_x[(start + k) * nf + a] = tau[c].eps[k];
        }
    }
}

/// A failure found inside an evaluation (which cannot return errors to the integrator).
#[derive(Debug, Clone)]
enum Fault {
    /// A non-finite input: deterministic, fatal at once.
    Input(SimulationError),
    /// A failure of the dynamics at a trial state: fatal if it persists.
    Dynamics(SimulationError),
}

impl Fault {
    fn error(self) -> SimulationError {
        match self {
            Fault::Input(e) | Fault::Dynamics(e) => e,
        }
    }
}

fn non_finite(time: f64, coordinate: &str, quantity: &'static str) -> SimulationError {
    SimulationError::NonFinite {
        time,
        coordinate: coordinate.to_string(),
        quantity,
    }
}

struct Rhs<'a, 'm> {
    model: &'m ChainModel,
    joints: &'a [JointSlot],
    plan: Plan,
    integrands: &'a [Integrand<'m>],
    /// Held controller outputs, per slot.
    held: RefCell<Vec<f64>>,
    scratch: RefCell<Scratch>,
    fault: RefCell<Option<Fault>>,
}

impl<'a, 'm> Rhs<'a, 'm> {
    /// The right-hand side of `plan`, its scratch built once here, controller outputs held at zero.
    fn new(
        model: &'m ChainModel,
        joints: &'a [JointSlot],
        integrands: &'a [Integrand<'m>],
        plan: Plan,
    ) -> Self {
        Self {
            model,
            joints,
            integrands,
            held: RefCell::new(vec![0.0; joints.len()]),
            scratch: RefCell::new(Scratch::new(model, &plan, joints.len())),
            fault: RefCell::new(None),
            plan,
        }
    }

    /// Full q and q̇ (and q̈ of the prescribed joints) at time `t` from the state `y`.
    fn fill_state(&self, t: f64, y: &[f64], s: &mut Scratch) -> Result<(), Fault> {
        let nf = self.plan.free.len();
        for (k, &c) in self.plan.free.iter().enumerate() {
            s.q[c] = y[k];
            s.qd[c] = y[nf + k];
        }
        for (slot, c, p) in &self.plan.prescribed {
            let v = p.sample(t);
            if !(v.position.is_finite() && v.velocity.is_finite() && v.acceleration.is_finite()) {
                return Err(Fault::Input(non_finite(
                    t,
                    &self.joints[*slot].name,
                    "prescribed motion",
                )));
            }
            s.q[*c] = v.position;
            s.qd[*c] = v.velocity;
            s.qdd[*c] = v.acceleration;
        }
        Ok(())
    }

    /// Evaluates the dynamics at (t, y): accelerations, drive and friction forces, currents, integrands.
    fn evaluate(&self, t: f64, y: &[f64], s: &mut Scratch) -> Result<(), Fault> {
        self.fill_state(t, y, s)?;
        let model = self.model;
        let names = &model.coordinate_names;
        let plan = &self.plan;
        let held = self.held.borrow();
        let omega_c = plan.coulomb_velocity;
        s.drive.fill(0.0);
        s.friction.fill(0.0);
        for (j, slot) in self.joints.iter().enumerate() {
            let c = slot.coordinate;
            let rate = s.qd[c];
            if let Some(f) = &slot.coulomb {
                s.friction[c] = f.torque(&rate, omega_c);
            }
            match &slot.drive {
                Drive::Free => s.drive[c] = held[j],
                Drive::Torque(sig) => {
                    let v = sig.value(t);
                    if !v.is_finite() {
                        return Err(Fault::Input(non_finite(t, &slot.name, "torque input")));
                    }
                    s.drive[c] = v + held[j];
                }
                Drive::Voltage(sig) => {
                    let v = sig.value(t);
                    if !v.is_finite() {
                        return Err(Fault::Input(non_finite(t, &slot.name, "voltage input")));
                    }
                    let u = v + held[j];
                    let Some(m) = slot.motor else { continue };
                    let i = match plan.current_state[j] {
                        Some(k) => {
                            let i = y[k];
                            s.current_rate[k] = m.current_rate(u, i, rate);
                            i
                        }
                        None => m.algebraic_current(u, &rate),
                    };
                    s.current[j] = i;
                    s.drive[c] = m.torque(i);
                }
                Drive::Prescribed(_) => {}
            }
        }
        let Scratch {
            ws,
            q,
            qd,
            qdd,
            drive,
            friction,
            chol,
            rhs,
            values,
            ..
        } = s;
        // One Newton-Euler pass for h; M by the composite-inertia recursion on that pass's poses.
        bias_forces(model, ws, q, qd);
        composite_mass_matrix(model, ws, q);
        let (m, h) = (&ws.mass, &ws.bias);
        // Finite checks over contiguous storage; the coordinate is looked up only on a failure.
        if let Some(c) = h.iter().position(|v| !v.is_finite()) {
            return Err(Fault::Dynamics(non_finite(t, &names[c], "bias force")));
        }
        if let Some(k) = m.as_slice().iter().position(|v| !v.is_finite()) {
            // Column-major storage: entry k lies in row k mod nq.
            let c = k % model.nq();
            return Err(Fault::Dynamics(non_finite(t, &names[c], "mass matrix")));
        }
        // r_F = τ_F − h_F − M_FP q̈_P, then M_FF q̈_F = r_F by Cholesky.
        let free = &plan.free;
        for (a, &fa) in free.iter().enumerate() {
            let mut r = drive[fa] + friction[fa] - h[fa];
            for (_, p, _) in &plan.prescribed {
                r -= m[(fa, *p)] * qdd[*p];
            }
            rhs[a] = r;
        }
        // M_FF = L Lᵀ, L row-major in `chol`.
        let nf = free.len();
        cholesky(nf, |i, j| m[(free[i], free[j])], chol)
            .map_err(|_| Fault::Dynamics(SimulationError::NotPositiveDefinite { time: t }))?;
        cholesky_solve(chol, nf, rhs);
        for (a, &fa) in free.iter().enumerate() {
            if !rhs[a].is_finite() {
                return Err(Fault::Dynamics(non_finite(t, &names[fa], "acceleration")));
            }
            qdd[fa] = rhs[a];
        }
        // Driving torques of the prescribed joints: τ_P = (M q̈ + h)_P − friction_P.
        for (_, p, _) in &plan.prescribed {
            let mut tau = h[*p] - friction[*p];
            for k in 0..model.nq() {
                tau += m[(*p, k)] * qdd[k];
            }
            drive[*p] = tau;
        }
        for (k, g) in self.integrands.iter().enumerate() {
            let v = g(&IntegrandInput {
                t,
                q,
                qd,
                qdd,
                drive,
                friction,
            });
            if !v.is_finite() {
                return Err(Fault::Input(non_finite(
                    t,
                    &format!("integral {k}"),
                    "integrand",
                )));
            }
            values[k] = v;
        }
        Ok(())
    }

    /// Calls the controller at (t, y) and holds its outputs.
    fn sample_controller(
        &self,
        c: &mut Controller<'_>,
        controlled: &[usize],
        t: f64,
        y: &[f64],
    ) -> Result<(), SimulationError> {
        let mut s = self.scratch.borrow_mut();
        self.fill_state(t, y, &mut s).map_err(Fault::error)?;
        let out = (c.law)(t, &s.q, &s.qd);
        if out.len() != controlled.len() {
            return Err(SimulationError::Controller {
                reason: format!(
                    "returned {} outputs at t = {t} s, expected {} (one per controlled joint: {})",
                    out.len(),
                    controlled.len(),
                    c.joints.join(", ")
                ),
            });
        }
        let mut held = self.held.borrow_mut();
        held.fill(0.0);
        for (&slot, v) in controlled.iter().zip(&out) {
            if !v.is_finite() {
                return Err(non_finite(t, &self.joints[slot].name, "controller output"));
            }
            held[slot] += v;
        }
        Ok(())
    }
}

impl Rhs<'_, '_> {
    /// The integrator cannot take an error from an evaluation: record the first failure (the caller poisons
    /// the result with NaN so that the step is rejected; the driver reports it).
    fn record_fault(&self, f: Fault) {
        let mut fault = self.fault.borrow_mut();
        if fault.is_none() {
            *fault = Some(f);
        }
    }

    /// The coordinate, joint or integral state `k` belongs to (for messages).
    fn state_owner(&self, k: usize) -> String {
        let plan = &self.plan;
        let nf = plan.free.len();
        let names = &self.model.coordinate_names;
        if k < 2 * nf {
            names[plan.free[k % nf]].clone()
        } else if k < plan.integrals {
            let slot = plan
                .current_state
                .iter()
                .position(|s| *s == Some(k))
                .unwrap_or(0);
            self.joints[slot].name.clone()
        } else {
            format!("integral {}", k - plan.integrals)
        }
    }

    /// f(t, y) = [q̇_F, q̈_F, di/dt, g] into `dydt`.
    fn derivative(
        &self,
        t: f64,
        y: &[f64],
        s: &mut Scratch,
        dydt: &mut [f64],
    ) -> Result<(), Fault> {
        self.evaluate(t, y, s)?;
        let plan = &self.plan;
        let nf = plan.free.len();
        for (k, &c) in plan.free.iter().enumerate() {
            dydt[k] = s.qd[c];
            dydt[nf + k] = s.qdd[c];
        }
        let currents = 2 * nf..plan.integrals;
        dydt[currents.clone()].copy_from_slice(&s.current_rate[currents]);
        dydt[plan.integrals..].copy_from_slice(&s.values);
        Ok(())
    }

    /// The state Jacobian J = ∂f/∂y at (t, y) into `j` (n × n, every entry written). No allocation.
    ///
    /// * ∂q̇_F/∂y: the identity on the q̇_F columns.
    /// * ∂q̈_F/∂y: with R(x) = ID(q, q̇, q̈) − τ_drive − friction (ID = M q̈ + h, [`inverse_dynamics`],
    ///   at the current full q̈ held fixed; x = (q_F, q̇_F), prescribed joints exact in time) the free rows
    ///   R_F vanish along every solution, so M_FF ∂q̈_F/∂x = ∂(τ_drive + friction)_F/∂x − ∂ID_F/∂x (the
    ///   identity ∂FD = −M⁻¹∂ID of Carpentier & Mansard, RSS 2018, with the drives added),
    ///   solved with the evaluation's Cholesky factor of M_FF. ∂ID_F/∂x by one jet pass over the 2·n_F
    ///   directions (passes of 32 beyond that); the drives' part in closed form: the Coulomb law
    ///   −T_c·tanh(q̇/ω_c) has slope −(T_c/ω_c)(1 − tanh²); a motor without a current state,
    ///   T = N k_t (u − k_t N q̇)/R, has slope −(N k_t)²/R; with one, T = N k_t i gives the current
    ///   column M_FF⁻¹ e N k_t. Torque signals and controller outputs do not depend on the state.
    /// * di/dt = (u − R i − k_t N q̇)/L: −R/L on i, −k_t N/L on q̇.
    /// * Integrals (user integrands): a central difference per column of (q_F, q̇_F, i), step
    ///   ε^(1/3)·max(|y_k|, 1) (error ≈ 1e-10 relative; a forward difference's O(√ε·g''/g') reached 1e-5 on
    ///   an integrand q̈², `tests/simulate_jacobian.rs`), only if there are integrands: 2·(2n_F + n_i)
    ///   evaluations; the integrands do not see the integrals, whose columns are zero.
    fn state_jacobian<J: IndexMut<(usize, usize), Output = f64>>(
        &self,
        t: f64,
        y: &[f64],
        s: &mut Scratch,
        j: &mut J,
    ) -> Result<(), Fault> {
        self.evaluate(t, y, s)?;
        let model = self.model;
        let plan = &self.plan;
        let nf = plan.free.len();
        let n = plan.len;
        for r in 0..n {
            for c in 0..n {
                j[(r, c)] = 0.0;
            }
        }
        for a in 0..nf {
            j[(a, nf + a)] = 1.0;
        }
        let Scratch {
            q,
            qd,
            qdd,
            chol,
            rhs,
            jac,
            ..
        } = s;
        // ∂ID_F/∂x, in passes of the narrowest jet that holds the remaining directions.
        let mut pass = StateDerivatives {
            model,
            plan,
            state: (q, qd, qdd),
            id_x: &mut jac.id_x,
        };
        jac.passes.run(2 * nf, &mut pass);
        // The drives' and friction's slopes on q̇_F, the current rows and the current columns.
        jac.drive_qd.fill(0.0);
        let omega_c = plan.coulomb_velocity;
        for (slot, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            let Some(a) = plan.free_index[c] else {
                continue; // prescribed: no state
            };
            if let Some(f) = &joint.coulomb {
                jac.drive_qd[a] -= f.damping(qd[c], omega_c);
            }
            let (Drive::Voltage(_), Some(m)) = (&joint.drive, joint.motor) else {
                continue;
            };
            match plan.current_state[slot] {
                Some(k) => {
                    j[(k, k)] = m.current_rate_per_current();
                    j[(k, nf + a)] = m.current_rate_per_rate();
                    rhs.fill(0.0);
                    rhs[a] = m.gain();
                    cholesky_solve(chol, nf, rhs);
                    for (b, v) in rhs.iter().enumerate() {
                        j[(nf + b, k)] = *v;
                    }
                }
                None => jac.drive_qd[a] -= m.back_emf_damping(),
            }
        }
        // ∂q̈_F/∂x = M_FF⁻¹ (∂(τ_drive + friction)_F/∂x − ∂ID_F/∂x), column by column.
        for d in 0..2 * nf {
            for (r, v) in rhs.iter_mut().zip(&jac.id_x[d * nf..(d + 1) * nf]) {
                *r = -v;
            }
            if d >= nf {
                rhs[d - nf] += jac.drive_qd[d - nf];
            }
            cholesky_solve(chol, nf, rhs);
            for (b, v) in rhs.iter().enumerate() {
                j[(nf + b, d)] = *v;
            }
        }
        // The integral rows by central differences (user closures), only if there are integrands.
        let o = plan.integrals;
        if n > o {
            let mut yp = std::mem::take(&mut s.jac.y);
            let mut g_plus = std::mem::take(&mut s.jac.values);
            yp.copy_from_slice(y);
            let mut result = Ok(());
            for col in 0..o {
                let h = f64::EPSILON.cbrt() * y[col].abs().max(1.0);
                yp[col] = y[col] + h;
                result = self.evaluate(t, &yp, s);
                if result.is_ok() {
                    g_plus.copy_from_slice(&s.values);
                    yp[col] = y[col] - h;
                    result = self.evaluate(t, &yp, s);
                }
                yp[col] = y[col];
                if result.is_err() {
                    break;
                }
                for (k, (gm, gp)) in s.values.iter().zip(&g_plus).enumerate() {
                    j[(o + k, col)] = (gp - gm) / (2.0 * h);
                }
            }
            s.jac.y = yp;
            s.jac.values = g_plus;
            result?;
        }
        for r in 0..n {
            for c in 0..n {
                if !j[(r, c)].is_finite() {
                    return Err(Fault::Dynamics(non_finite(
                        t,
                        &self.state_owner(r),
                        "state Jacobian",
                    )));
                }
            }
        }
        Ok(())
    }
}

impl ODE<f64, Vec<f64>> for Rhs<'_, '_> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let mut s = self.scratch.borrow_mut();
        if let Err(f) = self.derivative(t, y, &mut s, dydt) {
            self.record_fault(f);
            dydt.fill(f64::NAN);
        }
    }

    /// The exact Jacobian ([`Rhs::state_jacobian`]) instead of the crate's forward differences.
    fn jacobian(&self, t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        let mut s = self.scratch.borrow_mut();
        if let Err(f) = self.state_jacobian(t, y, &mut s, j) {
            self.record_fault(f);
            j.fill(f64::NAN);
        }
    }
}

type Dop853 = ExplicitRungeKutta<Ordinary, DormandPrince, f64, Vec<f64>, 8, 12, 16>;
type Rk4 = ExplicitRungeKutta<Ordinary, Fixed, f64, Vec<f64>, 4, 4, 4>;

/// Consecutive rejected steps with a failing evaluation before the failure is reported.
const MAX_FAULTY_REJECTIONS: usize = 12;
/// Consecutive rejected steps before the step size is declared collapsed.
const MAX_REJECTIONS: usize = 200;

struct Driver<'d, 'a, 'm> {
    rhs: &'d Rhs<'a, 'm>,
    outputs: &'d [f64],
    next_output: usize,
    t_end: f64,
    progress: Option<&'d mut (dyn FnMut(f64) + 'm)>,
    last_progress: f64,
    stats: RunStats,
    trajectory: &'d mut Trajectory,
    end_effector: usize,
}

fn integrator_error(e: OdeError<f64, Vec<f64>>) -> SimulationError {
    match e {
        OdeError::StepSize { t, .. } => SimulationError::StepSizeCollapse { time: t },
        OdeError::MaxSteps { t, .. } => SimulationError::MaxSteps { time: t },
        OdeError::Stiffness { t, .. } => SimulationError::Integrator {
            message: format!(
                "the problem is stiff at t = {t} s for the explicit integrator (try a fixed step, or a smaller \
                 Coulomb velocity scale or motor inductance)"
            ),
        },
        OdeError::BadInput { msg } => SimulationError::Integrator { message: msg },
        _ => SimulationError::Integrator {
            message: "unexpected integrator error".into(),
        },
    }
}

impl Driver<'_, '_, '_> {
    /// Takes a recorded evaluation failure, if any.
    fn take_fault(&self) -> Option<Fault> {
        self.rhs.fault.borrow_mut().take()
    }

    /// Integrates one segment [ta, tb] from `y` and returns the state at tb.
    fn segment<M>(
        &mut self,
        m: &mut M,
        ta: f64,
        tb: f64,
        y: &[f64],
        adaptive: bool,
    ) -> Result<Vec<f64>, SimulationError>
    where
        M: OrdinaryNumericalMethod<f64, Vec<f64>> + Interpolation<f64, Vec<f64>>,
    {
        let y0 = y.to_vec();
        let init = m.init(self.rhs, ta, tb, &y0);
        if let Some(f) = self.take_fault() {
            return Err(f.error());
        }
        let init = init.map_err(integrator_error)?;
        self.stats.evaluations += init.function;
        self.stats.jacobians += init.jacobian;
        let tiny = 10.0 * f64::EPSILON * tb.abs().max(1.0);
        let mut rejections = 0usize;
        let mut faulty = 0usize;
        while tb - m.t() > tiny {
            if m.t() + m.h() > tb {
                m.set_h(tb - m.t());
            }
            let step = m.step(self.rhs);
            let fault = self.take_fault();
            let evals = step.map_err(|e| match &fault {
                Some(f) => f.clone().error(),
                None => integrator_error(e),
            })?;
            self.stats.evaluations += evals.function;
            self.stats.jacobians += evals.jacobian;
            let rejected = matches!(m.status(), Status::RejectedStep);
            if let Some(f) = fault {
                match f {
                    Fault::Input(e) => return Err(e),
                    Fault::Dynamics(e) => {
                        faulty += 1;
                        if !adaptive || !rejected || faulty >= MAX_FAULTY_REJECTIONS {
                            return Err(e);
                        }
                    }
                }
            }
            if rejected {
                self.stats.rejected_steps += 1;
                rejections += 1;
                if rejections >= MAX_REJECTIONS {
                    return Err(SimulationError::StepSizeCollapse { time: m.t() });
                }
                continue;
            }
            rejections = 0;
            faulty = 0;
            self.stats.accepted_steps += 1;
            let (t_prev, t) = (m.t_prev(), m.t());
            self.check_state(t, m.y())?;
            self.check_deflection(t, m.y())?;
            if t - t_prev <= 4.0 * f64::EPSILON * t.abs().max(1.0) && tb - t > tiny {
                return Err(SimulationError::StepSizeCollapse { time: t });
            }
            let y_now = m.y().clone();
            // Outputs in (t_prev, t]; at the segment end, those up to tb.
            let until = if tb - t <= tiny { tb } else { t };
            self.emit_until(t_prev, t, until, &y_now, Some(m))?;
            if let Some(p) = self.progress.as_mut() {
                let frac = (t / self.t_end).clamp(0.0, 1.0);
                if frac - self.last_progress >= 1e-3 {
                    self.last_progress = frac;
                    p(frac);
                }
            }
        }
        let y_end = m.y().clone();
        let t_now = m.t();
        self.emit_until(t_now, t_now, tb, &y_end, None::<&mut M>)?;
        Ok(y_end)
    }

    /// Checks an accepted state for non-finite values, naming the coordinate.
    fn check_state(&self, t: f64, y: &[f64]) -> Result<(), SimulationError> {
        let Some(k) = y.iter().position(|v| !v.is_finite()) else {
            return Ok(());
        };
        let plan = &self.rhs.plan;
        let nf = plan.free.len();
        let quantity = if k < nf {
            "position"
        } else if k < 2 * nf {
            "velocity"
        } else if k < plan.integrals {
            "current"
        } else {
            "integral"
        };
        Err(non_finite(t, &self.rhs.state_owner(k), quantity))
    }

    /// Checks the tip deflections against the limit.
    fn check_deflection(&self, t: f64, y: &[f64]) -> Result<(), SimulationError> {
        let plan = &self.rhs.plan;
        let Some(ratio) = plan.deflection_limit else {
            return Ok(());
        };
        let model = self.rhs.model;
        let mut s = self.rhs.scratch.borrow_mut();
        self.rhs.fill_state(t, y, &mut s).map_err(Fault::error)?;
        for &b in &plan.flexible {
            let body = &model.bodies[b];
            let f = body.flexible.as_ref().expect("flexible bodies have a beam");
            let o = body.modal_offset;
            let [w, v] = flexlink::tip_deflection(f, &s.q[o..o + f.modes_w() + f.modes_v()]);
            let deflection = w.hypot(v);
            let limit = ratio * f.params().length;
            if deflection > limit {
                return Err(SimulationError::DeflectionLimit {
                    time: t,
                    link: body.name.clone(),
                    deflection,
                    limit,
                    ratio,
                });
            }
        }
        Ok(())
    }

    /// Records every pending output time ≤ `until`: inside the step [t_prev, t_now) of `m` by its dense
    /// output, otherwise (from t_now on, or without `m`) at the state `y` at t_now.
    fn emit_until<M>(
        &mut self,
        t_prev: f64,
        t_now: f64,
        until: f64,
        y: &[f64],
        mut m: Option<&mut M>,
    ) -> Result<(), SimulationError>
    where
        M: Interpolation<f64, Vec<f64>>,
    {
        while let Some(&t_out) = self.outputs.get(self.next_output) {
            if t_out > until {
                break;
            }
            let state = match m.as_deref_mut() {
                Some(m) if t_out < t_now => {
                    m.interpolate(t_out.max(t_prev)).map_err(integrator_error)?
                }
                _ => y.to_vec(),
            };
            self.record(t_out, &state)?;
            self.next_output += 1;
        }
        Ok(())
    }

    /// Appends the outputs at time `t`, state `y`, to the trajectory.
    fn record(&mut self, t: f64, y: &[f64]) -> Result<(), SimulationError> {
        self.check_state(t, y)?;
        let rhs = self.rhs;
        let model = rhs.model;
        let plan = &rhs.plan;
        let mut guard = rhs.scratch.borrow_mut();
        let s = &mut *guard;
        rhs.evaluate(t, y, s).map_err(Fault::error)?;
        forward_kinematics(model, &mut s.ws, &s.q, &s.qd, &s.qdd);
        let tr = &mut *self.trajectory;
        tr.times.push(t);
        tr.q.push(s.q.clone());
        tr.qd.push(s.qd.clone());
        tr.qdd.push(s.qdd.clone());
        tr.joint_torques
            .push(rhs.joints.iter().map(|j| s.drive[j.coordinate]).collect());
        tr.motor_currents
            .push(plan.motors.iter().map(|&j| s.current[j]).collect());
        tr.tip_deflections.push(
            plan.flexible
                .iter()
                .map(|&b| {
                    let body = &model.bodies[b];
                    let f = body.flexible.as_ref().expect("flexible bodies have a beam");
                    let o = body.modal_offset;
                    flexlink::tip_deflection(f, &s.q[o..o + f.modes_w() + f.modes_v()])
                })
                .collect(),
        );
        let p = &s.ws.bodies[self.end_effector].position_world;
        tr.end_effector_positions.push([p[0], p[1], p[2]]);
        tr.integrals.push(y[plan.integrals..].to_vec());
        Ok(())
    }
}
