//! Time simulation of a [`ChainModel`](crate::ChainModel) in `f64`: drives, prescribed motion, DC motors, a sampled controller,
//! and where the rows go: a [`RowSink`] takes each output row as it is computed ([`Simulation::run_into`]),
//! the [`CsvWriter`] writing it away, the [`Trajectory`] holding the whole run ([`Simulation::run`]).
//!
//! # Equations
//!
//! The model's equations are M(q)q̈ + h(q, q̇) = τ ([`mass_matrix`](crate::mass_matrix), [`bias_forces`](crate::bias_forces); h holds Coriolis,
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
//! linearisation exactly, ringing included, and so takes steps set by the nonlinearity alone; [`Method::RosenbrockW`]
//! is the Rosenbrock-W method ROS34PW2 ([`ode::rosw`], order 3) and [`Method::GeneralizedAlpha`] the fixed-step
//! generalized-α method ([`ode::galpha`], order 2), both with the structured tangent of `structured.rs` (M_FF
//! and the constant modal stiffness and damping, no derivative of the dynamics) for arms with many shapes; [`Method::FixedRk4`] is the classical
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
//! one, and a diverging run would otherwise grind on with ever smaller steps. Well before that, a tip
//! deflection beyond [`measured_deflection_range`] (5 % of the length, the range over which the
//! second-order model was measured against an exact beam, docs/model.md §6.9; 15 % with the nonlinear
//! curvature, §2.8) at an accepted step or an
//! output row leaves the run going and ends it with a [`SimulationWarning`] for that link, at its peak
//! ([`Trajectory::warnings`], [`RunReport::warnings`]). The simulator never panics on a run.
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

mod columns;
mod csv;
mod decimal;
mod driver;
mod error;
mod inputs;
mod jacobian;
mod options;
mod rhs;
mod simulation;
mod sink;
mod structured;
mod table;
mod trajectory;
mod warning;

pub use columns::{ColumnError, ColumnSelection, NearestColumns};
pub use csv::CsvWriter;
pub use error::{SimulationError, SimulationOption};
pub use inputs::{Controller, Drive, Integrand, IntegrandInput, Signal};
pub use jacobian::StateFunction;
pub use options::{
    DEFAULT_COULOMB_VELOCITY, DEFAULT_RHO_INFINITY, Method, OutputTimes, SimulationOptions,
};
pub use simulation::Simulation;
pub use sink::{Row, RowSink, TrajectoryHeader};
pub use table::CsvTable;
pub use trajectory::{RunStats, Trajectory};
pub use warning::{
    MEASURED_DEFLECTION_RANGE, MEASURED_DEFLECTION_RANGE_NONLINEAR, RunReport, SimulationWarning,
    measured_deflection_range,
};
