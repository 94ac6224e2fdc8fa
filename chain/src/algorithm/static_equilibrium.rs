//! The static equilibrium of the flexible links under gravity at given joint coordinates, so that a run can
//! start from rest in the deflected shape instead of releasing the undeflected beam (which sets every mode
//! ringing), as Adams, Simpack or Exudyn's `SolveStatic` allow.
//!
//! # The equation
//!
//! With every joint coordinate θ held and the modal coordinates η free, at rest (q̇ = q̈ = 0) the model's
//! equations M(q)q̈ + h(q, q̇) = τ reduce, in the modal rows, to the static balance
//!
//! h(θ, η, 0)_η = 0,
//!
//! the Galerkin projection of the static generalised link equations of docs/model.md §6 (their time
//! derivatives and ω dropped): EI_z w'''' − (N w')' = m g_y + F_y δ − M_z δ' and
//! EI_y v'''' − (N v')' = m g_z + F_z δ + M_y δ', N(x) = F_x + ∫ₓᴸ m g_x ds, with the tip loads (F, M) those
//! of the child bodies' weights carried through the exact mount map (docs/model.md §6, "Kinematic recursion"
//! and "Reaction wrench"). So h_η holds the elastic forces Kη, gravity with its axial-gravity geometric
//! stiffness, and the children's weights at the deflected tip; there are no centrifugal or damping terms
//! (q̇ = 0). Units: η in metres (each mode has φ_j(L) = ±1), h_η in newtons, gravity the model's (m/s²).
//!
//! # The method
//!
//! Newton's method on η, started from the modal entries of the given q: each iteration evaluates h_η and
//! its exact stiffness K = ∂h_η/∂η in one pass of [`inverse_dynamics`] on the forward-mode [`Jet`] (passes of
//! 32 directions, then the narrowest width that holds the rest), checks that K is positive definite (a
//! Cholesky factorisation of its symmetric part: a stable equilibrium), and takes the step Δη = −K⁻¹h_η (LU of
//! K). It stops when ‖Δη‖∞ ≤ rtol·‖η‖∞ + atol ([`EquilibriumOptions`]) and fails after `max_iterations`.
//! A solve allocates its own scratch (a one-off set-up computation, not a hot path).

use crate::algorithm::inverse_dynamics::inverse_dynamics;
use crate::algorithm::mass_matrix::bias_forces;
use crate::autodiff::Jet;
use crate::autodiff::width::{ByWidth, Pass};
use crate::autodiff::{JetPass, JetPasses};
use crate::linalg::cholesky;
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why [`static_equilibrium`] found no equilibrium. Each variant names the coordinate at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StaticEquilibriumError {
    /// The coordinates have the wrong length.
    #[error("q has {given} values, the model has {expected} coordinates ({names})")]
    Dimension {
        /// Values expected (nq).
        expected: usize,
        /// Values given.
        given: usize,
        /// The coordinate names, comma-separated.
        names: String,
    },
    /// A non-finite value of a coordinate given, or of the generalised force evaluated.
    #[error("non-finite {quantity} of `{coordinate}` in the static equilibrium")]
    NonFinite {
        /// The coordinate.
        coordinate: String,
        /// `position` (an input) or `generalised force` (an evaluation).
        quantity: &'static str,
    },
    /// An option out of range.
    #[error("static-equilibrium option `{option}` = {value} {reason}")]
    InvalidOption {
        /// `rtol`, `atol` or `max_iterations`.
        option: &'static str,
        /// The value given.
        value: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The stiffness ∂h_η/∂η is not positive definite: there is no stable equilibrium near the iterate
    /// (a link buckling under gravity, or a deflection outside the small-deflection model).
    #[error(
        "the stiffness ∂h/∂η is not positive definite at `{coordinate}` (Cholesky pivot {pivot:.4e} N/m) \
         after {iterations} Newton iterations: no stable static equilibrium (buckling under gravity, or \
         deflections outside the small-deflection model)"
    )]
    NotPositiveDefinite {
        /// The modal coordinate of the failing pivot.
        coordinate: String,
        /// The pivot (N/m).
        pivot: f64,
        /// Newton iterations completed before.
        iterations: usize,
    },
    /// Newton's method did not meet the tolerance within `max_iterations`.
    #[error(
        "the static equilibrium did not converge in {iterations} Newton iterations: last step {step:.4e} m, \
         residual {residual:.4e} N, largest at `{coordinate}`"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// ‖Δη‖∞ of the last step (m).
        step: f64,
        /// ‖h_η‖∞ at the last iterate (N).
        residual: f64,
        /// The modal coordinate with the largest residual.
        coordinate: String,
    },
}

/// The tolerances of [`static_equilibrium`]'s Newton iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumOptions {
    /// Relative tolerance on the Newton step: stop when ‖Δη‖∞ ≤ rtol·‖η‖∞ + atol (default 1e-10).
    pub rtol: f64,
    /// Absolute tolerance on the Newton step (m; default 1e-15).
    pub atol: f64,
    /// The most Newton iterations (default 20; an exact Newton step converges quadratically, so a few do).
    pub max_iterations: usize,
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-15,
            max_iterations: 20,
        }
    }
}

/// A static equilibrium found by [`static_equilibrium`].
#[derive(Debug, Clone, PartialEq)]
pub struct StaticEquilibrium {
    /// The coordinates: the joint coordinates as given, the modal coordinates at equilibrium (m).
    pub q: Vec<f64>,
    /// ‖Δη‖∞ of each Newton step (m), in order (its length is the number of iterations).
    pub steps: Vec<f64>,
    /// ‖h_η(q, 0)‖∞ at the solution (N).
    pub residual: f64,
}

/// The modal coordinates of the model, in the order of q.
pub(crate) fn modal_coordinates(model: &ChainModel) -> Vec<usize> {
    let mut modal = Vec::new();
    for b in &model.bodies {
        if let Some(f) = &b.flexible {
            modal.extend(b.modal_offset..b.modal_offset + f.modal_coordinates());
        }
    }
    modal
}

/// The modal coordinates η at which the flexible links are at rest under gravity with the joint
/// coordinates of `q` held: h(q, 0)_η = 0 (see the [module documentation](self), docs/model.md §6), by
/// Newton's method with the exact stiffness, started from the modal entries of `q` (zero for the
/// undeflected links). `q` is the full coordinate vector (rad, m; length [`ChainModel::nq`]). A model without
/// flexible links returns `q` unchanged.
///
/// # Errors
/// [`StaticEquilibriumError::Dimension`] for a `q` of the wrong length, [`StaticEquilibriumError::NonFinite`]
/// naming a non-finite coordinate (or generalised force), [`StaticEquilibriumError::InvalidOption`],
/// [`StaticEquilibriumError::NotPositiveDefinite`] naming the modal coordinate whose stiffness pivot is not
/// positive, and [`StaticEquilibriumError::NotConverged`] with the iterations, the residual and its worst
/// modal coordinate.
pub fn static_equilibrium(
    model: &ChainModel,
    q: &[f64],
    options: &EquilibriumOptions,
) -> Result<StaticEquilibrium, StaticEquilibriumError> {
    let nq = model.nq();
    let name = |c: usize| model.coordinate_names[c].clone();
    if q.len() != nq {
        return Err(StaticEquilibriumError::Dimension {
            expected: nq,
            given: q.len(),
            names: model.coordinate_names.join(", "),
        });
    }
    if let Some(c) = q.iter().position(|v| !v.is_finite()) {
        return Err(StaticEquilibriumError::NonFinite {
            coordinate: name(c),
            quantity: "position",
        });
    }
    for (option, v) in [("rtol", options.rtol), ("atol", options.atol)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(StaticEquilibriumError::InvalidOption {
                option,
                value: v.to_string(),
                reason: "must be finite and ≥ 0",
            });
        }
    }
    if options.max_iterations == 0 {
        return Err(StaticEquilibriumError::InvalidOption {
            option: "max_iterations",
            value: "0".into(),
            reason: "must be ≥ 1",
        });
    }
    let modal = modal_coordinates(model);
    let m = modal.len();
    let mut q = q.to_vec();
    let mut steps = Vec::new();
    let mut ws = ChainWorkspace::<f64>::new(model);
    if m == 0 {
        return Ok(StaticEquilibrium {
            q,
            steps,
            residual: 0.0,
        });
    }
    let mut h = DVector::<f64>::zeros(m);
    let mut k = DMatrix::<f64>::zeros(m, m);
    let mut jets = ByWidth::<JetPasses>::default();
    for iteration in 0..options.max_iterations {
        let mut pass = Stiffness {
            model,
            q: &q,
            modal: &modal,
            h: &mut h,
            k: &mut k,
        };
        jets.run(modal.len(), &mut pass);
        if let Some(i) = h.iter().position(|v| !v.is_finite()) {
            return Err(StaticEquilibriumError::NonFinite {
                coordinate: name(modal[i]),
                quantity: "generalised force",
            });
        }
        // A stable equilibrium has a positive definite stiffness (symmetric for this conservative balance;
        // its symmetric part is tested so that round-off asymmetry does not matter).
        let symmetric = (&k + k.transpose()) * 0.5;
        let mut factor = vec![0.0; m * m];
        if let Err(e) = cholesky(m, |i, j| symmetric[(i, j)], &mut factor) {
            return Err(StaticEquilibriumError::NotPositiveDefinite {
                coordinate: name(modal[e.index]),
                pivot: e.pivot,
                iterations: iteration,
            });
        }
        // K is regular (its symmetric part is positive definite), so LU succeeds.
        let Some(step) = k.clone().lu().solve(&h) else {
            return Err(StaticEquilibriumError::NotPositiveDefinite {
                coordinate: name(modal[0]),
                pivot: 0.0,
                iterations: iteration,
            });
        };
        for (i, &c) in modal.iter().enumerate() {
            q[c] -= step[i];
        }
        let size = step.amax();
        steps.push(size);
        let scale = modal.iter().map(|&c| q[c].abs()).fold(0.0, f64::max);
        if size <= options.rtol * scale + options.atol {
            let hq = bias_forces(model, &mut ws, &q, &vec![0.0; nq]);
            let residual = modal.iter().map(|&c| hq[c].abs()).fold(0.0, f64::max);
            return Ok(StaticEquilibrium { q, steps, residual });
        }
    }
    let hq = bias_forces(model, &mut ws, &q, &vec![0.0; nq]);
    let (worst, residual) = modal
        .iter()
        .map(|&c| (c, hq[c].abs()))
        .fold((modal[0], 0.0), |a, b| if b.1 > a.1 { b } else { a });
    Err(StaticEquilibriumError::NotConverged {
        iterations: options.max_iterations,
        step: steps.last().copied().unwrap_or(f64::NAN),
        residual,
        coordinate: name(worst),
    })
}

/// The stiffness passes: h_η(q, 0) into `h` and K = ∂h_η/∂η into `k` (rows and columns in the order of
/// `modal`), one pass per jet width of [`ByWidth`].
struct Stiffness<'a> {
    model: &'a ChainModel,
    q: &'a [f64],
    modal: &'a [usize],
    h: &'a mut DVector<f64>,
    k: &'a mut DMatrix<f64>,
}

impl Pass<JetPasses> for Stiffness<'_> {
    fn build<const N: usize>(&mut self) -> JetPass<N> {
        JetPass::new(self.model)
    }
    fn run<const N: usize>(&mut self, d: &mut JetPass<N>, start: usize) {
        stiffness_columns(
            d,
            self.model,
            self.q,
            self.modal,
            start,
            (&mut *self.h, &mut *self.k),
        );
    }
}

/// One jet pass of the inverse dynamics at rest (`d`'s rates and accelerations stay zero), seeded along
/// the modal coordinates `modal[start .. start + N]`: those columns of K, and h_η (the same in every pass).
fn stiffness_columns<const N: usize>(
    d: &mut JetPass<N>,
    model: &ChainModel,
    q: &[f64],
    modal: &[usize],
    start: usize,
    (h, k): (&mut DVector<f64>, &mut DMatrix<f64>),
) {
    for (c, v) in q.iter().enumerate() {
        d.q[c] = Jet::from(*v);
    }
    let cols = N.min(modal.len() - start);
    for j in 0..cols {
        let c = modal[start + j];
        d.q[c] = Jet::seeded(q[c], j);
    }
    // q̇ = q̈ = 0: τ = h(q, 0), gravity included.
    let tau = inverse_dynamics(model, &mut d.ws, &d.q, &d.qd, &d.qdd);
    for (i, &c) in modal.iter().enumerate() {
        h[i] = tau[c].re;
        for j in 0..cols {
            k[(i, start + j)] = tau[c].eps[j];
        }
    }
}
