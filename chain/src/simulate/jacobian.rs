//! The exact state Jacobian ∂f/∂y of the simulator's right-hand side, and [`StateFunction`], its public
//! face for stability analysis and other integrators.

use super::error::{Fault, SimulationError, non_finite};
use super::inputs::Drive;
use super::rhs::{Plan, Rhs, Scratch};
use crate::algorithm::inverse_dynamics::inverse_dynamics;
use crate::autodiff::Jet;
use crate::autodiff::width::{ByWidth, Pass};
use crate::autodiff::{JetPass, JetPasses};
use crate::linalg::cholesky_solve;
use crate::model::ChainModel;
use nalgebra::DMatrix;
use std::fmt;
use std::ops::IndexMut;

/// The state equations ẏ = f(t, y) of a [`Simulation`](super::Simulation) set-up and their exact Jacobian ∂f/∂y, for the
/// stability analysis of a run (the eigenvalues of J along it) or another integrator. Built by
/// [`Simulation::state_function`](super::Simulation::state_function); its scratch is built once, and [`StateFunction::derivative`] and
/// [`StateFunction::jacobian`] perform no heap allocation.
///
/// The state is y = [q_F, q̇_F, i, ∫g]: the free coordinates (all but the prescribed joints', in coordinate
/// order; rad, m), their rates, the currents of the voltage-driven motors with inductance (A, in joint
/// order) and the integrals of [`Simulation::integrand`](super::Simulation::integrand); [`StateFunction::state_names`] names them. A
/// controller's outputs are zero here (in a run they are constants held over each sample interval, so they
/// do not enter ∂f/∂y).
///
/// ```
/// use chain::{ChainModel, Drive, Profile, Simulation, SimulationOptions};
/// let robot = chain::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper_rig_roll15.urdf"))?;
/// let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
/// let mut sim = Simulation::new(&model);
/// sim.drive("motor", Drive::Prescribed(Profile::spin_up(1.0, 2.0)?))?;
/// let f = sim.state_function(&SimulationOptions::new(1.0))?;
/// let n = f.state_names().len(); // the beam's four modal coordinates and their rates
/// assert_eq!(n, 8);
/// let mut j = nalgebra::DMatrix::zeros(n, n);
/// f.jacobian(0.5, &vec![0.0; n], &mut j)?;
/// assert_eq!(j[(0, 4)], 1.0); // d(q_F)/dt = q̇_F
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct StateFunction<'a, 'm> {
    pub(super) rhs: Rhs<'a, 'm>,
}

impl fmt::Debug for StateFunction<'_, '_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StateFunction")
            .field("robot", &self.rhs.model.name)
            .field("states", &self.rhs.plan.len)
            .finish_non_exhaustive()
    }
}

impl StateFunction<'_, '_> {
    /// The states' names, in order: `q:<coordinate>`, `qd:<coordinate>`, `i:<joint>`, `integral:<k>`.
    pub fn state_names(&self) -> Vec<String> {
        let plan = &self.rhs.plan;
        let nf = plan.free.len();
        (0..plan.len)
            .map(|k| {
                let prefix = if k < nf {
                    "q:"
                } else if k < 2 * nf {
                    "qd:"
                } else if k < plan.integrals {
                    "i:"
                } else {
                    return format!("integral:{}", k - plan.integrals);
                };
                format!("{prefix}{}", self.rhs.state_owner(k))
            })
            .collect()
    }

    fn check_len(&self, what: &'static str, given: usize) -> Result<(), SimulationError> {
        let expected = self.rhs.plan.len;
        if given == expected {
            Ok(())
        } else {
            Err(SimulationError::StateDimension {
                what,
                expected,
                given,
            })
        }
    }

    /// f(t, y) into `dydt` (t in s).
    ///
    /// # Errors
    /// [`SimulationError::StateDimension`] for slices of the wrong length; the evaluation's errors
    /// ([`SimulationError::NonFinite`], [`SimulationError::NotPositiveDefinite`]).
    pub fn derivative(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), SimulationError> {
        self.check_len("y", y.len())?;
        self.check_len("dydt", dydt.len())?;
        let mut s = self.rhs.scratch.borrow_mut();
        self.rhs
            .derivative(t, y, &mut s, dydt)
            .map_err(Fault::error)
    }

    /// The Jacobian ∂f/∂y at (t, y) into `j` (n × n): exact (dual numbers and closed forms) except the
    /// integrals' rows, which are central differences of the integrands (the simulator's integrators use
    /// the same J).
    ///
    /// # Errors
    /// As [`StateFunction::derivative`]; [`SimulationError::NonFinite`] (`state Jacobian`) for a
    /// non-finite entry.
    pub fn jacobian(&self, t: f64, y: &[f64], j: &mut DMatrix<f64>) -> Result<(), SimulationError> {
        self.check_len("y", y.len())?;
        self.check_len("Jacobian rows", j.nrows())?;
        self.check_len("Jacobian columns", j.ncols())?;
        let mut s = self.rhs.scratch.borrow_mut();
        self.rhs
            .state_jacobian(t, y, &mut s, j)
            .map_err(Fault::error)
    }
}

/// Scratch of the state Jacobian: the jet passes of each width, built once per run.
pub(super) struct JacobianScratch {
    pub(super) passes: ByWidth<JetPasses>,
    /// ∂ID_F/∂(q_F, q̇_F), column-major (n_F × 2n_F).
    pub(super) id_x: Vec<f64>,
    /// ∂(τ_drive + friction)_c/∂q̇_c of each free coordinate (the drives' only dependence on (q_F, q̇_F)).
    pub(super) drive_qd: Vec<f64>,
    /// A perturbed state and the integrands at y + h e_k (central differences of the integral rows).
    pub(super) y: Vec<f64>,
    pub(super) values: Vec<f64>,
}

impl JacobianScratch {
    pub(super) fn new(model: &ChainModel, plan: &Plan) -> Self {
        let nf = plan.free.len();
        let mut s = Self {
            passes: ByWidth::default(),
            id_x: vec![0.0; 2 * nf * nf],
            drive_qd: vec![0.0; nf],
            y: vec![0.0; plan.len],
            values: vec![0.0; plan.len - plan.integrals],
        };
        let mut pass = StateDerivatives {
            model,
            plan,
            state: (&[], &[], &[]),
            id_x: &mut [],
        };
        s.passes.prepare(2 * nf, &mut pass);
        s
    }
}

/// The jet passes of ∂ID_F/∂(q_F, q̇_F) at the state `state` = (q, q̇, q̈), into `id_x`.
struct StateDerivatives<'a> {
    model: &'a ChainModel,
    plan: &'a Plan,
    state: (&'a [f64], &'a [f64], &'a [f64]),
    id_x: &'a mut [f64],
}

impl Pass<JetPasses> for StateDerivatives<'_> {
    fn build<const N: usize>(&mut self) -> JetPass<N> {
        JetPass::new(self.model)
    }
    fn run<const N: usize>(&mut self, d: &mut JetPass<N>, start: usize) {
        inverse_dynamics_state_derivatives(self.model, self.plan, d, self.state, start, self.id_x);
    }
}

/// One jet pass of the inverse dynamics ID(q, q̇, q̈) = M q̈ + h ([`inverse_dynamics`]) at the full q̈ held
/// fixed, seeded along the directions `start .. start + N` of x = (q_F, q̇_F) (direction a < n_F is q_F[a],
/// n_F + a is q̇_F[a]): the columns of ∂ID_F/∂x into `id_x` (column-major, n_F rows). No allocation.
fn inverse_dynamics_state_derivatives<const N: usize>(
    model: &ChainModel,
    plan: &Plan,
    d: &mut JetPass<N>,
    (q, qd, qdd): (&[f64], &[f64], &[f64]),
    start: usize,
    id_x: &mut [f64],
) {
    let nf = plan.free.len();
    let seed = |value: f64, direction: usize| -> Jet<N> {
        if (start..start + N).contains(&direction) {
            Jet::seeded(value, direction - start)
        } else {
            Jet::from(value)
        }
    };
    for c in 0..model.nq() {
        match plan.free_index[c] {
            Some(a) => {
                d.q[c] = seed(q[c], a);
                d.qd[c] = seed(qd[c], nf + a);
            }
            None => {
                d.q[c] = Jet::from(q[c]);
                d.qd[c] = Jet::from(qd[c]);
            }
        }
        d.qdd[c] = Jet::from(qdd[c]);
    }
    let tau = inverse_dynamics(model, &mut d.ws, &d.q, &d.qd, &d.qdd);
    let cols = N.min(2 * nf - start);
    for (a, &c) in plan.free.iter().enumerate() {
        for k in 0..cols {
            id_x[(start + k) * nf + a] = tau[c].eps[k];
        }
    }
}

impl Rhs<'_, '_> {
    /// The state Jacobian J = ∂f/∂y at (t, y) into `j` (n × n, every entry written). No allocation.
    ///
    /// * ∂q̇_F/∂y: the identity on the q̇_F columns.
    /// * ∂q̈_F/∂y: with R(x) = ID(q, q̇, q̈) − τ_drive − friction (ID = M q̈ + h, [`inverse_dynamics`],
    ///   at the current full q̈ held fixed; x = (q_F, q̇_F), prescribed joints exact in time) the free rows
    ///   R_F vanish along every solution, so M_FF ∂q̈_F/∂x = ∂(τ_drive + friction)_F/∂x − ∂ID_F/∂x (the
    ///   identity ∂FD = −M⁻¹∂ID of Carpentier & Mansard, RSS 2018, with the drives added),
    ///   solved with the evaluation's Cholesky factor of M_FF. ∂ID_F/∂x by one jet pass over the 2·n_F
    ///   directions (passes of 32 beyond that); the drives' part in closed form: the Coulomb law
    ///   −T_c·tanh(q̇/ω_c) has slope −(T_c/ω_c)(1 − tanh²); a motor without a current state,
    ///   T = N k_t (u − k_t N q̇)/R, has slope −(N k_t)²/R; with one, T = N k_t i gives the current
    ///   column M_FF⁻¹ e N k_t. Torque signals and controller outputs do not depend on the state.
    /// * di/dt = (u − R i − k_t N q̇)/L: −R/L on i, −k_t N/L on q̇.
    /// * Integrals (user integrands): a central difference per column of (q_F, q̇_F, i), step
    ///   ε^(1/3)·max(|y_k|, 1) (error ≈ 1e-10 relative; a forward difference's O(√ε·g''/g') reached 1e-5 on
    ///   an integrand q̈², `tests/simulate_jacobian.rs`), only if there are integrands: 2·(2n_F + n_i)
    ///   evaluations; the integrands do not see the integrals, whose columns are zero.
    pub(super) fn state_jacobian<J: IndexMut<(usize, usize), Output = f64>>(
        &self,
        t: f64,
        y: &[f64],
        s: &mut Scratch,
        j: &mut J,
    ) -> Result<(), Fault> {
        self.evaluate(t, y, s)?;
        let model = self.model;
        let plan = &self.plan;
        let nf = plan.free.len();
        let n = plan.len;
        for r in 0..n {
            for c in 0..n {
                j[(r, c)] = 0.0;
            }
        }
        for a in 0..nf {
            j[(a, nf + a)] = 1.0;
        }
        let Scratch {
            q,
            qd,
            qdd,
            chol,
            rhs,
            jac,
            ..
        } = s;
        // ∂ID_F/∂x, in passes of the narrowest jet that holds the remaining directions.
        let mut pass = StateDerivatives {
            model,
            plan,
            state: (q, qd, qdd),
            id_x: &mut jac.id_x,
        };
        jac.passes.run(2 * nf, &mut pass);
        // The drives' and friction's slopes on q̇_F, the current rows and the current columns.
        jac.drive_qd.fill(0.0);
        let omega_c = plan.coulomb_velocity;
        for (slot, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            let Some(a) = plan.free_index[c] else {
                continue; // prescribed: no state
            };
            if let Some(f) = &joint.coulomb {
                jac.drive_qd[a] -= f.damping(qd[c], omega_c);
            }
            let (Drive::Voltage(_), Some(m)) = (&joint.drive, joint.motor) else {
                continue;
            };
            match plan.current_state[slot] {
                Some(k) => {
                    j[(k, k)] = m.current_rate_per_current();
                    j[(k, nf + a)] = m.current_rate_per_rate();
                    rhs.fill(0.0);
                    rhs[a] = m.gain();
                    cholesky_solve(chol, nf, rhs);
                    for (b, v) in rhs.iter().enumerate() {
                        j[(nf + b, k)] = *v;
                    }
                }
                None => jac.drive_qd[a] -= m.back_emf_damping(),
            }
        }
        // ∂q̈_F/∂x = M_FF⁻¹ (∂(τ_drive + friction)_F/∂x − ∂ID_F/∂x), column by column.
        for d in 0..2 * nf {
            for (r, v) in rhs.iter_mut().zip(&jac.id_x[d * nf..(d + 1) * nf]) {
                *r = -v;
            }
            if d >= nf {
                rhs[d - nf] += jac.drive_qd[d - nf];
            }
            cholesky_solve(chol, nf, rhs);
            for (b, v) in rhs.iter().enumerate() {
                j[(nf + b, d)] = *v;
            }
        }
        // The integral rows by central differences (user closures), only if there are integrands.
        let o = plan.integrals;
        if n > o {
            let mut yp = std::mem::take(&mut s.jac.y);
            let mut g_plus = std::mem::take(&mut s.jac.values);
            yp.copy_from_slice(y);
            let mut result = Ok(());
            for col in 0..o {
                let h = f64::EPSILON.cbrt() * y[col].abs().max(1.0);
                yp[col] = y[col] + h;
                result = self.evaluate(t, &yp, s);
                if result.is_ok() {
                    g_plus.copy_from_slice(&s.values);
                    yp[col] = y[col] - h;
                    result = self.evaluate(t, &yp, s);
                }
                yp[col] = y[col];
                if result.is_err() {
                    break;
                }
                for (k, (gm, gp)) in s.values.iter().zip(&g_plus).enumerate() {
                    j[(o + k, col)] = (gp - gm) / (2.0 * h);
                }
            }
            s.jac.y = yp;
            s.jac.values = g_plus;
            result?;
        }
        for r in 0..n {
            for c in 0..n {
                if !j[(r, c)].is_finite() {
                    return Err(Fault::Dynamics(non_finite(
                        t,
                        &self.state_owner(r),
                        "state Jacobian",
                    )));
                }
            }
        }
        Ok(())
    }
}
