//! [`collect_linear`]: every sum of a finished DAG rewritten as one collected linear combination.

use super::context::read;
use super::dag::{reachable, use_counts};
use super::{Expr, FastMap, Node};
use flexlink::Scalar;

/// The same values as `roots`, with every sum rewritten as a collected linear combination: the sum is
/// flattened through its single-use parts (sums and constant multiples of sums that nothing else uses,
/// so that expanding them costs nothing), like terms are collected (cancelling terms dropped), and terms
/// with the same coefficient up to sign share one multiplication, c·x + c·y − c·z → c·(x + y − z).
/// Shared parts stay shared (they are one term of each sum that uses them). This is the generated code's
/// last pass: it changes the order of additions, so results agree with the unoptimised DAG to round-off.
pub fn collect_linear(roots: &[Expr]) -> Vec<Expr> {
    let Some(context) = roots.first().map(|r| r.context) else {
        return Vec::new();
    };
    let (order, uses) = read(|a| {
        let order = reachable(a, roots);
        let uses = use_counts(a, &order, roots);
        (order, uses)
    });
    let at = |i: u32| Expr::new(i, context);
    let node = |i: u32| at(i).node();
    let constant = |i: u32| match node(i) {
        Node::Const(b) => Some(f64::from_bits(b)),
        _ => None,
    };
    // A sum, or a constant multiple of a sum: (c, the sum).
    let scaled_sum = |i: u32| -> Option<(f64, u32)> {
        match node(i) {
            Node::Add(..) => Some((1.0, i)),
            Node::Mul(c, x) if matches!(node(x), Node::Add(..)) => constant(c).map(|c| (c, x)),
            _ => None,
        }
    };
    let mut new: FastMap<u32, Expr> = FastMap::default();
    let mut terms: Vec<(f64, u32)> = Vec::new();
    let mut stack: Vec<(f64, u32)> = Vec::new();
    for &i in &order {
        let n = |x: u32| new[&x];
        let v = match node(i) {
            Node::Const(_) | Node::Sym(_) => at(i),
            Node::Add(..) | Node::Mul(..) if scaled_sum(i).is_some() => {
                // Flatten through single-use sums; atoms are the other nodes (already rewritten).
                terms.clear();
                let mut k0 = 0.0;
                stack.clear();
                stack.push((1.0, i));
                while let Some((c, j)) = stack.pop() {
                    let expand = j == i || uses[&j] == 1;
                    match (expand, node(j), scaled_sum(j)) {
                        (true, Node::Add(x, y), _) => {
                            stack.push((c, y));
                            stack.push((c, x));
                        }
                        (true, _, Some((k, x))) if j == i || uses[&x] == 1 => {
                            stack.push((c * k, x))
                        }
                        _ => match (constant(j), node(j)) {
                            (Some(k), _) => k0 += c * k,
                            (None, Node::Mul(k, x)) if expand && constant(k).is_some() => {
                                terms.push((c * constant(k).unwrap_or(1.0), x));
                            }
                            _ => terms.push((c, j)),
                        },
                    }
                }
                // Like terms (in order of first appearance).
                let mut collected: Vec<(f64, Expr)> = Vec::with_capacity(terms.len());
                for &(c, j) in &terms {
                    let x = n(j);
                    match collected.iter_mut().find(|t| t.1 == x) {
                        Some(t) => t.0 += c,
                        None => collected.push((c, x)),
                    }
                }
                collected.retain(|t| t.0 != 0.0);
                // Groups of equal |c|: c·(Σ x⁺ − Σ x⁻). Sums are balanced trees, so that the generated
                // code's dependency chains are logarithmic in the number of terms, not linear.
                let mut done = vec![false; collected.len()];
                let (mut pos_groups, mut neg_groups) = (Vec::new(), Vec::new());
                let (mut pos, mut neg) = (Vec::new(), Vec::new());
                for g in 0..collected.len() {
                    if done[g] {
                        continue;
                    }
                    let mag = collected[g].0.abs();
                    pos.clear();
                    neg.clear();
                    for (t, d) in collected.iter().zip(done.iter_mut()).skip(g) {
                        if !*d && t.0.abs() == mag {
                            *d = true;
                            if t.0 > 0.0 { &mut pos } else { &mut neg }.push(t.1);
                        }
                    }
                    match (balanced_sum(&pos), balanced_sum(&neg)) {
                        (Some(p), Some(m)) => pos_groups.push((p - m) * mag),
                        (Some(p), None) => pos_groups.push(p * mag),
                        // Subtracted, so that the code reads a − b rather than −b + a.
                        (None, Some(m)) => neg_groups.push(m * mag),
                        (None, None) => {}
                    }
                }
                match (balanced_sum(&pos_groups), balanced_sum(&neg_groups)) {
                    (Some(p), Some(m)) => p - m + k0,
                    (Some(p), None) => p + k0,
                    (None, Some(m)) => Expr::constant(k0) - m,
                    (None, None) => Expr::constant(k0),
                }
            }
            Node::Add(a, b) => n(a) + n(b),
            Node::Mul(a, b) => n(a) * n(b),
            Node::Div(a, b) => n(a) / n(b),
            Node::Powi(a, p) => n(a).powi(p),
            Node::Call(f, a) => n(a).call(f),
        };
        new.insert(i, v);
    }
    roots.iter().map(|r| new[&r.id]).collect()
}

/// x₁ + … + xₙ as a balanced tree (None when empty).
fn balanced_sum(terms: &[Expr]) -> Option<Expr> {
    match terms.len() {
        0 => None,
        1 => Some(terms[0]),
        n => {
            let (a, b) = terms.split_at(n / 2);
            Some(balanced_sum(a)? + balanced_sum(b)?)
        }
    }
}
