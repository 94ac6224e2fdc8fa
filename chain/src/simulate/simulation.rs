//! [`Simulation`]: a set-up (drives, controller, integrands, end point) and its run.

use super::driver::{Dop853, Driver, Rk4, RowBuffers};
use super::error::{SimulationError, SimulationOption};
use super::inputs::{Controller, Drive, Integrand, IntegrandInput, JointSlot};
use super::jacobian::StateFunction;
use super::options::{Method, SimulationOptions, validate};
use super::rhs::{Plan, Rhs};
use super::sink::{RowSink, TrajectoryHeader};
use super::structured::{ModalTangent, StructuredOde, StructuredSource};
use super::trajectory::{RunStats, Trajectory};
use super::warning::{DeflectionPeaks, RunReport};
use crate::algorithm::static_equilibrium::{
    EquilibriumOptions, modal_coordinates, static_equilibrium,
};
use crate::end_point::{EndFrame, EndPoint, EndPointProbe};
use crate::model::ChainModel;
use crate::suggest::position;
use differential_equations::methods::ExplicitRungeKutta;
use ode::exprb::Exprb43;
use ode::galpha::{AlphaParameters, GeneralizedAlpha};
use ode::rodas::Rodas4;
use ode::rosw::Ros34pw2;
use std::fmt;

/// A simulation set-up: the model, one drive per joint, an optional controller, integrands, progress
/// reporting and the end point. Run it with [`Simulation::run`].
pub struct Simulation<'m> {
    model: &'m ChainModel,
    joints: Vec<JointSlot>,
    controller: Option<Controller<'m>>,
    progress: Option<Box<dyn FnMut(f64) + 'm>>,
    stop: Option<Box<dyn Fn() -> bool + 'm>>,
    integrands: Vec<Integrand<'m>>,
    end_point: EndFrame,
}

impl fmt::Debug for Simulation<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Simulation")
            .field("robot", &self.model.name)
            .field("joints", &self.joints)
            .field("controller", &self.controller)
            .field("integrands", &self.integrands.len())
            .field("end_point", &self.end_point.label())
            .finish_non_exhaustive()
    }
}

impl<'m> Simulation<'m> {
    /// A set-up of `model` (which holds the joints' Coulomb friction and motor data) with every joint free
    /// and the end point at the end of the last body of the depth-first order ([`EndPoint::Last`]).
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
            stop: None,
            integrands: Vec::new(),
            end_point: last_end(model),
        }
    }

    fn slot(&self, joint: &str) -> Result<usize, SimulationError> {
        position(joint, self.joints.iter().map(|j| j.name.as_str())).map_err(|u| {
            SimulationError::UnknownJoint {
                name: u.name,
                suggestion: u.suggestion,
                known: u.known,
            }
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
                option: SimulationOption::SampleTime,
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

    /// Stops the run when `stop()` returns `true` (a user's interruption, a time budget): it is called
    /// before every step, so it must be cheap (an atomic load), and the run then ends with
    /// [`SimulationError::Cancelled`] at the time reached.
    pub fn stop_when(&mut self, stop: impl Fn() -> bool + 'm) -> &mut Self {
        self.stop = Some(Box::new(stop));
        self
    }

    /// Reports `point` as the end point (the CSV's `ee_*` columns).
    ///
    /// # Errors
    /// [`SimulationError::EndPoint`] naming the link or frame, with a suggestion.
    pub fn end_point(&mut self, point: &EndPoint) -> Result<&mut Self, SimulationError> {
        self.end_point = point.resolve(self.model)?;
        Ok(self)
    }

    /// Runs the simulation from t = 0 to `options.t_end` and holds the whole trajectory (a
    /// [`Trajectory`] taking every row of [`Simulation::run_into`], with its statistics and warnings).
    ///
    /// # Errors
    /// As [`Simulation::run_into`] (a held trajectory never refuses a row).
    pub fn run(&mut self, options: &SimulationOptions) -> Result<Trajectory, SimulationError> {
        let mut trajectory = Trajectory::with_header(TrajectoryHeader::default());
        let report = self.run_into(options, &mut trajectory)?;
        trajectory.stats = report.stats;
        trajectory.warnings = report.warnings;
        Ok(trajectory)
    }

    /// Runs the simulation from t = 0 to `options.t_end`, handing `sink` the header and then each output
    /// row as it is computed, in time order; returns the integrator statistics and the run's warnings
    /// ([`SimulationWarning`](super::SimulationWarning): each flexible link whose tip deflection, at an
    /// accepted step or an output row, went beyond [`MEASURED_DEFLECTION_RANGE`](super::MEASURED_DEFLECTION_RANGE)).
    /// A sink that writes its rows away keeps the run's memory independent of the number of rows.
    ///
    /// # Errors
    /// [`SimulationError::InvalidOption`], [`SimulationError::InitialState`] or
    /// [`SimulationError::Controller`] for a bad set-up; [`SimulationError::NonFinite`],
    /// [`SimulationError::NotPositiveDefinite`], [`SimulationError::StepSizeCollapse`],
    /// [`SimulationError::MaxSteps`] or [`SimulationError::Integrator`] during the run;
    /// [`SimulationError::Output`] when the sink fails; [`SimulationError::Cancelled`] when the stop
    /// check of [`Simulation::stop_when`] says so. The sink has then taken the rows before the failure.
    pub fn run_into(
        &mut self,
        options: &SimulationOptions,
        sink: &mut dyn RowSink,
    ) -> Result<RunReport, SimulationError> {
        let outputs = validate(options)?;
        let model = self.model;
        let nq = model.nq();
        if nq == 0 {
            return Err(SimulationError::NothingToSimulate {
                robot: model.name.clone(),
            });
        }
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
        sink.begin(&self.header_of(&plan))
            .map_err(|e| SimulationError::output(0.0, &e))?;
        let dynamics = sink.needs_dynamics();
        let end_point_deviation = sink.needs_end_point_deviation();
        let end_point_position = end_point_deviation || sink.needs_end_point_position();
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
            stop: self.stop.as_deref(),
            last_progress: -1.0,
            stats: RunStats::default(),
            sink,
            row: RowBuffers::default(),
            end_point: EndPointProbe::new(model, self.end_point.clone()),
            dynamics,
            peaks: DeflectionPeaks::new(model.flexible_bodies().count()),
            end_point_position,
            end_point_deviation,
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
        // The structured tangent's constant blocks (ROS34PW2 and generalized-α).
        let modal = ModalTangent::new(model, plan);
        if let Method::GeneralizedAlpha { .. } = options.method
            && plan.len != 2 * nf
        {
            return Err(SimulationError::InvalidOption {
                option: SimulationOption::Method,
                value: "generalized-alpha".into(),
                reason: "integrates (q, q̇) alone: a motor with inductance or an integrand adds states it \
                         does not carry (use another method)",
            });
        }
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
                Method::RosenbrockW {
                    rtol,
                    atol,
                    max_steps,
                } => {
                    let source = StructuredSource {
                        rhs: &rhs,
                        modal: &modal,
                    };
                    let mut m = Ros34pw2::with_source(*rtol, *atol, source);
                    m.max_steps = *max_steps;
                    driver.segment(&mut m, ta, tb, &y, true)?
                }
                Method::GeneralizedAlpha { step, rho_infinity } => {
                    let n = ((tb - ta) / step - 1e-9).ceil().max(1.0);
                    let alpha_error =
                        |e: ode::galpha::GeneralizedAlphaError| SimulationError::Integrator {
                            message: e.to_string(),
                        };
                    let params =
                        AlphaParameters::chung_hulbert(*rho_infinity).map_err(alpha_error)?;
                    let mut m =
                        GeneralizedAlpha::new(params, (tb - ta) / n).map_err(alpha_error)?;
                    let ode = StructuredOde::new(&rhs, &modal);
                    driver.segment_of(&mut m, &ode, ta, tb, &y, false)?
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
        Ok(RunReport {
            stats: driver.stats,
            warnings: driver.peaks.warnings(model.flexible_bodies().map(|(b, f)| {
                (
                    b.name.as_str(),
                    super::warning::measured_deflection_range(f),
                )
            })),
        })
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

    /// The names of the columns a run with `options` hands its sink ([`RowSink::begin`]): what a
    /// [`ColumnSelection`](super::ColumnSelection) is resolved against before the run.
    ///
    /// # Errors
    /// [`SimulationError::InvalidOption`] as for [`Simulation::run`].
    pub fn header(&self, options: &SimulationOptions) -> Result<TrajectoryHeader, SimulationError> {
        validate(options)?;
        let plan = Plan::new(self.model, &self.joints, self.integrands.len(), options);
        Ok(self.header_of(&plan))
    }

    /// The names of the run's columns.
    fn header_of(&self, plan: &Plan) -> TrajectoryHeader {
        let model = self.model;
        TrajectoryHeader {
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
            flexible_links: model
                .flexible_bodies()
                .map(|(b, _)| b.name.clone())
                .collect(),
            twisting_links: model
                .flexible_bodies()
                .filter(|(_, f)| f.modes_t() > 0)
                .map(|(b, _)| b.name.clone())
                .collect(),
            end_point: self.end_point.label().to_string(),
        }
    }
}

/// The default end point: [`EndPoint::Last`], which every model with a body has.
fn last_end(model: &ChainModel) -> EndFrame {
    match EndPoint::Last.resolve(model) {
        Ok(f) => f,
        Err(e) => unreachable!("the last body always resolves: {e}"),
    }
}
