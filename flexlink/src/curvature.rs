//! The curvature's fourth-order strain energy V₄ (`docs/model.md` §2.8).
//!
//! For an inextensible beam whose sections do not turn about the neutral line (no twist), the bending
//! curvatures to third order in the slopes are
//!
//! ```text
//! κ_w = w'' + ½w'²w'' + w'v'v'' + γv'',   κ_v = v'' + ½v'²v'' − γw'',   γ(x) = −∫₀ˣ w''v' dξ,
//! ```
//!
//! and the strain energy ½∫(EI_z κ_w² + EI_y κ_v²) exceeds the second-order ½∫(EI_z w''² + EI_y v''²) by
//!
//! ```text
//! V₄ = ½∫[EI_z (w'w'' + v'v'')² + (EI_y − EI_z)(v'v'')² + 2(EI_z − EI_y) γ w''v''] dx.
//! ```
//!
//! Each factor is a quadratic form in the bending coordinates η = [q; p], so with the pair products
//! ζ = (η_a η_b)_{a ≤ b}, V₄ = ½ζᵀCζ with a constant symmetric C, integrated once here by the modal
//! integrals' quadrature. C splits into the pairs within a plane (q q and p p) and the pairs across the
//! planes (q p), which never meet: the first block carries the first two terms, the second the γ term,
//! which vanishes for equal stiffnesses. The twist coordinates take no part.

use crate::basis::ModeBasis;
use crate::quadrature::CompositeRule;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// V₄ = ½ζᵀCζ of one link (module docs), block-diagonal over the pairs within a plane and across them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvatureEnergy {
    /// The pairs (a, b), a ≤ b, within a plane: w with w, then v with v.
    same: Vec<(usize, usize)>,
    /// The pairs (a, b) of a w coordinate a with a v coordinate b (η indices).
    cross: Vec<(usize, usize)>,
    /// C on the `same` pairs (N·m², the units of EI times those of ζ⁻²).
    c_same: DMatrix<f64>,
    /// C on the `cross` pairs; empty when EI_z = EI_y or a plane has no shapes.
    c_cross: DMatrix<f64>,
}

/// The pairs (a, b), a ≤ b, of `0..n` shifted by `offset`.
fn pairs_of(n: usize, offset: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).flat_map(move |a| (a..n).map(move |b| (offset + a, offset + b)))
}

impl CurvatureEnergy {
    /// C by the rule `rule` on [0, L] (the modal integrals' rule, split at the correction stations);
    /// `ei_z`, `ei_y` the bending stiffnesses of w and v (N·m²). γ at each node is the running integral of
    /// the rule's samples ([`CompositeRule::prefix_integrals`]).
    pub(crate) fn new(
        basis_w: &ModeBasis,
        basis_v: &ModeBasis,
        ei_z: f64,
        ei_y: f64,
        rule: &CompositeRule,
    ) -> Self {
        let (nw, nv) = (basis_w.len(), basis_v.len());
        let same: Vec<_> = pairs_of(nw, 0).chain(pairs_of(nv, nw)).collect();
        let with_cross = nw > 0 && nv > 0 && ei_z != ei_y;
        let cross: Vec<_> = if with_cross {
            (0..nw)
                .flat_map(|a| (0..nv).map(move |b| (a, nw + b)))
                .collect()
        } else {
            Vec::new()
        };
        let mut c_same = DMatrix::zeros(same.len(), same.len());
        let mut c_cross = DMatrix::zeros(cross.len(), cross.len());
        // φ' and φ'' of every shape at every node, one evaluation of the shape each.
        let slopes = |b: &ModeBasis| -> (DMatrix<f64>, DMatrix<f64>) {
            let mut d1 = DMatrix::zeros(rule.nodes.len(), b.len());
            let mut d2 = DMatrix::zeros(rule.nodes.len(), b.len());
            for (g, &x) in rule.nodes.iter().enumerate() {
                for j in 0..b.len() {
                    let d = b.derivatives(j, x);
                    (d1[(g, j)], d2[(g, j)]) = (d[1], d[2]);
                }
            }
            (d1, d2)
        };
        let ((w1, w2), (v1, v2)) = (slopes(basis_w), slopes(basis_v));
        // Γ(x_g) = ∫₀^{x_g} φ_w''φ_v'ᵀ at every node, entry (i, j) in column i·n_v + j.
        let gamma = if with_cross {
            let f = DMatrix::from_fn(rule.nodes.len(), nw * nv, |g, c| {
                w2[(g, c / nv)] * v1[(g, c % nv)]
            });
            rule.prefix_integrals(&f)
        } else {
            DMatrix::zeros(0, 0)
        };
        // The pair vector α of a symmetric form ηᵀAη = Σ_{a≤b} α_ab η_a η_b.
        let pair_weight = |a: usize, b: usize| if a == b { 1.0 } else { 2.0 };
        let mut alpha_a = vec![0.0; same.len()];
        let mut alpha_c = vec![0.0; same.len()];
        let mut alpha_b = vec![0.0; cross.len()];
        let mut alpha_g = vec![0.0; cross.len()];
        for (g, &wt) in rule.weights.iter().enumerate() {
            // w'w'' + v'v'' and v'v'' on the same-plane pairs.
            for (k, &(a, b)) in same.iter().enumerate() {
                let (sym, c_only) = if a < nw {
                    (
                        0.5 * (w1[(g, a)] * w2[(g, b)] + w1[(g, b)] * w2[(g, a)]),
                        0.0,
                    )
                } else {
                    let (i, j) = (a - nw, b - nw);
                    let s = 0.5 * (v1[(g, i)] * v2[(g, j)] + v1[(g, j)] * v2[(g, i)]);
                    (s, s)
                };
                alpha_a[k] = pair_weight(a, b) * sym;
                alpha_c[k] = pair_weight(a, b) * c_only;
            }
            for (i, ai) in alpha_a.iter().enumerate() {
                for (j, aj) in alpha_a.iter().enumerate() {
                    c_same[(i, j)] +=
                        wt * (ei_z * ai * aj + (ei_y - ei_z) * alpha_c[i] * alpha_c[j]);
                }
            }
            if with_cross {
                // w''v'' = qᵀ(φ_w''φ_v''ᵀ)p and γ = −qᵀΓ(x)p: a cross pair (a, b) has weight 1 (a ≠ b).
                for (k, &(a, b)) in cross.iter().enumerate() {
                    let j = b - nw;
                    alpha_b[k] = w2[(g, a)] * v2[(g, j)];
                    alpha_g[k] = -gamma[(g, a * nv + j)];
                }
                let d = 2.0 * (ei_z - ei_y);
                for i in 0..cross.len() {
                    for j in 0..cross.len() {
                        c_cross[(i, j)] +=
                            wt * d * 0.5 * (alpha_g[i] * alpha_b[j] + alpha_b[i] * alpha_g[j]);
                    }
                }
            }
        }
        Self {
            same,
            cross,
            c_same,
            c_cross,
        }
    }

    /// The scratch length of [`Self::add_gradient`]: the number of pairs.
    pub(crate) fn scratch_len(&self) -> usize {
        self.same.len().max(self.cross.len())
    }

    /// V₄(η) (J), η = [q; p]. Performs no heap allocation.
    pub(crate) fn energy<S: Scalar>(&self, eta: &[S]) -> S {
        let block = |pairs: &[(usize, usize)], c: &DMatrix<f64>| {
            let mut v = S::zero();
            for (i, &(a, b)) in pairs.iter().enumerate() {
                let zi = eta[a].clone() * &eta[b];
                let mut row = S::zero();
                for (j, &(c2, d)) in pairs.iter().enumerate() {
                    row.add_scaled(&(eta[c2].clone() * &eta[d]), c[(i, j)]);
                }
                v += row * &zi;
            }
            v
        };
        (block(&self.same, &self.c_same) + block(&self.cross, &self.c_cross)) * 0.5
    }

    /// g += ∂V₄/∂η for η = [q; p] (`g` of length n_w + n_v); `zeta` is scratch of length
    /// [`Self::scratch_len`]. Performs no heap allocation.
    pub(crate) fn add_gradient<S: Scalar>(&self, eta: &[S], zeta: &mut [S], g: &mut [S]) {
        for (pairs, c) in [(&self.same, &self.c_same), (&self.cross, &self.c_cross)] {
            for (z, &(a, b)) in zeta.iter_mut().zip(pairs.iter()) {
                *z = eta[a].clone() * &eta[b];
            }
            // ∂(½ζᵀCζ)/∂η_m = Σ_p (Cζ)_p ∂ζ_p/∂η_m, ∂(η_aη_b)/∂η_a = η_b and ∂/∂η_b = η_a.
            for (i, &(a, b)) in pairs.iter().enumerate() {
                let mut y = S::zero();
                for (j, z) in zeta[..pairs.len()].iter().enumerate() {
                    y.add_scaled(z, c[(i, j)]);
                }
                g[a] += y.clone() * &eta[b];
                g[b] += y * &eta[a];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{LinkParams, Section};
    use crate::{BasisKind, FlexibleLink};
    use num_dual::Dual64;
    use testkit::SplitMix;

    fn link(section: Section, modes: (usize, usize), basis: BasisKind) -> FlexibleLink {
        FlexibleLink::new(
            LinkParams::new(0.9, 70e9, 2700.0, section)
                .with_modes(modes.0, modes.1)
                .with_basis(basis)
                .with_nonlinear_curvature(),
        )
        .expect("valid link")
    }

    /// V₄ straight from its integrand (module docs) on a rule twice as fine, with γ(x) on a rule of its
    /// own on [0, x]: a route that shares neither the pair form nor the prefix panels.
    fn direct(l: &FlexibleLink, eta: &[f64]) -> f64 {
        let (bw, bv) = (l.basis(crate::Plane::W), l.basis(crate::Plane::V));
        let (nw, nv) = (bw.len(), bv.len());
        let (z, y) = (l.bending_stiffness_w(), l.bending_stiffness_v());
        let len = l.params().length;
        let rule = CompositeRule::new(0.0, len, 16, 24);
        let field = |b: &ModeBasis, c: &[f64], x: f64, k: usize| -> f64 {
            (0..b.len()).map(|j| b.eval(j, x, k) * c[j]).sum()
        };
        let (q, p) = (&eta[..nw], &eta[nw..nw + nv]);
        rule.integrate(|x| {
            let (w1, w2) = (field(bw, q, x, 1), field(bw, q, x, 2));
            let (v1, v2) = (field(bv, p, x, 1), field(bv, p, x, 2));
            let gamma = if x > 0.0 {
                -CompositeRule::new(0.0, x, 8, 24)
                    .integrate(|t| field(bw, q, t, 2) * field(bv, p, t, 1))
            } else {
                0.0
            };
            0.5 * (z * (w1 * w2 + v1 * v2).powi(2)
                + (y - z) * (v1 * v2).powi(2)
                + 2.0 * (z - y) * gamma * w2 * v2)
        })
    }

    fn random_eta(rng: &mut SplitMix, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| rng.symmetric(scale)).collect()
    }

    #[test]
    fn pair_form_equals_the_integrand_integrated_directly() {
        // Reference: the integrand of docs/model.md §2.8 by an independent quadrature route.
        let mut rng = SplitMix(7);
        for (section, modes, basis) in [
            (
                Section::rectangle(0.008, 0.0134),
                (2, 2),
                BasisKind::ClampedFree,
            ),
            (
                Section::rectangle(0.02, 0.004),
                (3, 2),
                BasisKind::ClampedFree,
            ),
            (
                Section::rectangle(0.01, 0.01),
                (2, 3),
                BasisKind::ClampedFree,
            ),
            (
                Section::rectangle(0.008, 0.0134),
                (4, 0),
                BasisKind::ClampedFree,
            ),
        ] {
            let l = link(section, modes, basis);
            let n = modes.0 + modes.1;
            for _ in 0..3 {
                let eta = random_eta(&mut rng, n, 0.05);
                let v = l.curvature_energy(&eta);
                let r = direct(&l, &eta);
                assert!(
                    (v - r).abs() <= 1e-10 * r.abs(),
                    "{modes:?}: V4 {v:e} against {r:e}"
                );
            }
        }
    }

    #[test]
    fn gradient_is_the_derivative_of_the_energy() {
        // Reference: forward-mode dual numbers on V₄ itself, one direction at a time.
        let l = link(
            Section::rectangle(0.008, 0.0134),
            (3, 2),
            BasisKind::ClampedFree,
        );
        let c = l.curvature().unwrap();
        let mut rng = SplitMix(11);
        let eta = random_eta(&mut rng, 5, 0.08);
        let mut g = vec![0.0; 5];
        let mut scratch = vec![0.0; c.scratch_len()];
        c.add_gradient(&eta, &mut scratch, &mut g);
        for m in 0..5 {
            let d: Vec<Dual64> = (0..5)
                .map(|k| Dual64::new(eta[k], if k == m { 1.0 } else { 0.0 }))
                .collect();
            let dv = c.energy(&d).eps;
            assert!(
                (g[m] - dv).abs() <= 1e-12 * g.iter().fold(0.0f64, |a, b| a.max(b.abs())),
                "coordinate {m}: {} against {dv}",
                g[m]
            );
        }
    }

    #[test]
    fn a_square_section_energy_is_invariant_under_turning_the_deflection_plane() {
        // Reference: for EI_z = EI_y, V₄ = ½EI∫(w'w'' + v'v'')² depends on the deflection's shape, not on
        // the plane it lies in; with the same shapes in both planes, turning (w, v) by α leaves it unchanged.
        // An unequal section is not invariant (the γ and (v'v'')² terms).
        let sq = link(
            Section::rectangle(0.01, 0.01),
            (2, 2),
            BasisKind::ClampedFree,
        );
        let flat = link(
            Section::rectangle(0.02, 0.005),
            (2, 2),
            BasisKind::ClampedFree,
        );
        let mut rng = SplitMix(3);
        let q = random_eta(&mut rng, 2, 0.05);
        for alpha in [0.3f64, 1.1, 2.5] {
            let (c, s) = (alpha.cos(), alpha.sin());
            let turned = [c * q[0], c * q[1], s * q[0], s * q[1]];
            let plane = [q[0], q[1], 0.0, 0.0];
            let (a, b) = (sq.curvature_energy(&turned), sq.curvature_energy(&plane));
            assert!(
                (a - b).abs() <= 1e-12 * b,
                "square, α = {alpha}: {a:e} against {b:e}"
            );
            let (a, b) = (
                flat.curvature_energy(&turned),
                flat.curvature_energy(&plane),
            );
            assert!(
                (a - b).abs() > 1e-3 * b,
                "flat, α = {alpha}: {a:e} against {b:e}"
            );
        }
    }

    #[test]
    fn the_modal_integrals_rule_is_converged_for_the_pair_form() {
        // Reference: the same C on a rule with twice the panels (quadrature convergence).
        let l = link(
            Section::rectangle(0.008, 0.0134),
            (4, 3),
            BasisKind::ClampedTipMass,
        );
        let (bw, bv) = (l.basis(crate::Plane::W), l.basis(crate::Plane::V));
        let coarse = l.curvature().unwrap();
        let fine_rule = CompositeRule::new(0.0, l.params().length, 24, 24);
        let fine = CurvatureEnergy::new(
            bw,
            bv,
            l.bending_stiffness_w(),
            l.bending_stiffness_v(),
            &fine_rule,
        );
        let scale = fine.c_same.amax();
        assert!((&coarse.c_same - &fine.c_same).amax() <= 1e-11 * scale);
        assert!((&coarse.c_cross - &fine.c_cross).amax() <= 1e-11 * fine.c_cross.amax());
    }
}
