//! Assumed-mode shape sets of one bending plane of a clamped beam (`docs/model.md` §3, paper eqs. (19)-(20);
//! `docs/model.md` §3.8).
//!
//! A plane's shape set is its **normal modes**, Euler-Bernoulli eigenfunctions of the beam clamped at x = 0,
//!
//! φ_j(x) = C_j [cosh γ_j x − cos γ_j x − σ_j (sinh γ_j x − sin γ_j x)],   φ'''' = γ⁴ φ,
//!
//! optionally followed by **static correction shapes** ([`Corrections`]; see the `corrections` module). The
//! two kinds of normal modes differ in the condition at the tip x = L:
//!
//! * [`BasisKind::ClampedFree`]: free end, φ''(L) = φ'''(L) = 0; λ_j = γ_j L are the roots of
//!   1 + cos λ cosh λ = 0 (1.875104, 4.694091, 7.854757, …).
//! * [`BasisKind::ClampedTipMass`]: a rigid tip body (mass m, first moment s = m·c_x of its centre of mass
//!   c_x beyond the tip, rotary inertia J about the tip point) in the eigenproblem,
//!   EI φ'''(L) = −ω²(m φ(L) + s φ'(L)) and EI φ''(L) = ω²(s φ(L) + J φ'(L)), ω² = γ⁴EI/ρA. With
//!   r = m/(ρAL), c = s/(ρAL²), j = J/(ρAL³) the frequency equation is
//!   1 + cos λ cosh λ + rλ(cos λ sinh λ − sin λ cosh λ) − jλ³(sin λ cosh λ + cos λ sinh λ)
//!   + (rj − c²)λ⁴(1 − cos λ cosh λ) − 2cλ² sin λ sinh λ = 0 (derived in the `frequency` module).
//!
//! The eigenproblem treats each plane separately (J = J_zz for w, J_yy for v). A product of inertia I_yz
//! would couple the two planes' tip conditions, and a centre of mass off the beam axis would couple bending
//! with axial motion and torsion; neither is in the eigenproblem. Both stay in the dynamics, which are
//! exact for any basis: the basis only has to span the right space, and the coupled terms act through the
//! modal constants of the actual mass distribution.
//!
//! **Normalisation.** Every shape has generalised mass ∫ρAφ² + mφ(L)² + 2sφ(L)φ'(L) + Jφ'(L)² = ρAL/4 = μ
//! (the tip body's part is zero for clamped-free) and the sign of φ_j(L) is (−1)^(j+1), counting all
//! shapes of the plane. For the clamped-free basis this is exactly the paper's φ_j(L) = (−1)^(j+1)
//! (eq. (20)), since there ∫φ² = Lφ(L)²/4.
//!
//! **No cancellation.** cosh y − σ sinh y is evaluated as ½[(1 − σ)eʸ + (1 + σ)e⁻ʸ], with the tiny
//! 1 − σ ≈ 2(sin λ − cos λ)e^(−λ) carried as τ = (1 − σ)e^λ, computed without subtraction of large numbers
//! (`docs/model.md` §3). The terms stay O(1) for every mode, so values and derivatives are accurate to
//! ~1e-14 relative up to [`MAX_MODES`] with or without a tip body (tested at the cap).

mod corrections;
mod frequency;
mod torsion;

pub use corrections::{Corrections, MAX_STATIONS};
pub(crate) use frequency::TipRatios;
pub use torsion::TwistBasis;

use crate::error::BasisError;
use corrections::{Field, RitzShapes};
use frequency::{SERIES_LAMBDA, frequency_roots, raw_derivatives, sigma_tau};

/// ∫₀¹ Φ(λξ)² dξ of the unnormalised shape by a 16-point Gauss-Legendre rule, for λ < [`SERIES_LAMBDA`]:
/// Φ² is a power series in λξ whose terms beyond degree 31 are below 1e-20 of it there.
fn integral_of_square(lam: f64, sigma: f64, tau: f64) -> f64 {
    let (nodes, weights) = crate::quadrature::gauss_legendre(16);
    nodes
        .iter()
        .zip(&weights)
        .map(|(x, w)| {
            let phi = raw_derivatives(lam, sigma, tau, 0.5 * lam * (x + 1.0))[0];
            0.5 * w * phi * phi
        })
        .sum()
}

/// Which tip boundary condition the normal modes satisfy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum BasisKind {
    /// Clamped-free eigenfunctions (the paper's choice). A payload enters through the modal constants.
    #[default]
    ClampedFree,
    /// Clamped beam with a rigid tip body (mass, first moment, rotary inertia) in the eigenproblem.
    /// Converges much faster when the tip carries a heavy body: with the link's own payload as the tip
    /// body the mass matrix is exactly μI.
    ClampedTipMass,
}

/// Largest number of normal modes per plane: up to it the shapes evaluate to ~1e-14 relative (values and
/// derivatives, bare beam and heavy tip bodies; tested at the cap), and the root scan brackets every root.
pub const MAX_MODES: usize = 100;

/// The shape set of one bending plane of a clamped beam of length `L` (metres): normal modes first, then
/// the Ritz correction shapes by frequency; see the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeBasis {
    kind: BasisKind,
    length: f64,
    tip: TipRatios,
    /// λ_j = γ_j L of the normal modes, dimensionless.
    lambda: Vec<f64>,
    /// σ_j.
    sigma: Vec<f64>,
    /// τ_j = (1 − σ_j) e^(λ_j).
    tau: Vec<f64>,
    /// C_j, the normalisation factor.
    scale: Vec<f64>,
    ritz: RitzShapes,
}

impl ModeBasis {
    /// Clamped-free eigenfunctions of a beam of length `length` (m), `n` modes.
    pub fn clamped_free(length: f64, n: usize) -> Result<Self, BasisError> {
        Self::new(
            BasisKind::ClampedFree,
            length,
            n,
            [0.0; 3],
            &Corrections::none(),
        )
    }

    /// Clamped-tip-mass eigenfunctions: `mass_ratio` r = m/(ρAL), `inertia_ratio` j = J/(ρAL³), the tip
    /// body's centre of mass at the tip.
    pub fn clamped_tip_mass(
        length: f64,
        n: usize,
        mass_ratio: f64,
        inertia_ratio: f64,
    ) -> Result<Self, BasisError> {
        Self::new(
            BasisKind::ClampedTipMass,
            length,
            n,
            [mass_ratio, 0.0, inertia_ratio],
            &Corrections::none(),
        )
    }

    /// The general shape set: `n` normal modes of `kind` with the tip body `tip` = [r, c, j] =
    /// [m/(ρAL), s/(ρAL²), J/(ρAL³)] (must be zero for clamped-free), followed by the `corrections`.
    ///
    /// # Errors
    /// [`BasisError`] for more than [`MAX_MODES`] modes, a non-physical tip body (negative r or j,
    /// rj < c²), a station outside (0, L) or repeated, correction shapes that the modes already contain or
    /// that depend on each other, or a root not bracketed.
    pub fn new(
        kind: BasisKind,
        length: f64,
        n: usize,
        tip: [f64; 3],
        corrections: &Corrections,
    ) -> Result<Self, BasisError> {
        if n > MAX_MODES {
            return Err(BasisError::TooManyShapes {
                field: "modes",
                requested: n,
                max: MAX_MODES,
                reason: "beyond it the root scan and the shapes' accuracy are not verified",
            });
        }
        let [r, c, j] = tip;
        let tip = TipRatios {
            mass: r,
            moment: c,
            inertia: j,
        };
        validate_tip(kind, tip)?;
        corrections.validate(length)?;
        let lambda = frequency_roots(n, tip)?;
        let mut sigma = Vec::with_capacity(n);
        let mut tau = Vec::with_capacity(n);
        let mut scale = Vec::with_capacity(n);
        for (idx, &lam) in lambda.iter().enumerate() {
            let (s, t) = sigma_tau(lam, tip);
            sigma.push(s);
            tau.push(t);
            // Unnormalised shape Φ (C = 1) at the tip, in units where L = 1 (y = λ x / L).
            let d = raw_derivatives(lam, s, t, lam);
            // ∫_0^1 Φ² dξ by the identity ∫Φ² = [ξ(Φ''² − 2Φ'Φ''' + λ⁴Φ²) + 3ΦΦ''' − Φ'Φ'']_0^1 / (4λ⁴)
            // (derivatives with respect to ξ = x/L; the lower limit vanishes because Φ(0) = Φ'(0) = 0).
            let l4 = lam.powi(4);
            let (p0, p1, p2, p3) = (d[0], d[1] * lam, d[2] * lam * lam, d[3] * lam.powi(3));
            // Its terms are O(λ⁴) and cancel to O(λ⁸) for small λ; there a Gauss rule of Φ² is exact to
            // rounding (Φ is a power series in λξ).
            let int_sq = if lam < SERIES_LAMBDA {
                integral_of_square(lam, s, t)
            } else {
                (p2 * p2 - 2.0 * p1 * p3 + l4 * p0 * p0 + 3.0 * p0 * p3 - p1 * p2) / (4.0 * l4)
            };
            // ∫ρAΦ² + mΦ(L)² + JΦ'(L)² + 2sΦ(L)Φ'(L), over ρAL.
            let gen_mass = int_sq + r * p0 * p0 + j * p1 * p1 + 2.0 * c * p0 * p1;
            let sign = if idx.is_multiple_of(2) { 1.0 } else { -1.0 };
            scale.push((0.25 / gen_mass).sqrt() * sign * p0.signum());
        }
        let mut basis = Self {
            kind,
            length,
            tip,
            lambda,
            sigma,
            tau,
            scale,
            ritz: RitzShapes::default(),
        };
        if !corrections.is_empty() && n > 0 {
            let lam_max = basis.lambda.last().copied().unwrap_or(1.0);
            basis.ritz = RitzShapes::new(
                corrections,
                Field::Bending,
                length,
                tip,
                n,
                lam_max,
                |i, x| basis.mode_derivatives(i, x),
            )?;
        }
        Ok(basis)
    }

    /// The boundary condition at the tip of the normal modes.
    pub fn kind(&self) -> BasisKind {
        self.kind
    }
    /// Number of shapes: normal modes plus correction shapes.
    pub fn len(&self) -> usize {
        self.lambda.len() + self.ritz.len()
    }
    /// `true` if the basis has no shapes (a plane rigid in bending).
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
    /// `true` for the plain clamped-free eigenfunctions (no corrections): the shapes of the closed-form
    /// modal integrals.
    pub fn is_plain_clamped_free(&self) -> bool {
        self.kind == BasisKind::ClampedFree && self.ritz.len() == 0
    }
    /// Beam length L (m).
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Tip-body mass ratio r = m/(ρAL) built into the eigenproblem (0 for clamped-free).
    pub fn mass_ratio(&self) -> f64 {
        self.tip.mass
    }
    /// Tip-body first-moment ratio c = s/(ρAL²) built into the eigenproblem (0 for clamped-free).
    pub fn moment_ratio(&self) -> f64 {
        self.tip.moment
    }
    /// Tip-body rotary-inertia ratio j = J/(ρAL³) about the tip point, built into the eigenproblem (0 for
    /// clamped-free).
    pub fn inertia_ratio(&self) -> f64 {
        self.tip.inertia
    }
    /// Frequency parameter λ_j = γ_j L of shape `j` (0-based): the eigenvalue of a normal mode, the Ritz
    /// value of a correction shape.
    pub fn lambda(&self, j: usize) -> f64 {
        let n = self.lambda.len();
        if j < n {
            self.lambda[j]
        } else {
            self.ritz.lambda[j - n]
        }
    }
    /// Wavenumber γ_j (1/m) of shape `j` (0-based). Its frequency is ω_j = γ_j²√(EI/ρA) (the Ritz
    /// frequency for a correction shape).
    pub fn gamma(&self, j: usize) -> f64 {
        self.lambda(j) / self.length
    }
    /// The largest λ of the normal modes (1 without modes): what a quadrature rule must resolve.
    pub fn lambda_max(&self) -> f64 {
        self.lambda.last().copied().unwrap_or(1.0)
    }
    /// How much the terms of shape `j` cancel: 1 for a normal mode; for a correction shape, the sum of the
    /// mass norms of its static and modal terms over its own norm. Its values are accurate to about
    /// 1e-15 times this factor, relative (a few roundings of its largest terms and of its coefficients);
    /// a correction shape whose factor would exceed 1e9 is refused ([`BasisError::CorrectionCaptured`]).
    /// A correction shape is a static shape minus its modal content, so the factor grows as the retained
    /// modes capture more of that static shape (for the tip force on a clamped-free beam ≈ (nπ)^3.5 after
    /// n modes, 6e8 at 100; faster with a tip body, whose modes already carry tip loads: ≈ 7e8 at 8 modes
    /// for r = 1.8, j = 0.4) and as stations crowd together.
    pub fn cancellation(&self, j: usize) -> f64 {
        let n = self.lambda.len();
        if j < n {
            1.0
        } else {
            self.ritz.cancellation[j - n]
        }
    }
    /// σ_j of normal mode `j` (0-based, j < [`Self::normal_modes`]).
    pub fn sigma(&self, j: usize) -> f64 {
        self.sigma[j]
    }

    /// φ_j and its first four derivatives at `x` (m), 0 ≤ x ≤ L: `[φ, φ', φ'', φ''', φ'''']` in
    /// m⁰, m⁻¹, …, m⁻⁴ (the shapes are dimensionless). At a correction station the derivatives that jump
    /// take their value on the clamp side (x ≤ a).
    pub fn derivatives(&self, j: usize, x: f64) -> [f64; 5] {
        let n = self.lambda.len();
        if j < n {
            self.mode_derivatives(j, x)
        } else {
            self.ritz
                .derivatives(j - n, x, |i, y| self.mode_derivatives(i, y))
        }
    }

    fn mode_derivatives(&self, j: usize, x: f64) -> [f64; 5] {
        let lam = self.lambda[j];
        let g = lam / self.length;
        let d = raw_derivatives(lam, self.sigma[j], self.tau[j], g * x);
        let c = self.scale[j];
        [
            c * d[0],
            c * g * d[1],
            c * g * g * d[2],
            c * g.powi(3) * d[3],
            c * g.powi(4) * d[4],
        ]
    }

    /// The `order`-th derivative (0 ≤ order ≤ 4) of φ_j at `x` (m).
    pub fn eval(&self, j: usize, x: f64, order: usize) -> f64 {
        self.derivatives(j, x)[order]
    }

    /// Tip value φ_j(L).
    pub fn tip_value(&self, j: usize) -> f64 {
        self.eval(j, self.length, 0)
    }

    /// Tip slope φ_j'(L) (1/m).
    pub fn tip_slope(&self, j: usize) -> f64 {
        self.eval(j, self.length, 1)
    }

    /// The points inside (0, L) where the shapes have kinks (the correction stations): a quadrature rule
    /// splits its panels there.
    pub fn kinks(&self) -> Vec<f64> {
        self.ritz
            .kinks()
            .filter(|&a| a > 0.0 && a < self.length)
            .collect()
    }
}

fn validate_tip(kind: BasisKind, tip: TipRatios) -> Result<(), BasisError> {
    let fields = [
        ("tip_body.mass", tip.mass),
        ("tip_body.first_moment", tip.moment),
        ("tip_body.inertia", tip.inertia),
    ];
    if kind == BasisKind::ClampedFree {
        if let Some(&(field, value)) = fields.iter().find(|(_, v)| *v != 0.0) {
            return Err(BasisError::InvalidTipBody {
                field,
                value,
                reason: "clamped-free shapes have no tip body",
            });
        }
        return Ok(());
    }
    for (field, value) in fields {
        if !value.is_finite() || (field != "tip_body.first_moment" && value < 0.0) {
            return Err(BasisError::InvalidTipBody {
                field,
                value,
                reason: "must be finite, and non-negative for a mass or an inertia",
            });
        }
    }
    // J ≥ s²/m: the inertia about the body's own centre of mass, J − s²/m, is not negative.
    if tip.inertia * tip.mass < tip.moment * tip.moment * (1.0 - 1e-12) {
        return Err(BasisError::InvalidTipBody {
            field: "tip_body.inertia",
            value: tip.inertia,
            reason: "below s²/m: negative inertia about the centre of mass",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::CompositeRule;
    use approx::assert_relative_eq;

    #[test]
    fn clamped_free_roots_solve_the_frequency_equation() {
        // Reference: 1 + cos λ cosh λ = 0 (docs/model.md §3), written as cos λ + 1/cosh λ = 0 so that the
        // residual is O(1)-scaled; and the tabulated values 1.875104, 4.694091, 7.854757, 10.995541.
        let b = ModeBasis::clamped_free(1.2, 30).unwrap();
        for j in 0..30 {
            let lam = b.lambda(j);
            assert!(
                (lam.cos() + 1.0 / lam.cosh()).abs() < 1e-12,
                "mode {}",
                j + 1
            );
            // Bracketed in ((j − 1)π, jπ) and tending to (j − ½)π.
            assert!(
                lam > j as f64 * std::f64::consts::PI
                    && lam < (j + 1) as f64 * std::f64::consts::PI
            );
        }
        for (j, r) in [
            1.875104068711961,
            4.694091132974175,
            7.854757438237613,
            10.995540734875467,
        ]
        .iter()
        .enumerate()
        {
            assert_relative_eq!(b.lambda(j), *r, max_relative = 1e-14);
        }
        assert_relative_eq!(
            b.lambda(29),
            29.5 * std::f64::consts::PI,
            max_relative = 1e-14
        );
    }

    #[test]
    fn clamped_free_boundary_conditions_and_normalisation() {
        // Reference: clamped-free BCs φ(0) = φ'(0) = 0, φ''(L) = φ'''(L) = 0; φ_j(L) = (−1)^(j+1) (eq. 20);
        // φ'_j(L) = (−1)^(j+1) σ_j γ_j; for L = 1.2: φ'_1(L) = 1.1471, φ'_2(L) = −3.9840 (docs/model.md §3).
        let l = 1.2;
        let b = ModeBasis::clamped_free(l, 30).unwrap();
        for j in 0..30 {
            let d0 = b.derivatives(j, 0.0);
            let dl = b.derivatives(j, l);
            let g = b.gamma(j);
            assert!(
                d0[0].abs() < 1e-13 && d0[1].abs() / g < 1e-13,
                "clamped end, mode {}",
                j + 1
            );
            assert!(
                dl[2].abs() / g.powi(2) < 1e-11 && dl[3].abs() / g.powi(3) < 1e-11,
                "free end, mode {}",
                j + 1
            );
            let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
            assert_relative_eq!(dl[0], sign, epsilon = 1e-13);
            assert_relative_eq!(dl[1], sign * b.sigma(j) * g, max_relative = 1e-12);
        }
        assert_relative_eq!(b.tip_slope(0), 1.1471, epsilon = 5e-5);
        assert_relative_eq!(b.tip_slope(1), -3.9840, epsilon = 5e-5);
    }

    #[test]
    fn fourth_derivative_is_gamma4_phi_everywhere() {
        // Reference: the Euler-Bernoulli eigen-ODE φ'''' = γ⁴φ, for both bases, modes 1..30.
        for b in [
            ModeBasis::clamped_free(0.8, 30).unwrap(),
            ModeBasis::clamped_tip_mass(0.8, 30, 0.7, 0.02).unwrap(),
        ] {
            for j in 0..30 {
                for k in 0..=20 {
                    let x = 0.8 * k as f64 / 20.0;
                    let d = b.derivatives(j, x);
                    assert_relative_eq!(
                        d[4],
                        b.gamma(j).powi(4) * d[0],
                        epsilon = 1e-11 * b.gamma(j).powi(4)
                    );
                }
            }
        }
    }

    #[test]
    fn tip_mass_root_matches_closed_frequency_equation() {
        // Reference: 1 + cos λ cosh λ + rλ(cos λ sinh λ − sin λ cosh λ) = 0; λ₁ = 1.2479 at r = 1
        // (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-8; docs/model.md §8.3).
        let b = ModeBasis::clamped_tip_mass(1.0, 3, 1.0, 0.0).unwrap();
        let lam = b.lambda(0);
        let f =
            1.0 + lam.cos() * lam.cosh() + lam * (lam.cos() * lam.sinh() - lam.sin() * lam.cosh());
        assert!(f.abs() < 1e-13, "residual {f}");
        assert_relative_eq!(lam, 1.2479, epsilon = 5e-5);
    }

    #[test]
    fn tip_mass_basis_satisfies_its_boundary_conditions_and_is_mass_orthonormal() {
        // Reference: the tip BCs φ'' = (J γ⁴/ρA) φ', φ''' = −(m γ⁴/ρA) φ, and orthogonality of eigenfunctions
        // with respect to the mass operator ρA + m δ(x−L) + J δ'-terms: ∫ρAφ_iφ_j + mφ_iφ_j + Jφ'_iφ'_j = μδ_ij.
        let (l, rho_a, m, jp): (f64, f64, f64, f64) = (0.9, 0.4, 0.3, 0.004);
        let (r, jr) = (m / (rho_a * l), jp / (rho_a * l.powi(3)));
        let b = ModeBasis::clamped_tip_mass(l, 12, r, jr).unwrap();
        let rule = CompositeRule::new(0.0, l, 8, 24);
        let mu = rho_a * l / 4.0;
        for i in 0..12 {
            let gi4 = b.gamma(i).powi(4);
            let d = b.derivatives(i, l);
            assert_relative_eq!(
                d[2],
                jp * gi4 / rho_a * d[1],
                epsilon = 1e-10 * b.gamma(i).powi(2)
            );
            assert_relative_eq!(
                d[3],
                -m * gi4 / rho_a * d[0],
                epsilon = 1e-10 * b.gamma(i).powi(3)
            );
            let sign = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
            assert!(d[0] * sign > 0.0);
            for j in 0..12 {
                let dj = b.derivatives(j, l);
                let mass = rho_a * rule.integrate(|x| b.eval(i, x, 0) * b.eval(j, x, 0))
                    + m * d[0] * dj[0]
                    + jp * d[1] * dj[1];
                let want = if i == j { mu } else { 0.0 };
                assert_relative_eq!(mass, want, epsilon = 1e-12 * mu);
            }
        }
    }

    #[test]
    fn heavy_payload_pushes_the_first_root_down() {
        // Reference: for r ≫ 1 the first mode is a mass on a massless cantilever, λ₁⁴ ≈ 3/(r + 0.2357)
        // (Rayleigh with the static deflection shape; Blevins table 8-8).
        let r: f64 = 1e4;
        let b = ModeBasis::clamped_tip_mass(1.0, 2, r, 0.0).unwrap();
        assert_relative_eq!(
            b.lambda(0),
            (3.0 / (r + 0.2357)).powf(0.25),
            max_relative = 1e-5
        );
    }

    #[test]
    fn a_billion_times_the_beam_keeps_the_tip_conditions_and_the_mass_normalisation() {
        // Reference: the tip BCs and the mass normalisation of the test above, at r = 1e9, j = 1e3 (λ₁ =
        // 7.4e-3, evaluated from the series), and the series combinations against std's cosh ± cos,
        // sinh ± sin where those do not cancel (y near 1, a few ulps).
        for y in [0.6, 0.8, 0.999_999] {
            let [a, b, c, d] = frequency::combinations(y);
            let direct = [
                y.cosh() + y.cos(),
                y.sinh() + y.sin(),
                y.cosh() - y.cos(),
                y.sinh() - y.sin(),
            ];
            for (s, t) in [a, b, c, d].iter().zip(direct) {
                assert_relative_eq!(*s, t, max_relative = 1e-14);
            }
        }
        let (l, rho_a): (f64, f64) = (0.9, 0.4);
        let (m, jp) = (1e9 * rho_a * l, 1e3 * rho_a * l.powi(3));
        let b = ModeBasis::clamped_tip_mass(l, 4, 1e9, 1e3).unwrap();
        assert!(b.lambda(0) < 1e-2);
        let rule = CompositeRule::new(0.0, l, 8, 24);
        let mu = rho_a * l / 4.0;
        for i in 0..4 {
            let gi4 = b.gamma(i).powi(4);
            let d = b.derivatives(i, l);
            // φ''(L) is small beside the curvature at the clamp for the heavy body's mode: scale by both.
            let scale2 =
                (d[2].abs().max(jp * gi4 / rho_a * d[1].abs())).max(b.eval(i, 0.0, 2).abs());
            let scale3 = d[3].abs().max(m * gi4 / rho_a * d[0].abs());
            // The generalised mass ∫ρAφ² + mφ(L)² + Jφ'(L)² = μ of every mode.
            let mass = rho_a * rule.integrate(|x| b.eval(i, x, 0).powi(2))
                + m * d[0] * d[0]
                + jp * d[1] * d[1];
            assert_relative_eq!(mass, mu, epsilon = 1e-12 * mu);
            // The tip conditions of the series-evaluated first mode (the higher ones, λ > 0.25, keep the
            // exponential form, whose φ(L) ≈ 0 beside a body this heavy is a difference of O(1) terms).
            if i > 0 {
                continue;
            }
            assert!(
                (d[2] - jp * gi4 / rho_a * d[1]).abs() < 1e-12 * scale2,
                "mode {i}"
            );
            assert!(
                (d[3] + m * gi4 / rho_a * d[0]).abs() < 1e-12 * scale3,
                "mode {i}"
            );
        }
    }
}
