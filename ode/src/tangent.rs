//! Second-order systems M(q, t) q̈ = f(q, q̇, t) and their tangent blocks.
//!
//! A mechanical model is naturally second order: n_q coordinates q (joint angles and modal coordinates),
//! their rates v = q̇, and the residual of the equations of motion
//!
//! r(t, q, v, a) = M(q, t) a − f(q, v, t),
//!
//! which vanishes at a = q̈. Its tangent blocks are the mass matrix M = ∂r/∂a, the tangent damping
//! C_t = ∂r/∂v and the tangent stiffness K_t = ∂r/∂q. They serve two methods:
//!
//! * generalized-α ([`crate::galpha`]) solves r = 0 at the end of each step by a modified Newton iteration
//!   with the matrix S = c₂ M + c₁ C_t + K_t;
//! * ROS34PW2 ([`crate::rosw`]) with a [`crate::rosw::Structure::SecondOrder`] Jacobian source
//!   approximates the first-order Jacobian of y = (q, v, z) as
//!   J ≈ [[0, I, 0], [−M⁻¹K_t, −M⁻¹C_t, 0], [0, 0, 0]]
//!   and solves its stage systems with the same n_q×n_q matrix (c₂ = 1/(γh)², c₁ = 1/(γh)).
//!
//! For a flexible arm with constant, block-diagonal modal stiffness K and damping D, the cheap
//! approximation K_t ≈ K, C_t ≈ D (zero rows for the joints) and the current M(q) is exactly the stiff
//! linear part: no derivative of the dynamics is needed at all.

use crate::lu::Lu;

/// The tangent blocks M, C_t, K_t of a second-order system, n_q×n_q each, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Tangent {
    n: usize,
    mass: Vec<f64>,
    damping: Vec<f64>,
    stiffness: Vec<f64>,
}

impl Tangent {
    /// Zero blocks for n_q coordinates.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            mass: vec![0.0; n * n],
            damping: vec![0.0; n * n],
            stiffness: vec![0.0; n * n],
        }
    }

    /// n_q, the number of coordinates.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// M = ∂r/∂a, row-major.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// C_t = ∂r/∂v, row-major.
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// K_t = ∂r/∂q, row-major.
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness
    }

    /// The three blocks to fill, row-major: (M, C_t, K_t).
    pub fn blocks_mut(&mut self) -> (&mut [f64], &mut [f64], &mut [f64]) {
        (&mut self.mass, &mut self.damping, &mut self.stiffness)
    }

    /// Whether every entry is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.mass
            .iter()
            .chain(&self.damping)
            .chain(&self.stiffness)
            .all(|x| x.is_finite())
    }

    /// Forms S = c₂ M + c₁ C_t + K_t into `lu`, keeps the ∞-norms of its rows in `row_norms` (when given),
    /// and factors it; `false` if S is singular.
    pub(crate) fn factor_combination(
        &self,
        c2: f64,
        c1: f64,
        lu: &mut Lu,
        row_norms: Option<&mut [f64]>,
    ) -> bool {
        let s = lu.matrix_mut();
        for (((s, m), c), k) in s
            .iter_mut()
            .zip(&self.mass)
            .zip(&self.damping)
            .zip(&self.stiffness)
        {
            *s = c2 * m + c1 * c + k;
        }
        if let Some(norms) = row_norms {
            for (row, norm) in s.chunks_exact(self.n.max(1)).zip(norms.iter_mut()) {
                *norm = row.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
            }
        }
        lu.factor()
    }

    /// Copies M into `lu` and factors it; `false` if M is singular.
    pub(crate) fn factor_mass(&self, lu: &mut Lu) -> bool {
        lu.matrix_mut().copy_from_slice(&self.mass);
        lu.factor()
    }

    /// out = M x + C_t w (the right-hand side of the reduced stage system).
    pub(crate) fn mass_damping_product(&self, x: &[f64], w: &[f64], out: &mut [f64]) {
        let n = self.n;
        for (r, o) in out.iter_mut().enumerate() {
            let (m, c) = (
                &self.mass[r * n..(r + 1) * n],
                &self.damping[r * n..(r + 1) * n],
            );
            let mut v = 0.0;
            for j in 0..n {
                v += m[j] * x[j] + c[j] * w[j];
            }
            *o = v;
        }
    }
}

/// A second-order system M(q, t) q̈ = f(q, q̇, t) in residual form, for [`crate::galpha`].
///
/// `&self` as for `differential_equations`' `ODE`: a system that needs scratch keeps it in a cell.
pub trait SecondOrderSystem {
    /// n_q, the number of coordinates.
    fn dim(&self) -> usize;

    /// r = M(q, t) a − f(q, v, t).
    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]);

    /// The tangent blocks at (t, q, v, a): M = ∂r/∂a, C_t = ∂r/∂v, K_t = ∂r/∂q, exact or approximate (the
    /// Newton iteration converges with an approximation, more slowly; M should be exact for the initial
    /// acceleration M⁻¹f).
    fn tangent(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], tangent: &mut Tangent);
}
