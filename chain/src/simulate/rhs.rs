//! The simulator's right-hand side ẏ = f(t, y): the state layout ([`Plan`]), the drives, friction and
//! motor currents, the controller's held outputs, the forward dynamics of the free coordinates, and the
//! integrands; failures are recorded for the driver.

use super::error::{Fault, SimulationError, non_finite};
use super::inputs::{Controller, Drive, Integrand, IntegrandInput, JointSlot};
use super::jacobian::JacobianScratch;
use super::options::SimulationOptions;
use crate::algorithm::mass_matrix::{bias_forces, composite_mass_matrix};
use crate::linalg::{cholesky, cholesky_solve};
use crate::model::ChainModel;
use crate::profile::Profile;
use crate::workspace::ChainWorkspace;
use differential_equations::linalg::Matrix;
use differential_equations::ode::ODE;
use std::cell::RefCell;

/// The layout of the state and what each joint contributes.
pub(super) struct Plan {
    /// Free coordinates (not prescribed), in coordinate order.
    pub(super) free: Vec<usize>,
    /// Per coordinate: its index among the free ones (`None` if prescribed).
    pub(super) free_index: Vec<Option<usize>>,
    /// (slot, coordinate, profile) of each prescribed joint.
    pub(super) prescribed: Vec<(usize, usize, Profile)>,
    /// Voltage-driven slots.
    pub(super) motors: Vec<usize>,
    /// Per slot: the state index of its current (motors with L > 0).
    pub(super) current_state: Vec<Option<usize>>,
    /// Start of the integrals in the state.
    pub(super) integrals: usize,
    /// State length.
    pub(super) len: usize,
    /// ω_c.
    pub(super) coulomb_velocity: f64,
    /// Tip-deflection limit (fraction of the length).
    pub(super) deflection_limit: Option<f64>,
}

impl Plan {
    pub(super) fn new(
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
        Self {
            free,
            free_index,
            prescribed,
            motors,
            current_state,
            integrals: next,
            len: next + integrands,
            coulomb_velocity: o.coulomb_velocity,
            deflection_limit: o.deflection_limit,
        }
    }
}

/// Per-evaluation scratch, allocated once per run.
pub(super) struct Scratch {
    pub(super) ws: ChainWorkspace<f64>,
    pub(super) q: Vec<f64>,
    pub(super) qd: Vec<f64>,
    pub(super) qdd: Vec<f64>,
    pub(super) drive: Vec<f64>,
    pub(super) friction: Vec<f64>,
    /// Per slot: motor current (A).
    pub(super) current: Vec<f64>,
    /// dy/dt of the current states, indexed like the state.
    pub(super) current_rate: Vec<f64>,
    /// Cholesky factor of M_FF (lower, row-major, nf × nf).
    pub(super) chol: Vec<f64>,
    /// Right-hand side / solution of the free rows.
    pub(super) rhs: Vec<f64>,
    /// Integrand values.
    pub(super) values: Vec<f64>,
    /// The state Jacobian's scratch.
    pub(super) jac: JacobianScratch,
}

impl Scratch {
    pub(super) fn new(model: &ChainModel, plan: &Plan, slots: usize) -> Self {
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

pub(super) struct Rhs<'a, 'm> {
    pub(super) model: &'m ChainModel,
    pub(super) joints: &'a [JointSlot],
    pub(super) plan: Plan,
    pub(super) integrands: &'a [Integrand<'m>],
    /// Held controller outputs, per slot.
    pub(super) held: RefCell<Vec<f64>>,
    pub(super) scratch: RefCell<Scratch>,
    pub(super) fault: RefCell<Option<Fault>>,
}

impl<'a, 'm> Rhs<'a, 'm> {
    /// The right-hand side of `plan`, its scratch built once here, controller outputs held at zero.
    pub(super) fn new(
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
    pub(super) fn fill_state(&self, t: f64, y: &[f64], s: &mut Scratch) -> Result<(), Fault> {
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

    /// The error for a step that failed (`cause`) from the accepted state (t, y): M_FF's failure if it is
    /// not positive definite there, otherwise [`SimulationError::StepSizeCollapse`] naming the free
    /// coordinate with the largest acceleration and M_FF's smallest relative Cholesky pivot. `None` if the
    /// state cannot be evaluated.
    pub(super) fn step_failure(&self, t: f64, y: &[f64], cause: String) -> Option<SimulationError> {
        let mut guard = self.scratch.borrow_mut();
        let s = &mut *guard;
        match self.evaluate(t, y, s) {
            Err(Fault::Dynamics(e @ SimulationError::NotPositiveDefinite { .. })) => {
                return Some(e);
            }
            Err(_) => return None,
            Ok(()) => {}
        }
        let free = &self.plan.free;
        let nf = free.len();
        let names = &self.model.coordinate_names;
        let largest =
            |v: &mut dyn Iterator<Item = (usize, f64)>| v.max_by(|a, b| a.1.total_cmp(&b.1));
        let c = fastest(free, &s.qdd)?;
        // The evaluation's factor: l_jj² = d_j.
        let (a, neg_pivot) = largest(&mut (0..nf).map(|a| {
            (
                a,
                -s.chol[a * nf + a].powi(2) / s.ws.mass[(free[a], free[a])],
            )
        }))?;
        Some(SimulationError::StepSizeCollapse {
            time: t,
            cause,
            coordinate: names[c].clone(),
            acceleration: s.qdd[c],
            pivot_coordinate: names[free[a]].clone(),
            pivot: -neg_pivot,
        })
    }

    /// The free coordinate with the largest |q̈| at (t, y), by name, with its acceleration; `None` without
    /// free coordinates or when the dynamics fails there.
    pub(super) fn fastest_coordinate(&self, t: f64, y: &[f64]) -> Option<(String, f64)> {
        let mut guard = self.scratch.borrow_mut();
        let s = &mut *guard;
        self.evaluate(t, y, s).ok()?;
        let c = fastest(&self.plan.free, &s.qdd)?;
        Some((self.model.coordinate_names[c].clone(), s.qdd[c]))
    }

    /// Evaluates the dynamics at (t, y): accelerations, drive and friction forces, currents, integrands.
    pub(super) fn evaluate(&self, t: f64, y: &[f64], s: &mut Scratch) -> Result<(), Fault> {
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
        cholesky(nf, |i, j| m[(free[i], free[j])], chol).map_err(|e| {
            let c = free[e.index];
            Fault::Dynamics(SimulationError::NotPositiveDefinite {
                time: t,
                coordinate: names[c].clone(),
                pivot: e.pivot / m[(c, c)],
            })
        })?;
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
    pub(super) fn sample_controller(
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
    pub(super) fn record_fault(&self, f: Fault) {
        let mut fault = self.fault.borrow_mut();
        if fault.is_none() {
            *fault = Some(f);
        }
    }

    /// The coordinate, joint or integral state `k` belongs to (for messages).
    pub(super) fn state_owner(&self, k: usize) -> String {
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
    pub(super) fn derivative(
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

/// The coordinate among `free` with the largest |q̈|.
fn fastest(free: &[usize], qdd: &[f64]) -> Option<usize> {
    free.iter()
        .copied()
        .max_by(|&a, &b| qdd[a].abs().total_cmp(&qdd[b].abs()))
}
