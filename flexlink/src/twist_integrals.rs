//! Modal integrals of the twist shapes χ over 0 ≤ x ≤ L, and the slope integrals that couple the twist
//! with bending through the sections' polar inertia (`docs/model.md` §9).
//!
//! For the plain clamped-free sines χ_k = sin β_k x, β_kL = (2k − 1)π/2, the twist's own integrals have
//! closed forms, ∫χ_iχ_j = (L/2)δ_ij, ∫χ'_iχ'_j = β_i²(L/2)δ_ij, ∫χ_k = 1/β_k, χ_k(L) = (−1)^(k+1); every
//! other basis, and the integrals mixing bending slopes φ' with χ, use composite Gauss-Legendre quadrature
//! (cross-checked against the closed forms in the tests).

use crate::basis::{ModeBasis, TwistBasis};
use crate::quadrature::CompositeRule;
use nalgebra::{DMatrix, DVector};

/// The integrals of the twist shapes (n_t of them) and of their products with the bending slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistIntegrals {
    /// ∫χ_k dx (m).
    pub chi: DVector<f64>,
    /// ∫χ_iχ_j dx (m).
    pub chi_chi: DMatrix<f64>,
    /// ∫χ'_iχ'_j dx (1/m): the twist's stiffness over GJ.
    pub dchi_dchi: DMatrix<f64>,
    /// χ_k(L).
    pub tip_value: DVector<f64>,
    /// ∫φ'_w,i χ_k dx (n_w × n_t, dimensionless).
    pub slope_w: DMatrix<f64>,
    /// ∫φ'_v,i χ_k dx (n_v × n_t, dimensionless).
    pub slope_v: DMatrix<f64>,
    /// ∫φ'_w,i φ'_v,j dx (n_w × n_v, 1/m).
    pub slope_wv: DMatrix<f64>,
}

/// The twist's own integrals: closed forms for the plain clamped-free sines, `None` otherwise.
pub(crate) fn closed_form(t: &TwistBasis) -> Option<[DMatrix<f64>; 4]> {
    if !t.is_plain_clamped_free() {
        return None;
    }
    let n = t.len();
    let l = t.length();
    let beta: Vec<f64> = (0..n).map(|k| t.wavenumber(k)).collect();
    let sign = |k: usize| if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    Some([
        DMatrix::from_fn(n, 1, |k, _| 1.0 / beta[k]),
        DMatrix::from_diagonal_element(n, n, 0.5 * l),
        DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                0.5 * l * beta[i] * beta[i]
            } else {
                0.0
            }
        }),
        DMatrix::from_fn(n, 1, |k, _| sign(k)),
    ])
}

/// Values of order `order` of shapes `0..n` of `eval` at every node of `rule`.
fn table(n: usize, rule: &CompositeRule, eval: impl Fn(usize, f64) -> f64) -> Vec<Vec<f64>> {
    (0..n)
        .map(|j| rule.nodes.iter().map(|&x| eval(j, x)).collect())
        .collect()
}

/// Σ_k w_k a_i(x_k) b_j(x_k) for all i, j.
fn products(a: &[Vec<f64>], b: &[Vec<f64>], w: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(a.len(), b.len(), |i, j| {
        (0..w.len()).map(|k| w[k] * a[i][k] * b[j][k]).sum()
    })
}

impl TwistIntegrals {
    /// The integrals on `rule` (over [0, L], resolving the highest mode of every field and split at their
    /// kinks), closed forms where the twist basis has them.
    pub(crate) fn new(t: &TwistBasis, w: &ModeBasis, v: &ModeBasis, rule: &CompositeRule) -> Self {
        let (nt, nw, nv) = (t.len(), w.len(), v.len());
        let chi = table(nt, rule, |k, x| t.eval(k, x, 0));
        let dchi = table(nt, rule, |k, x| t.eval(k, x, 1));
        let dw = table(nw, rule, |i, x| w.eval(i, x, 1));
        let dv = table(nv, rule, |i, x| v.eval(i, x, 1));
        let wts = &rule.weights;
        let slope_wv = if w.is_plain_clamped_free() && v.is_plain_clamped_free() {
            // Both planes' shapes are the same functions: the leading block of one plane's S.
            let full = if nw >= nv { &dw } else { &dv };
            let s = products(full, full, wts);
            s.view((0, 0), (nw, nv)).into_owned()
        } else {
            products(&dw, &dv, wts)
        };
        let (chi_int, chi_chi, dchi_dchi, tip_value) = match closed_form(t) {
            Some([c, m, k, tv]) => (c.column(0).into_owned(), m, k, tv.column(0).into_owned()),
            None => (
                DVector::from_fn(nt, |k, _| (0..wts.len()).map(|i| wts[i] * chi[k][i]).sum()),
                products(&chi, &chi, wts),
                products(&dchi, &dchi, wts),
                DVector::from_fn(nt, |k, _| t.tip_value(k)),
            ),
        };
        Self {
            chi: chi_int,
            chi_chi,
            dchi_dchi,
            tip_value,
            slope_w: products(&dw, &chi, wts),
            slope_v: products(&dv, &chi, wts),
            slope_wv,
        }
    }

    /// The same integrals, all by quadrature on `rule` (for the cross-check of the closed forms).
    #[cfg(test)]
    pub(crate) fn quadrature(
        t: &TwistBasis,
        w: &ModeBasis,
        v: &ModeBasis,
        rule: &CompositeRule,
    ) -> Self {
        let nt = t.len();
        let chi = table(nt, rule, |k, x| t.eval(k, x, 0));
        let dchi = table(nt, rule, |k, x| t.eval(k, x, 1));
        let dw = table(w.len(), rule, |i, x| w.eval(i, x, 1));
        let dv = table(v.len(), rule, |i, x| v.eval(i, x, 1));
        let wts = &rule.weights;
        Self {
            chi: DVector::from_fn(nt, |k, _| (0..wts.len()).map(|i| wts[i] * chi[k][i]).sum()),
            chi_chi: products(&chi, &chi, wts),
            dchi_dchi: products(&dchi, &dchi, wts),
            tip_value: DVector::from_fn(nt, |k, _| t.tip_value(k)),
            slope_w: products(&dw, &chi, wts),
            slope_v: products(&dv, &chi, wts),
            slope_wv: products(&dw, &dv, wts),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::{BasisKind, Corrections};
    use crate::integrals::beam_rule;

    fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
        let err = (a - b).amax() / b.amax().max(1e-300);
        assert!(err <= tol, "{what}: {err:.1e}");
    }

    #[test]
    fn closed_forms_equal_quadrature_for_30_twist_modes() {
        // Reference: the closed forms of the module docs against composite Gauss-Legendre quadrature, 1e-12
        // of each block's size; the cross blocks ∫φ'χ against a rule with three times the panels.
        for l in [1.2, 0.35, 3.0] {
            let t = TwistBasis::clamped_free(l, 30).unwrap();
            let w = ModeBasis::clamped_free(l, 8).unwrap();
            let v = ModeBasis::clamped_free(l, 5).unwrap();
            let lam = t.lambda_max().max(w.lambda_max());
            let rule = beam_rule(l, lam, &[]);
            let cf = TwistIntegrals::new(&t, &w, &v, &rule);
            let qd = TwistIntegrals::quadrature(&t, &w, &v, &rule);
            close(&cf.chi_chi, &qd.chi_chi, 1e-12, "∫χχ");
            close(&cf.dchi_dchi, &qd.dchi_dchi, 1e-12, "∫χ'χ'");
            close(
                &DMatrix::from_column_slice(30, 1, cf.chi.as_slice()),
                &DMatrix::from_column_slice(30, 1, qd.chi.as_slice()),
                1e-12,
                "∫χ",
            );
            close(&cf.slope_wv, &qd.slope_wv, 1e-12, "∫φ'_wφ'_v");
            let fine = CompositeRule::new(0.0, l, 3 * (4 + (lam / 4.0).ceil() as usize), 24);
            let qf = TwistIntegrals::quadrature(&t, &w, &v, &fine);
            close(&cf.slope_w, &qf.slope_w, 1e-13, "∫φ'_wχ");
            close(&cf.slope_v, &qf.slope_v, 1e-13, "∫φ'_vχ");
        }
    }

    #[test]
    fn every_twist_basis_is_k_orthogonal() {
        // Reference: eigenfunctions and Ritz vectors of the same operator are orthogonal in its stiffness,
        // ∫χ'_iχ'_j = β_i²(L/2)δ_ij (normal modes and correction shapes alike).
        let l = 0.9;
        for (kind, j, corr) in [
            (BasisKind::ClampedFree, 0.0, Corrections::tip()),
            (BasisKind::ClampedTipMass, 0.6, Corrections::none()),
            (
                BasisKind::ClampedTipMass,
                0.6,
                Corrections::tip().with_stations([0.4]),
            ),
        ] {
            let t = TwistBasis::new(kind, l, 5, j, &corr).unwrap();
            let w = ModeBasis::clamped_free(l, 1).unwrap();
            let rule = beam_rule(l, t.lambda_max(), &t.kinks());
            let q = TwistIntegrals::new(&t, &w, &w, &rule);
            let kmax = q.dchi_dchi.amax();
            for a in 0..t.len() {
                for b in 0..t.len() {
                    let want = if a == b {
                        0.5 * l * t.wavenumber(a).powi(2)
                    } else {
                        0.0
                    };
                    assert!(
                        (q.dchi_dchi[(a, b)] - want).abs() < 1e-12 * kmax,
                        "{kind:?}: K[{a},{b}]"
                    );
                }
            }
        }
    }
}
