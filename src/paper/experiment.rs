//! One closed-loop run of the full nonlinear model under the sampled controller, and its figures.

use chain::{
    ChainModel, Controller, Drive, Method, OutputTimes, RobotDescription, Signal, Simulation,
    SimulationError, SimulationOptions, Trajectory,
};
use control::DiscreteController;
use std::cell::RefCell;

use super::{PaperError, Sensors, StudyParameters, design_model};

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
/// [`PaperError::Rig`] for a rig without the design's sensors or motor, [`PaperError::Simulation`],
/// [`PaperError::Interrupted`] once a stop is requested ([`crate::interrupt`]).
pub fn run_experiment(
    name: &'static str,
    robot: &RobotDescription,
    controller: &DiscreteController,
    p: &StudyParameters,
) -> Result<ExperimentRun, PaperError> {
    let simulation_error = |source| match source {
        SimulationError::Cancelled { .. } => PaperError::Interrupted(crate::interrupt::stopped()),
        source => PaperError::Simulation {
            experiment: name,
            source,
        },
    };
    let model = ChainModel::new(robot, [0.0; 3]).map_err(|source| PaperError::Load {
        rig: robot.name().to_owned(),
        source: Box::new(source),
    })?;
    let design = design_model(robot, &model)?;
    let sensors = Sensors::new(robot, &model, design.coordinates)?;
    let motor_joint = model
        .bodies()
        .iter()
        .find(|b| b.coordinate == Some(design.coordinates[0]))
        .map(|b| b.joint.clone())
        .unwrap_or_default();
    let roll = robot
        .joints()
        .iter()
        .find(|j| {
            model
                .bodies()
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
        sim.stop_when(|| crate::interrupt::requested().is_some());
        let options = SimulationOptions::new(p.t_end)
            .method(Method::dop853(1e-10, 1e-12))
            .output(OutputTimes::Even(p.output_interval));
        sim.run(&options).map_err(simulation_error)?
    };
    let held = held.into_inner();
    let coordinate = |c: usize| -> Vec<f64> { run.q.iter().map(|q| q[c]).collect() };
    let nw = model
        .bodies()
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
