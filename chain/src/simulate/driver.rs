//! The integration driver: one segment at a time with any of the methods, fault handling, state and
//! deflection checks, progress, and the outputs at the requested times.

use super::error::{Fault, SimulationError, non_finite};
use super::options::OutputSchedule;
use super::rhs::Rhs;
use super::sink::{Row, RowSink};
use super::trajectory::RunStats;
use super::warning::DeflectionPeaks;
use crate::end_point::EndPointProbe;
use differential_equations::error::Error as OdeError;
use differential_equations::interpolate::Interpolation;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Fixed, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::status::Status;

pub(super) type Dop853 = ExplicitRungeKutta<Ordinary, DormandPrince, f64, Vec<f64>, 8, 12, 16>;
pub(super) type Rk4 = ExplicitRungeKutta<Ordinary, Fixed, f64, Vec<f64>, 4, 4, 4>;

/// Consecutive rejected steps with a failing evaluation before the failure is reported.
const MAX_FAULTY_REJECTIONS: usize = 12;
/// The cause of [`SimulationError::StepSizeCollapse`] when the step size itself collapsed.
const COLLAPSED: &str =
    "the step size collapsed (a stiff or discontinuous input, or tolerances too tight)";
/// Consecutive rejected steps before the step size is declared collapsed.
const MAX_REJECTIONS: usize = 200;

pub(super) struct Driver<'d, 'a, 'm> {
    pub(super) rhs: &'d Rhs<'a, 'm>,
    pub(super) outputs: &'d OutputSchedule,
    pub(super) next_output: usize,
    pub(super) t_end: f64,
    pub(super) progress: Option<&'d mut (dyn FnMut(f64) + 'm)>,
    /// Polled before every step: `true` stops the run with [`SimulationError::Cancelled`].
    pub(super) stop: Option<&'d (dyn Fn() -> bool + 'm)>,
    pub(super) last_progress: f64,
    pub(super) stats: RunStats,
    /// Takes each output row.
    pub(super) sink: &'d mut dyn RowSink,
    /// The row's per-joint, per-motor and per-link values, reused from row to row.
    pub(super) row: RowBuffers,
    pub(super) end_point: EndPointProbe,
    /// Whether the sink reads the rows' dynamics ([`RowSink::needs_dynamics`]): each row then evaluates
    /// it at its state; otherwise the row takes q and q̇ alone.
    pub(super) dynamics: bool,
    /// Each flexible link's peak tip deflection so far, at the accepted steps and the output rows.
    pub(super) peaks: DeflectionPeaks,
    /// Whether the sink reads the end point's position ([`RowSink::needs_end_point_position`]).
    pub(super) end_point_position: bool,
    /// Whether the sink reads the end point's deviation and orientation error against its rigid pose
    /// ([`RowSink::needs_end_point_deviation`]); the position comes with them.
    pub(super) end_point_deviation: bool,
}

/// The parts of an output row that are not slices of the workspace, kept across rows.
#[derive(Default)]
pub(super) struct RowBuffers {
    joint_torques: Vec<f64>,
    motor_currents: Vec<f64>,
    tip_deflections: Vec<[f64; 2]>,
    tip_twists: Vec<f64>,
}

fn integrator_error(e: OdeError<f64, Vec<f64>>) -> SimulationError {
    match e {
        OdeError::StepSize { t, .. } => SimulationError::Integrator {
            message: format!("{COLLAPSED} at t = {t} s"),
        },
        OdeError::MaxSteps { t, .. } => SimulationError::MaxSteps {
            time: t,
            coordinate: None,
            acceleration: 0.0,
        },
        OdeError::Stiffness { t, .. } => SimulationError::Integrator {
            message: format!(
                "the problem is stiff for the explicit integrator near t = {t} s (try a fixed step, or a \
                 smaller Coulomb velocity scale or motor inductance)"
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
    pub(super) fn segment<M>(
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
        let rhs = self.rhs;
        self.segment_of(m, rhs, ta, tb, y, adaptive)
    }

    /// [`Self::segment`] with `m` stepping `ode`, the simulator's equations with another Jacobian (its
    /// evaluations record their faults in the driver's right-hand side).
    pub(super) fn segment_of<M, F>(
        &mut self,
        m: &mut M,
        ode: &F,
        ta: f64,
        tb: f64,
        y: &[f64],
        adaptive: bool,
    ) -> Result<Vec<f64>, SimulationError>
    where
        M: OrdinaryNumericalMethod<f64, Vec<f64>> + Interpolation<f64, Vec<f64>>,
        F: ODE<f64, Vec<f64>>,
    {
        let y0 = y.to_vec();
        // The accepted state, copied for the outputs (one buffer per segment, none per step).
        let mut y_now = y0.clone();
        let init = m.init(ode, ta, tb, &y0);
        if let Some(f) = self.take_fault() {
            return Err(f.error());
        }
        // A start-up failure (the initial step size), named by the start state.
        let init = init.map_err(|e| self.named_failure(e, ta, &y0))?;
        self.stats.evaluations += init.function;
        self.stats.jacobians += init.jacobian;
        let tiny = 10.0 * f64::EPSILON * tb.abs().max(1.0);
        let mut rejections = 0usize;
        let mut faulty = 0usize;
        while tb - m.t() > tiny {
            if self.stop.is_some_and(|stop| stop()) {
                return Err(SimulationError::Cancelled { time: m.t() });
            }
            if m.t() + m.h() > tb {
                m.set_h(tb - m.t());
            }
            let step = m.step(ode);
            let fault = self.take_fault();
            let evals = match step {
                Ok(evals) => evals,
                Err(e) => {
                    return Err(match fault {
                        Some(f) => f.error(),
                        // A step that failed from the accepted state (t, y), named by that state.
                        None => self.named_failure(e, m.t(), m.y()),
                    });
                }
            };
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
                    return Err(self.collapse(COLLAPSED.into(), m.t(), m.y()));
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
                return Err(self.collapse(COLLAPSED.into(), t, m.y()));
            }
            y_now.copy_from_slice(m.y());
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

    /// The integrator's error `e` from the accepted state (t, y), named by that state: a collapsed step
    /// size or a failed implicit step (which some methods report as a bad input) by [`Self::collapse`],
    /// an exhausted step budget by the coordinate with the largest acceleration.
    fn named_failure(&self, e: OdeError<f64, Vec<f64>>, t: f64, y: &[f64]) -> SimulationError {
        match e {
            OdeError::StepSize { .. } => self.collapse(COLLAPSED.into(), t, y),
            e => match integrator_error(e) {
                SimulationError::Integrator { message } => self.collapse(message, t, y),
                SimulationError::MaxSteps { time, .. } => {
                    let named = self.rhs.fastest_coordinate(t, y);
                    // Naming evaluates the dynamics; it leaves no fault for the run.
                    self.take_fault();
                    let (coordinate, acceleration) = match named {
                        Some((c, a)) => (Some(c), a),
                        None => (None, 0.0),
                    };
                    SimulationError::MaxSteps {
                        time,
                        coordinate,
                        acceleration,
                    }
                }
                other => other,
            },
        }
    }

    /// A failed step from the accepted state (t, y) (`cause`: a collapsed step size, an implicit step that
    /// did not converge), named by the state ([`Rhs::step_failure`]).
    fn collapse(&self, cause: String, t: f64, y: &[f64]) -> SimulationError {
        let named = self.rhs.step_failure(t, y, cause.clone());
        // Naming evaluates the dynamics; it leaves no fault for the run.
        self.take_fault();
        named.unwrap_or_else(|| SimulationError::Integrator {
            message: format!("{cause} at t = {t} s"),
        })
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

    /// Notes the tip deflections of the accepted state (t, y) in the peaks, and checks them against the
    /// limit.
    fn check_deflection(&mut self, t: f64, y: &[f64]) -> Result<(), SimulationError> {
        let rhs = self.rhs;
        let plan = &rhs.plan;
        let model = rhs.model;
        let mut s = rhs.scratch.borrow_mut();
        rhs.fill_state(t, y, &mut s).map_err(Fault::error)?;
        for (k, (body, f)) in model.flexible_bodies().enumerate() {
            let o = body.modal_offset;
            let tip = flexlink::tip_deflection(f, &s.q[o..o + f.modal_coordinates()]);
            let length = f.params().length;
            self.peaks.note(k, t, tip, length);
            let Some(ratio) = plan.deflection_limit else {
                continue;
            };
            let deflection = tip[0].hypot(tip[1]);
            let limit = ratio * length;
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
    pub(super) fn emit_until<M>(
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
        while let Some(t_out) = self.outputs.get(self.next_output) {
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

    /// Computes the outputs at time `t`, state `y`, and hands them to the sink.
    fn record(&mut self, t: f64, y: &[f64]) -> Result<(), SimulationError> {
        self.check_state(t, y)?;
        let rhs = self.rhs;
        let model = rhs.model;
        let plan = &rhs.plan;
        let mut guard = rhs.scratch.borrow_mut();
        let s = &mut *guard;
        let b = &mut self.row;
        b.joint_torques.clear();
        b.motor_currents.clear();
        if self.dynamics {
            rhs.evaluate(t, y, s).map_err(Fault::error)?;
            self.stats.output_evaluations += 1;
            b.joint_torques
                .extend(rhs.joints.iter().map(|j| s.drive[j.coordinate]));
            b.motor_currents
                .extend(plan.motors.iter().map(|&j| s.current[j]));
        } else {
            rhs.fill_state(t, y, s).map_err(Fault::error)?;
        }
        b.tip_deflections.clear();
        b.tip_deflections
            .extend(model.flexible_bodies().map(|(body, f)| {
                let o = body.modal_offset;
                flexlink::tip_deflection(f, &s.q[o..o + f.modal_coordinates()])
            }));
        for (k, ((_, f), &tip)) in model.flexible_bodies().zip(&b.tip_deflections).enumerate() {
            self.peaks.note(k, t, tip, f.params().length);
        }
        b.tip_twists.clear();
        b.tip_twists.extend(
            model
                .flexible_bodies()
                .filter(|(_, f)| f.modes_t() > 0)
                .map(|(body, f)| {
                    let o = body.modal_offset;
                    flexlink::tip_twist(f, &s.q[o..o + f.modal_coordinates()])
                }),
        );
        // With the dynamics, the evaluation's Newton-Euler pass left the poses of q in the workspace.
        let (position, deviation, rotation_error) = if self.end_point_deviation {
            let e = if self.dynamics {
                self.end_point.sample_with(model, &s.ws, &s.q)
            } else {
                self.end_point.sample(model, &s.q)
            };
            (
                Some(e.position.into()),
                Some(e.deviation.into()),
                Some(e.rotation_error.into()),
            )
        } else if self.end_point_position {
            let p = if self.dynamics {
                self.end_point.position_with(&s.ws, &s.q)
            } else {
                self.end_point.position(model, &s.q)
            };
            (Some(p.into()), None, None)
        } else {
            (None, None, None)
        };
        let qdd: &[f64] = if self.dynamics { &s.qdd } else { &[] };
        let row = Row {
            t,
            q: &s.q,
            qd: &s.qd,
            qdd,
            joint_torques: &b.joint_torques,
            motor_currents: &b.motor_currents,
            tip_deflections: &b.tip_deflections,
            tip_twists: &b.tip_twists,
            end_point_position: position,
            end_point_deviation: deviation,
            end_point_rotation_error: rotation_error,
            integrals: &y[plan.integrals..],
        };
        self.sink
            .row(&row)
            .map_err(|e| SimulationError::output(t, &e))
    }
}
