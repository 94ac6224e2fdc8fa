//! [`Design`]: a robot file, the parameters to vary, a maneuver and the metrics; evaluates one sample or
//! a whole sweep in parallel.

use crate::interrupt;
use crate::study::error::StudyError;
use crate::study::metric::{self, EndPointRun, Metric};
use crate::study::parameter::{self, BoundParameter, Parameter, Quantity};
use crate::study::sampling::Sampling;
use crate::study::target::resolve_target;
use chain::EndPoint;
use chain::SimulationError;
use chain::{
    ChainModel, Drive, Method, ModeMethod, ModeOptions, OperatingPoint, OutputTimes, Profile,
    RobotDescription, Signal, Simulation, SimulationOptions, Trajectory, modal_analysis,
};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How one joint is driven during the maneuver.
#[derive(Debug, Clone, PartialEq)]
pub enum ManeuverDrive {
    /// Prescribed motion (rad or m).
    Prescribed(Profile),
    /// Joint torque or force (N·m or N).
    Torque(Profile),
    /// Motor voltage (V), for a joint with a `dc_motor` actuator.
    Voltage(Profile),
}

/// The motion every sample performs, and the run's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Maneuver {
    /// Drives by joint name; other joints are free.
    pub drives: Vec<(String, ManeuverDrive)>,
    /// End time (s).
    pub t_end: f64,
    /// Residual metrics look at t ≥ this time (s); default: half the run.
    pub residual_from: Option<f64>,
    /// Gravity in the root frame (m/s²).
    pub gravity: [f64; 3],
    /// DOP853 relative tolerance (default 1e-8, as `flexrobot simulate`).
    pub rtol: f64,
    /// DOP853 absolute tolerance (default 1e-10).
    pub atol: f64,
    /// Output samples over the run (the metrics' time resolution; default 1000).
    pub samples: usize,
    /// Start each run with the flexible links in their static equilibrium under gravity at the joints'
    /// start pose ([`SimulationOptions::from_static_equilibrium`]), each sample at its own (default off:
    /// the links start undeflected).
    pub from_equilibrium: bool,
}

impl Maneuver {
    /// A maneuver of `t_end` seconds with the given drives, gravity along −z, and default tolerances.
    pub fn new(t_end: f64, drives: Vec<(String, ManeuverDrive)>) -> Self {
        Self {
            drives,
            t_end,
            residual_from: None,
            gravity: [0.0, 0.0, -9.81],
            rtol: 1e-8,
            atol: 1e-10,
            samples: 1000,
            from_equilibrium: false,
        }
    }

    /// Where the residual metrics start (s): [`Maneuver::residual_from`], or half the run.
    pub fn residual_start(&self) -> f64 {
        self.residual_from.unwrap_or(0.5 * self.t_end)
    }

    fn validate(&self) -> Result<(), StudyError> {
        let bad = |option, value, reason| {
            Err(StudyError::InvalidOption {
                option,
                value,
                reason,
            })
        };
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return bad("t_end", self.t_end, "must be positive and finite (s)");
        }
        let r = self.residual_start();
        if !(r.is_finite() && (0.0..=self.t_end).contains(&r)) {
            return bad("residual_from", r, "must lie in [0, t_end] (s)");
        }
        if self.samples == 0 {
            return bad("samples", 0.0, "must be at least 1");
        }
        Ok(())
    }
}

/// One evaluated sample: the parameter values and the metrics, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Parameter values, in the design's parameter order (SI units).
    pub values: Vec<f64>,
    /// Metric values in the design's metric order, or the error's message (the error names the sample).
    pub outcome: Result<Vec<f64>, String>,
}

/// All samples of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// Parameter labels as given (`zeta_L`, `thickness@beam`).
    pub parameters: Vec<String>,
    /// Parameter units.
    pub parameter_units: Vec<&'static str>,
    /// The parameters' intervals (FROM..TO, SI units; `start == end` for a held parameter).
    pub parameter_ranges: Vec<std::ops::Range<f64>>,
    /// The metrics.
    pub metrics: Vec<Metric>,
    /// The samples, in sampling order.
    pub samples: Vec<Sample>,
}

impl SweepResult {
    /// The worst successful sample for metric `m` (largest error, or lowest frequency), if any.
    pub fn worst(&self, m: usize) -> Option<&Sample> {
        let larger = self.metrics[m].larger_is_worse();
        self.samples
            .iter()
            .filter_map(|s| s.outcome.as_ref().ok().map(|v| (s, v[m])))
            .max_by(|a, b| {
                if larger {
                    a.1.total_cmp(&b.1)
                } else {
                    b.1.total_cmp(&a.1)
                }
            })
            .map(|(s, _)| s)
    }

    /// `value` of parameter `i` as a fraction of its interval: 0 at FROM, 1 at TO (the abscissa of a
    /// sweep plot with several parameters). NaN for a held parameter (FROM = TO).
    pub fn interval_fraction(&self, i: usize, value: f64) -> f64 {
        let range = &self.parameter_ranges[i];
        (value - range.start) / (range.end - range.start)
    }

    /// Number of failed samples.
    pub fn failures(&self) -> usize {
        self.samples.iter().filter(|s| s.outcome.is_err()).count()
    }

    /// CSV: one row per sample, the parameters, then the metrics (empty for a failed sample, and for a
    /// settling time that did not settle) and an `error` column.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        let mut header: Vec<String> = self
            .parameters
            .iter()
            .zip(&self.parameter_units)
            .map(|(p, u)| format!("{p} ({u})"))
            .collect();
        header.extend(self.metrics.iter().map(|m| format!("{m} ({})", m.unit())));
        header.push("error".into());
        s.push_str(&header.join(","));
        s.push('\n');
        for sample in &self.samples {
            let mut row: Vec<String> = sample.values.iter().map(|v| format!("{v:e}")).collect();
            match &sample.outcome {
                Ok(m) => {
                    // A settling time that did not settle is an empty cell.
                    row.extend(self.metrics.iter().zip(m).map(|(metric, v)| {
                        if metric.is_not_settled(*v) {
                            String::new()
                        } else {
                            format!("{v:e}")
                        }
                    }));
                    row.push(String::new());
                }
                Err(e) => {
                    row.extend(self.metrics.iter().map(|_| String::new()));
                    row.push(format!("\"{}\"", e.replace('"', "'")));
                }
            }
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    }

    /// JSON: `{parameters: [{name, unit}], metrics: [{name, unit}], samples: [{values, metrics | error}],
    /// worst: [{metric, values, value}]}`. A settling time that did not settle is `null` among a
    /// sample's `metrics`, which then has `not_settled`: the names of those metrics; a worst case that
    /// did not settle has `value: null` and `not_settled: true`.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let samples: Vec<_> = self
            .samples
            .iter()
            .map(|s| match &s.outcome {
                Ok(m) => {
                    let unsettled: Vec<String> = self
                        .metrics
                        .iter()
                        .zip(m)
                        .filter(|(metric, v)| metric.is_not_settled(**v))
                        .map(|(metric, _)| metric.to_string())
                        .collect();
                    let mut sample = json!({"values": s.values, "metrics": m});
                    if !unsettled.is_empty() {
                        sample["not_settled"] = json!(unsettled);
                    }
                    sample
                }
                Err(e) => json!({"values": s.values, "error": e}),
            })
            .collect();
        let worst: Vec<_> = (0..self.metrics.len())
            .filter_map(|m| {
                self.worst(m).map(|s| {
                    let value = s.outcome.as_ref().map(|v| v[m]).unwrap_or(f64::NAN);
                    let mut worst = json!({
                        "metric": self.metrics[m].to_string(),
                        "values": s.values,
                        "value": value,
                    });
                    if self.metrics[m].is_not_settled(value) {
                        worst["not_settled"] = json!(true);
                    }
                    worst
                })
            })
            .collect();
        json!({
            "parameters": self.parameters.iter().zip(&self.parameter_units)
                .map(|(p, u)| json!({"name": p, "unit": u})).collect::<Vec<_>>(),
            "metrics": self.metrics.iter().map(|m| json!({"name": m.to_string(), "unit": m.unit()}))
                .collect::<Vec<_>>(),
            "samples": samples,
            "worst": worst,
        })
    }
}

/// A design study: the robot file, the parameters, the maneuver and the metrics, checked once.
#[derive(Debug, Clone)]
pub struct Design {
    pub(super) source: String,
    source_name: String,
    pub(super) params: Vec<BoundParameter>,
    pub(super) maneuver: Maneuver,
    pub(super) metrics: Vec<Metric>,
    pub(super) end_point: EndPoint,
    nominal: RobotDescription,
    loading: chain::LoadOptions,
}

impl Design {
    /// Checks the study on the robot file `source` (extended URDF text; `source_name` names it in
    /// messages): the file loads, each parameter's target exists (or is the only candidate), the
    /// maneuver's joints exist, and the end point resolves.
    ///
    /// # Errors
    /// [`StudyError::Load`] for the nominal file, [`StudyError::Target`], [`StudyError::Range`],
    /// [`StudyError::InvalidOption`], [`StudyError::Maneuver`] for an unknown maneuver joint.
    pub fn new(
        source: &str,
        source_name: &str,
        parameters: &[Parameter],
        maneuver: Maneuver,
        metrics: &[Metric],
        end_point: EndPoint,
    ) -> Result<Self, StudyError> {
        Self::new_with_loading(
            source,
            source_name,
            parameters,
            maneuver,
            metrics,
            end_point,
            chain::LoadOptions::default(),
        )
    }

    /// [`Design::new`], the file and every sample read with `loading`.
    ///
    /// # Errors
    /// As [`Design::new`].
    pub fn new_with_loading(
        source: &str,
        source_name: &str,
        parameters: &[Parameter],
        maneuver: Maneuver,
        metrics: &[Metric],
        end_point: EndPoint,
        loading: chain::LoadOptions,
    ) -> Result<Self, StudyError> {
        let nominal = chain::from_str_with(source, &loading).map_err(|e| StudyError::Load {
            sample: format!("nominal ({source_name})"),
            source: Box::new(e),
        })?;
        maneuver.validate()?;
        if metrics.is_empty() {
            return Err(StudyError::InvalidOption {
                option: "metrics",
                value: 0.0,
                reason: "at least one metric is needed",
            });
        }
        let mut params = Vec::with_capacity(parameters.len());
        for p in parameters {
            p.validate()?;
            let (target, unit) = resolve_target(&nominal, p)?;
            params.push(BoundParameter {
                kind: p.kind,
                target,
                range: p.range.clone(),
                unit,
                label: p.to_string(),
            });
        }
        let design = Self {
            source: source.to_string(),
            source_name: source_name.to_string(),
            params,
            maneuver,
            metrics: metrics.to_vec(),
            end_point,
            nominal,
            loading,
        };
        // The nominal robot with the maneuver: catches unknown joints and end points before a long sweep.
        let model = ChainModel::new(&design.nominal, design.maneuver.gravity).map_err(|e| {
            StudyError::Load {
                sample: "nominal".into(),
                source: Box::new(e),
            }
        })?;
        design
            .simulation(&model, &[], "nominal")
            .map_err(|e| match e {
                StudyError::Simulation { source, .. } => StudyError::Maneuver { source },
                e => e,
            })?;
        design.end_point.resolve(&model)?;
        Ok(design)
    }

    /// The nominal robot.
    pub fn nominal(&self) -> &RobotDescription {
        &self.nominal
    }

    /// The parameters' labels.
    pub fn parameter_labels(&self) -> Vec<String> {
        self.params.iter().map(|p| p.label.clone()).collect()
    }

    /// The maneuver.
    pub fn maneuver(&self) -> &Maneuver {
        &self.maneuver
    }

    /// The metrics.
    pub fn metrics(&self) -> &[Metric] {
        &self.metrics
    }

    fn label(&self, values: &[f64]) -> String {
        self.params
            .iter()
            .zip(values)
            .map(|(p, v)| format!("{} = {v:e}", p.label))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The robot file with `values` (one per parameter, SI units) written in.
    ///
    /// # Errors
    /// [`StudyError::Source`], [`StudyError::Target`] or [`StudyError::Conflict`].
    pub fn source_with(&self, values: &[f64]) -> Result<String, StudyError> {
        parameter::apply(&self.source, &self.params, values)
    }

    /// The start positions a sample's `values` give (the [`Quantity::JointPosition`] parameters), by
    /// joint.
    pub(super) fn start_pose<'a>(&'a self, values: &[f64]) -> Vec<(&'a str, f64)> {
        self.params
            .iter()
            .zip(values)
            .filter(|(p, _)| p.kind == Quantity::JointPosition)
            .map(|(p, &v)| (p.target.as_str(), v))
            .collect()
    }

    /// The maneuver's simulation of `model`, started from `start` (joint positions by name; a prescribed
    /// joint's profile is shifted to start there).
    fn simulation<'m>(
        &self,
        model: &'m ChainModel,
        start: &[(&str, f64)],
        sample: &str,
    ) -> Result<Simulation<'m>, StudyError> {
        let wrap = |e| StudyError::Simulation {
            sample: sample.to_string(),
            source: Box::new(e),
        };
        let from = |joint: &str| {
            start
                .iter()
                .filter(|(j, _)| *j == joint)
                .map(|(_, q)| q)
                .sum::<f64>()
        };
        let mut sim = Simulation::new(model);
        for (joint, drive) in &self.maneuver.drives {
            let d = match drive {
                ManeuverDrive::Prescribed(p) => {
                    Drive::Prescribed(p.shifted(from(joint)).map_err(|e| {
                        StudyError::StartPose {
                            sample: sample.to_string(),
                            reason: format!("joint `{joint}`: {e}"),
                        }
                    })?)
                }
                ManeuverDrive::Torque(p) => Drive::Torque(Signal::from(p.clone())),
                ManeuverDrive::Voltage(p) => Drive::Voltage(Signal::from(p.clone())),
            };
            sim.drive(joint, d).map_err(wrap)?;
        }
        sim.end_point(&self.end_point).map_err(|e| match e {
            SimulationError::EndPoint(e) => StudyError::EndPoint(e),
            e => wrap(e),
        })?;
        Ok(sim)
    }

    /// Evaluates every metric for one sample (`values` in parameter order, SI units).
    ///
    /// # Errors
    /// [`StudyError::Load`] if the edited robot does not load (naming the sample), [`StudyError::Simulation`]
    /// if its run fails, [`StudyError::Modes`] for a singular structure.
    pub fn evaluate(&self, values: &[f64]) -> Result<Vec<f64>, StudyError> {
        let sample = self.label(values);
        let text = self.source_with(values)?;
        let robot =
            chain::from_str_with(&text, &self.loading).map_err(|source| StudyError::Load {
                sample: sample.clone(),
                source: Box::new(source),
            })?;
        let start = self.start_pose(values);
        let mut out = vec![f64::NAN; self.metrics.len()];
        if self.metrics.iter().any(|m| m.needs_simulation()) {
            let (_, run) = self.run(&robot, &start, &sample)?;
            let end = EndPointRun::new(&run);
            for (o, m) in out.iter_mut().zip(&self.metrics) {
                if m.needs_simulation() {
                    *o = metric::from_run(*m, &run, &end, self.maneuver.residual_start());
                }
            }
        }
        if let Some(k_max) = self
            .metrics
            .iter()
            .filter_map(|m| match m {
                Metric::NaturalFrequency(k) => Some(*k),
                _ => None,
            })
            .max()
        {
            let f = self.frequencies(&robot, &start, &sample, k_max)?;
            for (o, m) in out.iter_mut().zip(&self.metrics) {
                if let Metric::NaturalFrequency(k) = m {
                    *o = f[k - 1];
                }
            }
        }
        Ok(out)
    }

    /// Runs the maneuver on `robot` (the sample labelled `sample`) from the start pose `start` (joint
    /// positions by name; [`Design::start_pose`]): its model, the run sampled at [`Maneuver::samples`] even
    /// times, with the end point's position, deviation and orientation error. A joint of `start` that the
    /// maneuver does not prescribe starts there at rest.
    ///
    /// # Errors
    /// [`StudyError::Load`], [`StudyError::EndPoint`] for an end point the robot lacks,
    /// [`StudyError::Simulation`], [`StudyError::Interrupted`].
    pub(super) fn run(
        &self,
        robot: &RobotDescription,
        start: &[(&str, f64)],
        sample: &str,
    ) -> Result<(ChainModel, Trajectory), StudyError> {
        let model =
            ChainModel::new(robot, self.maneuver.gravity).map_err(|source| StudyError::Load {
                sample: sample.to_string(),
                source: Box::new(source),
            })?;
        let run = {
            let mut sim = self.simulation(&model, start, sample)?;
            let mut options = SimulationOptions::new(self.maneuver.t_end)
                .method(Method::dop853(self.maneuver.rtol, self.maneuver.atol))
                .output(OutputTimes::Even(
                    self.maneuver.t_end / self.maneuver.samples as f64,
                ))
                .from_static_equilibrium(self.maneuver.from_equilibrium);
            let unprescribed: Vec<(&str, f64)> = start
                .iter()
                .filter(|(j, _)| !self.prescribes(j))
                .copied()
                .collect();
            if !unprescribed.is_empty() {
                let nq = model.coordinate_names().len();
                let mut q0 = vec![0.0; nq];
                for (joint, q) in unprescribed {
                    let c = OperatingPoint::coordinate(&model, joint).map_err(|e| {
                        StudyError::StartPose {
                            sample: sample.to_string(),
                            reason: e.to_string(),
                        }
                    })?;
                    q0[c] += q;
                }
                options = options.initial_state(q0, vec![0.0; nq]);
            }
            sim.stop_when(|| interrupt::requested().is_some());
            sim.run(&options).map_err(|source| match source {
                SimulationError::Cancelled { .. } => StudyError::Interrupted(interrupt::stopped()),
                source => StudyError::Simulation {
                    sample: sample.to_string(),
                    source: Box::new(source),
                },
            })?
        };
        Ok((model, run))
    }

    /// The first `count` natural frequencies (Hz) of `robot`, as [`Metric::NaturalFrequency`] defines
    /// them: `flexrobot modes` at the maneuver's start pose (each prescribed joint at its profile's value at
    /// t = 0, each joint of `start` at its position there, everything else at zero), gravity off, the
    /// prescribed joints and those of `start` held and the others free, the undamped problem
    /// K φ = ω² M φ with the rigid-body modes of free joints left out.
    ///
    /// # Errors
    /// [`StudyError::Load`], or [`StudyError::Modes`] for a singular structure or one with fewer than
    /// `count` vibration modes.
    pub(super) fn frequencies(
        &self,
        robot: &RobotDescription,
        start: &[(&str, f64)],
        sample: &str,
        count: usize,
    ) -> Result<Vec<f64>, StudyError> {
        let model = ChainModel::new(robot, [0.0; 3]).map_err(|source| StudyError::Load {
            sample: sample.to_string(),
            source: Box::new(source),
        })?;
        let held: Vec<&str> = self
            .maneuver
            .drives
            .iter()
            .filter(|(_, d)| matches!(d, ManeuverDrive::Prescribed(_)))
            .map(|(j, _)| j.as_str())
            .chain(start.iter().map(|(j, _)| *j))
            .collect();
        let modes_error = |reason: String| StudyError::Modes {
            sample: sample.to_string(),
            reason,
        };
        let mut pose = OperatingPoint::rest(&model);
        let profile_start = self
            .maneuver
            .drives
            .iter()
            .filter_map(|(joint, drive)| match drive {
                ManeuverDrive::Prescribed(p) => Some((joint.as_str(), p.position(0.0))),
                _ => None,
            });
        let mut at: Vec<(&str, f64)> = Vec::new();
        for (joint, q) in profile_start.chain(start.iter().copied()) {
            match at.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, sum)) => *sum += q,
                None => at.push((joint, q)),
            }
        }
        for (joint, q) in at {
            pose = pose
                .with_coordinate(&model, joint, q, 0.0)
                .map_err(|e| modes_error(e.to_string()))?;
        }
        let options = ModeOptions {
            operating_point: Some(pose),
            spin: Vec::new(),
            free: robot
                .joints()
                .iter()
                .filter(|j| j.kind.is_actuated() && !held.contains(&j.name.as_str()))
                .map(|j| j.name.clone())
                .collect(),
            method: ModeMethod::Symmetric,
        };
        let f: Vec<f64> = modal_analysis(&model, &options)
            .map_err(|e| modes_error(e.to_string()))?
            .modes
            .iter()
            .filter(|m| !m.rigid_body)
            .map(|m| m.frequency_hz)
            .take(count)
            .collect();
        if f.len() < count {
            return Err(StudyError::Modes {
                sample: sample.to_string(),
                reason: format!(
                    "the structure has {} vibration modes, f{count} was asked",
                    f.len()
                ),
            });
        }
        Ok(f)
    }

    /// Evaluates the design at every sample of `sampling`, in parallel (rayon), calling `progress` with
    /// the number of finished samples and the total after each one. Failed samples are kept with their
    /// error; the sweep itself fails only for an unusable sampling or an interruption.
    ///
    /// # Errors
    /// [`StudyError::InvalidOption`] from the sampling, [`StudyError::Interrupted`] once a stop is
    /// requested ([`crate::interrupt`]).
    pub fn sweep(
        &self,
        sampling: &Sampling,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<SweepResult, StudyError> {
        self.sweep_resuming(sampling, &[], progress, &|_, _| {})
    }

    /// The parameter values of every sample of `sampling`, in sampling order (SI units).
    ///
    /// # Errors
    /// [`StudyError::InvalidOption`] from the sampling.
    pub fn sample_values(&self, sampling: &Sampling) -> Result<Vec<Vec<f64>>, StudyError> {
        let degenerate: Vec<bool> = self
            .params
            .iter()
            .map(|p| p.range.start == p.range.end)
            .collect();
        Ok(sampling
            .unit_points(&degenerate)?
            .iter()
            .map(|u| {
                self.params
                    .iter()
                    .zip(u)
                    .map(|(p, &x)| p.range.start + x * (p.range.end - p.range.start))
                    .collect()
            })
            .collect())
    }

    /// [`Design::sweep`] that takes the samples `finished` earlier (each with its index in the sampling)
    /// as they are and evaluates only the others, calling `on_sample(index, sample)` as each of those
    /// finishes (from the worker threads, in completion order): a sweep that records its samples as they
    /// complete can be finished after an interruption, and the sampling being seeded, the result is the
    /// one an uninterrupted sweep gives.
    ///
    /// # Errors
    /// As [`Design::sweep`]; [`StudyError::Resume`] for a finished sample whose index is outside the
    /// sampling, given twice, or whose values are not the sampling's at that index.
    pub fn sweep_resuming(
        &self,
        sampling: &Sampling,
        finished: &[(usize, Sample)],
        progress: &(dyn Fn(usize, usize) + Sync),
        on_sample: &(dyn Fn(usize, &Sample) + Sync),
    ) -> Result<SweepResult, StudyError> {
        let points = self.sample_values(sampling)?;
        let total = points.len();
        let known = self.check_finished(&points, finished)?;
        let done = AtomicUsize::new(finished.len());
        let samples = points
            .into_par_iter()
            .zip(known)
            .enumerate()
            .map(|(index, (values, known))| {
                if let Some(sample) = known {
                    return Ok(sample.clone());
                }
                interrupt::check()?;
                let outcome = match self.evaluate(&values) {
                    Err(StudyError::Interrupted(e)) => return Err(StudyError::Interrupted(e)),
                    outcome => outcome.map_err(|e| e.to_string()),
                };
                let sample = Sample { values, outcome };
                on_sample(index, &sample);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                Ok(sample)
            })
            .collect::<Result<Vec<_>, StudyError>>()?;
        Ok(SweepResult {
            parameters: self.parameter_labels(),
            parameter_units: self.params.iter().map(|p| p.unit).collect(),
            parameter_ranges: self.params.iter().map(|p| p.range.clone()).collect(),
            metrics: self.metrics.clone(),
            samples,
        })
    }

    /// The samples `finished` earlier (each with its index) placed at their indices among the sampling's
    /// `points`, checked against them ([`Design::sweep_resuming`]).
    ///
    /// # Errors
    /// [`StudyError::Resume`] for a finished sample whose index is outside the sampling, given twice, or
    /// whose values are not the sampling's at that index.
    pub fn check_finished<'a>(
        &self,
        points: &[Vec<f64>],
        finished: &'a [(usize, Sample)],
    ) -> Result<Vec<Option<&'a Sample>>, StudyError> {
        let total = points.len();
        let mut known: Vec<Option<&Sample>> = vec![None; total];
        for (index, sample) in finished {
            let resume = |reason: String| StudyError::Resume {
                index: *index,
                reason,
            };
            let Some(slot) = known.get_mut(*index) else {
                return Err(resume(format!("the sampling has {total} samples")));
            };
            if slot.is_some() {
                return Err(resume("given twice".into()));
            }
            if sample.values != points[*index] {
                return Err(resume(format!(
                    "its values ({}) are not the sampling's ({}): another study or seed",
                    self.label(&sample.values),
                    self.label(&points[*index])
                )));
            }
            *slot = Some(sample);
        }
        Ok(known)
    }

    /// The file's name as given.
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// `true` if the maneuver prescribes `joint`'s motion.
    fn prescribes(&self, joint: &str) -> bool {
        self.maneuver
            .drives
            .iter()
            .any(|(j, d)| j == joint && matches!(d, ManeuverDrive::Prescribed(_)))
    }
}
