//! [`Expr`]: a hash-consed expression DAG that implements [`flexlink::Scalar`].
//!
//! Every node lives once in the arena of a [`Context`]: building `a + b` looks the node up in a hash map
//! and returns the existing handle if the same node was built before, so shared subexpressions are shared
//! by construction (the DAG is its own common-subexpression elimination). An [`Expr`] is a copyable
//! handle, a node index and its context's id. Operators cannot take a context argument, so they use the
//! context entered on the current thread ([`Context::enter`] returns a guard; scopes nest, the innermost
//! is used). Dropping a context frees its nodes; a handle used outside its own context panics with a
//! message naming both, rather than reading another context's node (a scoping bug of the caller, not
//! reachable from input data). Contexts and handles are bound to their thread (neither `Send` nor `Sync`).
//!
//! ```
//! use symbolic::{Context, Expr};
//! use flexlink::Scalar;
//! let context = Context::new();
//! let _scope = context.enter();
//! let x = Expr::symbol("x", "x");
//! assert_eq!((x + 1.0) - 1.0, x);
//! assert_eq!(x.sin() * 0.0, Expr::from(0.0));
//! ```
//!
//! Simplification happens while building (`build.rs`), and is cheap and local (no expansion):
//! * constant folding (`2·3 → 6`, `sin(0) → 0`), the identities `x + 0`, `x·1`, `x·0 → 0`, `x/1`, `x^0`, `x^1`;
//! * constants go first and are pulled out of products (`x·(2y) → 2(xy)`), so that like terms collect:
//!   `x + x → 2x`, `2x − 3x → −x`, `x·x → x²`, `x²·x → x³`;
//! * one level into a sum: `(x + y) − y → x`, and a constant factor over a sum with a constant term:
//!   `2(1 + x) → 2 + 2x`;
//! * cancellation across two sums of up to 16 terms each, looked at flat: `(c + x) − (c + x) → 0`,
//!   `(x + y) − (y + z) → x − z` (the cancelled term is removed, the rest of each sum kept as it was
//!   built, so that shared parts stay shared);
//! * `x − y` is `x + (−1)y`, `−x` is `(−1)x`.
//!
//! Node indices follow creation order, and the rules order commutative operands by index, so the same
//! sequence of operations in a fresh context always gives the same DAG (and the same generated code).
//!
//! Passes over a finished DAG borrow the context's nodes, nothing is copied: [`derivatives`] (chain
//! rule), [`collect_linear`] (for generated code: every sum collected as one linear combination through
//! its single-use parts, terms of equal coefficient sharing a product), [`size`], and [`Tape`] (numeric
//! evaluation, which once compiled no longer needs the context).
//!
//! `0·x → 0` and `x − x → 0` are applied even though in IEEE arithmetic they fail for infinite or NaN `x`;
//! the model's expressions are finite for finite states.
//!
//! Equality ([`PartialEq`]) is structural identity of the node, which hash-consing makes a handle
//! comparison (handles of different contexts are never equal); [`flexlink::Scalar::value`] is `Some` only for a
//! constant. There is no ordering.

mod build;
mod collect;
mod context;
mod dag;
mod derivative;
mod ops;
mod tape;

pub use collect::collect_linear;
pub(crate) use context::{Arena, read};
pub use context::{Context, Entered};
pub use dag::{ExprSize, size};
pub(crate) use dag::{reachable, use_counts};
pub use derivative::derivatives;
pub use tape::{Tape, UnboundSymbol};

use std::collections::HashMap;
use std::marker::PhantomData;

/// The elementary functions of one argument.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Func {
    /// sin x (x in radians).
    Sin,
    /// cos x.
    Cos,
    /// √x.
    Sqrt,
    /// eˣ.
    Exp,
    /// tanh x.
    Tanh,
}

impl Func {
    /// Evaluates the function.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Tanh => x.tanh(),
        }
    }
    /// The function's name in Rust (`x.sin()`) and C (`sin(x)`).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Tanh => "tanh",
        }
    }
}

/// One node of the DAG. Children are arena indices, always smaller than the node's own index, so index
/// order is a topological order.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A constant (the bits of an `f64`; −0 is stored as +0).
    Const(u64),
    /// A symbol (index into the symbol table).
    Sym(u32),
    /// a + b (a constant, if any, first; otherwise the smaller index first).
    Add(u32, u32),
    /// a·b (a constant, if any, first; otherwise the smaller index first).
    Mul(u32, u32),
    /// a / b.
    Div(u32, u32),
    /// aⁿ for an integer n ∉ {0, 1}.
    Powi(u32, i32),
    /// f(a).
    Call(Func, u32),
}

/// A named symbol: a state, rate, input or kept parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolInfo {
    /// Plain-text name, e.g. `qd[3]` or `EI_z`.
    pub name: String,
    /// LaTeX, e.g. `\dot{q}_{1}`.
    pub latex: String,
}

pub(crate) type FastMap<K, V> = HashMap<K, V, foldhash::fast::FixedState>;

/// A handle to a node of a [`Context`]'s arena (see the module docs): a node index and the context's id,
/// `Copy`, neither `Send` nor `Sync`.
///
/// # Panics
/// Every operation (arithmetic, [`flexlink::Scalar`], the accessors below, the passes and printers that
/// take expressions) panics when no context is entered or the handle's context is not the innermost
/// entered one; `Debug` does not (it then shows the handle only).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Expr {
    id: u32,
    context: u32,
    _thread_bound: PhantomData<*const ()>,
}

impl Expr {
    fn new(id: u32, context: u32) -> Self {
        Self {
            id,
            context,
            _thread_bound: PhantomData,
        }
    }
    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        context::with(|a| {
            let k = a.konst(c);
            a.handle(k)
        })
    }
    /// The symbol named `name`, printed in LaTeX as `latex`. The same (name, LaTeX) pair gives the same
    /// symbol in a context.
    pub fn symbol(name: &str, latex: &str) -> Self {
        context::with(|a| {
            let s = a.symbol(name, latex);
            a.handle(s)
        })
    }
    /// `f(self)`.
    pub fn call(self, f: Func) -> Self {
        ops::unary(self, |a, i| a.call(f, i))
    }
    /// The arena index of this node (its position in its context's topological order).
    pub fn id(self) -> u32 {
        self.id
    }
    /// The node this handle points to.
    pub fn node(self) -> Node {
        read(|a| a.nodes()[a.index(self) as usize])
    }
    /// The constant's value, if this is a constant.
    pub fn as_const(self) -> Option<f64> {
        match self.node() {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }
    /// The symbol's name and LaTeX, if this is a symbol.
    pub fn as_symbol(self) -> Option<SymbolInfo> {
        read(|a| match a.nodes()[a.index(self) as usize] {
            Node::Sym(s) => Some(a.symbol_info(s).clone()),
            _ => None,
        })
    }
}

impl std::fmt::Debug for Expr {
    /// The node, when the handle's context is the entered one; otherwise only the handle.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let node = context::try_read(*self, |a| {
            let n = a.nodes()[self.id as usize];
            let name = match n {
                Node::Sym(s) => Some(a.symbol_info(s).name.clone()),
                _ => None,
            };
            (n, name)
        });
        match node {
            Some((Node::Const(b), _)) => write!(f, "Expr({:?})", f64::from_bits(b)),
            Some((Node::Sym(_), Some(name))) => write!(f, "Expr({name})"),
            Some((n, _)) => write!(f, "Expr(#{}: {n:?})", self.id),
            None => write!(f, "Expr(#{} of context #{})", self.id, self.context),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexlink::Scalar;
    use num_traits::Zero;

    fn x() -> Expr {
        Expr::symbol("x", "x")
    }
    fn y() -> Expr {
        Expr::symbol("y", "y")
    }

    #[test]
    fn hash_consing_shares_equal_nodes() {
        let context = Context::new();
        let _scope = context.enter();
        // Reference: the definition of hash-consing: structurally equal nodes are one node.
        let a = x() * y() + x().sin();
        let b = y() * x() + x().sin();
        assert_eq!(a, b);
        assert_eq!(a.id(), b.id());
    }

    #[test]
    fn construction_simplifies() {
        let context = Context::new();
        let _scope = context.enter();
        // Reference: the identities listed in the module docs.
        assert!((x() - x()).is_zero());
        assert_eq!(x() + x(), x() * 2.0);
        assert_eq!(x() * 2.0 - x() * 3.0, -x());
        assert_eq!(x() * x(), x().powi(2));
        assert_eq!(x().powi(2) * x(), x().powi(3));
        assert_eq!((x() * 0.0 + 1.0) * y(), y());
        assert_eq!(Expr::from(2.0) * 3.0 + 1.0, Expr::from(7.0));
        assert_eq!((x() * 2.0) * (y() * 3.0), (x() * y()) * 6.0);
        assert_eq!(Expr::from(0.0).sin(), Expr::from(0.0));
        assert_eq!(Expr::from(0.0).cos().value(), Some(1.0));
        assert_eq!(x().value(), None);
        assert_eq!((x() + 1.0) + 2.0, x() + 3.0);
        assert_eq!((x() + y() * 3.0) - y() * 3.0, x());
        assert_eq!(-(-x().cos() + 1.0) + 1.0, x().cos());
        assert_eq!((y().sin() + x()) + x(), y().sin() + x() * 2.0);
    }

    #[test]
    fn sums_cancel_across_both_sides() {
        let context = Context::new();
        let _scope = context.enter();
        // Reference: the identities listed in the module docs; the mass-matrix columns τ(e_j) − τ(0) of
        // `model/` rely on them to drop the elastic terms K q, which both sides carry inside their sums.
        let z = Expr::symbol("z", "z");
        let c = x().cos() * 0.5 + 0.45;
        assert!((c - (x().cos() * 0.5 + 0.45)).is_zero());
        assert_eq!((x() + y().sin()) - (y().sin() + z), x() - z);
        assert_eq!(
            ((x() + y()) * 3.0 + z) - (y() * 3.0 + 1.0),
            (x() * 3.0 + z) - 1.0
        );
    }

    #[test]
    fn collect_linear_shares_coefficients_and_keeps_values() {
        let context = Context::new();
        let _scope = context.enter();
        // Reference: c·x + c·y − c·z = c·(x + y − z) (3 operations for the products and sums instead of 5),
        // and (2x + 3y) + (x − 3y) = 3x; values checked against the tape of the unoptimised expressions.
        let z = Expr::symbol("z", "z");
        let (sx, sy, sz) = (x().sin(), y().sin(), z.sin());
        let a = sx * 0.3 + sy * 0.3 - sz * 0.3;
        let b = (sx * 2.0 + sy * 3.0) * x() + (sx - sy * 3.0) * y();
        let s = sx * 2.0 + sy * 3.0 + (sx - sy * 3.0);
        let opt = collect_linear(&[a, b, s]);
        assert_eq!(opt[0], (sx + sy - sz) * 0.3);
        assert_eq!(opt[2], sx * 3.0);
        assert!(size(&opt).dag_operations < size(&[a, b, s]).dag_operations);
        let inputs = [x(), y(), z];
        let v = [0.3, -1.1, 2.0];
        let want = Tape::new(&[a, b, s], &inputs).unwrap().eval(&v);
        let got = Tape::new(&opt, &inputs).unwrap().eval(&v);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-15 * w.abs().max(1.0), "{g} vs {w}");
        }
    }

    #[test]
    fn derivative_rules() {
        let context = Context::new();
        let _scope = context.enter();
        // Reference: d/dx of each elementary function, evaluated against the closed forms at x = 0.7, y = 1.3.
        let (xv, yv) = (0.7, 1.3);
        let cases: Vec<(Expr, f64)> = vec![
            (x().sin() * y(), xv.cos() * yv),
            (x().cos(), -xv.sin()),
            (x().sqrt(), 0.5 / xv.sqrt()),
            (x().exp() * x(), xv.exp() * (1.0 + xv)),
            (x().tanh(), 1.0 - xv.tanh().powi(2)),
            (x().powi(-3), -3.0 * xv.powi(-4)),
            (
                y() / (x() * x() + 1.0),
                -yv * 2.0 * xv / (xv * xv + 1.0).powi(2),
            ),
            (x().recip(), -1.0 / (xv * xv)),
        ];
        let roots: Vec<Expr> = cases.iter().map(|c| c.0).collect();
        let d = derivatives(&roots, x());
        let tape = Tape::new(&d, &[x(), y()]).unwrap();
        for (got, (_, want)) in tape.eval(&[xv, yv]).iter().zip(&cases) {
            assert!(
                (got - want).abs() < 1e-14 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
    }

    #[test]
    fn tape_reports_unbound_symbols() {
        let context = Context::new();
        let _scope = context.enter();
        let err = Tape::new(&[x() + y()], &[x()]).unwrap_err();
        assert_eq!(err.symbol, "y");
    }

    #[test]
    fn size_counts_shared_operations_once() {
        let context = Context::new();
        let _scope = context.enter();
        // (x + y)² built as s·s with s = x + y: 1 addition shared, so 2 distinct operations, 2 in the tree;
        // s·t with t = sin s: tree 1 + 1 + (1 + 1) = 4, DAG 3 (add, sin, mul).
        let s = x() + y();
        let t = s.sin() * s;
        let z = size(&[t]);
        assert_eq!(z.dag_operations, 3);
        assert_eq!(z.tree_operations, 4.0);
    }
}
