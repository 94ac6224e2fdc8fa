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
//! Both forms below integrate this by the modal integrals' rule, so they agree to round-off; which one a
//! link takes depends only on its shape counts (the cheaper by operation count, [`CurvatureEnergy::new`]).
//!
//! * **Pairs.** Each factor is a quadratic form in the bending coordinates η = [q; p], so with the pair
//!   products ζ = (η_a η_b)_{a ≤ b}, V₄ = ½ζᵀCζ with a constant symmetric C integrated once. C splits into
//!   the pairs within a plane (q q and p p) and the pairs across the planes (q p), which never meet: the
//!   first block carries the first two terms, the second the γ term, which vanishes for equal
//!   stiffnesses. An evaluation costs O(n⁴) in the shapes per plane n, nothing beside a few shapes.
//! * **Nodes.** The integrand at the rule's nodes from the slopes and curvatures there, γ by the rule's
//!   running-integral operator ([`PrefixOperator`]), and the gradient by the adjoint of the same steps:
//!   O(nodes × n) = O(n²), since the rule's nodes grow with the highest shape's wavenumber.
//!
//! The twist coordinates take no part.

use crate::basis::ModeBasis;
use crate::quadrature::{CompositeRule, PrefixOperator};
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// V₄ of one link (module docs), in the form its shape counts make cheaper.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurvatureEnergy {
    /// Shapes in w and in v.
    n: (usize, usize),
    form: Form,
}

/// The two evaluations of V₄ (module docs).
#[derive(Debug, Clone, PartialEq)]
enum Form {
    Pairs(PairForm),
    Nodes(NodeForm),
}

/// V₄ = ½ζᵀCζ, block-diagonal over the pairs within a plane and across them.
#[derive(Debug, Clone, PartialEq)]
struct PairForm {
    /// The pairs (a, b), a ≤ b, within a plane: w with w, then v with v.
    same: Vec<(usize, usize)>,
    /// The pairs (a, b) of a w coordinate a with a v coordinate b (η indices).
    cross: Vec<(usize, usize)>,
    /// C on the `same` pairs (N·m², the units of EI times those of ζ⁻²).
    c_same: DMatrix<f64>,
    /// C on the `cross` pairs; empty when EI_z = EI_y or a plane has no shapes.
    c_cross: DMatrix<f64>,
}

/// V₄ from the integrand at the rule's nodes.
#[derive(Debug, Clone, PartialEq)]
struct NodeForm {
    /// The rule's weights (m).
    weights: Vec<f64>,
    /// φ_w', φ_w'', φ_v', φ_v'' at the nodes, a row of the shapes per node (node-major).
    w1: Vec<f64>,
    w2: Vec<f64>,
    v1: Vec<f64>,
    v2: Vec<f64>,
    /// γ's running integral; `None` when the γ term vanishes (EI_z = EI_y or a plane has no shapes).
    prefix: Option<PrefixOperator>,
    /// EI_z and EI_y (N·m²).
    ei_z: f64,
    ei_y: f64,
}

/// The pairs (a, b), a ≤ b, of `0..n` shifted by `offset`.
fn pairs_of(n: usize, offset: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).flat_map(move |a| (a..n).map(move |b| (offset + a, offset + b)))
}

/// φ' and φ'' of every shape of `b` at every node of `rule`, node-major, one evaluation of a shape each.
fn slopes_at_nodes(b: &ModeBasis, rule: &CompositeRule) -> (Vec<f64>, Vec<f64>) {
    let n = b.len();
    let mut d1 = vec![0.0; rule.nodes.len() * n];
    let mut d2 = vec![0.0; rule.nodes.len() * n];
    for (g, &x) in rule.nodes.iter().enumerate() {
        for j in 0..n {
            let d = b.derivatives(j, x);
            (d1[g * n + j], d2[g * n + j]) = (d[1], d[2]);
        }
    }
    (d1, d2)
}

impl CurvatureEnergy {
    /// V₄ by the rule `rule` on [0, L] (the modal integrals' rule, split at the correction stations);
    /// `ei_z`, `ei_y` the bending stiffnesses of w and v (N·m²). The form follows the multiply-adds of a
    /// gradient: |pairs within|² + |pairs across|² for the pairs, 4·nodes·(n_w + n_v) plus 2·nodes·points
    /// (γ's running integral and its adjoint) for the nodes. The node form is taken when its count is
    /// under twice the pairs': building C costs the pairs' count once per node, and on the two-link arm
    /// that moves the measured crossover, build included, to between 8 and 12 shapes a plane (at 16 the
    /// node form is 7× faster, at 32 about 80×). The shipped counts (a few shapes) take the pair form.
    pub(crate) fn new(
        basis_w: &ModeBasis,
        basis_v: &ModeBasis,
        ei_z: f64,
        ei_y: f64,
        rule: &CompositeRule,
    ) -> Self {
        let (nw, nv) = (basis_w.len(), basis_v.len());
        let with_cross = nw > 0 && nv > 0 && ei_z != ei_y;
        let same = (nw * (nw + 1) + nv * (nv + 1)) / 2;
        let cross = if with_cross { nw * nv } else { 0 };
        let nodes = rule.nodes.len();
        let pair_ops = same * same + cross * cross;
        let points = if with_cross {
            rule.prefix_operator().points()
        } else {
            0
        };
        let node_ops = 4 * nodes * (nw + nv) + 2 * nodes * points;
        let form = if node_ops < 2 * pair_ops {
            Form::Nodes(NodeForm::new(
                basis_w, basis_v, ei_z, ei_y, rule, with_cross,
            ))
        } else {
            Form::Pairs(PairForm::new(
                basis_w, basis_v, ei_z, ei_y, rule, with_cross,
            ))
        };
        Self { n: (nw, nv), form }
    }

    /// The scratch length of [`Self::add_gradient`].
    pub(crate) fn scratch_len(&self) -> usize {
        match &self.form {
            Form::Pairs(f) => f.same.len().max(f.cross.len()),
            Form::Nodes(f) => NODE_SCRATCH * f.weights.len(),
        }
    }

    /// V₄(η) (J), η = [q; p]. The pair form performs no heap allocation; the node form takes its scratch
    /// from the heap (an energy is a diagnostic, not a step of the dynamics).
    pub(crate) fn energy<S: Scalar>(&self, eta: &[S]) -> S {
        match &self.form {
            Form::Pairs(f) => f.energy(eta),
            Form::Nodes(f) => {
                let mut scratch = vec![S::zero(); NODE_SCRATCH * f.weights.len()];
                f.evaluate(self.n, eta, &mut scratch, None)
            }
        }
    }

    /// g += ∂V₄/∂η for η = [q; p] (`g` of length n_w + n_v); `scratch` of length [`Self::scratch_len`].
    /// Performs no heap allocation.
    pub(crate) fn add_gradient<S: Scalar>(&self, eta: &[S], scratch: &mut [S], g: &mut [S]) {
        match &self.form {
            Form::Pairs(f) => f.add_gradient(eta, scratch, g),
            Form::Nodes(f) => {
                f.evaluate(self.n, eta, scratch, Some(g));
            }
        }
    }
}

impl PairForm {
    /// C by the rule; γ at each node is the running integral of the rule's samples
    /// ([`CompositeRule::prefix_integrals`]).
    fn new(
        basis_w: &ModeBasis,
        basis_v: &ModeBasis,
        ei_z: f64,
        ei_y: f64,
        rule: &CompositeRule,
        with_cross: bool,
    ) -> Self {
        let (nw, nv) = (basis_w.len(), basis_v.len());
        let same: Vec<_> = pairs_of(nw, 0).chain(pairs_of(nv, nw)).collect();
        let cross: Vec<_> = if with_cross {
            (0..nw)
                .flat_map(|a| (0..nv).map(move |b| (a, nw + b)))
                .collect()
        } else {
            Vec::new()
        };
        let mut c_same = DMatrix::zeros(same.len(), same.len());
        let mut c_cross = DMatrix::zeros(cross.len(), cross.len());
        let ((w1, w2), (v1, v2)) = (
            slopes_at_nodes(basis_w, rule),
            slopes_at_nodes(basis_v, rule),
        );
        // Γ(x_g) = ∫₀^{x_g} φ_w''φ_v'ᵀ at every node, entry (i, j) in column i·n_v + j.
        let gamma = if with_cross {
            let f = DMatrix::from_fn(rule.nodes.len(), nw * nv, |g, c| {
                w2[g * nw + c / nv] * v1[g * nv + c % nv]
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
            let (w1, w2) = (&w1[g * nw..(g + 1) * nw], &w2[g * nw..(g + 1) * nw]);
            let (v1, v2) = (&v1[g * nv..(g + 1) * nv], &v2[g * nv..(g + 1) * nv]);
            // w'w'' + v'v'' and v'v'' on the same-plane pairs.
            for (k, &(a, b)) in same.iter().enumerate() {
                let (sym, c_only) = if a < nw {
                    (0.5 * (w1[a] * w2[b] + w1[b] * w2[a]), 0.0)
                } else {
                    let (i, j) = (a - nw, b - nw);
                    let s = 0.5 * (v1[i] * v2[j] + v1[j] * v2[i]);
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
                    alpha_b[k] = w2[a] * v2[j];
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

    fn energy<S: Scalar>(&self, eta: &[S]) -> S {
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

    fn add_gradient<S: Scalar>(&self, eta: &[S], zeta: &mut [S], g: &mut [S]) {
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

/// Σ_j row_j x_j.
fn dot<S: Scalar>(row: &[f64], x: &[S]) -> S {
    let mut s = S::zero();
    for (r, xj) in row.iter().zip(x) {
        s.add_scaled(xj, *r);
    }
    s
}

/// g_j += a·row_j.
fn add_row<S: Scalar>(g: &mut [S], row: &[f64], a: &S) {
    for (gj, r) in g.iter_mut().zip(row) {
        gj.add_scaled(a, *r);
    }
}

impl NodeForm {
    fn new(
        basis_w: &ModeBasis,
        basis_v: &ModeBasis,
        ei_z: f64,
        ei_y: f64,
        rule: &CompositeRule,
        with_cross: bool,
    ) -> Self {
        let ((w1, w2), (v1, v2)) = (
            slopes_at_nodes(basis_w, rule),
            slopes_at_nodes(basis_v, rule),
        );
        Self {
            weights: rule.weights.clone(),
            w1,
            w2,
            v1,
            v2,
            prefix: with_cross.then(|| rule.prefix_operator()),
            ei_z,
            ei_y,
        }
    }

    /// V₄(η), and with `grad` also g += ∂V₄/∂η by the adjoint of the same steps. `scratch` holds
    /// [`NODE_SCRATCH`] values a node: w', w'', v', v'' there; γ; −w''v' (then ∂V/∂γ); and Pᵀ∂V/∂γ.
    fn evaluate<S: Scalar>(
        &self,
        (nw, nv): (usize, usize),
        eta: &[S],
        scratch: &mut [S],
        grad: Option<&mut [S]>,
    ) -> S {
        let nodes = self.weights.len();
        let (q, p) = (&eta[..nw], &eta[nw..nw + nv]);
        let (fields, rest) = scratch[..NODE_SCRATCH * nodes].split_at_mut(4 * nodes);
        let (gamma, rest) = rest.split_at_mut(nodes);
        let (h, h_bar) = rest.split_at_mut(nodes);
        for g in 0..nodes {
            fields[4 * g] = dot(&self.w1[g * nw..(g + 1) * nw], q);
            fields[4 * g + 1] = dot(&self.w2[g * nw..(g + 1) * nw], q);
            fields[4 * g + 2] = dot(&self.v1[g * nv..(g + 1) * nv], p);
            fields[4 * g + 3] = dot(&self.v2[g * nv..(g + 1) * nv], p);
        }
        // γ = −P(w''v'), the no-spin frame's turn at the nodes.
        if let Some(prefix) = &self.prefix {
            for g in 0..nodes {
                h[g] = -(fields[4 * g + 1].clone() * &fields[4 * g + 2]);
            }
            prefix.apply(h, gamma);
        }
        // d = EI_z − EI_y; the integrand EI_z s² − d t² + 2dγ f with s = w'w'' + v'v'', t = v'v'',
        // f = w''v''.
        let d = self.ei_z - self.ei_y;
        let mut energy = S::zero();
        for g in 0..nodes {
            let (a, b, c, e) = node_fields(fields, g);
            let t = c.clone() * e;
            let s = a.clone() * b + &t;
            let mut integrand = s.clone() * &s * self.ei_z - &(t.clone() * &t * d);
            if self.prefix.is_some() {
                integrand += gamma[g].clone() * b * e * (2.0 * d);
            }
            energy.add_scaled(&integrand, 0.5 * self.weights[g]);
        }
        let Some(grad) = grad else {
            return energy;
        };
        let (gq, gp) = grad[..nw + nv].split_at_mut(nw);
        // ∂V/∂γ_g = w_g d f_g, and since γ = −P(w''v'), ∂V/∂(w''v') = −Pᵀ(∂V/∂γ).
        if let Some(prefix) = &self.prefix {
            for g in 0..nodes {
                let (_, b, _, e) = node_fields(fields, g);
                h[g] = b.clone() * e * self.weights[g] * d;
            }
            prefix.apply_transpose(h, h_bar);
        }
        for g in 0..nodes {
            let (a, b, c, e) = node_fields(fields, g);
            let wt = self.weights[g];
            let t = c.clone() * e;
            let vs = (a.clone() * b + &t) * (wt * self.ei_z);
            let vst = vs.clone() - &(t * (wt * d));
            let a_bar = vs.clone() * b;
            let mut b_bar = vs * a;
            let mut c_bar = vst.clone() * e;
            let mut e_bar = vst * c;
            if self.prefix.is_some() {
                let vf = gamma[g].clone() * (wt * d);
                b_bar += vf.clone() * e - &(h_bar[g].clone() * c);
                c_bar -= h_bar[g].clone() * b;
                e_bar += vf * b;
            }
            add_row(gq, &self.w1[g * nw..(g + 1) * nw], &a_bar);
            add_row(gq, &self.w2[g * nw..(g + 1) * nw], &b_bar);
            add_row(gp, &self.v1[g * nv..(g + 1) * nv], &c_bar);
            add_row(gp, &self.v2[g * nv..(g + 1) * nv], &e_bar);
        }
        energy
    }
}

/// Scratch values a node of the node form takes.
const NODE_SCRATCH: usize = 7;

/// w', w'', v', v'' at node `g`.
fn node_fields<S>(fields: &[S], g: usize) -> (&S, &S, &S, &S) {
    (
        &fields[4 * g],
        &fields[4 * g + 1],
        &fields[4 * g + 2],
        &fields[4 * g + 3],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{LinkParams, Section};
    use crate::{BasisKind, FlexibleLink};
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

    /// The link's V₄ in both forms, pairs then nodes, on the link's own rule.
    fn both_forms(l: &FlexibleLink) -> [CurvatureEnergy; 2] {
        let (bw, bv) = (l.basis(crate::Plane::W), l.basis(crate::Plane::V));
        let (z, y) = (l.bending_stiffness_w(), l.bending_stiffness_v());
        let rule = l.modal_rule();
        let cross = !bw.is_empty() && !bv.is_empty() && z != y;
        let n = (bw.len(), bv.len());
        [
            CurvatureEnergy {
                n,
                form: Form::Pairs(PairForm::new(bw, bv, z, y, &rule, cross)),
            },
            CurvatureEnergy {
                n,
                form: Form::Nodes(NodeForm::new(bw, bv, z, y, &rule, cross)),
            },
        ]
    }

    fn random_eta(rng: &mut SplitMix, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| rng.symmetric(scale)).collect()
    }

    #[test]
    fn both_forms_equal_the_integrand_integrated_directly() {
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
            let forms = both_forms(&l);
            for _ in 0..3 {
                let eta = random_eta(&mut rng, n, 0.05);
                let r = direct(&l, &eta);
                for v in [
                    l.curvature_energy(&eta),
                    forms[0].energy(&eta),
                    forms[1].energy(&eta),
                ] {
                    assert!(
                        (v - r).abs() <= 1e-10 * r.abs(),
                        "{modes:?}: V4 {v:e} against {r:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_is_the_derivative_of_the_energy() {
        // Reference: forward-mode dual numbers on V₄ itself, one direction at a time, in both forms; for
        // a flat section in both planes (the γ term), a square one (no γ term) and one plane only.
        let mut rng = SplitMix(11);
        for (section, modes) in [
            (Section::rectangle(0.008, 0.0134), (3, 2)),
            (Section::rectangle(0.01, 0.01), (2, 3)),
            (Section::rectangle(0.008, 0.0134), (0, 3)),
        ] {
            let l = link(section, modes, BasisKind::ClampedFree);
            let n = modes.0 + modes.1;
            let eta = random_eta(&mut rng, n, 0.08);
            for c in &both_forms(&l) {
                let g = crate::test_support::added_gradient(&eta, c.scratch_len(), |e, s, g| {
                    c.add_gradient(e, s, g)
                });
                crate::test_support::assert_gradient_is_the_derivative(
                    &eta,
                    &g,
                    |d| c.energy(d),
                    1e-12,
                    &format!("{modes:?}"),
                );
            }
        }
    }

    #[test]
    fn the_two_forms_agree_to_round_off_and_the_cheaper_is_taken() {
        // Reference: the pair form's C is the node form's integrand on the same rule, so energy and
        // gradient agree to round-off at any shape count. The choice follows the operation counts:
        // pairs at a few shapes a plane, nodes at many.
        let mut rng = SplitMix(5);
        for (modes, nodes) in [((2, 2), false), ((8, 8), false), ((14, 14), true)] {
            let l = link(
                Section::rectangle(0.008, 0.0134),
                modes,
                BasisKind::ClampedFree,
            );
            let taken = l.curvature().unwrap();
            assert_eq!(matches!(taken.form, Form::Nodes(_)), nodes, "{modes:?}");
            let n = modes.0 + modes.1;
            // Slopes of a few percent, spread over the shapes as a smooth deflection's are.
            let eta: Vec<f64> = (0..n)
                .map(|k| rng.symmetric(0.05) / (1 + k % modes.0.max(1)) as f64)
                .collect();
            let [pairs, nodes] = both_forms(&l);
            let (vp, vn) = (pairs.energy(&eta), nodes.energy(&eta));
            assert!(
                (vp - vn).abs() <= 1e-12 * vp.abs(),
                "{modes:?}: {vp:e} against {vn:e}"
            );
            let grad = |c: &CurvatureEnergy| {
                crate::test_support::added_gradient(&eta, c.scratch_len(), |e, s, g| {
                    c.add_gradient(e, s, g)
                })
            };
            let (gp, gn) = (grad(&pairs), grad(&nodes));
            let gmax = gp.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for (k, (a, b)) in gp.iter().zip(&gn).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-11 * gmax,
                    "{modes:?}, coordinate {k}: {a:e} against {b:e}"
                );
            }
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
        let (Form::Pairs(coarse), Form::Pairs(fine)) = (&coarse.form, &fine.form) else {
            panic!("a link of 4 and 3 shapes takes the pair form")
        };
        let scale = fine.c_same.amax();
        assert!((&coarse.c_same - &fine.c_same).amax() <= 1e-11 * scale);
        assert!((&coarse.c_cross - &fine.c_cross).amax() <= 1e-11 * fine.c_cross.amax());
    }
}
