//! The options of one run: the integration method, the output times, the Coulomb velocity scale, the
//! deflection limit and the initial state, and their validation.

use super::error::{SimulationError, SimulationOption};

/// Default velocity scale ω_c of the smooth Coulomb friction law T_c·tanh(θ̇/ω_c) (rad/s or m/s).
pub const DEFAULT_COULOMB_VELOCITY: f64 = 1e-3;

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
    /// Error-controlled ROS34PW2 ([`ode::rosw`]: an L-stable Rosenbrock-W method of order 3, dense output
    /// of order 3) with the model's structured Jacobian: the current mass matrix M_FF of the free
    /// coordinates, the constant block-diagonal modal stiffness and damping of the flexible links, and the
    /// joints' viscous, Coulomb and back-EMF slopes; no derivative of the dynamics. A W-method keeps its
    /// order with this approximation, so it is reused for up to 20 accepted steps. For arms with many
    /// shapes, whose stiff modes carry little response. The motor-current and integral states are
    /// treated explicitly: for a stiff motor current (a small inductance) use [`Method::Rodas`]. The error
    /// per step is kept below atol + rtol·|y| componentwise.
    RosenbrockW {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (rad, m, A …).
        atol: f64,
        /// Step budget (accepted and rejected), per integration segment.
        max_steps: usize,
    },
    /// Generalized-α ([`ode::galpha`], Chung & Hulbert) at the fixed step `step` (s), second order,
    /// implicit, with the numerical damping ρ∞ ∈ [0, 1] of the modes the step does not resolve (1: none,
    /// energy-conserving on linear systems; 0: annihilated in one step). Its modified Newton iteration
    /// uses the same structured tangent as [`Method::RosenbrockW`], refreshed only when the iteration
    /// contracts slowly. For sampled loops at a fixed step and arms with many shapes. The state must be
    /// (q_F, q̇_F) alone: motors with inductance and integrands are refused
    /// ([`SimulationError::InvalidOption`]). With a controller, each sample interval is split into equal
    /// steps no longer than `step`.
    GeneralizedAlpha {
        /// Step (s).
        step: f64,
        /// Spectral radius at ωh → ∞, in [0, 1].
        rho_infinity: f64,
    },
    /// Classical fixed-step RK4 with step `step` (s); with a controller, each sample interval is split
    /// into equal steps no longer than `step`.
    FixedRk4 {
        /// Step (s).
        step: f64,
    },
}

/// The default spectral radius ρ∞ of [`Method::GeneralizedAlpha`]: modes far above 1/h lose 20 % of their
/// amplitude per step, while the resolved ones are damped only at third order in ωh.
pub const DEFAULT_RHO_INFINITY: f64 = 0.8;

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

    /// ROS34PW2 with the structured Jacobian, the given tolerances and a budget of 10⁷ steps per
    /// integration segment.
    pub fn rosenbrock_w(rtol: f64, atol: f64) -> Self {
        Method::RosenbrockW {
            rtol,
            atol,
            max_steps: 10_000_000,
        }
    }

    /// Generalized-α with the step `step` (s) and the spectral radius `rho_infinity` at ωh → ∞.
    pub fn generalized_alpha(step: f64, rho_infinity: f64) -> Self {
        Method::GeneralizedAlpha { step, rho_infinity }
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

fn invalid(option: SimulationOption, value: f64, reason: &'static str) -> SimulationError {
    SimulationError::InvalidOption {
        option,
        value: value.to_string(),
        reason,
    }
}

/// The output times of a run, in increasing order: evenly spaced ones computed as they are asked for (so a
/// run's memory does not grow with their number), listed ones held.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum OutputSchedule {
    /// k·dt for k = 0..=n, the last one at most t_end, then t_end itself if `t_end_after`.
    Even {
        dt: f64,
        n: usize,
        t_end: f64,
        t_end_after: bool,
    },
    /// Sorted, without repeats.
    Listed(Vec<f64>),
}

impl OutputSchedule {
    /// The output time of index `k`, if there is one.
    pub(super) fn get(&self, k: usize) -> Option<f64> {
        match *self {
            OutputSchedule::Even {
                dt,
                n,
                t_end,
                t_end_after,
            } => match k.cmp(&n) {
                std::cmp::Ordering::Less => Some(k as f64 * dt),
                std::cmp::Ordering::Equal if t_end_after => Some(k as f64 * dt),
                std::cmp::Ordering::Equal => Some((k as f64 * dt).min(t_end)),
                std::cmp::Ordering::Greater if t_end_after && k == n + 1 => Some(t_end),
                std::cmp::Ordering::Greater => None,
            },
            OutputSchedule::Listed(ref t) => t.get(k).copied(),
        }
    }
}

/// Checks the options and returns the output times.
pub(super) fn validate(o: &SimulationOptions) -> Result<OutputSchedule, SimulationError> {
    let pos = "must be positive and finite";
    if !(o.t_end.is_finite() && o.t_end > 0.0) {
        return Err(invalid(SimulationOption::TEnd, o.t_end, pos));
    }
    if !(o.coulomb_velocity.is_finite() && o.coulomb_velocity > 0.0) {
        return Err(invalid(
            SimulationOption::CoulombVelocity,
            o.coulomb_velocity,
            pos,
        ));
    }
    if let Some(r) = o.deflection_limit
        && !(r.is_finite() && r > 0.0)
    {
        return Err(invalid(SimulationOption::DeflectionLimit, r, pos));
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
        }
        | Method::RosenbrockW {
            rtol,
            atol,
            max_steps,
        } => {
            if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
                return Err(invalid(SimulationOption::Rtol, rtol, "must be in (0, 1)"));
            }
            if !(atol.is_finite() && atol > 0.0) {
                return Err(invalid(SimulationOption::Atol, atol, pos));
            }
            if max_steps == 0 {
                return Err(invalid(
                    SimulationOption::MaxSteps,
                    0.0,
                    "must be at least 1",
                ));
            }
        }
        Method::FixedRk4 { step } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(invalid(SimulationOption::Step, step, pos));
            }
        }
        Method::GeneralizedAlpha { step, rho_infinity } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(invalid(SimulationOption::Step, step, pos));
            }
            if !(0.0..=1.0).contains(&rho_infinity) {
                return Err(invalid(
                    SimulationOption::RhoInfinity,
                    rho_infinity,
                    "must be in [0, 1]",
                ));
            }
        }
    }
    match &o.output {
        OutputTimes::Even(dt) => {
            if !(dt.is_finite() && *dt > 0.0) {
                return Err(invalid(SimulationOption::Dt, *dt, pos));
            }
            let n = (o.t_end / dt + 1e-9).floor();
            if n > 1e8 {
                return Err(invalid(
                    SimulationOption::Dt,
                    *dt,
                    "gives more than 1e8 output times",
                ));
            }
            let n = n as usize;
            // The last even time, and t_end after it unless it is t_end (within a billionth of dt).
            let t_end_after = o.t_end - n as f64 * dt > 1e-9 * dt;
            Ok(OutputSchedule::Even {
                dt: *dt,
                n,
                t_end: o.t_end,
                t_end_after,
            })
        }
        OutputTimes::Times(t) => {
            if let Some(&bad) = t
                .iter()
                .find(|t| !(t.is_finite() && **t >= 0.0 && **t <= o.t_end))
            {
                return Err(invalid(
                    SimulationOption::OutputTime,
                    bad,
                    "must lie in [0, t_end]",
                ));
            }
            let mut times = t.clone();
            times.sort_by(f64::total_cmp);
            times.dedup();
            Ok(OutputSchedule::Listed(times))
        }
    }
}
