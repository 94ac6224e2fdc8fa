//! Composite Gauss-Legendre quadrature on an interval.
//!
//! Written by hand: the nodes are 20 lines of Newton iteration on the Legendre recurrence, and we need them
//! only at model-build time (in `f64`), so a dependency would buy nothing. The running-integral operator
//! acts on model scalars too (the curvature energy's node form).

use crate::scalar::Scalar;

/// Nodes and weights of an `n`-point Gauss-Legendre rule on [-1, 1], accurate to about 1e-16.
///
/// Newton's method on P_n from the Tricomi initial guess; P_n and P_n' by the three-term recurrence.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        // Tricomi's approximation of the i-th root (descending order).
        let theta = std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5);
        let mut z = theta.cos() * (1.0 - (nf - 1.0) / (8.0 * nf * nf * nf));
        let mut dp = 0.0;
        for _ in 0..100 {
            let (p, d) = legendre_and_derivative(n, z);
            dp = d;
            let dz = p / d;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre_and_derivative(n, z);
        if d != 0.0 {
            dp = d;
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

fn legendre_and_derivative(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    let dp = nf * (z * p1 - p0) / (z * z - 1.0);
    (p1, dp)
}

/// A composite Gauss-Legendre rule on [a, b]: `panels` equal panels of `points` nodes each.
#[derive(Debug, Clone)]
pub struct CompositeRule {
    /// Abscissae in [a, b].
    pub nodes: Vec<f64>,
    /// Weights (sum to b − a).
    pub weights: Vec<f64>,
    /// The panels' left ends, ascending, then the right end b.
    edges: Vec<f64>,
    /// Nodes per panel.
    points: usize,
}

impl CompositeRule {
    /// Builds the rule. `panels ≥ 1`, `points ≥ 1`.
    pub fn new(a: f64, b: f64, panels: usize, points: usize) -> Self {
        let (t, w) = gauss_legendre(points);
        let h = (b - a) / panels as f64;
        let mut nodes = Vec::with_capacity(panels * points);
        let mut weights = Vec::with_capacity(panels * points);
        let edges = (0..=panels)
            .map(|k| if k == panels { b } else { a + h * k as f64 })
            .collect();
        for k in 0..panels {
            let lo = a + h * k as f64;
            for (ti, wi) in t.iter().zip(&w) {
                nodes.push(lo + 0.5 * h * (ti + 1.0));
                weights.push(0.5 * h * wi);
            }
        }
        Self {
            nodes,
            weights,
            edges,
            points,
        }
    }

    /// The rule of [`Self::new`] with its panels also split at every point of `breaks` inside (a, b), so that
    /// integrands with a kink there (a jump in a derivative) are integrated piece by piece at full order.
    /// Each piece between breaks gets ⌈panels·(piece length)/(b − a)⌉ equal panels. Without a break inside
    /// (a, b) the rule is exactly [`Self::new`]'s.
    pub fn split(a: f64, b: f64, panels: usize, points: usize, breaks: &[f64]) -> Self {
        let mut cuts: Vec<f64> = breaks.iter().copied().filter(|&x| x > a && x < b).collect();
        if cuts.is_empty() {
            return Self::new(a, b, panels, points);
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut nodes = Vec::new();
        let mut weights = Vec::new();
        let mut edges = Vec::new();
        let mut lo = a;
        for hi in cuts.into_iter().chain(std::iter::once(b)) {
            let k = ((panels as f64) * (hi - lo) / (b - a)).ceil().max(1.0) as usize;
            let piece = Self::new(lo, hi, k, points);
            nodes.extend(piece.nodes);
            weights.extend(piece.weights);
            edges.extend_from_slice(&piece.edges[..k]);
            lo = hi;
        }
        edges.push(b);
        Self {
            nodes,
            weights,
            edges,
            points,
        }
    }

    /// The running integrals ∫ₐ^{x_g} f of the functions sampled at the nodes (`values`: a row per node,
    /// a column per function), one row per node, by [`Self::prefix_operator`].
    pub fn prefix_integrals(&self, values: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
        let op = self.prefix_operator();
        let mut out = nalgebra::DMatrix::zeros(values.nrows(), values.ncols());
        for c in 0..values.ncols() {
            op.apply(
                values.column(c).as_slice(),
                out.column_mut(c).as_mut_slice(),
            );
        }
        out
    }

    /// The operator that takes a function's samples at the nodes to its running integrals ∫ₐ^{x_g} f at
    /// the nodes: the panels before x_g whole, and on x_g's own panel the integral of the polynomial through
    /// the panel's samples (degree `points` − 1, the rule's own accuracy), by the spectral integration
    /// matrix of the Gauss nodes. No new sample of f is needed.
    pub fn prefix_operator(&self) -> PrefixOperator {
        let n = self.points;
        let (t, w) = gauss_legendre(n);
        // S_gm = ∫_{−1}^{t_g} ℓ_m(τ) dτ, ℓ_m the Lagrange basis on the nodes t (degree n − 1, so the
        // n-point rule mapped onto [−1, t_g] is exact); ℓ at a point in barycentric form, all m at once.
        let bary: Vec<f64> = (0..n)
            .map(|m| {
                1.0 / (0..n)
                    .filter(|&k| k != m)
                    .fold(1.0, |p, k| p * (t[m] - t[k]))
            })
            .collect();
        let mut spectral = vec![0.0; n * n];
        let mut r = vec![0.0; n];
        for g in 0..n {
            let half = 0.5 * (t[g] + 1.0);
            for (tau, wk) in t.iter().zip(&w) {
                let x = -1.0 + half * (tau + 1.0);
                match t.iter().position(|&tk| tk == x) {
                    Some(k) => spectral[g * n + k] += half * wk,
                    None => {
                        for k in 0..n {
                            r[k] = bary[k] / (x - t[k]);
                        }
                        let sum: f64 = r.iter().sum();
                        for m in 0..n {
                            spectral[g * n + m] += half * wk * r[m] / sum;
                        }
                    }
                }
            }
        }
        PrefixOperator {
            spectral,
            halves: self.edges.windows(2).map(|e| 0.5 * (e[1] - e[0])).collect(),
            weights: self.weights.clone(),
            points: n,
        }
    }

    /// ∫ f over the interval.
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(x, w)| w * f(*x))
            .sum()
    }
}

/// The running-integral operator P of a [`CompositeRule`] ([`CompositeRule::prefix_operator`]): (Pf)_g =
/// ∫ₐ^{x_g} f from the samples f at the nodes. P is block lower triangular by panels (the panels before
/// whole, the node's own by the spectral matrix), so it and its transpose act in O(nodes × points).
/// Generic over the scalar, for model code that integrates state-dependent samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PrefixOperator {
    /// S_gm = ∫_{−1}^{t_g} ℓ_m on the reference panel, row-major (points × points).
    spectral: Vec<f64>,
    /// The panels' half-widths, in order.
    halves: Vec<f64>,
    /// The rule's weights.
    weights: Vec<f64>,
    /// Nodes per panel.
    points: usize,
}

impl PrefixOperator {
    /// The number of nodes it acts on.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether it acts on no node.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// Nodes per panel.
    pub fn points(&self) -> usize {
        self.points
    }

    /// `out` = P·`values` (both of [`Self::len`]). Performs no heap allocation.
    pub fn apply<S: Scalar>(&self, values: &[S], out: &mut [S]) {
        let n = self.points;
        let mut before = S::zero();
        for (k, &half) in self.halves.iter().enumerate() {
            let rows = k * n..(k + 1) * n;
            for (g, o) in out[rows.clone()].iter_mut().enumerate() {
                let mut part = S::zero();
                for (m, v) in values[rows.clone()].iter().enumerate() {
                    part.add_scaled(v, self.spectral[g * n + m]);
                }
                *o = before.clone() + part * half;
            }
            let mut whole = S::zero();
            for (v, &w) in values[rows.clone()].iter().zip(&self.weights[rows]) {
                whole.add_scaled(v, w);
            }
            before += whole;
        }
    }

    /// `out` = Pᵀ·`values` (both of [`Self::len`]): the adjoint, (Pᵀy)_m = w_m Σ_{g after m's panel} y_g +
    /// h_k Σ_{g in m's panel k} S_gm y_g. Performs no heap allocation.
    pub fn apply_transpose<S: Scalar>(&self, values: &[S], out: &mut [S]) {
        let n = self.points;
        let mut after = S::zero();
        for (k, &half) in self.halves.iter().enumerate().rev() {
            let rows = k * n..(k + 1) * n;
            for (m, o) in out[rows.clone()].iter_mut().enumerate() {
                let mut part = S::zero();
                for (g, v) in values[rows.clone()].iter().enumerate() {
                    part.add_scaled(v, self.spectral[g * n + m]);
                }
                *o = after.clone() * self.weights[k * n + m] + part * half;
            }
            for v in &values[rows] {
                after += v.clone();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        // Reference: an n-point Gauss rule is exact for degree 2n − 1; ∫_0^2 x^k = 2^(k+1)/(k+1).
        for n in [1, 2, 5, 12, 40] {
            let rule = CompositeRule::new(0.0, 2.0, 1, n);
            for k in 0..(2 * n) {
                let exact = 2f64.powi(k as i32 + 1) / (k as f64 + 1.0);
                assert_relative_eq!(
                    rule.integrate(|x| x.powi(k as i32)),
                    exact,
                    max_relative = 1e-13
                );
            }
        }
    }

    #[test]
    fn prefix_integrals_are_the_running_integrals() {
        // Reference: ∫₀ˣ t⁵ dt = x⁶/6 and ∫₀ˣ sin 7t dt = (1 − cos 7x)/7 at every node of a split rule
        // (24 nodes a panel: the interpolant of sin 7t on a 0.4 m panel is then exact to round-off; the
        // running integral is exact for degree `points` − 1 on a panel, the whole panel for 2·points − 1).
        let rule = CompositeRule::split(0.0, 1.3, 3, 24, &[0.4]);
        let values = nalgebra::DMatrix::from_fn(rule.nodes.len(), 2, |g, c| {
            let x = rule.nodes[g];
            if c == 0 { x.powi(5) } else { (7.0 * x).sin() }
        });
        let p = rule.prefix_integrals(&values);
        for (g, &x) in rule.nodes.iter().enumerate() {
            assert!(
                (p[(g, 0)] - x.powi(6) / 6.0).abs() < 1e-14,
                "x = {x}: {:e}",
                p[(g, 0)] - x.powi(6) / 6.0
            );
            assert!(
                (p[(g, 1)] - (1.0 - (7.0 * x).cos()) / 7.0).abs() < 1e-13,
                "x = {x}"
            );
        }
    }

    #[test]
    fn the_prefix_operator_transpose_is_its_adjoint() {
        // Reference: ⟨P f, y⟩ = ⟨f, Pᵀ y⟩ for any f, y (the definition of the transpose), on a split rule
        // whose panels differ in width; and P f equals the running integrals column by column.
        let rule = CompositeRule::split(0.0, 1.3, 3, 6, &[0.4]);
        let op = rule.prefix_operator();
        assert_eq!(op.len(), rule.nodes.len());
        let n = op.len();
        let f: Vec<f64> = (0..n).map(|g| (1.7 * g as f64).sin()).collect();
        let y: Vec<f64> = (0..n).map(|g| (0.3 + 0.9 * g as f64).cos()).collect();
        let (mut pf, mut pty) = (vec![0.0; n], vec![0.0; n]);
        op.apply(&f, &mut pf);
        op.apply_transpose(&y, &mut pty);
        let lhs: f64 = pf.iter().zip(&y).map(|(a, b)| a * b).sum();
        let rhs: f64 = f.iter().zip(&pty).map(|(a, b)| a * b).sum();
        assert!(
            (lhs - rhs).abs() <= 1e-13 * lhs.abs().max(1.0),
            "{lhs} against {rhs}"
        );
        let m = rule.prefix_integrals(&nalgebra::DMatrix::from_column_slice(n, 1, &f));
        assert_eq!(m.as_slice(), &pf[..]);
    }

    #[test]
    fn composite_rule_integrates_oscillatory_functions() {
        // Reference: ∫_0^π sin(40 x)² dx = π/2.
        let rule = CompositeRule::new(0.0, std::f64::consts::PI, 8, 24);
        assert_relative_eq!(
            rule.integrate(|x| (40.0 * x).sin().powi(2)),
            std::f64::consts::FRAC_PI_2,
            max_relative = 1e-14
        );
    }
}
