//! Symbolic differentiation: the chain rule over the DAG.

use super::context::read;
use super::dag::reachable;
use super::{Expr, FastMap, Func, Node};
use flexlink::Scalar;

/// The derivatives ∂rᵢ/∂`var` of every root with respect to the symbol `var`, by the chain rule over the
/// DAG (each node differentiated once; the results share the DAG with the roots).
///
/// # Panics
/// If `var` is not a symbol (a caller's bug, not an input error).
pub fn derivatives(roots: &[Expr], var: Expr) -> Vec<Expr> {
    assert!(
        matches!(var.node(), Node::Sym(_)),
        "derivatives are taken with respect to a symbol"
    );
    let order = read(|a| reachable(a, roots));
    let at = |i: u32| Expr::new(i, var.context);
    let node = |i: u32| at(i).node();
    let mut d: FastMap<u32, Expr> = FastMap::default();
    let zero = Expr::constant(0.0);
    for &i in &order {
        let di = match node(i) {
            Node::Const(_) => zero,
            Node::Sym(_) => {
                if i == var.id {
                    Expr::constant(1.0)
                } else {
                    zero
                }
            }
            Node::Add(a, b) => d[&a] + d[&b],
            Node::Mul(a, b) => d[&a] * at(b) + at(a) * d[&b],
            Node::Div(a, b) => (d[&a] - at(i) * d[&b]) / at(b),
            Node::Powi(a, n) => at(a).powi(n - 1) * d[&a] * f64::from(n),
            Node::Call(f, a) => {
                let da = d[&a];
                match f {
                    Func::Sin => at(a).cos() * da,
                    Func::Cos => -(at(a).sin() * da),
                    Func::Sqrt => da / at(i) * 0.5,
                    Func::Exp => at(i) * da,
                    Func::Tanh => (-(at(i) * at(i)) + 1.0) * da,
                }
            }
        };
        d.insert(i, di);
    }
    roots.iter().map(|r| d[&r.id]).collect()
}
