//! The structured tangent of the simulator's equations for the stiff methods: M_FF(q) from the evaluation,
//! and the constant stiffness and damping that make a many-shape arm stiff.
//!
//! Of the free rows of M(q) q̈ + h(q, q̇) = τ (docs/model.md, equations of motion), the part of h that
//! grows with the number of shapes is linear and constant: the modal stiffness K_w, K_v and damping
//! D_w, D_v of each flexible link (block-diagonal per link and plane, the elastic and damping terms of
//! the modal rows, docs/model.md, modal equations), to which the joints add their viscous friction, the
//! slope (T_c/ω_c)(1 − tanh²(q̇/ω_c)) of the smooth Coulomb law and a motor's back-EMF damping (N k_t)²/R.
//! The tangent blocks
//!
//! M = M_FF(q),  C_t = D + diag(joint slopes),  K_t = K
//!
//! then hold the stiff linear part of the dynamics exactly and leave out the slow nonlinear rest (the
//! configuration dependence of M and h, the Coriolis and centrifugal terms, gravity): no derivative of
//! the dynamics is taken. [`StructuredSource`] hands them to ROS34PW2 ([`ode::rosw`], a W-method, of
//! order 3 with any approximation), [`StructuredOde`] to generalized-α's modified Newton iteration
//! ([`ode::galpha`], through its first-order face: J = [[0, I], [−M⁻¹K_t, −M⁻¹C_t]]).

use super::error::Fault;
use super::rhs::{Plan, Rhs, Scratch};
use crate::linalg::cholesky_solve;
use crate::model::ChainModel;
use differential_equations::linalg::Matrix;
use differential_equations::ode::ODE;
use ode::rosw::{JacobianSource, Refresh, Structure};
use ode::tangent::Tangent;
use std::cell::RefCell;

/// The constant blocks of the structured tangent over the free coordinates, row-major n_F × n_F.
pub(super) struct ModalTangent {
    nf: usize,
    /// K: the flexible links' modal stiffness, zero rows for the joints.
    stiffness: Vec<f64>,
    /// D: the modal damping and the joints' viscous friction.
    damping: Vec<f64>,
}

impl ModalTangent {
    /// The blocks of `model` over the free coordinates of `plan`.
    pub(super) fn new(model: &ChainModel, plan: &Plan) -> Self {
        let nf = plan.free.len();
        let mut stiffness = vec![0.0; nf * nf];
        let mut damping = vec![0.0; nf * nf];
        for body in &model.bodies {
            if let Some(a) = body.coordinate.and_then(|c| plan.free_index[c]) {
                damping[a * nf + a] += body.viscous_friction;
            }
            let Some(f) = &body.flexible else { continue };
            let k = f.constants();
            let o = body.modal_offset;
            let (nw, nv) = (f.modes_w(), f.modes_v());
            let mut fields = vec![
                (o, &k.w.stiffness, f.damping_w().as_slice()),
                (o + nw, &k.v.stiffness, f.damping_v().as_slice()),
            ];
            if let Some(t) = f.twist_constants() {
                fields.push((o + nw + nv, &t.stiffness, f.damping_t()));
            }
            for (start, kk, dd) in fields {
                for i in 0..kk.nrows() {
                    let Some(a) = plan.free_index[start + i] else {
                        continue;
                    };
                    damping[a * nf + a] += dd[i];
                    for j in 0..kk.ncols() {
                        if let Some(b) = plan.free_index[start + j] {
                            stiffness[a * nf + b] = kk[(i, j)];
                        }
                    }
                }
            }
        }
        Self {
            nf,
            stiffness,
            damping,
        }
    }

    /// C_t = D plus the joints' state-dependent slopes at the evaluated q̇ (in `s`), into `c`.
    fn damping_at(&self, rhs: &Rhs<'_, '_>, s: &Scratch, c: &mut [f64]) {
        c.copy_from_slice(&self.damping);
        let plan = &rhs.plan;
        for (slot, joint) in rhs.joints.iter().enumerate() {
            let Some(a) = plan.free_index[joint.coordinate] else {
                continue;
            };
            let d = &mut c[a * self.nf + a];
            if let Some(f) = &joint.coulomb {
                *d += f.damping(s.qd[joint.coordinate], plan.coulomb_velocity);
            }
            if let (super::inputs::Drive::Voltage(_), Some(m), None) =
                (&joint.drive, joint.motor, plan.current_state[slot])
            {
                *d += m.back_emf_damping();
            }
        }
    }

    /// Evaluates the dynamics at (t, y) and writes M = M_FF, C_t, K_t into `tangent`.
    fn write(
        &self,
        rhs: &Rhs<'_, '_>,
        t: f64,
        y: &[f64],
        s: &mut Scratch,
        tangent: &mut Tangent,
    ) -> Result<(), Fault> {
        rhs.evaluate(t, y, s)?;
        let (m, c, k) = tangent.blocks_mut();
        let free = &rhs.plan.free;
        let mass = &s.ws.mass;
        for (a, &fa) in free.iter().enumerate() {
            for (b, &fb) in free.iter().enumerate() {
                m[a * self.nf + b] = mass[(fa, fb)];
            }
        }
        k.copy_from_slice(&self.stiffness);
        self.damping_at(rhs, s, c);
        Ok(())
    }
}

/// ROS34PW2's Jacobian source: the structured tangent in second-order form over (q_F, q̇_F), the motor
/// currents and integrals treated explicitly.
pub(super) struct StructuredSource<'d, 'a, 'm> {
    pub(super) rhs: &'d Rhs<'a, 'm>,
    pub(super) modal: &'d ModalTangent,
}

impl JacobianSource for StructuredSource<'_, '_, '_> {
    fn structure(&self) -> Structure {
        Structure::SecondOrder {
            positions: self.modal.nf,
        }
    }

    /// The blocks at (t, y); a failing evaluation is recorded for the driver and poisons the blocks
    /// with NaN, so that the attempt is rejected.
    fn refresh<F: ODE<f64, Vec<f64>> + ?Sized>(
        &mut self,
        _ode: &F,
        t: f64,
        y: &Vec<f64>,
        _dy: &[f64],
        out: Refresh<'_>,
    ) {
        let Refresh::SecondOrder(tangent) = out else {
            return;
        };
        let mut s = self.rhs.scratch.borrow_mut();
        if let Err(f) = self.modal.write(self.rhs, t, y, &mut s, tangent) {
            self.rhs.record_fault(f);
            tangent.blocks_mut().0.fill(f64::NAN);
        }
    }

    fn evaluations(&self, _n: usize) -> usize {
        1
    }
}

/// The simulator's equations with the structured Jacobian J = [[0, I], [−M⁻¹K_t, −M⁻¹C_t]] in place of
/// the exact one, for generalized-α's first-order face (state (q_F, q̇_F) only).
pub(super) struct StructuredOde<'d, 'a, 'm> {
    rhs: &'d Rhs<'a, 'm>,
    modal: &'d ModalTangent,
    /// C_t, row-major n_F × n_F.
    damping: RefCell<Vec<f64>>,
}

impl<'d, 'a, 'm> StructuredOde<'d, 'a, 'm> {
    pub(super) fn new(rhs: &'d Rhs<'a, 'm>, modal: &'d ModalTangent) -> Self {
        Self {
            rhs,
            modal,
            damping: RefCell::new(vec![0.0; modal.nf * modal.nf]),
        }
    }

    fn structured_jacobian(
        &self,
        t: f64,
        y: &[f64],
        s: &mut Scratch,
        j: &mut Matrix<f64>,
    ) -> Result<(), Fault> {
        self.rhs.evaluate(t, y, s)?;
        let nf = self.modal.nf;
        let mut c = self.damping.borrow_mut();
        self.modal.damping_at(self.rhs, s, &mut c);
        j.fill(0.0);
        for a in 0..nf {
            j[(a, nf + a)] = 1.0;
        }
        let Scratch { chol, rhs, .. } = s;
        for d in 0..2 * nf {
            let (block, col) = if d < nf {
                (&self.modal.stiffness, d)
            } else {
                (&*c, d - nf)
            };
            for (a, r) in rhs.iter_mut().enumerate() {
                *r = -block[a * nf + col];
            }
            cholesky_solve(chol, nf, rhs);
            for (b, v) in rhs.iter().enumerate() {
                j[(nf + b, d)] = *v;
            }
        }
        Ok(())
    }
}

impl ODE<f64, Vec<f64>> for StructuredOde<'_, '_, '_> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.rhs.diff(t, y, dydt);
    }

    fn jacobian(&self, t: f64, y: &Vec<f64>, j: &mut Matrix<f64>) {
        let mut s = self.rhs.scratch.borrow_mut();
        if let Err(f) = self.structured_jacobian(t, y, &mut s, j) {
            self.rhs.record_fault(f);
            j.fill(f64::NAN);
        }
    }
}
