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

use chain::{
    ChainModel, ChainWorkspace, Controller, Drive, Face, LoadError, Method, OutputTimes,
    RobotDescription, Sensor, Signal, Simulation, SimulationError, SimulationOptions, Trajectory,
    bias_forces, mass_matrix,
};
use control::{
    ControlError, DiscreteController, LqgError, LqgWeights, SampledPlant, ServoReference,
    lqg_servo, zoh,
};
use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;
use std::cell::RefCell;
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The shipped rig of Experiment 1 (ζ_L = 0), `robots/paper_rig_roll0.urdf`.
pub const RIG_ROLL0_URDF: &str = include_str!("../robots/paper_rig_roll0.urdf");
/// The shipped rig of Experiment 2 (ζ_L = 15°), `robots/paper_rig_roll15.urdf`.
pub const RIG_ROLL15_URDF: &str = include_str!("../robots/paper_rig_roll15.urdf");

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

/// The linear design model of docs/model.md §5.3: M0 ẍ + D0 ẋ + K0 x = B0 u on x = [θ_b, q1, q2] (rad, m, m),
/// u the motor voltage (V), and its state-space form on [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
#[derive(Debug, Clone, PartialEq)]
pub struct DesignModel {
    /// The rig it was built from.
    pub robot: String,
    /// The chain model's coordinates of θ_b, q1, q2.
    pub coordinates: [usize; 3],
    /// M0 = M(0) restricted to (θ_b, q1, q2), with the reflected rotor inertia (kg·m², kg·m, kg).
    pub m0: DMatrix<f64>,
    /// D0 = ∂h/∂q̇ at rest (hub viscous friction, modal damping) plus the back-EMF damping (N k_t)²/R on
    /// θ_b.
    pub d0: DMatrix<f64>,
    /// K0 = ∂h/∂q at rest (modal stiffness).
    pub k0: DMatrix<f64>,
    /// B0 = [N k_t/R, 0, 0]ᵀ (N·m/V).
    pub b0: DMatrix<f64>,
    /// A = [[0, I], [−M0⁻¹K0, −M0⁻¹D0]], 6 × 6.
    pub a: DMatrix<f64>,
    /// B = [0; M0⁻¹B0], 6 × 1.
    pub b: DMatrix<f64>,
    /// The back-EMF damping (N k_t)²/R (N·m·s/rad).
    pub back_emf_damping: f64,
}

/// Builds the design model of a rig (`model` built from `robot` with gravity off) from the chain's public
/// API: M0 from [`mass_matrix`] at rest, K0 and D0 by differentiating [`bias_forces`] at rest with dual
/// numbers (exact), the motor from the joint's `dc_motor` data (module documentation: inductance and
/// Coulomb friction left out). The actuated joint is the one with a DC motor; q1, q2 are the first two
/// in-plane (w) modes of the flexible link.
///
/// # Errors
/// [`PaperError::Rig`] if the rig has no DC-motor joint or no flexible link with two w modes,
/// [`PaperError::SingularMass`].
pub fn design_model(
    robot: &RobotDescription,
    model: &ChainModel,
) -> Result<DesignModel, PaperError> {
    let rig_error = |what: &str| PaperError::Rig {
        rig: robot.name.clone(),
        what: what.to_string(),
    };
    let (theta, k_u, back_emf) =
        motor(model).ok_or_else(|| rig_error("no joint with a dc_motor actuator"))?;
    let beam = model
        .bodies
        .iter()
        .find(|b| b.flexible.as_ref().is_some_and(|f| f.modes_w() >= 2))
        .ok_or_else(|| rig_error("no flexible link with two in-plane (w) modes"))?;
    let coordinates = [theta, beam.modal_offset, beam.modal_offset + 1];
    let nq = model.nq();
    // M(0).
    let mut ws = ChainWorkspace::<f64>::new(model);
    let zero = vec![0.0; nq];
    let m_full = mass_matrix(model, &mut ws, &zero).clone();
    // ∂h/∂q and ∂h/∂q̇ at rest, one dual direction at a time.
    let mut dws = ChainWorkspace::<Dual64>::new(model);
    let dzero = vec![Dual64::from(0.0); nq];
    let mut k_full = DMatrix::<f64>::zeros(nq, nq);
    let mut d_full = DMatrix::<f64>::zeros(nq, nq);
    for j in 0..nq {
        let mut dq = dzero.clone();
        dq[j] = Dual64::new(0.0, 1.0);
        let h = bias_forces(model, &mut dws, &dq, &dzero);
        for i in 0..nq {
            k_full[(i, j)] = h[i].eps;
        }
        let h = bias_forces(model, &mut dws, &dzero, &dq);
        for i in 0..nq {
            d_full[(i, j)] = h[i].eps;
        }
    }
    let restrict =
        |full: &DMatrix<f64>| DMatrix::from_fn(3, 3, |i, j| full[(coordinates[i], coordinates[j])]);
    let m0 = restrict(&m_full);
    let k0 = restrict(&k_full);
    let mut d0 = restrict(&d_full);
    d0[(0, 0)] += back_emf;
    let mut b0 = DMatrix::<f64>::zeros(3, 1);
    b0[(0, 0)] = k_u;
    let m_inv = m0.clone().try_inverse().ok_or(PaperError::SingularMass)?;
    let mut a = DMatrix::<f64>::zeros(6, 6);
    a.view_mut((0, 3), (3, 3))
        .copy_from(&DMatrix::identity(3, 3));
    a.view_mut((3, 0), (3, 3)).copy_from(&(-(&m_inv * &k0)));
    a.view_mut((3, 3), (3, 3)).copy_from(&(-(&m_inv * &d0)));
    let mut b = DMatrix::<f64>::zeros(6, 1);
    b.view_mut((3, 0), (3, 1)).copy_from(&(&m_inv * &b0));
    Ok(DesignModel {
        robot: robot.name.clone(),
        coordinates,
        m0,
        d0,
        k0,
        b0,
        a,
        b,
        back_emf_damping: back_emf,
    })
}

/// The DC-motor joint's coordinate, k_u = N k_t/R (N·m/V) and the back-EMF damping (N k_t)²/R.
fn motor(model: &ChainModel) -> Option<(usize, f64, f64)> {
    model.moving_joints().iter().find_map(|j| {
        let m = j.motor()?;
        Some((j.coordinate(), m.voltage_gain(), m.back_emf_damping()))
    })
}

/// The rig's measurements y = [θ_b, ε_w1, ε_w2] as linear functions of the chain coordinates, and the
/// integrated output θ_e of eq. (26) as a combination of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensors {
    /// The coordinates of θ_b, q1, q2.
    pub coordinates: [usize; 3],
    /// The potentiometer's gain (signal per rad).
    pub angle_gain: f64,
    /// Strain per unit q_j of each in-plane gauge: G_kj = ∓(offset) φ_j''(x_k) (face +y: ε = −y w'').
    pub gauge_rows: [[f64; 2]; 2],
    /// The tip slopes φ_1'(L), φ_2'(L) (1/m).
    pub tip_slopes: [f64; 2],
    /// The gauges' names.
    pub gauges: [String; 2],
}

impl Sensors {
    /// The rig's potentiometer and its first two in-plane strain gauges (faces ±y, in file order) on the
    /// flexible link, for the design coordinates `coordinates` of [`DesignModel`].
    ///
    /// # Errors
    /// [`PaperError::Rig`] when an angle sensor on the motor joint or two w gauges are missing.
    pub fn new(
        robot: &RobotDescription,
        model: &ChainModel,
        coordinates: [usize; 3],
    ) -> Result<Self, PaperError> {
        let rig_error = |what: &str| PaperError::Rig {
            rig: robot.name.clone(),
            what: what.to_string(),
        };
        let motor_joint = &model
            .bodies
            .iter()
            .find(|b| b.coordinate == Some(coordinates[0]))
            .ok_or_else(|| rig_error("no body on the hub coordinate"))?
            .joint;
        let angle_gain = robot
            .sensors
            .iter()
            .find_map(|s| match s {
                Sensor::Angle { joint, gain, .. } if joint == motor_joint => Some(*gain),
                _ => None,
            })
            .ok_or_else(|| rig_error("no angle sensor on the motor joint"))?;
        let beam = model
            .bodies
            .iter()
            .find(|b| b.flexible.is_some() && b.modal_offset == coordinates[1])
            .ok_or_else(|| rig_error("no flexible link on the modal coordinates"))?;
        let link = beam
            .flexible
            .as_ref()
            .ok_or_else(|| rig_error("no flexible link"))?;
        let basis = link.basis(flexlink::Plane::W);
        let gauges: Vec<(String, [f64; 2])> = robot
            .sensors
            .iter()
            .filter_map(|s| match s {
                Sensor::StrainGauge {
                    name,
                    link: l,
                    station,
                    face,
                    offset,
                    ..
                } if *l == beam.name && matches!(face, Face::PlusY | Face::MinusY) => {
                    let y = if *face == Face::PlusY {
                        *offset
                    } else {
                        -*offset
                    };
                    Some((
                        name.clone(),
                        [0, 1].map(|j| -y * basis.eval(j, *station, 2)),
                    ))
                }
                _ => None,
            })
            .take(2)
            .collect();
        let [g1, g2] = <[(String, [f64; 2]); 2]>::try_from(gauges)
            .map_err(|_| rig_error("fewer than two in-plane strain gauges (faces ±y)"))?;
        let slopes = &link.constants().w.tip_slope;
        Ok(Self {
            coordinates,
            angle_gain,
            gauge_rows: [g1.1, g2.1],
            tip_slopes: [slopes[0], slopes[1]],
            gauges: [g1.0, g2.0],
        })
    }

    /// C, 3 × 6 on the design state [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
    pub fn measurement_matrix(&self) -> DMatrix<f64> {
        let g = &self.gauge_rows;
        DMatrix::from_row_slice(
            3,
            6,
            &[
                self.angle_gain,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0, //
                0.0,
                g[0][0],
                g[0][1],
                0.0,
                0.0,
                0.0, //
                0.0,
                g[1][0],
                g[1][1],
                0.0,
                0.0,
                0.0,
            ],
        )
    }

    /// H, 1 × 3: θ_e = θ_b + φ'(L)ᵀq from the measurements, q = G⁻¹[ε_w1, ε_w2] (the decoupling matrix
    /// G⁻¹ of docs/model.md §5.3). `None` if G is singular.
    pub fn end_point_angle_row(&self) -> Option<DMatrix<f64>> {
        let g = &self.gauge_rows;
        let decoupling =
            nalgebra::Matrix2::new(g[0][0], g[0][1], g[1][0], g[1][1]).try_inverse()?;
        let s = nalgebra::RowVector2::new(self.tip_slopes[0], self.tip_slopes[1]) * decoupling;
        Some(DMatrix::from_row_slice(
            1,
            3,
            &[1.0 / self.angle_gain, s[0], s[1]],
        ))
    }

    /// The measurements at the chain coordinates `q`.
    pub fn measure(&self, q: &[f64]) -> [f64; 3] {
        let [t, q1, q2] = self.coordinates.map(|c| q[c]);
        let g = &self.gauge_rows;
        [
            self.angle_gain * t,
            g[0][0] * q1 + g[0][1] * q2,
            g[1][0] * q1 + g[1][1] * q2,
        ]
    }

    /// θ_e of eq. (26) at the chain coordinates `q` (rad).
    pub fn end_point_angle(&self, q: &[f64]) -> f64 {
        q[self.coordinates[0]]
            + self.tip_slopes[0] * q[self.coordinates[1]]
            + self.tip_slopes[1] * q[self.coordinates[2]]
    }
}

/// Designs the LQG servo for the design model and sensors (ZOH at T_s, Bryson weights, the noise model of
/// [`StudyParameters`]).
///
/// # Errors
/// [`PaperError::Sampling`], [`PaperError::Design`], [`PaperError::Rig`] for a singular gauge matrix.
pub fn design_controller(
    design: &DesignModel,
    sensors: &Sensors,
    p: &StudyParameters,
) -> Result<DiscreteController, PaperError> {
    let ts = p.sample_time;
    let (phi, gamma) = zoh(&design.a, &design.b, ts).map_err(PaperError::Sampling)?;
    let c = sensors.measurement_matrix();
    let h = sensors
        .end_point_angle_row()
        .ok_or_else(|| PaperError::Rig {
            rig: design.robot.clone(),
            what: "the in-plane strain gauges cannot separate q1 and q2 (singular gauge matrix)"
                .into(),
        })?;
    let q = DMatrix::from_diagonal(&DVector::from_iterator(
        7,
        p.state_scales.iter().map(|s| ts / (s * s)),
    ));
    let r = DMatrix::from_element(1, 1, ts / (p.voltage_scale * p.voltage_scale));
    let mut qn = &gamma * gamma.transpose() * (p.input_noise * p.input_noise);
    for i in 4..6 {
        qn[(i, i)] += p.modal_noise * p.modal_noise;
    }
    let rn = DMatrix::from_diagonal(&DVector::from_vec(vec![
        (sensors.angle_gain * p.angle_noise).powi(2),
        p.strain_noise.powi(2),
        p.strain_noise.powi(2),
    ]));
    lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &gamma,
            c: &c,
            sample_time: ts,
        },
        &h,
        &LqgWeights { q, r, qn, rn },
        p.reference,
    )
    .map_err(PaperError::Design)
}

/// One closed-loop run: the trajectory and the series the figures show, at the output times.
#[derive(Debug, Clone)]
pub struct ExperimentRun {
    /// `Experiment 1` or `Experiment 2`.
    pub name: &'static str,
    /// The roll misalignment ζ_L of the rig (rad).
    pub roll: f64,
    /// The simulator's trajectory (all coordinates, rates, accelerations, currents).
    pub trajectory: Trajectory,
    /// Output times (s).
    pub t: Vec<f64>,
    /// Hub angle θ_b (rad).
    pub theta_b: Vec<f64>,
    /// End-point angle θ_e = θ_b + φ'(L)ᵀq, eq. (26) (rad).
    pub theta_e: Vec<f64>,
    /// In-plane modal coordinates q1, q2 (m).
    pub q: [Vec<f64>; 2],
    /// Out-of-plane modal coordinates p1, p2 (m).
    pub p: [Vec<f64>; 2],
    /// The rate ṗ1 (m/s).
    pub p1_rate: Vec<f64>,
    /// The chain coordinates of θ_b, q1, q2, p1, p2.
    pub coordinates: [usize; 5],
    /// The held motor voltage (V).
    pub voltage: Vec<f64>,
    /// The motor current (A).
    pub current: Vec<f64>,
}

/// Simulates the full nonlinear model of `robot` (built with gravity off, see the module documentation)
/// under a copy of `controller` (reset to rest), the reference stepping to `p.step` at t = 0.
///
/// DOP853 with rtol 10⁻¹⁰ and atol 10⁻¹², restarted at every sample (the input jumps there).
///
/// # Errors
/// [`PaperError::Rig`] for a rig without the design's sensors or motor, [`PaperError::Simulation`].
pub fn run_experiment(
    name: &'static str,
    robot: &RobotDescription,
    controller: &DiscreteController,
    p: &StudyParameters,
) -> Result<ExperimentRun, PaperError> {
    let simulation_error = |source| PaperError::Simulation {
        experiment: name,
        source,
    };
    let model = ChainModel::new(robot, [0.0; 3]).map_err(|source| PaperError::Load {
        rig: robot.name.clone(),
        source: Box::new(source),
    })?;
    let design = design_model(robot, &model)?;
    let sensors = Sensors::new(robot, &model, design.coordinates)?;
    let motor_joint = model
        .bodies
        .iter()
        .find(|b| b.coordinate == Some(design.coordinates[0]))
        .map(|b| b.joint.clone())
        .unwrap_or_default();
    let roll = robot
        .joints
        .iter()
        .find(|j| {
            model
                .bodies
                .iter()
                .any(|b| b.joint == j.name && b.flexible.is_some())
        })
        .map_or(0.0, |j| j.origin.rpy[0]);
    let mut ctl = controller.clone();
    ctl.reset();
    let held = RefCell::new(Vec::<(f64, f64)>::new());
    let step = p.step;
    let run = {
        let mut sim = Simulation::new(&model);
        sim.drive(&motor_joint, Drive::Voltage(Signal::Constant(0.0)))
            .map_err(simulation_error)?;
        let law = |t: f64, q: &[f64], _qd: &[f64]| {
            let y = sensors.measure(q);
            // A refused step (non-finite y) is reported by the simulator as a non-finite output.
            let u = ctl.step(&[step], &y).map_or(f64::NAN, |u| u[0]);
            held.borrow_mut().push((t, u));
            vec![u]
        };
        sim.controller(Controller::new(p.sample_time, &[motor_joint.as_str()], law))
            .map_err(simulation_error)?;
        let options = SimulationOptions::new(p.t_end)
            .method(Method::dop853(1e-10, 1e-12))
            .output(OutputTimes::Even(p.output_interval));
        sim.run(&options).map_err(simulation_error)?
    };
    let held = held.into_inner();
    let coordinate = |c: usize| -> Vec<f64> { run.q.iter().map(|q| q[c]).collect() };
    let nw = model
        .bodies
        .iter()
        .find_map(|b| {
            b.flexible
                .as_ref()
                .filter(|_| b.modal_offset == design.coordinates[1])
        })
        .map_or(2, |f| f.modes_w());
    let v0 = design.coordinates[1] + nw;
    let voltage = run
        .times
        .iter()
        .map(|&t| {
            // The output held at t: the last sample at or before t (1e-9 s for the rounding of k·T_s).
            let k = held.partition_point(|(tk, _)| *tk <= t + 1e-9);
            held[k.saturating_sub(1)].1
        })
        .collect();
    Ok(ExperimentRun {
        name,
        roll,
        t: run.times.clone(),
        theta_b: coordinate(design.coordinates[0]),
        theta_e: run.q.iter().map(|q| sensors.end_point_angle(q)).collect(),
        q: [
            coordinate(design.coordinates[1]),
            coordinate(design.coordinates[2]),
        ],
        p: [coordinate(v0), coordinate(v0 + 1)],
        p1_rate: run.qd.iter().map(|qd| qd[v0]).collect(),
        coordinates: [
            design.coordinates[0],
            design.coordinates[1],
            design.coordinates[2],
            v0,
            v0 + 1,
        ],
        voltage,
        current: run.motor_currents.iter().map(|i| i[0]).collect(),
        trajectory: run,
    })
}

/// The figures of one experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentFigures {
    /// max |q1| (m).
    pub peak_q1: f64,
    /// max |p1| (m).
    pub peak_p1: f64,
    /// The last time |θ_e − r| exceeds 2 % of the step (s).
    pub settling_time: f64,
    /// (max θ_e − r)/r.
    pub overshoot: f64,
    /// θ_e at the end (rad).
    pub final_theta_e: f64,
    /// max |u| (V).
    pub peak_voltage: f64,
}

impl ExperimentFigures {
    /// The figures of `run` for the reference step `step` (rad).
    pub fn of(run: &ExperimentRun, step: f64) -> Self {
        let peak = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let settle = run
            .theta_e
            .iter()
            .rposition(|te| (te - step).abs() > 0.02 * step.abs())
            .map_or(0.0, |k| run.t[(k + 1).min(run.t.len() - 1)]);
        let max_te = run.theta_e.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
        Self {
            peak_q1: peak(&run.q[0]),
            peak_p1: peak(&run.p[0]),
            settling_time: settle,
            overshoot: (max_te - step) / step,
            final_theta_e: run.theta_e.last().copied().unwrap_or(f64::NAN),
            peak_voltage: peak(&run.voltage),
        }
    }
}

/// The frequency (Hz) of `x` over the samples with t in [t0, t1], from its zero crossings (linear
/// interpolation between samples): (crossings − 1)/(2 · (last − first crossing)). `None` with fewer than
/// three crossings.
pub fn zero_crossing_frequency(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Option<f64> {
    let mut crossings = Vec::new();
    for k in 1..t.len().min(x.len()) {
        if t[k - 1] < t0 || t[k] > t1 {
            continue;
        }
        let (a, b) = (x[k - 1], x[k]);
        if (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0) {
            crossings.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    let n = crossings.len();
    (n >= 3).then(|| (n - 1) as f64 / (2.0 * (crossings[n - 1] - crossings[0])))
}

/// The hub-inertia drive of the first in-plane and first out-of-plane mode along a run:
/// f_m(t_k) = −M_{m,θ}(q_k) θ̈_b(t_k), the modal force the hub's acceleration applies through the mass
/// matrix's coupling (docs/model.md §4.2: M_qθ = b c, M_pθ = −a c). Returns (f_q1, f_p1) (N).
pub fn hub_drive(
    robot: &RobotDescription,
    run: &ExperimentRun,
) -> Result<(Vec<f64>, Vec<f64>), PaperError> {
    let model = ChainModel::new(robot, [0.0; 3]).map_err(|source| PaperError::Load {
        rig: robot.name.clone(),
        source: Box::new(source),
    })?;
    let [theta, q1, _, p1, _] = run.coordinates;
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let mut fq = Vec::with_capacity(run.t.len());
    let mut fp = Vec::with_capacity(run.t.len());
    for (q, qdd) in run.trajectory.q.iter().zip(&run.trajectory.qdd) {
        let m = mass_matrix(&model, &mut ws, q);
        fq.push(-m[(q1, theta)] * qdd[theta]);
        fp.push(-m[(p1, theta)] * qdd[theta]);
    }
    Ok((fq, fp))
}

/// The first out-of-plane mode of `robot` linearized at rest (gravity off), as (damped frequency in Hz,
/// damping ratio): the eigenvalue nearest ω_v1 of [[0, I], [−M⁻¹K, −M⁻¹D]] on all the chain's coordinates,
/// M = M(0), K = ∂h/∂q and D = ∂h/∂q̇ at rest (exact, dual numbers).
///
/// * `hub_damping: None`: the hub free and nothing damped (D = 0). Through the mass coupling −a c of
///   docs/model.md §4.2 the free hub raises the frequency above the clamped f_v1 by a factor
///   ≈ 1/√(1 − a²cᵀM_qq⁻¹c/J) (docs/model.md §8.15: between clamped-free and pinned-free); with the hub held
///   it is f_v1.
/// * `hub_damping: Some(c)`: D as modelled (modal damping, joint viscous friction) plus c (N·m·s/rad) on the
///   hub, for instance the motor's back-EMF damping (N k_t)²/R when its voltage is held, as the ZOH holds it
///   between samples.
///
/// `None` if the rig has no flexible link with a v mode or M is singular.
pub fn out_of_plane_mode(robot: &RobotDescription, hub_damping: Option<f64>) -> Option<(f64, f64)> {
    let model = ChainModel::new(robot, [0.0; 3]).ok()?;
    let link = model.bodies.iter().find_map(|b| b.flexible.as_ref())?;
    let omega_v1 = *link.basis_frequencies(flexlink::Plane::V).first()?;
    let (theta, _, _) = motor(&model)?;
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let m = mass_matrix(&model, &mut ws, &vec![0.0; nq]).clone();
    let mut dws = ChainWorkspace::<Dual64>::new(&model);
    let dzero = vec![Dual64::from(0.0); nq];
    let mut k = DMatrix::<f64>::zeros(nq, nq);
    let mut d = DMatrix::<f64>::zeros(nq, nq);
    for j in 0..nq {
        let mut dq = dzero.clone();
        dq[j] = Dual64::new(0.0, 1.0);
        let h = bias_forces(&model, &mut dws, &dq, &dzero);
        for i in 0..nq {
            k[(i, j)] = h[i].eps;
        }
        let h = bias_forces(&model, &mut dws, &dzero, &dq);
        for i in 0..nq {
            d[(i, j)] = h[i].eps;
        }
    }
    match hub_damping {
        None => d.fill(0.0),
        Some(c) => d[(theta, theta)] += c,
    }
    let m_inv = m.try_inverse()?;
    let mut a = DMatrix::<f64>::zeros(2 * nq, 2 * nq);
    a.view_mut((0, nq), (nq, nq))
        .copy_from(&DMatrix::identity(nq, nq));
    a.view_mut((nq, 0), (nq, nq)).copy_from(&(-(&m_inv * &k)));
    a.view_mut((nq, nq), (nq, nq)).copy_from(&(-(&m_inv * &d)));
    a.complex_eigenvalues()
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|x, y| {
            (x.norm() - omega_v1)
                .abs()
                .total_cmp(&(y.norm() - omega_v1).abs())
        })
        .map(|z| (z.im / std::f64::consts::TAU, -z.re / z.norm()))
}

/// The damping ratio of an oscillation of frequency `f` (Hz) in `x` over [t0, t1]: the least-squares
/// slope −σ of ln|x| at its extrema between zero crossings, ζ = σ/√(σ² + (2πf)²). `None` with fewer than
/// three extrema.
pub fn decay_damping_ratio(t: &[f64], x: &[f64], t0: f64, t1: f64, f: f64) -> Option<f64> {
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let mut current: Option<(f64, f64)> = None;
    for k in 0..t.len().min(x.len()) {
        if t[k] < t0 || t[k] > t1 {
            continue;
        }
        if k > 0 && x[k - 1] * x[k] < 0.0 {
            peaks.extend(current.take());
        }
        if current.is_none_or(|(_, a)| x[k].abs() > a) {
            current = Some((t[k], x[k].abs()));
        }
    }
    // The last half cycle may be cut by the window: left out.
    if peaks.len() < 3 {
        return None;
    }
    let n = peaks.len() as f64;
    let (st, sl) = peaks
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, v)| (a + t, b + v.ln()));
    let (mt, ml) = (st / n, sl / n);
    let (num, den) = peaks.iter().fold((0.0, 0.0), |(a, b), (t, v)| {
        (a + (t - mt) * (v.ln() - ml), b + (t - mt) * (t - mt))
    });
    let sigma = -num / den;
    let w = std::f64::consts::TAU * f;
    Some(sigma / (sigma * sigma + w * w).sqrt())
}

/// The centred moving average of `x` over `width` samples (fewer at the ends).
fn moving_average(x: &[f64], width: usize) -> Vec<f64> {
    let half = width / 2;
    let mut prefix = vec![0.0; x.len() + 1];
    for (k, v) in x.iter().enumerate() {
        prefix[k + 1] = prefix[k] + v;
    }
    (0..x.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(half), (k + width - half).min(x.len()));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

/// The band-pass filter used to measure the p1 oscillation, on samples `dt` apart: a centred boxcar over
/// one controller sample T_s (its response vanishes at every multiple of 1/T_s, so the ripple the held
/// input puts on the accelerations goes, and 23 Hz passes with a gain of 0.98 and no phase shift), minus
/// a centred boxcar over one period 1/f of the expected oscillation (which removes the slow response and
/// passes frequencies near f, where its own gain is near zero).
pub fn band_pass(x: &[f64], dt: f64, sample_time: f64, f: f64) -> Vec<f64> {
    let samples = |t: f64| ((t / dt).round() as usize).max(1);
    let smooth = moving_average(x, samples(sample_time));
    let slow = moving_average(&smooth, samples(1.0 / f));
    smooth.iter().zip(&slow).map(|(a, b)| a - b).collect()
}

/// The window [t_a, t_w] in which the p1 oscillation is measured: from one period 1/f_v1 after the step
/// (the filter's edge) to the last output time at which the band-passed |ṗ1| reaches 10 % of its peak
/// (after that the free oscillation, damped through the hub's coupling, is below the rest of the signal).
pub fn p1_window(t: &[f64], filtered_rate: &[f64], f_v1: f64) -> (f64, f64) {
    let peak = filtered_rate.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let last = filtered_rate
        .iter()
        .rposition(|v| v.abs() >= 0.1 * peak)
        .unwrap_or(0);
    (t.first().copied().unwrap_or(0.0) + 1.0 / f_v1, t[last])
}

/// The study's figures (printed by `flexrobot paper`).
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Experiment 1 (ζ_L = 0).
    pub exp1: ExperimentFigures,
    /// Experiment 2 (ζ_L = 15°).
    pub exp2: ExperimentFigures,
    /// The first out-of-plane basis frequency f_v1 of the rig (Hz).
    pub f_v1: f64,
    /// The first out-of-plane frequency of the ζ_L = 15° rig with the hub free and undamped
    /// ([`out_of_plane_mode`], Hz): the upper end of where p1 can oscillate (the held hub gives f_v1).
    pub f_v1_free_hub: f64,
    /// The first out-of-plane mode of the ζ_L = 15° rig with the motor's voltage held (the back-EMF
    /// damping on the hub, [`out_of_plane_mode`]): (damped frequency in Hz, damping ratio). The
    /// controller's feedback at 23 Hz comes on top.
    pub p1_mode_voltage_held: (f64, f64),
    /// The damping ratio of p1 in Experiment 2 measured from the decay of the band-passed ṗ1 in
    /// [`p1_window`] ([`decay_damping_ratio`]).
    pub p1_damping: Option<f64>,
    /// The frequency of p1 in Experiment 2, from the zero crossings of ṗ1 after [`band_pass`], in
    /// [`p1_window`] (Hz). ṗ1 rather than p1: differentiation weakens the slow quasi-static part
    /// −aα_1θ̈_b/ω_v1² (θ̈_b at ~1 Hz) 20-fold against the free oscillation near 23 Hz.
    pub p1_frequency: Option<f64>,
    /// The window [t0, t1] of that measurement (s).
    pub p1_window: (f64, f64),
    /// The least-squares ratio Σf_p1 f_q1 / Σf_q1² of the hub drives of p1 and q1 in Experiment 2.
    pub drive_ratio: f64,
    /// −tan ζ_L of Experiment 2.
    pub expected_drive_ratio: f64,
    /// max_t |θ_e,2 − θ_e,1| (rad).
    pub theta_e_difference: f64,
    /// max_t |q1,2 − q1,1| (m).
    pub q1_difference: f64,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<36} {:>14} {:>14}",
            "", "Experiment 1", "Experiment 2"
        )?;
        writeln!(f, "{:<36} {:>14} {:>14}", "", "ζ_L = 0", "ζ_L = 15°")?;
        let row = |f: &mut fmt::Formatter<'_>, name: &str, a: f64, b: f64| {
            writeln!(f, "{name:<36} {a:>14.4e} {b:>14.4e}")
        };
        let (a, b) = (&self.exp1, &self.exp2);
        row(f, "peak |q1| (m)", a.peak_q1, b.peak_q1)?;
        row(f, "peak |p1| (m)", a.peak_p1, b.peak_p1)?;
        row(
            f,
            "θ_e settling time, 2 % (s)",
            a.settling_time,
            b.settling_time,
        )?;
        row(
            f,
            "θ_e overshoot (fraction of step)",
            a.overshoot,
            b.overshoot,
        )?;
        row(f, "θ_e at the end (rad)", a.final_theta_e, b.final_theta_e)?;
        row(f, "peak |u| (V)", a.peak_voltage, b.peak_voltage)?;
        match self.p1_frequency {
            Some(fr) => writeln!(
                f,
                "p1 frequency, Exp. 2, t in [{:.2}, {:.2}] s: {fr:.3} Hz (f_v1 = {:.3} Hz clamped, {:+.2} %; \
                 {:.3} Hz with the hub free)",
                self.p1_window.0,
                self.p1_window.1,
                self.f_v1,
                100.0 * (fr / self.f_v1 - 1.0),
                self.f_v1_free_hub
            )?,
            None => writeln!(f, "p1 frequency, Exp. 2: too few zero crossings")?,
        }
        writeln!(
            f,
            "p1 damping ratio, Exp. 2: {} (mode with the motor voltage held: {:.3} Hz, ζ = {:.4})",
            self.p1_damping
                .map_or("-".to_string(), |z| format!("{z:.4}")),
            self.p1_mode_voltage_held.0,
            self.p1_mode_voltage_held.1
        )?;
        writeln!(
            f,
            "p1/q1 hub-drive ratio, Exp. 2: {:.6} (−tan 15° = {:.6})",
            self.drive_ratio, self.expected_drive_ratio
        )?;
        writeln!(
            f,
            "Exp. 2 − Exp. 1: max |Δθ_e| = {:.3e} rad, max |Δq1| = {:.3e} m",
            self.theta_e_difference, self.q1_difference
        )
    }
}

/// Both experiments with the one controller, and the report.
#[derive(Debug, Clone)]
pub struct Study {
    /// The parameters used.
    pub parameters: StudyParameters,
    /// The ζ_L = 0 design model.
    pub design: DesignModel,
    /// The rig's sensors (ζ_L = 0 rig).
    pub sensors: Sensors,
    /// The controller as designed (at rest).
    pub controller: DiscreteController,
    /// Experiment 1 (ζ_L = 0).
    pub exp1: ExperimentRun,
    /// Experiment 2 (ζ_L = 15°).
    pub exp2: ExperimentRun,
    /// The figures.
    pub report: Report,
}

/// Loads one of the shipped rigs.
fn shipped(name: &str, text: &str) -> Result<RobotDescription, PaperError> {
    chain::from_str(text).map_err(|source| PaperError::Load {
        rig: name.to_string(),
        source: Box::new(source),
    })
}

impl Study {
    /// Runs the study on the shipped rigs (`robots/paper_rig_roll0.urdf`, `paper_rig_roll15.urdf`).
    ///
    /// # Errors
    /// [`PaperError::Option`] for a non-positive time parameter, and the errors of [`design_model`],
    /// [`design_controller`], [`run_experiment`].
    pub fn run(parameters: StudyParameters) -> Result<Self, PaperError> {
        let rig0 = shipped("paper_rig_roll0", RIG_ROLL0_URDF)?;
        let rig15 = shipped("paper_rig_roll15", RIG_ROLL15_URDF)?;
        Self::run_on(&rig0, &rig15, parameters)
    }

    /// Runs the study on two rigs: `rig0` (the design rig and Experiment 1) and `rig15` (Experiment 2).
    ///
    /// # Errors
    /// As for [`Study::run`].
    pub fn run_on(
        rig0: &RobotDescription,
        rig15: &RobotDescription,
        parameters: StudyParameters,
    ) -> Result<Self, PaperError> {
        let p = parameters;
        for (option, value) in [
            ("sample_time", p.sample_time),
            ("t_end", p.t_end),
            ("output_interval", p.output_interval),
            ("step", p.step.abs()),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PaperError::Option { option, value });
            }
        }
        let model0 = ChainModel::new(rig0, [0.0; 3]).map_err(|source| PaperError::Load {
            rig: rig0.name.clone(),
            source: Box::new(source),
        })?;
        let design = design_model(rig0, &model0)?;
        let sensors = Sensors::new(rig0, &model0, design.coordinates)?;
        let controller = design_controller(&design, &sensors, &p)?;
        let exp1 = run_experiment("Experiment 1", rig0, &controller, &p)?;
        let exp2 = run_experiment("Experiment 2", rig15, &controller, &p)?;
        let f1 = ExperimentFigures::of(&exp1, p.step);
        let f2 = ExperimentFigures::of(&exp2, p.step);
        let f_v1 = model0
            .bodies
            .iter()
            .find_map(|b| b.flexible.as_ref())
            .map_or(f64::NAN, |f| {
                f.basis_frequencies(flexlink::Plane::V)[0] / std::f64::consts::TAU
            });
        let dt = p.output_interval;
        let filtered = band_pass(&exp2.p1_rate, dt, p.sample_time, f_v1);
        let window = p1_window(&exp2.t, &filtered, f_v1);
        let p1_frequency = zero_crossing_frequency(&exp2.t, &filtered, window.0, window.1);
        let f_v1_free_hub = out_of_plane_mode(rig15, None).map_or(f64::NAN, |m| m.0);
        let p1_mode_voltage_held =
            out_of_plane_mode(rig15, Some(design.back_emf_damping)).unwrap_or((f64::NAN, f64::NAN));
        let p1_damping = p1_frequency
            .and_then(|f| decay_damping_ratio(&exp2.t, &filtered, window.0, window.1, f));
        let (fq, fp) = hub_drive(rig15, &exp2)?;
        let num: f64 = fq.iter().zip(&fp).map(|(a, b)| a * b).sum();
        let den: f64 = fq.iter().map(|a| a * a).sum();
        let max_diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let report = Report {
            exp1: f1,
            exp2: f2,
            f_v1,
            f_v1_free_hub,
            p1_mode_voltage_held,
            p1_damping,
            p1_frequency,
            p1_window: window,
            drive_ratio: num / den,
            expected_drive_ratio: -exp2.roll.tan(),
            theta_e_difference: max_diff(&exp1.theta_e, &exp2.theta_e),
            q1_difference: max_diff(&exp1.q[0], &exp2.q[0]),
        };
        Ok(Self {
            parameters: p,
            design,
            sensors,
            controller,
            exp1,
            exp2,
            report,
        })
    }

    /// The file names [`Study::write`] writes, in order.
    pub const FILES: [&'static str; 6] = [
        "exp1.csv",
        "exp2.csv",
        "fig4_theta_e.png",
        "fig5_p1_exp1.png",
        "fig6_q1.png",
        "fig7_p1_exp2.png",
    ];

    /// Writes [`Study::FILES`] into `dir` (created if absent), all or none: everything is written into a
    /// fresh staging directory inside `dir` first, and only when every file is complete are they renamed
    /// into place (renames within one directory, which replace each target atomically). Returns the
    /// paths.
    ///
    /// CSV columns: `t` (s), `theta_b`, `theta_e` (rad), `q1`, `q2`, `p1`, `p2` (m), `u` (V), `i` (A).
    ///
    /// # Errors
    /// [`PaperError::Write`] naming the file. A failure while writing leaves `dir`'s files as they were;
    /// only a failing rename (which the operating system does not do within a writable directory) could
    /// leave some replaced. The staging directory is removed either way.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, PaperError> {
        let write_error = |path: &Path, message: String| PaperError::Write {
            path: path.to_path_buf(),
            message,
        };
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e.to_string()))?;
        let staging = dir.join(format!(".flexrobot-paper.{}.tmp", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| write_error(&staging, e.to_string()))?;
        let result = self.write_into(&staging);
        let result = result.and_then(|()| {
            let mut written = Vec::new();
            for name in Self::FILES {
                let target = dir.join(name);
                std::fs::rename(staging.join(name), &target)
                    .map_err(|e| write_error(&target, e.to_string()))?;
                written.push(target);
            }
            Ok(written)
        });
        let _ = std::fs::remove_dir_all(&staging);
        result
    }

    fn write_into(&self, dir: &Path) -> Result<(), PaperError> {
        for (run, name) in [(&self.exp1, Self::FILES[0]), (&self.exp2, Self::FILES[1])] {
            let path = dir.join(name);
            write_csv(run, &path).map_err(|e| PaperError::Write {
                path: path.clone(),
                message: e.to_string(),
            })?;
        }
        let plot_error = |name: &str, e: crate::plot::PlotError| PaperError::Write {
            path: dir.join(name),
            message: e.to_string(),
        };
        let (e1, e2) = (&self.exp1, &self.exp2);
        let r = self.parameters.step;
        let figures: [(&str, &str, &ExperimentRun, Vec<crate::plot::Panel>); 4] = [
            (
                Self::FILES[2],
                "Fig. 4: end-point angle θ_e, both experiments",
                e1,
                vec![crate::plot::Panel {
                    y_label: "end-point angle θ_e (rad)".into(),
                    series: vec![
                        ("θ_e, Exp. 1 (ζ_L = 0)".into(), e1.theta_e.clone()),
                        ("θ_e, Exp. 2 (ζ_L = 15°)".into(), e2.theta_e.clone()),
                        ("reference".into(), vec![r; e1.t.len()]),
                    ],
                }],
            ),
            (
                Self::FILES[3],
                "Fig. 5: first out-of-plane mode p1, Exp. 1 (ζ_L = 0)",
                e1,
                vec![crate::plot::Panel {
                    y_label: "p1 (m)".into(),
                    series: vec![
                        ("p1, Exp. 1 (ζ_L = 0)".into(), e1.p[0].clone()),
                        ("p1, Exp. 2, for scale".into(), e2.p[0].clone()),
                    ],
                }],
            ),
            (
                Self::FILES[4],
                "Fig. 6: first in-plane mode q1, both experiments",
                e1,
                vec![crate::plot::Panel {
                    y_label: "q1 (m)".into(),
                    series: vec![
                        ("q1, Exp. 1 (ζ_L = 0)".into(), e1.q[0].clone()),
                        ("q1, Exp. 2 (ζ_L = 15°)".into(), e2.q[0].clone()),
                    ],
                }],
            ),
            (
                Self::FILES[5],
                "Fig. 7: first out-of-plane mode p1, Exp. 2 (ζ_L = 15°)",
                e2,
                vec![crate::plot::Panel {
                    y_label: "p1 (m)".into(),
                    series: vec![("p1, Exp. 2".into(), e2.p[0].clone())],
                }],
            ),
        ];
        for (name, title, run, panels) in figures {
            crate::plot::plot_panels(&dir.join(name), title, &run.t, &panels)
                .map_err(|e| plot_error(name, e))?;
        }
        Ok(())
    }
}

/// Writes one run's CSV (the columns of [`Study::write`]).
fn write_csv(run: &ExperimentRun, path: &Path) -> Result<(), crate::output::WriteError> {
    crate::output::write_atomically(path, |w| write_csv_to(run, w))
}

/// One run's CSV onto `w`.
fn write_csv_to(run: &ExperimentRun, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    writeln!(w, "t,theta_b,theta_e,q1,q2,p1,p2,u,i")?;
    for k in 0..run.t.len() {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            run.t[k],
            run.theta_b[k],
            run.theta_e[k],
            run.q[0][k],
            run.q[1][k],
            run.p[0][k],
            run.p[1][k],
            run.voltage[k],
            run.current[k]
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! The design model against central finite differences of the nonlinear forward dynamics, the
    //! end-point-angle row against docs/model.md §5.3, the decoupling of p at ζ_L = 0, and the signal
    //! helpers on closed forms.
    use super::*;
    use chain::forward_dynamics;

    fn rig0() -> (RobotDescription, ChainModel) {
        let robot = chain::from_str(RIG_ROLL0_URDF).unwrap();
        let model = ChainModel::new(&robot, [0.0; 3]).unwrap();
        (robot, model)
    }

    #[test]
    fn design_model_equals_finite_differences_of_the_nonlinear_dynamics() {
        // Reference: central differences (step δ, error O(δ²)) of q̈ = M⁻¹(τ − h) at rest, restricted to
        // (θ_b, q1, q2). The motor's electrical part is not in forward_dynamics, so the back-EMF damping is
        // removed from D0 and the voltage input is compared as a torque, B_τ = M0⁻¹e_θ = B/k_u.
        let (robot, model) = rig0();
        let d = design_model(&robot, &model).unwrap();
        let nq = model.nq();
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let mut qdd = |q: &[f64], qd: &[f64], tau: &[f64]| -> Vec<f64> {
            let a = forward_dynamics(&model, &mut ws, q, qd, tau);
            d.coordinates.iter().map(|&c| a[c]).collect()
        };
        let zero = vec![0.0; nq];
        let delta = 1e-6;
        let mut a_fd = DMatrix::<f64>::zeros(3, 7);
        for (col, &c) in d.coordinates.iter().enumerate() {
            for (block, offset) in [(0, 0), (1, 3)] {
                let (mut plus, mut minus) = (zero.clone(), zero.clone());
                plus[c] = delta;
                minus[c] = -delta;
                let (fp, fm) = if block == 0 {
                    (qdd(&plus, &zero, &zero), qdd(&minus, &zero, &zero))
                } else {
                    (qdd(&zero, &plus, &zero), qdd(&zero, &minus, &zero))
                };
                for i in 0..3 {
                    a_fd[(i, offset + col)] = (fp[i] - fm[i]) / (2.0 * delta);
                }
            }
        }
        let (mut tp, mut tm) = (zero.clone(), zero.clone());
        tp[d.coordinates[0]] = delta;
        tm[d.coordinates[0]] = -delta;
        let (fp, fm) = (qdd(&zero, &zero, &tp), qdd(&zero, &zero, &tm));
        for i in 0..3 {
            a_fd[(i, 6)] = (fp[i] - fm[i]) / (2.0 * delta);
        }
        // The design model's mechanical part: rows 3..6 of A without the back-EMF term, and B/k_u.
        let mut d_mech = d.d0.clone();
        d_mech[(0, 0)] -= d.back_emf_damping;
        let m_inv = d.m0.clone().try_inverse().unwrap();
        let mut a_design = DMatrix::<f64>::zeros(3, 7);
        a_design
            .view_mut((0, 0), (3, 3))
            .copy_from(&(-(&m_inv * &d.k0)));
        a_design
            .view_mut((0, 3), (3, 3))
            .copy_from(&(-(&m_inv * &d_mech)));
        a_design
            .view_mut((0, 6), (3, 1))
            .copy_from(&(d.b.rows(3, 3) / d.b0[(0, 0)]));
        let err = (&a_fd - &a_design).norm() / a_design.norm();
        println!("design model vs central differences: relative difference {err:e}");
        assert!(
            err <= 1e-6,
            "relative difference {err:e}\nFD {a_fd}\ndesign {a_design}"
        );
        // The stiffness is the modal stiffness μω² (clamped-free basis: K_w = μ diag(ω²), docs/model.md §3.6).
        let link = model
            .bodies
            .iter()
            .find_map(|b| b.flexible.as_ref())
            .unwrap();
        let omega = link.basis_frequencies(flexlink::Plane::W);
        let mu = d.m0[(1, 1)];
        for (j, w) in omega.iter().take(2).enumerate() {
            let k = d.k0[(1 + j, 1 + j)];
            assert!(
                (k - mu * w * w).abs() <= 1e-9 * k,
                "K0[{j}] = {k} vs μω² = {}",
                mu * w * w
            );
        }
        assert_eq!(d.k0[(0, 0)], 0.0, "θ_b is cyclic");
        // The motor: k_u = N k_t/R and (N k_t)²/R from the URDF's data (50, 0.0302 N·m/A, 0.299 Ω).
        let kn: f64 = 50.0 * 0.0302;
        assert!((d.b0[(0, 0)] - kn / 0.299).abs() <= 1e-12 * d.b0[(0, 0)]);
        assert!((d.back_emf_damping - kn * kn / 0.299).abs() <= 1e-12 * d.back_emf_damping);
    }

    #[test]
    fn out_of_plane_coordinates_decouple_at_zero_roll() {
        // docs/model.md §5.6: at ζ_L = 0 (a = 0) M couples θ to p by −a c = 0 and nothing else couples them at
        // rest, so dropping p from the design model is exact. Exact zeros, not small numbers.
        let (_, model) = rig0();
        let nq = model.nq();
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let m = mass_matrix(&model, &mut ws, &vec![0.0; nq]).clone();
        let v = ["beam.v1", "beam.v2"]
            .map(|n| model.coordinate_names.iter().position(|c| c == n).unwrap());
        for &p in &v {
            for c in ["motor", "beam.w1", "beam.w2"] {
                let i = model.coordinate_names.iter().position(|x| x == c).unwrap();
                assert_eq!(m[(p, i)], 0.0, "M[{p}, {c}]");
            }
        }
    }

    #[test]
    fn end_point_angle_row_is_eq_26() {
        // docs/model.md §5.3: C = [1, 1.1471, −3.9840, 0, 0, 0] for L = 1.2 m (φ_j'(L) of the clamped-free basis
        // with generalised mass ρAL/4, i.e. |φ_j(L)| = 1, printed to 4 decimals), and H C = C_e up to the
        // round-off of inverting the 2 × 2 gauge matrix.
        let (robot, model) = rig0();
        let d = design_model(&robot, &model).unwrap();
        let s = Sensors::new(&robot, &model, d.coordinates).unwrap();
        let c_e = s.end_point_angle_row().unwrap() * s.measurement_matrix();
        let reference = [1.0, 1.1471, -3.9840, 0.0, 0.0, 0.0];
        for (j, r) in reference.iter().enumerate() {
            assert!((c_e[j] - r).abs() <= 5e-5, "C_e[{j}] = {} vs {r}", c_e[j]);
        }
        let exact = DMatrix::from_row_slice(
            1,
            6,
            &[1.0, s.tip_slopes[0], s.tip_slopes[1], 0.0, 0.0, 0.0],
        );
        assert!((&c_e - &exact).norm() <= 1e-12 * exact.norm());
        assert_eq!(s.gauges, ["sg_w1".to_string(), "sg_w2".to_string()]);
        // The gauges at the interior zeros of φ_3'' are not blind to modes 1, 2 (an invertible G).
        let g = s.gauge_rows;
        assert!((g[0][0] * g[1][1] - g[0][1] * g[1][0]).abs() > 1e-9);
    }

    #[test]
    fn printed_order_is_a_permutation_onto_eq_25() {
        // Printed [θ_b, θ̇_b, q1, q2, q̇1, q̇2] from ours [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
        let ours = ["θ_b", "q1", "q2", "θ̇_b", "q̇1", "q̇2"];
        let printed: Vec<&str> = PRINTED_ORDER.iter().map(|&i| ours[i]).collect();
        assert_eq!(printed, ["θ_b", "θ̇_b", "q1", "q2", "q̇1", "q̇2"]);
    }

    #[test]
    fn signal_helpers_on_closed_forms() {
        // A sine of 23.1 Hz on a slow ramp and a 200 Hz ripple (the held input's): the band-pass and the
        // zero crossings recover 23.1 Hz to 0.1 %.
        let dt = 1e-3;
        let t: Vec<f64> = (0..1000).map(|k| k as f64 * dt).collect();
        let f = 23.1;
        let x: Vec<f64> = t
            .iter()
            .map(|&t| {
                (std::f64::consts::TAU * f * t).sin()
                    + 3.0 * t
                    + 0.3 * (std::f64::consts::TAU * 200.0 * t).sin()
            })
            .collect();
        let y = band_pass(&x, dt, 5e-3, 22.85);
        let measured = zero_crossing_frequency(&t, &y, 0.1, 0.9).unwrap();
        assert!((measured / f - 1.0).abs() <= 1e-3, "{measured}");
        // A pure sine needs no filter: crossings exactly every half period.
        let s: Vec<f64> = t
            .iter()
            .map(|&t| (std::f64::consts::TAU * 10.0 * t + 0.3).sin())
            .collect();
        assert!((zero_crossing_frequency(&t, &s, 0.0, 1.0).unwrap() - 10.0).abs() <= 1e-3);
        assert!(zero_crossing_frequency(&t, &vec![1.0; 1000], 0.0, 1.0).is_none());
        // A damped sine e^{−ζωt} sin(ω_d t), ζ = 0.05 at 23 Hz: the decay of its extrema gives ζ back (the
        // extrema on 1 ms samples are off the true peaks by up to half a sample: 1 % on ζ).
        let (zeta, w) = (0.05_f64, std::f64::consts::TAU * 23.0);
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let d: Vec<f64> = t
            .iter()
            .map(|&t| (-zeta * w * t).exp() * (wd * t).sin())
            .collect();
        let z = decay_damping_ratio(&t, &d, 0.0, 0.5, wd / std::f64::consts::TAU).unwrap();
        assert!((z / zeta - 1.0).abs() <= 0.01, "{z}");
    }
}
