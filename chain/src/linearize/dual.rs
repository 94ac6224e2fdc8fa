//! The dual pass: the residual's and the outputs' derivatives along the coordinate states by one inverse
//! dynamics on [`Jet`]s per width, on dual workspaces built once per [`Linearization`].
//!
//! [`Linearization`]: super::Linearization

use super::operating_point::{OpValues, OperatingPoint};
use super::plan::Plan;
use super::terms::{add_tip_force, drive_torques, output_value};
use crate::algorithm::inverse_dynamics::rnea;
use crate::autodiff::Jet;
use crate::autodiff::width::{Family, Pass};
use crate::model::{ChainModel, MovingJoint};
use crate::workspace::ChainWorkspace;
use nalgebra::{DMatrix, Vector3};

/// Per-pass dual scratch, built once per [`Linearization`] and width.
pub(super) struct DualScratch<const N: usize> {
    pub(super) ws: ChainWorkspace<Jet<N>>,
    pub(super) q: Vec<Jet<N>>,
    pub(super) qd: Vec<Jet<N>>,
    pub(super) qdd: Vec<Jet<N>>,
    pub(super) tau: Vec<Jet<N>>,
    pub(super) unit: Vec<Jet<N>>,
    pub(super) zeros: Vec<Jet<N>>,
    pub(super) y: Vec<Jet<N>>,
}

impl<const N: usize> DualScratch<N> {
    fn new(model: &ChainModel, outputs: usize) -> Self {
        let nq = model.nq();
        let z = |n| vec![Jet::<N>::from(0.0); n];
        Self {
            ws: ChainWorkspace::new(model),
            q: z(nq),
            qd: z(nq),
            qdd: z(nq),
            tau: z(nq),
            unit: z(nq),
            zeros: z(nq),
            y: z(outputs),
        }
    }
}

/// [`DualScratch`] at each width, for [`ByWidth`].
pub(super) struct DualScratches;

impl Family for DualScratches {
    type At<const N: usize> = DualScratch<N>;
}

/// The dual passes of one linearization: [`dual_pass`] at each width.
pub(super) struct DualPass<'a> {
    pub(super) joints: &'a [MovingJoint],
    pub(super) plan: &'a Plan,
    pub(super) op: &'a OperatingPoint,
    pub(super) values: &'a OpValues,
    pub(super) model: &'a ChainModel,
    pub(super) currents: &'a [f64],
    pub(super) qdd0: &'a [f64],
    pub(super) outputs: usize,
    pub(super) jr: &'a mut DMatrix<f64>,
    pub(super) jy: &'a mut DMatrix<f64>,
    pub(super) y0: &'a mut [f64],
}

impl Pass<DualScratches> for DualPass<'_> {
    fn build<const N: usize>(&mut self) -> DualScratch<N> {
        DualScratch::new(self.model, self.outputs)
    }
    fn run<const N: usize>(&mut self, d: &mut DualScratch<N>, start: usize) {
        dual_pass(
            self.joints,
            self.plan,
            self.op,
            self.values,
            self.model,
            self.currents,
            self.qdd0,
            d,
            start,
            self.jr,
            self.jy,
            self.y0,
        );
    }
}

/// One dual pass over directions `start .. start + N` of (q_s, q̇_s): the columns of ∂ID/∂z − ∂τ/∂z (all
/// coordinate rows) into `jr` and of ∂y/∂z into `jy`; y₀ into `y0`. No allocation.
#[allow(clippy::too_many_arguments)]
fn dual_pass<const N: usize>(
    joints: &[MovingJoint],
    plan: &Plan,
    op: &OperatingPoint,
    values: &OpValues,
    model: &ChainModel,
    currents: &[f64],
    qdd0: &[f64],
    d: &mut DualScratch<N>,
    start: usize,
    jr: &mut DMatrix<f64>,
    jy: &mut DMatrix<f64>,
    y0: &mut [f64],
) {
    let nq = model.nq();
    let ns = plan.states.len();
    let seed = |value: f64, direction: usize| -> Jet<N> {
        if direction >= start && direction < start + N {
            Jet::seeded(value, direction - start)
        } else {
            Jet::from(value)
        }
    };
    for c in 0..nq {
        match plan.state_of[c] {
            Some(s) => {
                d.q[c] = seed(op.q[c], s);
                d.qd[c] = seed(op.qd[c], ns + s);
            }
            None => {
                d.q[c] = Jet::from(op.q[c]);
                d.qd[c] = Jet::from(op.qd[c]);
            }
        }
        d.qdd[c] = Jet::from(qdd0[c]);
    }
    // τ(q, q̇) in duals, without the Coulomb law: its slope (T_c/ω_c)(1 − tanh²) is added in closed form
    // by the caller, which also covers operating points deep in the saturated range.
    drive_torques(joints, None, plan, values, &d.qd, currents, &mut d.tau);
    for (t, &b) in plan.tip_bodies.iter().enumerate() {
        let f0 = values.tip[t];
        if f0 == Vector3::zeros() {
            continue; // no state dependence at zero force (its B column is in f64)
        }
        let f = f0.map(Jet::<N>::from);
        add_tip_force(
            model,
            &mut d.ws,
            &d.q,
            b,
            &f,
            &mut d.unit,
            &d.zeros,
            &mut d.tau,
        );
    }
    rnea(model, &mut d.ws, &d.q, &d.qd, &d.qdd, true);
    let width = 2 * ns;
    let cols = N.min(width - start);
    for c in 0..nq {
        let r = d.ws.tau[c] - d.tau[c];
        for k in 0..cols {
            jr[(c, start + k)] = r.eps[k];
        }
    }
    // Outputs, from the kinematics the inverse dynamics left in the workspace.
    for (o, kind) in plan.outputs.iter().enumerate() {
        d.y[o] = output_value(model, &d.ws, &d.q, &d.qd, kind);
        y0[o] = d.y[o].re;
        for k in 0..cols {
            jy[(o, start + k)] = d.y[o].eps[k];
        }
    }
}
