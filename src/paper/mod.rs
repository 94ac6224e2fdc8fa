//! The paper's experiments reproduced: an LQG servo with an integral state designed on the linearized
//! ζ_L = 0 rig, and closed-loop simulations of the full nonlinear model at ζ_L = 0 (Experiment 1) and
//! ζ_L = 15° (Experiment 2) with the same controller (paper §3, docs/model.md §5.4).
//!
//! # The pieces
//!
//! * [`design_model`]: the linear design model M0 ẍ + D0 ẋ + K0 x = B0 u of docs/model.md §5.3 on
//!   x = [θ_b, q1, q2] (the ζ_L = 0 rig truncated to its two in-plane modes, p dropped: at ζ_L = 0 it is
//!   uncontrollable from the hub), with the DC motor's voltage input, in the state ordering
//!   x = [θ_b, q1, q2, θ̇_b, q̇1, q̇2] (see [`PRINTED_ORDER`] for the permutation of the printed eq. (25)).
//! * [`Sensors`]: the rig's measurements y = [θ_b (potentiometer), ε_w1, ε_w2 (the two in-plane strain
//!   gauges)] and the dead-reckoned end-point angle θ_e = θ_b + φ_1'(L)q1 + φ_2'(L)q2 (eq. (26)), which is
//!   integrated.
//! * [`design_controller`]: ZOH at T_s, then [`control::lqg_servo`] (LQR on [x; x_I], predictor
//!   Kalman filter).
//! * [`run_experiment`]: the full nonlinear chain model (both planes, centrifugal and Coriolis terms, the
//!   motor's current with its inductance, Coulomb friction) under the sampled controller, a 0.3 rad step
//!   of the reference at t = 0.
//! * [`Study::run`]: both experiments and the [`Report`]; [`Study::write`] writes the CSV files and the
//!   figures like the paper's Figs. 4-7.
//!
//! # Choices the paper leaves open ([`StudyParameters::default`])
//!
//! The rig's mechanics are the shipped `robots/paper_rig_roll*.urdf` (their comments mark every assumed
//! value: E, ρ, h = 0.05 m, the hub, the 50:1 motor, 1 % / 0.5 % modal damping, gauge stations). The rest:
//!
//! * **Gravity removed.** With ζ_A = 0 gravity is along the actuator axis: it does no work on θ_b
//!   (∂V/∂θ_b = 0, docs/model.md §4.3) and only adds a static sag, about which the motion superposes to first
//!   order; the rig's strain-gauge bridges read deviations from rest. Removing it makes the rest state an
//!   exact equilibrium, so p ≡ 0 at ζ_L = 0 holds exactly (docs/model.md §8.5), which starting from a sagged
//!   equilibrium would not (the sag is stiffened by θ̇², a second-order coupling of 1-2 %).
//! * **The motor's inductance is left out of the design** (L/R = 0.27 ms ≪ T_s): the current is algebraic,
//!   i = (u − k_t N θ̇_b)/R, so B0 = [N k_t/R, 0, 0]ᵀ (V → N·m) and the back-EMF adds (N k_t)²/R to the hub
//!   damping. The simulation keeps the inductance.
//! * **Coulomb friction is left out of the design** (non-smooth; the paper adds the integral state for
//!   it); the simulation keeps it (0.05 N·m, smoothed with tanh(θ̇/10⁻³ rad/s)).
//! * **T_s = 5 ms** (200 Hz): 28 samples per period of the second in-plane mode (7.16 Hz), 8.8 per period
//!   of the first out-of-plane mode (22.85 Hz), which the controller neither models nor needs to see.
//! * **Weights** by Bryson's rule, Q = T_s diag(1/x_max²), R = T_s/u_max²: x_max = 20 mrad for θ_b,
//!   5 mm and 2 mm for q1 and q2, 0.5 rad/s for θ̇_b, 0.05 m/s for q̇1 and q̇2, 3 mrad·s for the integral of
//!   θ_e, and u_max = 2 V. The hub position is weighted most relative to its own motion, as the paper
//!   says (20 mrad is 7 % of the 0.3 rad move; q1's 5 mm is 15 % of its 33 mm peak).
//! * **The reference enters through the integrator only** ([`ServoReference::IntegratorOnly`]): with an
//!   equilibrium feed-forward the integral of the error over a step must vanish, which forces an
//!   overshoot as large as the rise (40-50 % here). With these choices the response is like the paper's
//!   Fig. 4: θ_e settles within 2 % in 1.7 s with 5 % overshoot (and the small initial undershoot of a
//!   non-collocated tip), q1 peaks at 3.3 cm, the voltage at 0.54 V.
//! * **Noise** for the Kalman filter: an input disturbance of 0.2 V (friction, torque ripple) entering
//!   through Γ, 10⁻⁶ of model error on each modal rate, a potentiometer noise of 0.5 mrad and a gauge noise
//!   of 1 µε (a strain gauge resolves about that).

use chain::{LoadError, SimulationError};
use control::{ControlError, LqgError, ServoReference};
use std::path::PathBuf;
use thiserror::Error;

mod analysis;
mod design;
mod experiment;
mod report;
mod study;
#[cfg(test)]
mod tests;

pub use analysis::{
    band_pass, decay_damping_ratio, hub_drive, out_of_plane_mode, p1_window,
    zero_crossing_frequency,
};
pub use design::{DesignModel, Sensors, design_controller, design_model};
pub use experiment::{ExperimentFigures, ExperimentRun, run_experiment};
pub use report::Report;
pub use study::Study;

/// The shipped rig of Experiment 1 (ζ_L = 0), `robots/paper_rig_roll0.urdf`.
pub const RIG_ROLL0_URDF: &str = include_str!("../../robots/paper_rig_roll0.urdf");
/// The shipped rig of Experiment 2 (ζ_L = 15°), `robots/paper_rig_roll15.urdf`.
pub const RIG_ROLL15_URDF: &str = include_str!("../../robots/paper_rig_roll15.urdf");

/// The printed eq. (25) orders the state [θ_b, θ̇_b, q1, q2, q̇1, q̇2]; this crate uses
/// x = [θ_b, q1, q2, θ̇_b, q̇1, q̇2] (positions, then rates). Printed state i is our state
/// `PRINTED_ORDER[i]`: x_printed = P x with P_ij = 1 for j = `PRINTED_ORDER[i]`.
pub const PRINTED_ORDER: [usize; 6] = [0, 3, 1, 2, 4, 5];

/// Why the study failed. Each variant names the rig, the sensor, the coordinate or the file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PaperError {
    /// A rig description did not load.
    #[error("rig `{rig}`: {source}")]
    Load {
        /// `paper_rig_roll0` or `paper_rig_roll15` (or the caller's name).
        rig: String,
        /// The loader's error (boxed: it is large and cold).
        source: Box<LoadError>,
    },
    /// The rig lacks what the study needs (a DC-motor joint, a flexible link with two in-plane modes, a
    /// sensor).
    #[error("rig `{rig}`: {what}")]
    Rig {
        /// The robot's name.
        rig: String,
        /// What is missing.
        what: String,
    },
    /// The mass-matrix block of the design coordinates is singular.
    #[error("the design model's mass matrix M0 is singular")]
    SingularMass,
    /// The sampling of the design model failed.
    #[error("ZOH of the design model: {0}")]
    Sampling(ControlError),
    /// The LQG design failed.
    #[error("LQG design: {0}")]
    Design(LqgError),
    /// A closed-loop simulation failed.
    #[error("{experiment}: {source}")]
    Simulation {
        /// `Experiment 1` or `Experiment 2`.
        experiment: &'static str,
        /// The simulator's error.
        source: SimulationError,
    },
    /// An option is out of range.
    #[error("{option} = {value} must be positive and finite")]
    Option {
        /// The option.
        option: &'static str,
        /// Its value.
        value: f64,
    },
    /// A stop was requested ([`crate::interrupt`]) before the study finished; nothing was written.
    #[error(transparent)]
    Interrupted(#[from] crate::interrupt::Interrupted),
    /// An output file could not be written (nothing of the set was written).
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The path.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

/// The choices the paper leaves open (module documentation for the defaults and why).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyParameters {
    /// Controller sample time T_s (s).
    pub sample_time: f64,
    /// Simulated time (s).
    pub t_end: f64,
    /// The reference step at t = 0 (rad).
    pub step: f64,
    /// Output interval of the trajectories (s).
    pub output_interval: f64,
    /// Bryson scales x_max of [θ_b (rad), q1 (m), q2 (m), θ̇_b (rad/s), q̇1, q̇2 (m/s), x_I (rad·s)].
    pub state_scales: [f64; 7],
    /// Bryson scale u_max of the voltage (V).
    pub voltage_scale: f64,
    /// Standard deviation of the input disturbance (V) in the Kalman filter's process noise.
    pub input_noise: f64,
    /// Standard deviation of the model error on each modal rate per sample (m/s).
    pub modal_noise: f64,
    /// Potentiometer noise (rad).
    pub angle_noise: f64,
    /// Strain-gauge noise (strain).
    pub strain_noise: f64,
    /// How the reference enters the control law.
    pub reference: ServoReference,
}

impl Default for StudyParameters {
    fn default() -> Self {
        Self {
            sample_time: 5e-3,
            t_end: 4.0,
            step: 0.3,
            output_interval: 1e-3,
            state_scales: [0.02, 5e-3, 2e-3, 0.5, 0.05, 0.05, 3e-3],
            voltage_scale: 2.0,
            input_noise: 0.2,
            modal_noise: 1e-6,
            angle_noise: 5e-4,
            strain_noise: 1e-6,
            reference: ServoReference::IntegratorOnly,
        }
    }
}
