//! Assumed-mode shape sets of the twist θ_t(x) of a clamped beam (`docs/model.md` §9).
//!
//! St-Venant torsion: GJ θ_t'' = ρI_p θ̈_t on the beam, θ_t(0) = 0 at the clamp. The normal modes are
//! χ(x) = C sin βx, ω = β√(GJ/ρI_p), with the tip condition
//!
//! * [`BasisKind::ClampedFree`]: no torque at the tip, θ_t'(L) = 0, so βL = (2k − 1)π/2;
//! * [`BasisKind::ClampedTipMass`]: a rigid tip body of rotary inertia J_t about the beam axis,
//!   GJ θ_t'(L) = −J_t θ̈_t(L), i.e. GJ χ'(L) = ω²J_t χ(L). With j = J_t/(ρI_pL) this is
//!   βL tan βL = 1/j, evaluated as cos λ − jλ sin λ = 0 (λ = βL), whose k-th root lies in
//!   [(k − 1)π, (k − ½)π].
//!
//! Normalisation: ∫ρI_pχ² + J_tχ(L)² = ρI_pL/2 = μ_t and sign χ_k(L) = (−1)^(k+1), so that the clamped-free
//! shapes are exactly sin βx with χ(L) = ±1 and the coordinates are the tip twist's share (rad). Static
//! correction shapes (a unit torque at the tip and at stations, the twist min(x, a)) are added and made M-
//! and K-orthogonal by the bending planes' Ritz machinery (`corrections`).

use super::corrections::{Field, RitzShapes};
use super::frequency::TipRatios;
use super::{BasisKind, Corrections, MAX_MODES};
use crate::error::BasisError;

/// The twist's shape set of a clamped beam of length `L` (m): normal modes first, then the Ritz
/// correction shapes by frequency; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistBasis {
    kind: BasisKind,
    length: f64,
    /// j = J_t/(ρI_pL).
    inertia_ratio: f64,
    /// λ_k = β_k L.
    lambda: Vec<f64>,
    /// C_k.
    scale: Vec<f64>,
    ritz: RitzShapes,
}

impl TwistBasis {
    /// Clamped-free twist shapes sin((2k − 1)πx/2L) of a beam of length `length` (m), `n` of them.
    pub fn clamped_free(length: f64, n: usize) -> Result<Self, BasisError> {
        Self::new(BasisKind::ClampedFree, length, n, 0.0, &Corrections::none())
    }

    /// The general twist shape set: `n` normal modes of `kind` with the tip body's rotary inertia about the
    /// axis `inertia_ratio` j = J_t/(ρI_pL) (zero for clamped-free), then the `corrections` (one torque
    /// shape per load point).
    ///
    /// # Errors
    /// [`BasisError`] for more than [`MAX_MODES`] modes, a negative or non-finite j, a tip inertia given to
    /// a clamped-free basis, invalid stations or correction shapes that the modes already contain.
    pub fn new(
        kind: BasisKind,
        length: f64,
        n: usize,
        inertia_ratio: f64,
        corrections: &Corrections,
    ) -> Result<Self, BasisError> {
        if n > MAX_MODES {
            return Err(BasisError::TooManyShapes {
                field: "modes_t",
                requested: n,
                max: MAX_MODES,
                reason: "beyond it the twist shapes' accuracy is not verified",
            });
        }
        let j = inertia_ratio;
        let invalid = match kind {
            BasisKind::ClampedFree => (j != 0.0).then_some("clamped-free shapes have no tip body"),
            _ => (!j.is_finite() || j < 0.0).then_some("must be finite and non-negative"),
        };
        if let Some(reason) = invalid {
            return Err(BasisError::InvalidTipBody {
                field: "tip_body.inertia_t",
                value: j,
                reason,
            });
        }
        corrections.validate(length)?;
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut lambda = Vec::with_capacity(n);
        let mut scale = Vec::with_capacity(n);
        for k in 0..n {
            if kind == BasisKind::ClampedFree {
                lambda.push((2 * k + 1) as f64 * half_pi);
                scale.push(1.0);
                continue;
            }
            let lo = k as f64 * std::f64::consts::PI;
            let lam = twist_root(j, lo, lo + half_pi);
            // ∫₀¹ sin²λξ dξ + j sin²λ, in units ρI_p = L = 1; the target is ½.
            let (s, c) = lam.sin_cos();
            let gen_mass = 0.5 - s * c / (2.0 * lam) + j * s * s;
            lambda.push(lam);
            scale.push((0.5 / gen_mass).sqrt());
        }
        let mut basis = Self {
            kind,
            length,
            inertia_ratio: j,
            lambda,
            scale,
            ritz: RitzShapes::default(),
        };
        if !corrections.is_empty() && n > 0 {
            let tip = TipRatios {
                mass: j,
                moment: 0.0,
                inertia: 0.0,
            };
            let lam_max = basis.lambda_max();
            basis.ritz = RitzShapes::new(
                corrections,
                Field::Twist,
                length,
                tip,
                n,
                lam_max,
                |i, x| basis.mode_derivatives(i, x),
            )?;
        }
        Ok(basis)
    }

    /// The tip condition of the normal modes.
    pub fn kind(&self) -> BasisKind {
        self.kind
    }
    /// Number of shapes: normal modes plus correction shapes.
    pub fn len(&self) -> usize {
        self.lambda.len() + self.ritz.len()
    }
    /// `true` without shapes (a torsion-free link).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of normal modes (the leading shapes).
    pub fn normal_modes(&self) -> usize {
        self.lambda.len()
    }
    /// Number of correction shapes (the trailing shapes).
    pub fn corrections(&self) -> usize {
        self.ritz.len()
    }
    /// `true` for the plain clamped-free sines (no corrections): the shapes of the closed-form integrals.
    pub fn is_plain_clamped_free(&self) -> bool {
        self.kind == BasisKind::ClampedFree && self.ritz.len() == 0
    }
    /// Beam length L (m).
    pub fn length(&self) -> f64 {
        self.length
    }
    /// The tip body's ratio j = J_t/(ρI_pL) in the eigenproblem (0 for clamped-free).
    pub fn inertia_ratio(&self) -> f64 {
        self.inertia_ratio
    }
    /// λ_k = β_k L of shape `k` (0-based): the eigenvalue of a normal mode, the Ritz value of a correction.
    pub fn lambda(&self, k: usize) -> f64 {
        let n = self.lambda.len();
        if k < n {
            self.lambda[k]
        } else {
            self.ritz.lambda[k - n]
        }
    }
    /// Wavenumber β_k (1/m) of shape `k`; its frequency is ω_k = β_k√(GJ/ρI_p).
    pub fn wavenumber(&self, k: usize) -> f64 {
        self.lambda(k) / self.length
    }
    /// The largest λ of the normal modes (1 without modes): what a quadrature rule must resolve.
    pub fn lambda_max(&self) -> f64 {
        self.lambda.last().copied().unwrap_or(1.0)
    }
    /// How much the terms of shape `k` cancel (1 for a normal mode; see
    /// [`crate::ModeBasis::cancellation`]).
    pub fn cancellation(&self, k: usize) -> f64 {
        let n = self.lambda.len();
        if k < n {
            1.0
        } else {
            self.ritz.cancellation[k - n]
        }
    }

    /// χ_k and its first four derivatives at `x` (m), 0 ≤ x ≤ L (m⁰ … m⁻⁴). At a correction station the
    /// derivatives that jump take their value on the clamp side.
    pub fn derivatives(&self, k: usize, x: f64) -> [f64; 5] {
        let n = self.lambda.len();
        if k < n {
            self.mode_derivatives(k, x)
        } else {
            self.ritz
                .derivatives(k - n, x, |i, y| self.mode_derivatives(i, y))
        }
    }

    fn mode_derivatives(&self, k: usize, x: f64) -> [f64; 5] {
        let b = self.lambda[k] / self.length;
        let (s, c) = (b * x).sin_cos();
        let a = self.scale[k];
        [
            a * s,
            a * b * c,
            -a * b * b * s,
            -a * b.powi(3) * c,
            a * b.powi(4) * s,
        ]
    }

    /// The `order`-th derivative (0 ≤ order ≤ 4) of χ_k at `x` (m).
    pub fn eval(&self, k: usize, x: f64, order: usize) -> f64 {
        self.derivatives(k, x)[order]
    }
    /// Tip value χ_k(L).
    pub fn tip_value(&self, k: usize) -> f64 {
        self.eval(k, self.length, 0)
    }
    /// The correction stations inside (0, L), where the shapes have kinks.
    pub fn kinks(&self) -> Vec<f64> {
        self.ritz
            .kinks()
            .filter(|&a| a > 0.0 && a < self.length)
            .collect()
    }
}

/// The root of cos λ − jλ sin λ in [lo, hi] = [(k − 1)π, (k − ½)π] by bisection to the last bit. The
/// function is ±1 at lo and ∓jλ at hi, so the bracket holds for every j > 0.
fn twist_root(j: f64, mut lo: f64, mut hi: f64) -> f64 {
    let f = |l: f64| l.cos() - j * l * l.sin();
    let mut f_lo = f(lo);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if m <= lo || m >= hi {
            break;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if fm.signum() == f_lo.signum() {
            lo = m;
            f_lo = fm;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::CompositeRule;

    #[test]
    fn loaded_roots_solve_the_frequency_equation_and_the_shapes_are_orthonormal() {
        // Reference: βL tan βL = ρI_pL/J_t (the tip condition GJχ'(L) = ω²J_tχ(L)), and orthogonality of
        // the eigenfunctions in the mass form ∫ρI_pχ_iχ_j + J_tχ_i(L)χ_j(L) = μ_t δ_ij (ρI_p = 1 here).
        let (l, j) = (0.8, 0.7);
        let b = TwistBasis::new(BasisKind::ClampedTipMass, l, 12, j, &Corrections::none()).unwrap();
        let rule = CompositeRule::new(0.0, l, 8, 24);
        for k in 0..12 {
            let lam = b.lambda(k);
            assert!(
                (lam * lam.tan() - 1.0 / j).abs() < 1e-10 * (1.0 + lam * lam),
                "mode {k}"
            );
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert!(b.tip_value(k) * sign > 0.0);
            for i in 0..12 {
                let m = rule.integrate(|x| b.eval(k, x, 0) * b.eval(i, x, 0))
                    + j * l * b.tip_value(k) * b.tip_value(i);
                let want = if i == k { 0.5 * l } else { 0.0 };
                assert!((m - want).abs() < 1e-13, "M[{k},{i}] = {m}");
            }
        }
    }

    #[test]
    fn clamped_free_shapes_are_exact_sines() {
        // Reference: χ_k = sin((2k − 1)πx/2L), χ_k(L) = (−1)^(k+1), χ_k'(L) = 0.
        let l = 1.3;
        let b = TwistBasis::clamped_free(l, 20).unwrap();
        for k in 0..20 {
            let beta = (2 * k + 1) as f64 * std::f64::consts::PI / (2.0 * l);
            assert!((b.wavenumber(k) - beta).abs() < 1e-15 * beta);
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert!((b.tip_value(k) - sign).abs() < 1e-14);
            assert!(b.eval(k, l, 1).abs() < 1e-13 * beta);
        }
    }
}
