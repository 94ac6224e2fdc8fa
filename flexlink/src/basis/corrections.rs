//! Static correction shapes (modal truncation augmentation) as Ritz vectors (`docs/model.md` §3, bases for
//! what a link carries).
//!
//! A concentrated force or moment at a station a of the clamped beam deflects it, statically, in a
//! piecewise cubic (EI = 1):
//!
//! ```text
//! unit force at a:   s(x) = x²(3a − x)/6 (x ≤ a),   a²(3x − a)/6 (x ≥ a)      (φ''' jumps by 1 at a)
//! unit moment at a:  s(x) = x²/2 (x ≤ a),           a x − a²/2 (x ≥ a)         (φ'' jumps by 1 at a)
//! ```
//!
//! (the tip shapes are a = L). The normal modes φ_j have zero shear and moment jumps inside the beam, so a
//! finite set of them represents such a load's static deflection only approximately; adding the static
//! shapes makes it exact. To keep the basis orthogonal they are (1) orthogonalised against the retained
//! modes in the eigenproblem's mass inner product
//!
//! ```text
//! ⟨u, v⟩ = ∫ρA uv dx + m u_L v_L + s(u_L v'_L + u'_L v_L) + J u'_L v'_L
//! ```
//!
//! (twice, in the discrete inner product of the quadrature rule), then (2) combined by the small
//! generalised eigenproblem K_cc y = ω̂² M_cc y of the residuals (K = EI∫u''v''), so that the whole set is
//! M- and K-orthogonal: the modes are exact eigenfunctions of the same operator, so K(φ_j, r) =
//! γ_j⁴ M(φ_j, r) = 0 for every residual r. The Ritz values ω̂_k = γ̂_k²√(EI/ρA) are their frequencies.
//!
//! The twist uses the same machinery ([`Field::Twist`]): the static twist under a unit torque at a is
//! min(x, a)/GJ (θ' jumps at a), the mass inner product is ∫ρI_p uv + J_t u_L v_L and the stiffness
//! GJ∫u'v'.
//!
//! Integrals over shapes with kinks split the quadrature panels at every station (exact for the cubic
//! pieces; the static-static blocks are checked against their closed forms in the tests). A correction
//! shape is a small difference of its terms when the retained modes already hold most of its static
//! shape; [`crate::ModeBasis::cancellation`] reports by how much, and a shape beyond 1e9 is refused.

use super::frequency::TipRatios;
use crate::error::BasisError;
use crate::quadrature::CompositeRule;
use nalgebra::{DMatrix, SymmetricEigen};

/// Which static correction shapes a plane's basis adds to its normal modes; see the module docs.
///
/// The shapes are, in this order before diagonalisation: tip force and tip moment (if `tip`), then a
/// force and a moment at each station. Stations lie strictly inside the beam, 0 < a < L, and differ from
/// each other (a station at the tip is the `tip` flag).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Corrections {
    /// Add the static shapes of a unit tip force and a unit tip moment.
    pub tip: bool,
    /// Interior stations a (m from the clamp) at which a unit force and a unit moment are applied.
    pub stations: Vec<f64>,
}

/// Most interior stations per basis: each adds two shapes to a dense Ritz block, and stations closer than
/// about a percent of L make that block numerically singular anyway.
pub const MAX_STATIONS: usize = 16;

/// Largest cancellation factor of a correction shape (see [`crate::ModeBasis::cancellation`]): beyond it
/// its values would be accurate to worse than ~1e-6 relative, because the retained modes already represent
/// that static deflection almost entirely.
const MAX_CANCELLATION: f64 = 1e9;

/// Smallest eigenvalue of the correction residuals' normalised Gram matrix below which they are dependent.
const DEPENDENCE_TOLERANCE: f64 = 1e-10;

impl Corrections {
    /// No correction shapes.
    pub fn none() -> Self {
        Self::default()
    }
    /// The tip force and tip moment shapes.
    pub fn tip() -> Self {
        Self {
            tip: true,
            stations: Vec::new(),
        }
    }
    /// Adds interior stations (m).
    pub fn with_stations(mut self, stations: impl IntoIterator<Item = f64>) -> Self {
        self.stations.extend(stations);
        self
    }
    /// Number of correction shapes of a bending plane, 2·(tip + stations): a force and a moment shape per
    /// load point.
    pub fn count(&self) -> usize {
        2 * self.twist_count()
    }
    /// Number of correction shapes of the twist, tip + stations: a torque shape per load point.
    pub fn twist_count(&self) -> usize {
        usize::from(self.tip) + self.stations.len()
    }
    /// `true` without any correction shape.
    pub fn is_empty(&self) -> bool {
        self.count() == 0
    }

    /// Checks the stations against the beam length `length` (m).
    pub(crate) fn validate(&self, length: f64) -> Result<(), BasisError> {
        if self.stations.len() > MAX_STATIONS {
            return Err(BasisError::TooManyShapes {
                field: "corrections.stations",
                requested: self.stations.len(),
                max: MAX_STATIONS,
                reason: "each station adds a dense pair of Ritz shapes",
            });
        }
        for (index, &a) in self.stations.iter().enumerate() {
            let reason = if !a.is_finite() || a <= 0.0 || a > length {
                Some("outside the open interval (0, L)")
            } else if a == length {
                Some("at the tip, which the `tip` flag covers")
            } else if self.stations[..index].contains(&a) {
                Some("repeats an earlier station")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(BasisError::InvalidStation {
                    index,
                    value: a,
                    length,
                    reason,
                });
            }
        }
        Ok(())
    }

    /// The static loads (force and moment, or torque; station) of `field`, tip first.
    fn loads(&self, length: f64, field: Field) -> Vec<(Load, f64)> {
        let mut v = Vec::with_capacity(self.count());
        let at = self
            .tip
            .then_some(length)
            .into_iter()
            .chain(self.stations.iter().copied());
        for a in at {
            match field {
                Field::Bending => {
                    v.push((Load::Force, a));
                    v.push((Load::Moment, a));
                }
                Field::Twist => v.push((Load::Torque, a)),
            }
        }
        v
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Load {
    Force,
    Moment,
    Torque,
}

/// The deformation field a shape set describes: what its loads, strain and frequencies are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Field {
    /// Bending (Euler-Bernoulli): loads force and moment, stiffness EI∫u''v'', ω² = γ⁴EI/ρA, shapes
    /// normalised to ρAL/4.
    Bending,
    /// Twist (St-Venant): load torque, stiffness GJ∫u'v', ω² = β²GJ/ρI_p, shapes normalised to ρI_pL/2.
    Twist,
}

impl Field {
    /// The derivative that carries the strain.
    fn strain_order(self) -> usize {
        match self {
            Field::Bending => 2,
            Field::Twist => 1,
        }
    }
    /// The generalised mass of a shape over the field's mass per length and L.
    fn unit_mass(self) -> f64 {
        match self {
            Field::Bending => 0.25,
            Field::Twist => 0.5,
        }
    }
    /// λ = L·(eigenvalue)^power: γL from γ⁴, βL from β².
    fn eigen_power(self) -> f64 {
        match self {
            Field::Bending => 0.25,
            Field::Twist => 0.5,
        }
    }
}

/// Derivatives 0..=4 at x of the static deflection (EI = 1) or twist (GJ = 1) under a unit load at a
/// (module docs).
fn static_derivatives(load: Load, a: f64, x: f64) -> [f64; 5] {
    match (load, x <= a) {
        (Load::Force, true) => [
            x * x * (3.0 * a - x) / 6.0,
            a * x - 0.5 * x * x,
            a - x,
            -1.0,
            0.0,
        ],
        (Load::Force, false) => [a * a * (3.0 * x - a) / 6.0, 0.5 * a * a, 0.0, 0.0, 0.0],
        (Load::Moment, true) => [0.5 * x * x, x, 1.0, 0.0, 0.0],
        (Load::Moment, false) => [a * x - 0.5 * a * a, a, 0.0, 0.0, 0.0],
        (Load::Torque, true) => [x, 1.0, 0.0, 0.0, 0.0],
        (Load::Torque, false) => [a, 0.0, 0.0, 0.0, 0.0],
    }
}

/// The Ritz correction shapes of one plane: ψ_k = Σ_a A_ka s_a + Σ_j B_kj φ_j.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct RitzShapes {
    loads: Vec<(Load, f64)>,
    /// A (n_c × n_s): coefficients of the static shapes.
    static_coef: DMatrix<f64>,
    /// B (n_c × n_m): coefficients of the normal modes.
    mode_coef: DMatrix<f64>,
    /// λ̂_k = γ̂_k L.
    pub(crate) lambda: Vec<f64>,
    /// (Σ_a |A_ka|‖s_a‖ + Σ_j |B_kj|‖φ_j‖)/‖ψ_k‖ in the mass norm: how much the terms of ψ_k cancel.
    pub(crate) cancellation: Vec<f64>,
}

/// Values of one shape at the nodes of a rule and at the tip.
struct Samples {
    nodes: Vec<[f64; 5]>,
    tip: [f64; 2],
}

/// The inner products of the eigenproblem in units ρA = EI = 1 (twist: ρI_p = GJ = 1), on one quadrature
/// rule.
struct InnerProducts<'a> {
    weights: &'a [f64],
    /// m/ρA (m), s/ρA (m²), J/ρA (m³); for the twist J_t/ρI_p (m), 0, 0.
    tip: [f64; 3],
    /// The derivative in the strain energy (2 bending, 1 twist).
    strain: usize,
}

impl InnerProducts<'_> {
    fn mass(&self, u: &Samples, v: &Samples) -> f64 {
        let beam: f64 = (0..self.weights.len())
            .map(|k| self.weights[k] * u.nodes[k][0] * v.nodes[k][0])
            .sum();
        let [m, s, j] = self.tip;
        beam + m * u.tip[0] * v.tip[0]
            + s * (u.tip[0] * v.tip[1] + u.tip[1] * v.tip[0])
            + j * u.tip[1] * v.tip[1]
    }
    fn stiffness(&self, u: &Samples, v: &Samples) -> f64 {
        (0..self.weights.len())
            .map(|k| self.weights[k] * u.nodes[k][self.strain] * v.nodes[k][self.strain])
            .sum()
    }
}

impl RitzShapes {
    /// Builds the correction shapes of `corrections` for a `field` whose normal modes are evaluated by
    /// `mode` (`n_modes` of them, mass-normalised to L/4 (bending) or L/2 (twist) in units of the mass per
    /// length, highest λ `lam_max`), beam length `length` and tip body `tip` (for the twist, `tip.mass` is
    /// J_t/(ρI_pL)). The stations must have been validated.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        corrections: &Corrections,
        field: Field,
        length: f64,
        tip: TipRatios,
        n_modes: usize,
        lam_max: f64,
        mode: impl Fn(usize, f64) -> [f64; 5],
    ) -> Result<Self, BasisError> {
        let loads = corrections.loads(length, field);
        let ns = loads.len();
        if ns == 0 {
            return Ok(Self::default());
        }
        let panels = 4 + (lam_max / 4.0).ceil() as usize;
        let rule = CompositeRule::split(0.0, length, panels, 24, &corrections.stations);
        let ip = InnerProducts {
            weights: &rule.weights,
            tip: [
                tip.mass * length,
                tip.moment * length * length,
                tip.inertia * length.powi(3),
            ],
            strain: field.strain_order(),
        };
        let sample = |f: &dyn Fn(f64) -> [f64; 5]| {
            let at_l = f(length);
            Samples {
                nodes: rule.nodes.iter().map(|&x| f(x)).collect(),
                tip: [at_l[0], at_l[1]],
            }
        };
        let modes: Vec<Samples> = (0..n_modes).map(|j| sample(&|x| mode(j, x))).collect();
        // Static shapes, scaled to unit mass norm.
        let mut norms = Vec::with_capacity(ns);
        let mut residuals: Vec<Samples> = loads
            .iter()
            .map(|&(load, a)| {
                let mut s = sample(&|x| static_derivatives(load, a, x));
                let n = ip.mass(&s, &s).sqrt();
                scale_samples(&mut s, 1.0 / n);
                norms.push(n);
                s
            })
            .collect();
        // Orthogonalise against the modes twice: C = G⁻¹⟨φ, s⟩ with G the modes' discrete Gram matrix.
        let mut coef = DMatrix::zeros(n_modes, ns);
        if n_modes > 0 {
            let gram = DMatrix::from_fn(n_modes, n_modes, |i, j| ip.mass(&modes[i], &modes[j]));
            let chol = gram.cholesky().ok_or(BasisError::DependentCorrections {
                reason: "the normal modes' Gram matrix is not positive definite",
            })?;
            for _ in 0..2 {
                let b = DMatrix::from_fn(n_modes, ns, |j, a| ip.mass(&modes[j], &residuals[a]));
                let c = chol.solve(&b);
                for (a, r) in residuals.iter_mut().enumerate() {
                    for (j, m) in modes.iter().enumerate() {
                        axpy_samples(r, -c[(j, a)], m);
                    }
                }
                coef += c;
            }
        }
        let mcc = DMatrix::from_fn(ns, ns, |a, b| ip.mass(&residuals[a], &residuals[b]));
        let kcc = DMatrix::from_fn(ns, ns, |a, b| ip.stiffness(&residuals[a], &residuals[b]));
        let diag: Vec<f64> = (0..ns).map(|a| mcc[(a, a)].max(0.0).sqrt()).collect();
        if let Some(a) = diag.iter().position(|&d| d < 1.0 / MAX_CANCELLATION) {
            return Err(BasisError::CorrectionCaptured {
                shape: a,
                cancellation: 1.0 / diag[a],
            });
        }
        let normalised = DMatrix::from_fn(ns, ns, |a, b| mcc[(a, b)] / (diag[a] * diag[b]));
        let smallest = SymmetricEigen::new(normalised)
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if smallest < DEPENDENCE_TOLERANCE {
            return Err(BasisError::DependentCorrections {
                reason: "the correction shapes are linearly dependent after removing the normal modes",
            });
        }
        // K_cc y = ω̂² M_cc y: M_cc = LLᵀ, L⁻¹K_ccL⁻ᵀ = UΛUᵀ, Y = L⁻ᵀU (YᵀM_ccY = I).
        let chol = mcc
            .clone()
            .cholesky()
            .ok_or(BasisError::DependentCorrections {
                reason: "the correction residuals' mass matrix is not positive definite",
            })?;
        let l = chol.l();
        let l_inv = l
            .clone()
            .try_inverse()
            .ok_or(BasisError::DependentCorrections {
                reason: "the correction residuals' mass matrix is singular",
            })?;
        let a = &l_inv * &kcc * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..ns).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let y = l_inv.transpose() * &eig.eigenvectors;
        let mut static_coef = DMatrix::<f64>::zeros(ns, ns);
        let mut mode_coef = DMatrix::<f64>::zeros(ns, n_modes);
        let mut lambda = Vec::with_capacity(ns);
        let mut cancellation = Vec::with_capacity(ns);
        let unit = (field.unit_mass() * length).sqrt();
        for (k, &col) in order.iter().enumerate() {
            // ψ_k = Σ_a Y_ak r_a, r_a = s_a/n_a − Σ_j C_ja φ_j; tip value fixes the sign ((−1)^index).
            let tip_value: f64 = (0..ns).map(|a| y[(a, col)] * residuals[a].tip[0]).sum();
            let index = n_modes + k;
            let sign = if index.is_multiple_of(2) { 1.0 } else { -1.0 };
            let c = unit * sign * tip_value.signum();
            for a in 0..ns {
                static_coef[(k, a)] = c * y[(a, col)] / norms[a];
                for j in 0..n_modes {
                    mode_coef[(k, j)] -= c * y[(a, col)] * coef[(j, a)];
                }
            }
            lambda.push(eig.eigenvalues[col].max(0.0).powf(field.eigen_power()) * length);
            let terms: f64 = (0..ns)
                .map(|a| static_coef[(k, a)].abs() * norms[a])
                .sum::<f64>()
                + (0..n_modes)
                    .map(|j| mode_coef[(k, j)].abs() * unit)
                    .sum::<f64>();
            let factor = terms / unit;
            if factor > MAX_CANCELLATION {
                return Err(BasisError::CorrectionCaptured {
                    shape: k,
                    cancellation: factor,
                });
            }
            cancellation.push(factor);
        }
        Ok(Self {
            loads,
            static_coef,
            mode_coef,
            lambda,
            cancellation,
        })
    }

    /// Number of correction shapes.
    pub(crate) fn len(&self) -> usize {
        self.lambda.len()
    }

    /// Derivatives 0..=4 of ψ_k at x, given the normal modes' evaluator.
    pub(crate) fn derivatives(
        &self,
        k: usize,
        x: f64,
        mode: impl Fn(usize, f64) -> [f64; 5],
    ) -> [f64; 5] {
        let mut out = [0.0; 5];
        for (a, &(load, at)) in self.loads.iter().enumerate() {
            let d = static_derivatives(load, at, x);
            for (o, v) in out.iter_mut().zip(d) {
                *o += self.static_coef[(k, a)] * v;
            }
        }
        for j in 0..self.mode_coef.ncols() {
            let d = mode(j, x);
            for (o, v) in out.iter_mut().zip(d) {
                *o += self.mode_coef[(k, j)] * v;
            }
        }
        out
    }

    /// The stations at which the shapes have kinks (tip excluded).
    pub(crate) fn kinks(&self) -> impl Iterator<Item = f64> + '_ {
        self.loads.iter().map(|&(_, a)| a)
    }
}

fn scale_samples(s: &mut Samples, f: f64) {
    for n in &mut s.nodes {
        for v in n.iter_mut() {
            *v *= f;
        }
    }
    for v in &mut s.tip {
        *v *= f;
    }
}

fn axpy_samples(r: &mut Samples, c: f64, m: &Samples) {
    for (rn, mn) in r.nodes.iter_mut().zip(&m.nodes) {
        for (a, b) in rn.iter_mut().zip(mn) {
            *a += c * b;
        }
    }
    for (a, b) in r.tip.iter_mut().zip(&m.tip) {
        *a += c * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Piecewise polynomial coefficients [c0, c1, c2, c3] of a static shape on [0, a] and on [a, L].
    fn pieces(load: Load, a: f64) -> [[f64; 4]; 2] {
        match load {
            Load::Force => [
                [0.0, 0.0, 0.5 * a, -1.0 / 6.0],
                [-a.powi(3) / 6.0, 0.5 * a * a, 0.0, 0.0],
            ],
            Load::Moment => [[0.0, 0.0, 0.5, 0.0], [-0.5 * a * a, a, 0.0, 0.0]],
            Load::Torque => [[0.0, 1.0, 0.0, 0.0], [a, 0.0, 0.0, 0.0]],
        }
    }

    /// ∫₀ᴸ u v dx of two static shapes, exactly: products of the polynomial pieces integrated term by term
    /// between the sorted breakpoints.
    fn exact_mass(u: (Load, f64), v: (Load, f64), length: f64) -> f64 {
        let mut cuts = vec![0.0, u.1.min(v.1), u.1.max(v.1), length];
        cuts.dedup();
        let mut total = 0.0;
        for w in cuts.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let pu = pieces(u.0, u.1)[usize::from(mid > u.1)];
            let pv = pieces(v.0, v.1)[usize::from(mid > v.1)];
            for (i, ci) in pu.iter().enumerate() {
                for (j, cj) in pv.iter().enumerate() {
                    let k = (i + j + 1) as i32;
                    total += ci * cj * (w[1].powi(k) - w[0].powi(k)) / k as f64;
                }
            }
        }
        total
    }

    #[test]
    fn static_blocks_by_quadrature_equal_their_closed_forms() {
        // References: ∫s_i s_j by exact integration of the cubic pieces; ∫s_i''s_j'' (EI = 1) by
        // Maxwell-Betti reciprocity: it is the work of load i on the deflection of load j, s_j(a_i) for a
        // force, s_j'(a_i) for a moment (at a = b: a³/3, a²/2, a, the cantilever compliances).
        let length = 1.3;
        let corr = Corrections::tip().with_stations([0.31, 0.8]);
        let loads = corr.loads(length, Field::Bending);
        let rule = CompositeRule::split(0.0, length, 5, 24, &corr.stations);
        let ip = InnerProducts {
            weights: &rule.weights,
            tip: [0.0; 3],
            strain: 2,
        };
        let samples: Vec<Samples> = loads
            .iter()
            .map(|&(load, a)| Samples {
                nodes: rule
                    .nodes
                    .iter()
                    .map(|&x| static_derivatives(load, a, x))
                    .collect(),
                tip: [0.0; 2],
            })
            .collect();
        for (i, &u) in loads.iter().enumerate() {
            for (j, &v) in loads.iter().enumerate() {
                let m = ip.mass(&samples[i], &samples[j]);
                let want = exact_mass(u, v, length);
                assert!(
                    (m - want).abs() < 1e-14 * want.abs().max(1e-3),
                    "M[{i},{j}]: {m} vs {want}"
                );
                let k = ip.stiffness(&samples[i], &samples[j]);
                let d = static_derivatives(v.0, v.1, u.1);
                let want = if u.0 == Load::Force { d[0] } else { d[1] };
                assert!(
                    (k - want).abs() < 1e-14 * want.abs().max(1e-3),
                    "K[{i},{j}]: {k} vs {want}"
                );
            }
        }
    }
}
