//! The stages of one linearization: the operating accelerations in `f64`, the state Jacobians (dual pass
//! or the analytical rigid path), the input and current terms in closed form, and the assembly of A, B, C
//! and the second-order form.

use super::channels::{Input, JointDrive, Output};
use super::dual::DualPass;
use super::error::{LinearizeError, NonFiniteQuantity};
use super::linearization::{Linearization, Names};
use super::operating_point::{OpValues, OperatingPoint};
use super::plan::{InputKind, Plan, state_name};
use super::rigid;
use super::system::{LinearSystem, SecondOrderForm};
use super::terms::{add_tip_force, drive_torques};
use crate::algorithm::inverse_dynamics::rnea;
use crate::algorithm::mass_matrix::composite_mass_matrix;
use crate::linalg::{cholesky, cholesky_solve, cholesky_solve_rows};
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;
use nalgebra::{DMatrix, Vector3};

/// The `f64` scratch.
pub(super) struct Scratch {
    pub(super) ws: ChainWorkspace<f64>,
    pub(super) unit: Vec<f64>,
    pub(super) zeros: Vec<f64>,
    pub(super) tau: Vec<f64>,
}

/// The sizes of one linearization.
#[derive(Debug, Clone, Copy)]
struct Dims {
    /// Coordinates.
    nq: usize,
    /// Coordinate states s.
    ns: usize,
    /// Free coordinates (the dynamic rows).
    nf: usize,
    /// Current states.
    ni: usize,
    /// States, 2 n_s + n_i.
    nx: usize,
    /// Inputs.
    nu: usize,
    /// Outputs.
    ny: usize,
}

/// What one linearization is about: the model (with the operating gravity), the plan, the operating point
/// with its drive values and currents, and the sizes.
struct Problem<'a> {
    model: &'a ChainModel,
    plan: &'a Plan,
    op: &'a OperatingPoint,
    values: &'a OpValues,
    currents: &'a [f64],
    dims: Dims,
}

/// The operating point in `f64`: M(q₀), the Cholesky factor of M_FF (row-major) and q̈₀.
struct Operating {
    mass: DMatrix<f64>,
    chol: Vec<f64>,
    qdd: Vec<f64>,
}

/// The state Jacobians: ∂R/∂(q_s, q̇_s) of every coordinate row, ∂y/∂(q_s, q̇_s), and y₀.
struct StateJacobians {
    jr: DMatrix<f64>,
    jy: DMatrix<f64>,
    y0: Vec<f64>,
}

/// The first-order form: A, B and ẋ₀ = f(x₀, u₀).
struct FirstOrder {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    xdot0: Vec<f64>,
}

/// The closed-form terms of the inputs and currents.
struct InputTerms {
    /// ∂R_F/∂u.
    ru: DMatrix<f64>,
    /// ∂(di/dt)/∂u.
    bi: DMatrix<f64>,
    /// The rows q̈_P = u of prescribed accelerations.
    qdd_p_input: DMatrix<f64>,
    /// (input, state) of each prescribed acceleration input.
    mass_cols_p: Vec<(usize, usize)>,
    /// ∂R_F/∂i.
    r_i: DMatrix<f64>,
}

impl Linearization<'_> {
    /// Linearizes `model` (the set-up's model with the operating gravity) about `op` with `plan`.
    pub(super) fn linearize_with(
        &mut self,
        model: &ChainModel,
        plan: &Plan,
        op: &OperatingPoint,
        values: &OpValues,
        currents: &[f64],
        sc: &mut Scratch,
    ) -> Result<LinearSystem, LinearizeError> {
        let ns = plan.states.len();
        let ni = plan.currents.len();
        let p = Problem {
            model,
            plan,
            op,
            values,
            currents,
            dims: Dims {
                nq: model.nq(),
                ns,
                nf: plan.free.len(),
                ni,
                nx: 2 * ns + ni,
                nu: plan.inputs.len(),
                ny: plan.outputs.len(),
            },
        };
        let operating = self.operating_accelerations(&p, sc)?;
        let jacobians = self.state_jacobians(&p, &operating.qdd, &sc.ws)?;
        let terms = self.input_terms(&p, &operating.mass, sc);
        let Dims { ns, nf, .. } = p.dims;
        let jr_f = DMatrix::from_fn(nf, 2 * ns, |i, j| jacobians.jr[(plan.free[i], j)]);
        let first = self.first_order(&p, &operating, &jr_f, &terms)?;
        let second = second_order_form(&p, &operating.mass, &jr_f, &terms);
        Ok(self.system(&p, first, jacobians, second))
    }

    /// Stage 1, in `f64`: τ₀, M(q₀), h(q₀, q̇₀) and the operating accelerations q̈_F0.
    fn operating_accelerations(
        &self,
        p: &Problem,
        sc: &mut Scratch,
    ) -> Result<Operating, LinearizeError> {
        let Problem {
            model,
            plan,
            op,
            values,
            ..
        } = *p;
        let Dims { nq, nf, .. } = p.dims;
        let names = &model.coordinate_names;
        let mut qdd0 = vec![0.0; nq];
        for (s, j) in self.joints.iter().enumerate() {
            if plan.drives[s] == JointDrive::Prescribed {
                qdd0[j.coordinate] = values.acceleration[s];
            }
        }
        drive_torques(
            self.joints,
            self.coulomb_velocity,
            plan,
            values,
            &op.qd,
            p.currents,
            &mut sc.tau,
        );
        for (t, &b) in plan.tip_bodies.iter().enumerate() {
            let f = values.tip[t];
            if f != Vector3::zeros() {
                add_tip_force(
                    model,
                    &mut sc.ws,
                    &op.q,
                    b,
                    &f,
                    &mut sc.unit,
                    &sc.zeros,
                    &mut sc.tau,
                );
            }
        }
        // r = τ − ID(q, q̇, q̈ with q̈_F = 0); M by the composite-inertia recursion on that pass's poses, which
        // stay in the workspace for the analytical rigid derivatives (one kinematics pass in all).
        rnea(model, &mut sc.ws, &op.q, &op.qd, &qdd0, true);
        composite_mass_matrix(model, &mut sc.ws, &op.q);
        let m = sc.ws.mass.clone();
        let mut r = vec![0.0; nf];
        for (a, &c) in plan.free.iter().enumerate() {
            r[a] = sc.tau[c] - sc.ws.tau[c];
            if !r[a].is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: names[c].clone(),
                    quantity: NonFiniteQuantity::GeneralisedForce,
                });
            }
        }
        let mut chol = vec![0.0; nf * nf];
        cholesky(nf, |i, j| m[(plan.free[i], plan.free[j])], &mut chol).map_err(|e| {
            LinearizeError::NotPositiveDefinite {
                state: format!("qd:{}", names[plan.free[e.index]]),
                pivot: e.pivot,
            }
        })?;
        let mut acc_f = r;
        cholesky_solve(&chol, nf, &mut acc_f);
        for (a, &c) in plan.free.iter().enumerate() {
            qdd0[c] = acc_f[a];
        }
        Ok(Operating {
            mass: m,
            chol,
            qdd: qdd0,
        })
    }

    /// Stage 2: ∂R/∂(q_s, q̇_s) and ∂y/∂(q_s, q̇_s) by the dual passes (or the analytical derivatives of
    /// an all-rigid model at the operating poses in `poses`), the Coulomb law's slope in closed form, and
    /// y₀.
    fn state_jacobians(
        &mut self,
        p: &Problem,
        qdd0: &[f64],
        poses: &ChainWorkspace<f64>,
    ) -> Result<StateJacobians, LinearizeError> {
        let Problem {
            model, plan, op, ..
        } = *p;
        let Dims { nq, ns, ny, .. } = p.dims;
        let width = 2 * ns;
        let mut jr = DMatrix::<f64>::zeros(nq, width); // rows: every coordinate of R (free used)
        let mut jy = DMatrix::<f64>::zeros(ny, width);
        let mut y0 = vec![0.0; ny];
        // All-rigid models: the analytical derivatives instead of the dual passes.
        let analytical = self.analytical
            && rigid::state_jacobians(
                &mut self.rigid,
                self.joints,
                plan,
                poses,
                &op.q,
                &op.qd,
                model,
                qdd0,
                &mut jr,
                &mut jy,
                &mut y0,
            );
        // At least one pass (it also evaluates the outputs), unless the analytical path did it all.
        if !analytical {
            let mut pass = DualPass {
                joints: self.joints,
                plan,
                op,
                values: p.values,
                model,
                currents: p.currents,
                qdd0,
                outputs: ny,
                jr: &mut jr,
                jy: &mut jy,
                y0: &mut y0,
            };
            self.duals.run(width.max(1), &mut pass);
        }
        // The smooth Coulomb law's slope: ∂R/∂q̇ = +(T_c/ω_c)(1 − tanh²(q̇/ω_c)).
        if let Some(w) = self.coulomb_velocity {
            for j in self.joints {
                if let (Some(f), Some(s)) = (&j.coulomb, plan.state_of[j.coordinate]) {
                    jr[(j.coordinate, ns + s)] += f.damping(op.qd[j.coordinate], w);
                }
            }
        }
        for (k, v) in y0.iter().enumerate() {
            if !v.is_finite() {
                return Err(LinearizeError::NonFinite {
                    name: self.outputs[k].name(),
                    quantity: NonFiniteQuantity::Output,
                });
            }
        }
        Ok(StateJacobians { jr, jy, y0 })
    }

    /// Stage 3, closed forms in `f64`: ∂R_F/∂u, ∂R_F/∂i and the motor rows.
    fn input_terms(&self, p: &Problem, m: &DMatrix<f64>, sc: &mut Scratch) -> InputTerms {
        let Problem {
            model, plan, op, ..
        } = *p;
        let Dims { ns, nf, ni, nu, .. } = p.dims;
        let mut ru = DMatrix::<f64>::zeros(nf, nu); // ∂R_F/∂u
        let mut bi = DMatrix::<f64>::zeros(ni, nu); // ∂(di/dt)/∂u
        let mut qdd_p_input = DMatrix::<f64>::zeros(ns, nu); // q̈_P = u rows
        let mut mass_cols_p: Vec<(usize, usize)> = Vec::new(); // (input, state) of prescribed inputs
        for (k, inp) in plan.inputs.iter().enumerate() {
            match inp {
                InputKind::Torque { coordinate } => {
                    if let Some(a) = plan.free.iter().position(|c| c == coordinate) {
                        ru[(a, k)] = -1.0;
                    }
                }
                InputKind::Voltage { slot, motor: mo } => {
                    let j = &self.joints[*slot];
                    match plan.current_of[*slot] {
                        Some(ci) => bi[(ci, k)] = mo.current_rate_per_voltage(),
                        None => {
                            if let Some(a) = plan.free.iter().position(|c| *c == j.coordinate) {
                                ru[(a, k)] = -mo.voltage_gain();
                            }
                        }
                    }
                }
                InputKind::TipForce { body, axis } => {
                    let mut f = Vector3::zeros();
                    f[*axis] = 1.0;
                    sc.tau.iter_mut().for_each(|t| *t = 0.0);
                    add_tip_force(
                        model,
                        &mut sc.ws,
                        &op.q,
                        *body,
                        &f,
                        &mut sc.unit,
                        &sc.zeros,
                        &mut sc.tau,
                    );
                    for (a, &c) in plan.free.iter().enumerate() {
                        ru[(a, k)] = -sc.tau[c];
                    }
                }
                InputKind::Base { axis } => {
                    // ID is affine in the gravity: ∂ID/∂g_k = ID(g = e_k) − ID(g = 0) at (q₀, 0, 0), and
                    // g_eff = g − a, so ∂R/∂a_k = −∂ID/∂g_k.
                    let mut mk = model.clone();
                    mk.gravity = Vector3::zeros();
                    mk.gravity[*axis] = 1.0;
                    rnea(&mk, &mut sc.ws, &op.q, &sc.zeros, &sc.zeros, false);
                    let without: Vec<f64> = sc.ws.tau.iter().copied().collect();
                    rnea(&mk, &mut sc.ws, &op.q, &sc.zeros, &sc.zeros, true);
                    for (a, &c) in plan.free.iter().enumerate() {
                        ru[(a, k)] = -(sc.ws.tau[c] - without[c]);
                    }
                }
                // with their states, below
                InputKind::Prescribed { .. } => {}
            }
        }
        for p in &plan.prescribed_inputs {
            for (a, &c) in plan.free.iter().enumerate() {
                ru[(a, p.input)] = m[(c, p.coordinate)];
            }
            qdd_p_input[(p.state, p.input)] = 1.0;
            mass_cols_p.push((p.input, p.state));
        }
        // ∂R_F/∂i = −N k_t on the motor's row.
        let mut r_i = DMatrix::<f64>::zeros(nf, ni);
        for (ci, (&s, mo)) in plan.currents.iter().zip(&plan.current_motors).enumerate() {
            let j = &self.joints[s];
            if let Some(a) = plan.free.iter().position(|c| *c == j.coordinate) {
                r_i[(a, ci)] = -mo.gain();
            }
        }
        InputTerms {
            ru,
            bi,
            qdd_p_input,
            mass_cols_p,
            r_i,
        }
    }

    /// Stage 4: A, B and ẋ₀ from the free rows' Jacobians `jr_f` = ∂R_F/∂(q_s, q̇_s) and the input terms,
    /// by the implicit-function theorem (∂q̈_F/∂z = −M_FF⁻¹ ∂R_F/∂z), and the motor rows.
    fn first_order(
        &self,
        p: &Problem,
        operating: &Operating,
        jr_f: &DMatrix<f64>,
        terms: &InputTerms,
    ) -> Result<FirstOrder, LinearizeError> {
        let Problem { plan, op, .. } = *p;
        let Dims { ns, ni, nx, nu, .. } = p.dims;
        let chol = &operating.chol;
        let acc_x = chol_solve_negated(chol, jr_f); // ∂q̈_F/∂(q_s, q̇_s)
        let acc_i = chol_solve_negated(chol, &terms.r_i);
        let acc_u = chol_solve_negated(chol, &terms.ru);
        let mut a = DMatrix::<f64>::zeros(nx, nx);
        let mut b = DMatrix::<f64>::zeros(nx, nu);
        for k in 0..ns {
            a[(k, ns + k)] = 1.0;
        }
        for (fa, &st) in plan.free_states.iter().enumerate() {
            let row = ns + st;
            for j in 0..2 * ns {
                a[(row, j)] = acc_x[(fa, j)];
            }
            for ci in 0..ni {
                a[(row, 2 * ns + ci)] = acc_i[(fa, ci)];
            }
            for k in 0..nu {
                b[(row, k)] = acc_u[(fa, k)];
            }
        }
        for s in 0..ns {
            for k in 0..nu {
                if terms.qdd_p_input[(s, k)] != 0.0 {
                    b[(ns + s, k)] = terms.qdd_p_input[(s, k)];
                }
            }
        }
        let mut xdot0 = vec![0.0; nx];
        for (k, &c) in plan.states.iter().enumerate() {
            xdot0[k] = op.qd[c];
            xdot0[ns + k] = operating.qdd[c];
        }
        for (ci, (&s, mo)) in plan.currents.iter().zip(&plan.current_motors).enumerate() {
            let j = &self.joints[s];
            let row = 2 * ns + ci;
            a[(row, row)] = mo.current_rate_per_current();
            if let Some(st) = plan.state_of[j.coordinate] {
                a[(row, ns + st)] = mo.current_rate_per_rate();
            }
            for k in 0..nu {
                b[(row, k)] = terms.bi[(ci, k)];
            }
            let u = op.input(&Input::Voltage(j.name.clone()));
            xdot0[row] = mo.current_rate(u, p.currents[ci], op.qd[j.coordinate]);
        }
        if let Some(k) = a.iter().position(|v| !v.is_finite()) {
            return Err(LinearizeError::NonFinite {
                name: state_name(&p.model.coordinate_names, plan, self.joints, k % nx),
                quantity: NonFiniteQuantity::JacobianEntry,
            });
        }
        Ok(FirstOrder { a, b, xdot0 })
    }

    /// The result: A, B, C = ∂y/∂x (D = 0) with the names (cached while the states and currents stay the
    /// same), x₀, u₀, y₀, ẋ₀ and the second-order form.
    fn system(
        &mut self,
        p: &Problem,
        first: FirstOrder,
        jacobians: StateJacobians,
        second_order: SecondOrderForm,
    ) -> LinearSystem {
        let Problem {
            model, plan, op, ..
        } = *p;
        let Dims { ns, nx, nu, ny, .. } = p.dims;
        let names = &model.coordinate_names;
        let mut c = DMatrix::<f64>::zeros(ny, nx);
        for o in 0..ny {
            for j in 0..2 * ns {
                c[(o, j)] = jacobians.jy[(o, j)];
            }
        }
        let mut state0 = vec![0.0; nx];
        for (k, &cc) in plan.states.iter().enumerate() {
            state0[k] = op.q[cc];
            state0[ns + k] = op.qd[cc];
        }
        state0[2 * ns..].copy_from_slice(p.currents);
        if !self
            .names
            .as_ref()
            .is_some_and(|n| n.states == plan.states && n.currents == plan.currents)
        {
            self.names = Some(Names {
                states: plan.states.clone(),
                currents: plan.currents.clone(),
                state: (0..nx)
                    .map(|k| state_name(names, plan, self.joints, k))
                    .collect(),
                input: self.inputs.iter().map(Input::name).collect(),
                output: self.outputs.iter().map(Output::name).collect(),
                coordinates: plan.states.iter().map(|&cc| self.role(cc)).collect(),
            });
        }
        let cached = self.names.as_ref().expect("names set above");
        LinearSystem {
            robot: model.name.clone(),
            a: first.a,
            b: first.b,
            c,
            d: DMatrix::zeros(ny, nu),
            state_names: cached.state.clone(),
            input_names: cached.input.clone(),
            output_names: cached.output.clone(),
            coordinates: cached.coordinates.clone(),
            state0,
            input0: self.inputs.iter().map(|i| op.input(i)).collect(),
            output0: jacobians.y0,
            state_derivative0: first.xdot0,
            second_order,
        }
    }
}

/// The second-order form over the coordinate states s: the free rows of M, K = ∂R/∂q and D = ∂R/∂q̇,
/// B = −∂R/∂u (the prescribed accelerations' columns in M instead) and G = −∂R/∂i; a prescribed
/// acceleration input's row is q̈_P = u.
fn second_order_form(
    p: &Problem,
    m: &DMatrix<f64>,
    jr_f: &DMatrix<f64>,
    terms: &InputTerms,
) -> SecondOrderForm {
    let plan = p.plan;
    let Dims { ns, ni, nu, .. } = p.dims;
    let mut so_m = DMatrix::<f64>::zeros(ns, ns);
    let mut so_d = DMatrix::<f64>::zeros(ns, ns);
    let mut so_k = DMatrix::<f64>::zeros(ns, ns);
    let mut so_b = DMatrix::<f64>::zeros(ns, nu);
    let mut so_g = DMatrix::<f64>::zeros(ns, ni);
    for (fa, (&cf, &row)) in plan.free.iter().zip(&plan.free_states).enumerate() {
        for (s2, &c2) in plan.states.iter().enumerate() {
            so_m[(row, s2)] = m[(cf, c2)];
            so_k[(row, s2)] = jr_f[(fa, s2)];
            so_d[(row, s2)] = jr_f[(fa, ns + s2)];
        }
        for k in 0..nu {
            so_b[(row, k)] = -terms.ru[(fa, k)];
        }
        for &(k, _) in &terms.mass_cols_p {
            so_b[(row, k)] = 0.0; // M_FP q̈_P sits in the mass columns
        }
        for ci in 0..ni {
            so_g[(row, ci)] = -terms.r_i[(fa, ci)];
        }
    }
    for &(k, s) in &terms.mass_cols_p {
        so_m[(s, s)] = 1.0;
        so_b[(s, k)] = 1.0;
    }
    SecondOrderForm {
        coordinates: plan
            .states
            .iter()
            .map(|&cc| p.model.coordinate_names[cc].clone())
            .collect(),
        mass: so_m,
        damping: so_d,
        stiffness: so_k,
        input: so_b,
        current: so_g,
        kinetic_mass: DMatrix::from_fn(ns, ns, |i, j| m[(plan.states[i], plan.states[j])]),
    }
}

/// −M_FF⁻¹ r for every column of `r` at once, by the row-major Cholesky factor `l` of M_FF
/// ([`cholesky_solve_rows`]).
fn chol_solve_negated(l: &[f64], r: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = r.shape();
    if n == 0 || m == 0 {
        return -r;
    }
    let mut xt = -r.transpose(); // m × n column-major: column i is row i of −r
    cholesky_solve_rows(l, n, xt.as_mut_slice(), m);
    xt.transpose()
}
