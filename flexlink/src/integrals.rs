//! Modal integrals of a [`ModeBasis`] over 0 ≤ x ≤ L (`docs/model.md` §3).
//!
//! Two independent routes, cross-checked in the tests to 1e-12:
//! * [`ModalIntegrals::closed_form`], the closed forms of `docs/model.md` §3 (plain clamped-free basis);
//! * [`ModalIntegrals::quadrature`], composite Gauss-Legendre quadrature (any basis), its panels split at
//!   the kinks of correction shapes so that every piece is smooth.

use crate::basis::ModeBasis;
use crate::quadrature::CompositeRule;
use nalgebra::{DMatrix, DVector};

/// The integrals of products of mode shapes that the modal constants are made of (matrices n×n,
/// vectors n, n = number of modes in the basis; SI units with L in metres).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalIntegrals {
    /// ∫φ_j dx (m).
    pub phi: DVector<f64>,
    /// ∫x φ_j dx (m²).
    pub x_phi: DVector<f64>,
    /// ∫φ_iφ_j dx (m).
    pub phi_phi: DMatrix<f64>,
    /// S_ij = ∫φ'_iφ'_j dx (1/m): foreshortening u_L = −½(qᵀSq + pᵀSp).
    pub slope: DMatrix<f64>,
    /// P1_ij = ∫(L − x)φ'_iφ'_j dx (dimensionless): axial gravity stiffness.
    pub p1: DMatrix<f64>,
    /// P2_ij = ∫(L² − x²)φ'_iφ'_j dx (m): centrifugal stiffness.
    pub p2: DMatrix<f64>,
    /// ∫φ''_iφ''_j dx (1/m³): bending stiffness over EI.
    pub curvature: DMatrix<f64>,
    /// φ_j(L).
    pub tip_value: DVector<f64>,
    /// φ'_j(L) (1/m).
    pub tip_slope: DVector<f64>,
}

impl ModalIntegrals {
    /// The closed forms of `docs/model.md` §3, for the plain clamped-free basis; `None` for other bases.
    ///
    /// With λ = γL, e_ij = (−1)^(i+j), D = γ_i⁴ − γ_j⁴, Δ = σ_iγ_i − σ_jγ_j, P = γ_i²γ_j²:
    /// ∫φ_iφ_j = (L/4)δ_ij, ∫φ''_iφ''_j = (γ_i⁴L/4)δ_ij, ∫φ_j = σ_j/γ_j, ∫xφ_j = 1/γ_j²,
    /// S_ii = ¼σγ(2 + σλ), S_ij = [e(γ_i⁴γ_jσ_j − γ_j⁴γ_iσ_i) − PΔ]/D,
    /// P1_ii = ¼(2 − σλ + ½(σλ)²), P1_ij = P[2(γ_i² − eγ_j²)² − LDΔ]/D²,
    /// P2_ii = (L/4)(5/2 − σλ + ⅔(σλ)²), P2_ij = −LP[LDΔ + 8eP]/D².
    pub fn closed_form(basis: &ModeBasis) -> Option<Self> {
        if !basis.is_plain_clamped_free() {
            return None;
        }
        let n = basis.len();
        let l = basis.length();
        let g: Vec<f64> = (0..n).map(|j| basis.gamma(j)).collect();
        let s: Vec<f64> = (0..n).map(|j| basis.sigma(j)).collect();
        let sign = |j: usize| if j.is_multiple_of(2) { 1.0 } else { -1.0 };
        let mut slope = DMatrix::zeros(n, n);
        let mut p1 = DMatrix::zeros(n, n);
        let mut p2 = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    let sl = s[i] * g[i] * l;
                    slope[(i, i)] = 0.25 * s[i] * g[i] * (2.0 + sl);
                    p1[(i, i)] = 0.25 * (2.0 - sl + 0.5 * sl * sl);
                    p2[(i, i)] = 0.25 * l * (2.5 - sl + 2.0 / 3.0 * sl * sl);
                } else {
                    let e = sign(i) * sign(j);
                    let d = g[i].powi(4) - g[j].powi(4);
                    let delta = s[i] * g[i] - s[j] * g[j];
                    let p = g[i].powi(2) * g[j].powi(2);
                    slope[(i, j)] = (e * (g[i].powi(4) * g[j] * s[j] - g[j].powi(4) * g[i] * s[i])
                        - p * delta)
                        / d;
                    p1[(i, j)] = p
                        * (2.0 * (g[i].powi(2) - e * g[j].powi(2)).powi(2) - l * d * delta)
                        / (d * d);
                    p2[(i, j)] = -l * p * (l * d * delta + 8.0 * e * p) / (d * d);
                }
            }
        }
        Some(Self {
            phi: DVector::from_fn(n, |j, _| s[j] / g[j]),
            x_phi: DVector::from_fn(n, |j, _| 1.0 / g[j].powi(2)),
            phi_phi: DMatrix::from_diagonal_element(n, n, 0.25 * l),
            slope,
            p1,
            p2,
            curvature: DMatrix::from_fn(
                n,
                n,
                |i, j| if i == j { 0.25 * l * g[i].powi(4) } else { 0.0 },
            ),
            tip_value: DVector::from_fn(n, |j, _| sign(j)),
            tip_slope: DVector::from_fn(n, |j, _| sign(j) * s[j] * g[j]),
        })
    }

    /// Composite Gauss-Legendre quadrature with enough panels to resolve the highest mode (24 points per
    /// panel and at least one panel per 4 rad of γ_n L, split at the kinks); exact to ~1e-14 relative for
    /// any basis.
    pub fn quadrature(basis: &ModeBasis) -> Self {
        Self::quadrature_on(
            basis,
            &beam_rule(basis.length(), basis.lambda_max(), &basis.kinks()),
        )
    }

    /// [`Self::quadrature`] on a given rule over [0, L].
    pub(crate) fn quadrature_on(basis: &ModeBasis, rule: &CompositeRule) -> Self {
        let n = basis.len();
        let l = basis.length();
        let nodes = rule.nodes.len();
        // Values and derivatives of all modes at all nodes.
        let table: Vec<Vec<[f64; 5]>> = (0..n)
            .map(|j| {
                rule.nodes
                    .iter()
                    .map(|&x| basis.derivatives(j, x))
                    .collect()
            })
            .collect();
        let weighted = |order_a: usize, order_b: usize, weight: &dyn Fn(f64) -> f64| {
            DMatrix::from_fn(n, n, |i, j| {
                (0..nodes)
                    .map(|k| {
                        rule.weights[k]
                            * weight(rule.nodes[k])
                            * table[i][k][order_a]
                            * table[j][k][order_b]
                    })
                    .sum()
            })
        };
        Self {
            phi: DVector::from_fn(n, |j, _| {
                (0..nodes).map(|k| rule.weights[k] * table[j][k][0]).sum()
            }),
            x_phi: DVector::from_fn(n, |j, _| {
                (0..nodes)
                    .map(|k| rule.weights[k] * rule.nodes[k] * table[j][k][0])
                    .sum()
            }),
            phi_phi: weighted(0, 0, &|_| 1.0),
            slope: weighted(1, 1, &|_| 1.0),
            p1: weighted(1, 1, &|x| l - x),
            p2: weighted(1, 1, &|x| l * l - x * x),
            curvature: weighted(2, 2, &|_| 1.0),
            tip_value: DVector::from_fn(n, |j, _| basis.tip_value(j)),
            tip_slope: DVector::from_fn(n, |j, _| basis.tip_slope(j)),
        }
    }

    /// Closed forms where the basis has them, quadrature otherwise.
    pub fn new(basis: &ModeBasis) -> Self {
        Self::closed_form(basis).unwrap_or_else(|| Self::quadrature(basis))
    }

    /// Closed forms where the basis has them, quadrature on `rule` otherwise.
    pub(crate) fn on(basis: &ModeBasis, rule: &CompositeRule) -> Self {
        Self::closed_form(basis).unwrap_or_else(|| Self::quadrature_on(basis, rule))
    }
}

/// ∫φ_a φ_bᵀ dx (n_a × n_b, m) of two bases on one beam: the cross-plane mass block. A leading block of the
/// closed form (L/4)δ when both are plain clamped-free, quadrature on `rule` otherwise.
pub(crate) fn cross_phi_phi(a: &ModeBasis, b: &ModeBasis, rule: &CompositeRule) -> DMatrix<f64> {
    let (na, nb) = (a.len(), b.len());
    if a.is_plain_clamped_free() && b.is_plain_clamped_free() {
        let l = a.length();
        return DMatrix::from_fn(na, nb, |i, j| if i == j { 0.25 * l } else { 0.0 });
    }
    let ta: Vec<Vec<f64>> = (0..na)
        .map(|i| rule.nodes.iter().map(|&x| a.eval(i, x, 0)).collect())
        .collect();
    let tb: Vec<Vec<f64>> = (0..nb)
        .map(|j| rule.nodes.iter().map(|&x| b.eval(j, x, 0)).collect())
        .collect();
    DMatrix::from_fn(na, nb, |i, j| {
        (0..rule.nodes.len())
            .map(|k| rule.weights[k] * 1.0 * ta[i][k] * tb[j][k])
            .sum()
    })
}

/// The composite rule on [0, `upto`] of a beam whose shapes oscillate up to λ = `lam_max` and have kinks at
/// `kinks`: 4 + ⌈λ_max/4⌉ panels of 24 Gauss points over the whole length's share, split at the kinks.
pub(crate) fn beam_rule(upto: f64, lam_max: f64, kinks: &[f64]) -> CompositeRule {
    let panels = 4 + (lam_max / 4.0).ceil() as usize;
    CompositeRule::split(0.0, upto, panels, 24, kinks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn assert_matrix_close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
        let scale = b.amax().max(1e-300);
        let err = (a - b).amax() / scale;
        assert!(err <= tol, "{what}: max rel. error {err:.2e} > {tol:.0e}");
    }

    #[test]
    fn closed_forms_equal_quadrature_to_1e12_for_30_modes() {
        // Reference: docs/model.md §3 closed forms against the composite Gauss-Legendre route.
        for l in [1.2, 0.35, 3.0] {
            let b = ModeBasis::clamped_free(l, 30).unwrap();
            let cf = ModalIntegrals::closed_form(&b).unwrap();
            let qd = ModalIntegrals::quadrature(&b);
            // Row-by-row scaling: the entries grow like γ⁴, so compare each block with its own magnitude.
            assert_matrix_close(&cf.phi_phi, &qd.phi_phi, 1e-12, "∫φφ = (L/4)δ");
            assert_matrix_close(&cf.slope, &qd.slope, 1e-12, "S = ∫φ'φ'");
            assert_matrix_close(&cf.p1, &qd.p1, 1e-12, "P1 = ∫(L−x)φ'φ'");
            assert_matrix_close(&cf.p2, &qd.p2, 1e-12, "P2 = ∫(L²−x²)φ'φ'");
            assert_matrix_close(&cf.curvature, &qd.curvature, 1e-12, "∫φ''φ'' = (γ⁴L/4)δ");
            for j in 0..30 {
                assert_relative_eq!(cf.phi[j], qd.phi[j], epsilon = 1e-12 * cf.phi.amax());
                assert_relative_eq!(cf.x_phi[j], qd.x_phi[j], epsilon = 1e-12 * cf.x_phi.amax());
                assert_relative_eq!(cf.tip_value[j], qd.tip_value[j], epsilon = 1e-13);
                assert_relative_eq!(cf.tip_slope[j], qd.tip_slope[j], max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn southwell_coefficients_from_p2() {
        // Reference: Southwell coefficients at zero hub radius, K_S,i = (2/L)·P2_ii/... in the form of
        // docs/model.md §3.5, K_S,i = 5/4 − σλ/2 + (σλ)²/3: 1.1933, 6.4782, 17.860.
        let b = ModeBasis::clamped_free(1.0, 3).unwrap();
        let cf = ModalIntegrals::closed_form(&b).unwrap();
        // −κ_ii = (ρA/2μ) P2_ii with μ = ρAL/4 → K_S = 2 P2_ii / L.
        for (i, want) in [1.1933, 6.4782, 17.860].iter().enumerate() {
            assert_relative_eq!(2.0 * cf.p2[(i, i)], *want, max_relative = 5e-5);
        }
    }
}

#[cfg(test)]
mod basis_tests {
    use super::*;
    use crate::basis::{BasisKind, Corrections};

    #[test]
    fn quadrature_is_converged_and_orthogonal_for_every_basis() {
        // Reference: (1) the same integrals on a rule with three times the panels agree to 1e-13 of each
        // block's size (the default rule is converged); (2) the bases are K-orthogonal, ∫φ''φ''ᵀ =
        // diag(γ⁴)L/4, which holds exactly for eigenfunctions and Ritz vectors alike. A correction shape is
        // a static shape minus its modal content, so its values carry the rounding of its terms,
        // ≈ 1e-15 × [`ModeBasis::cancellation`]; the tolerances add 4e-15 × the largest factor.
        let corr = Corrections::tip().with_stations([0.37]);
        let l = 1.1;
        for (kind, tip, corr) in [
            (BasisKind::ClampedFree, [0.0; 3], Corrections::none()),
            (BasisKind::ClampedFree, [0.0; 3], corr.clone()),
            (
                BasisKind::ClampedTipMass,
                [0.8, 0.1, 0.05],
                Corrections::none(),
            ),
            (BasisKind::ClampedTipMass, [0.8, 0.1, 0.05], corr.clone()),
        ] {
            let b = ModeBasis::new(kind, l, 6, tip, &corr).unwrap();
            let cancellation = 4e-15 * (0..b.len()).map(|j| b.cancellation(j)).fold(0.0, f64::max);
            let coarse = ModalIntegrals::quadrature(&b);
            let panels = 3 * (4 + (b.lambda_max() / 4.0).ceil() as usize);
            let fine = ModalIntegrals::quadrature_on(
                &b,
                &CompositeRule::split(0.0, l, panels, 24, &b.kinks()),
            );
            for (a, f, what) in [
                (&coarse.phi_phi, &fine.phi_phi, "∫φφ"),
                (&coarse.slope, &fine.slope, "S"),
                (&coarse.p1, &fine.p1, "P1"),
                (&coarse.p2, &fine.p2, "P2"),
                (&coarse.curvature, &fine.curvature, "∫φ''φ''"),
            ] {
                let err = (a - f).amax() / f.amax();
                let tol = 1e-13 + cancellation;
                println!(
                    "{kind:?} ({} shapes), {what}: {err:.1e} (tolerance {tol:.1e})",
                    b.len()
                );
                assert!(
                    err < tol,
                    "{kind:?} ({} shapes), {what}: {err:.1e}",
                    b.len()
                );
            }
            let kmax = coarse.curvature.amax();
            for i in 0..b.len() {
                for j in 0..b.len() {
                    let want = if i == j {
                        0.25 * l * b.gamma(i).powi(4)
                    } else {
                        0.0
                    };
                    let err = (coarse.curvature[(i, j)] - want).abs() / kmax;
                    assert!(err < 1e-12 + cancellation, "{kind:?}: K[{i},{j}] {err:.1e}");
                }
            }
        }
    }
}
