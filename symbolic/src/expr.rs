//! [`Expr`]: a hash-consed expression DAG that implements [`flexlink::Scalar`].
//!
//! Every node lives once in a **thread-local arena**: building `a + b` looks the node up in a hash map and
//! returns the existing handle if the same node was built before, so shared subexpressions are shared by
//! construction (the DAG is its own common-subexpression elimination). An [`Expr`] is a `u32` handle into
//! the arena of the thread that built it; it is deliberately neither `Send` nor `Sync` (the compiler stops
//! a handle from crossing threads). The arena lives as long as its thread and only grows.
//!
//! Simplification happens while building, and is cheap and local (no expansion):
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
//! [`collect_linear`] is a further pass over a finished DAG, for generated code: every sum collected as
//! one linear combination through its single-use parts, terms of equal coefficient sharing a product.
//!
//! `0·x → 0` and `x − x → 0` are applied even though in IEEE arithmetic they fail for infinite or NaN `x`;
//! the model's expressions are finite for finite states.
//!
//! Equality ([`PartialEq`]) is structural identity of the node, which hash-consing makes a handle
//! comparison; [`Scalar::value`] is `Some` only for a constant. There is no ordering.

use flexlink::Scalar;
use std::cell::RefCell;
use std::collections::HashMap;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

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

#[derive(Default)]
struct Arena {
    nodes: Vec<Node>,
    index: FastMap<Node, u32>,
    symbols: Vec<SymbolInfo>,
    symbol_index: HashMap<(String, String), u32>,
    /// Scratch term lists of [`Arena::add`] (kept to avoid an allocation per addition).
    scratch_a: Vec<(f64, u32)>,
    scratch_b: Vec<(f64, u32)>,
}

/// The base of a flat sum's constant term (no node has this index).
const CONSTANT_TERM: u32 = u32::MAX;
/// Sums with more terms than this are not flattened by [`Arena::add`].
const MAX_FLAT_TERMS: usize = 16;

thread_local! {
    static ARENA: RefCell<Arena> = RefCell::new(Arena::default());
}

fn with<R>(f: impl FnOnce(&mut Arena) -> R) -> R {
    ARENA.with(|a| f(&mut a.borrow_mut()))
}

/// A handle to a node of this thread's expression arena (see the module docs).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Expr {
    id: u32,
    _thread_local: PhantomData<*const ()>,
}

fn e(id: u32) -> Expr {
    Expr {
        id,
        _thread_local: PhantomData,
    }
}

fn bits(c: f64) -> u64 {
    if c == 0.0 { 0 } else { c.to_bits() }
}

impl Arena {
    fn intern(&mut self, n: Node) -> u32 {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = u32::try_from(self.nodes.len()).expect("fewer than 2³² expression nodes");
        self.nodes.push(n);
        self.index.insert(n, id);
        id
    }
    fn konst(&mut self, c: f64) -> u32 {
        self.intern(Node::Const(bits(c)))
    }
    fn as_const(&self, a: u32) -> Option<f64> {
        match self.nodes[a as usize] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }
    /// (c, x) with a = c·x (c = 1 when a is not a scaled node).
    fn split_coefficient(&self, a: u32) -> (f64, u32) {
        if let Node::Mul(c, x) = self.nodes[a as usize]
            && let Some(c) = self.as_const(c)
        {
            return (c, x);
        }
        (1.0, a)
    }
    /// (x, n) with a = xⁿ.
    fn split_power(&self, a: u32) -> (u32, i32) {
        match self.nodes[a as usize] {
            Node::Powi(x, n) => (x, n),
            _ => (a, 1),
        }
    }
    fn scale(&mut self, c: f64, x: u32) -> u32 {
        if c == 1.0 {
            return x;
        }
        if c == 0.0 {
            return self.konst(0.0);
        }
        let k = self.konst(c);
        self.mul(k, x)
    }
    /// Appends the terms (coefficient, base) of `c·a` written as a flat sum (the constant term with base
    /// [`CONSTANT_TERM`]), looking through sums and constant multiples of sums. False when the sum has more
    /// than [`MAX_FLAT_TERMS`] terms (the caller then leaves it as it is).
    fn flatten(&self, c: f64, a: u32, out: &mut Vec<(f64, u32)>) -> bool {
        match self.nodes[a as usize] {
            Node::Add(x, y) => self.flatten(c, x, out) && self.flatten(c, y, out),
            Node::Const(b) => {
                out.push((c * f64::from_bits(b), CONSTANT_TERM));
                out.len() <= MAX_FLAT_TERMS
            }
            _ => {
                let (k, x) = self.split_coefficient(a);
                if k != 1.0 && matches!(self.nodes[x as usize], Node::Add(..)) {
                    return self.flatten(c * k, x, out);
                }
                out.push((c * k, x));
                out.len() <= MAX_FLAT_TERMS
            }
        }
    }
    fn add(&mut self, a: u32, b: u32) -> u32 {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.konst(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        // Cancellation across both sums, flattened: when a term of one cancels a term of the other
        // ((c + x) − (c + x) → 0, (x + y) − (y + z) → x − z), the sum is rebuilt from the surviving terms.
        // Otherwise it is left as built, so that its shared parts stay shared.
        let mut ta = std::mem::take(&mut self.scratch_a);
        let mut tb = std::mem::take(&mut self.scratch_b);
        ta.clear();
        tb.clear();
        let mut cancel = None;
        if self.flatten(1.0, a, &mut ta) && self.flatten(1.0, b, &mut tb) {
            // A base that occurs once on each side with opposite coefficients.
            cancel = tb.iter().find_map(|&(cb, xb)| {
                let mut on_a = ta.iter().filter(|t| t.1 == xb);
                match (on_a.next(), on_a.next()) {
                    (Some(&(ca, _)), None)
                        if ca + cb == 0.0 && tb.iter().filter(|t| t.1 == xb).count() == 1 =>
                    {
                        Some(xb)
                    }
                    _ => None,
                }
            });
        }
        let merged = cancel.map(|x| {
            let ra = self.remove_term(a, x);
            let rb = self.remove_term(b, x);
            (ra, rb)
        });
        self.scratch_a = ta;
        self.scratch_b = tb;
        if let Some((ra, rb)) = merged {
            return self.add(ra, rb);
        }
        // A constant first; a constant plus (constant + y) folds.
        let (a, b) = if self.as_const(b).is_some() || (self.as_const(a).is_none() && b < a) {
            (b, a)
        } else {
            (a, b)
        };
        if self.as_const(a).is_some() {
            return self.raw_add(a, b);
        }
        // Like terms: c₁x + c₂x = (c₁ + c₂)x.
        let (ca, xa) = self.split_coefficient(a);
        let (cb, xb) = self.split_coefficient(b);
        if xa == xb {
            return self.scale(ca + cb, xa);
        }
        // One level into a sum: (x + y) + c·y = x + (1 + c)·y.
        for (s, (co, xo)) in [(a, (cb, xb)), (b, (ca, xa))] {
            if let Node::Add(x, y) = self.nodes[s as usize] {
                let (cx, bx) = self.split_coefficient(x);
                if bx == xo && self.as_const(x).is_none() {
                    let t = self.scale(cx + co, bx);
                    return self.add(t, y);
                }
                let (cy, by) = self.split_coefficient(y);
                if by == xo {
                    let t = self.scale(cy + co, by);
                    return self.add(x, t);
                }
            }
        }
        self.intern(Node::Add(a, b))
    }
    /// `a` with its term in `base` removed (the sum structure around it kept), for a base that occurs
    /// in `a`'s flat sum exactly once.
    fn remove_term(&mut self, a: u32, base: u32) -> u32 {
        match self.nodes[a as usize] {
            Node::Add(x, y) => {
                if self.has_term(x, base) {
                    let rx = self.remove_term(x, base);
                    self.add(rx, y)
                } else {
                    let ry = self.remove_term(y, base);
                    self.add(x, ry)
                }
            }
            Node::Const(_) => self.konst(0.0),
            _ => {
                let (k, x) = self.split_coefficient(a);
                if x == base {
                    return self.konst(0.0);
                }
                if x == a {
                    // Not a term of `a` (callers only ask for terms that are there).
                    return a;
                }
                // A constant multiple of a sum that holds the term.
                let r = self.remove_term(x, base);
                self.scale(k, r)
            }
        }
    }
    /// Whether `base` is a term of `a`'s flat sum (the constant term for [`CONSTANT_TERM`]).
    fn has_term(&self, a: u32, base: u32) -> bool {
        match self.nodes[a as usize] {
            Node::Add(x, y) => self.has_term(x, base) || self.has_term(y, base),
            Node::Const(_) => base == CONSTANT_TERM,
            _ => {
                let (k, x) = self.split_coefficient(a);
                x == base
                    || (k != 1.0
                        && matches!(self.nodes[x as usize], Node::Add(..))
                        && self.has_term(x, base))
            }
        }
    }
    /// a + b without collection: a constant first (a constant plus (constant + y) folds), otherwise the
    /// smaller index first.
    fn raw_add(&mut self, a: u32, b: u32) -> u32 {
        let (a, b) = if self.as_const(b).is_some() || (self.as_const(a).is_none() && b < a) {
            (b, a)
        } else {
            (a, b)
        };
        if let Some(ca) = self.as_const(a)
            && let Node::Add(c, y) = self.nodes[b as usize]
            && let Some(cb) = self.as_const(c)
        {
            if ca + cb == 0.0 {
                return y;
            }
            let k = self.konst(ca + cb);
            return self.raw_add(k, y);
        }
        self.intern(Node::Add(a, b))
    }
    fn mul(&mut self, a: u32, b: u32) -> u32 {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.konst(x * y),
            (Some(0.0), None) | (None, Some(0.0)) => return self.konst(0.0),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            _ => {}
        }
        let (a, b) = if self.as_const(b).is_some() || (self.as_const(a).is_none() && b < a) {
            (b, a)
        } else {
            (a, b)
        };
        if let Some(ca) = self.as_const(a) {
            // c·(d·y) = (cd)·y.
            let (cb, y) = self.split_coefficient(b);
            if cb != 1.0 {
                return self.scale(ca * cb, y);
            }
            // c·(d + y) = cd + c·y: keeps "constant + rest" canonical, so that 1 − (1 − cos x) → cos x.
            if let Node::Add(d, y) = self.nodes[b as usize]
                && let Some(d) = self.as_const(d)
            {
                let k = self.konst(ca * d);
                let t = self.scale(ca, y);
                return self.add(k, t);
            }
            return self.intern(Node::Mul(a, b));
        }
        // Pull constants out: (c x)(d y) = (cd)(x y).
        let (ca, xa) = self.split_coefficient(a);
        let (cb, xb) = self.split_coefficient(b);
        if ca != 1.0 || cb != 1.0 {
            let p = self.mul(xa, xb);
            return self.scale(ca * cb, p);
        }
        // Like factors: xⁿ·xᵐ = xⁿ⁺ᵐ.
        let (ba, na) = self.split_power(a);
        let (bb, nb) = self.split_power(b);
        if ba == bb {
            return self.powi(ba, na + nb);
        }
        self.intern(Node::Mul(a, b))
    }
    fn div(&mut self, a: u32, b: u32) -> u32 {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.konst(x / y),
            (Some(0.0), None) => return a,
            (None, Some(y)) => return self.scale(1.0 / y, a),
            _ => {}
        }
        let (ca, xa) = self.split_coefficient(a);
        if ca != 1.0 {
            let q = self.div(xa, b);
            return self.scale(ca, q);
        }
        let (cb, xb) = self.split_coefficient(b);
        if cb != 1.0 {
            let q = self.div(a, xb);
            return self.scale(1.0 / cb, q);
        }
        self.intern(Node::Div(a, b))
    }
    fn powi(&mut self, a: u32, n: i32) -> u32 {
        if n == 0 {
            return self.konst(1.0);
        }
        if n == 1 {
            return a;
        }
        if let Some(c) = self.as_const(a) {
            return self.konst(c.powi(n));
        }
        if let Node::Powi(x, m) = self.nodes[a as usize]
            && let Some(k) = m.checked_mul(n)
        {
            return self.powi(x, k);
        }
        let (c, x) = self.split_coefficient(a);
        if c != 1.0 {
            let p = self.powi(x, n);
            return self.scale(c.powi(n), p);
        }
        self.intern(Node::Powi(a, n))
    }
    fn call(&mut self, f: Func, a: u32) -> u32 {
        if let Some(c) = self.as_const(a) {
            return self.konst(f.apply(c));
        }
        self.intern(Node::Call(f, a))
    }
    fn symbol(&mut self, name: &str, latex: &str) -> u32 {
        let key = (name.to_string(), latex.to_string());
        let s = match self.symbol_index.get(&key) {
            Some(&s) => s,
            None => {
                let s = self.symbols.len() as u32;
                self.symbols.push(SymbolInfo {
                    name: name.to_string(),
                    latex: latex.to_string(),
                });
                self.symbol_index.insert(key, s);
                s
            }
        };
        self.intern(Node::Sym(s))
    }
}

impl Expr {
    /// The constant `c`.
    pub fn constant(c: f64) -> Self {
        e(with(|a| a.konst(c)))
    }
    /// The symbol named `name`, printed in LaTeX as `latex`. The same (name, LaTeX) pair gives the same
    /// symbol in a thread.
    pub fn symbol(name: &str, latex: &str) -> Self {
        e(with(|a| a.symbol(name, latex)))
    }
    /// The arena index of this node (its position in the topological order).
    pub fn id(self) -> u32 {
        self.id
    }
    /// The handle of the node at arena index `id` (an index from [`Expr::id`] or a walk of this thread's
    /// arena).
    pub(crate) fn from_node_id(id: u32) -> Self {
        e(id)
    }
    /// The node this handle points to.
    pub fn node(self) -> Node {
        with(|a| a.nodes[self.id as usize])
    }
    /// The constant's value, if this is a constant.
    pub fn as_const(self) -> Option<f64> {
        with(|a| a.as_const(self.id))
    }
    /// The symbol's name and LaTeX, if this is a symbol.
    pub fn as_symbol(self) -> Option<SymbolInfo> {
        with(|a| match a.nodes[self.id as usize] {
            Node::Sym(s) => Some(a.symbols[s as usize].clone()),
            _ => None,
        })
    }
}

/// The nodes of this thread's arena with indices in `ids`, a snapshot for algorithms that walk the DAG.
pub(crate) fn nodes_snapshot() -> Vec<Node> {
    with(|a| a.nodes.clone())
}

/// The symbol table of this thread's arena.
pub(crate) fn symbols_snapshot() -> Vec<SymbolInfo> {
    with(|a| a.symbols.clone())
}

/// Number of nodes in this thread's arena (every node ever built, reachable or not).
pub fn arena_size() -> usize {
    with(|a| a.nodes.len())
}

impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.node() {
            Node::Const(b) => write!(f, "Expr({:?})", f64::from_bits(b)),
            Node::Sym(_) => write!(
                f,
                "Expr({})",
                self.as_symbol().map(|s| s.name).unwrap_or_default()
            ),
            n => write!(f, "Expr(#{}: {n:?})", self.id),
        }
    }
}

impl std::fmt::Display for Expr {
    /// Plain text of the expression written out as a tree (exponential in the depth of sharing: for big
    /// DAGs use [`crate::print::cse_listing`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::print::text(*self))
    }
}

impl From<f64> for Expr {
    fn from(c: f64) -> Self {
        Expr::constant(c)
    }
}

impl num_traits::Zero for Expr {
    fn zero() -> Self {
        Expr::constant(0.0)
    }
    /// Structurally the constant 0 (an expression that merely evaluates to 0 is not).
    fn is_zero(&self) -> bool {
        self.as_const() == Some(0.0)
    }
}

impl num_traits::One for Expr {
    fn one() -> Self {
        Expr::constant(1.0)
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $method:ident, $assign_tr:ident, $assign_f:ident) => {
        impl $tr for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: Expr) -> Expr {
                e(with(|a| a.$method(self.id, o.id)))
            }
        }
        impl<'a> $tr<&'a Expr> for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: &'a Expr) -> Expr {
                e(with(|a| a.$method(self.id, o.id)))
            }
        }
        impl $tr<f64> for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: f64) -> Expr {
                e(with(|a| {
                    let c = a.konst(o);
                    a.$method(self.id, c)
                }))
            }
        }
        impl $assign_tr for Expr {
            #[inline]
            fn $assign_f(&mut self, o: Expr) {
                *self = $tr::$f(*self, o);
            }
        }
    };
}

impl Arena {
    fn sub(&mut self, a: u32, b: u32) -> u32 {
        let nb = self.scale(-1.0, b);
        self.add(a, nb)
    }
}

binop!(Add, add, add, AddAssign, add_assign);
binop!(Sub, sub, sub, SubAssign, sub_assign);
binop!(Mul, mul, mul, MulAssign, mul_assign);
impl Div for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: Expr) -> Expr {
        e(with(|a| a.div(self.id, o.id)))
    }
}
impl<'a> Div<&'a Expr> for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: &'a Expr) -> Expr {
        e(with(|a| a.div(self.id, o.id)))
    }
}
impl Div<f64> for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: f64) -> Expr {
        e(with(|a| {
            let c = a.konst(o);
            a.div(self.id, c)
        }))
    }
}
impl Neg for Expr {
    type Output = Expr;
    #[inline]
    fn neg(self) -> Expr {
        e(with(|a| a.scale(-1.0, self.id)))
    }
}
impl AddAssign<f64> for Expr {
    #[inline]
    fn add_assign(&mut self, o: f64) {
        *self = *self + o;
    }
}
impl MulAssign<f64> for Expr {
    #[inline]
    fn mul_assign(&mut self, o: f64) {
        *self = *self * o;
    }
}

impl Scalar for Expr {
    fn sin(&self) -> Self {
        e(with(|a| a.call(Func::Sin, self.id)))
    }
    fn cos(&self) -> Self {
        e(with(|a| a.call(Func::Cos, self.id)))
    }
    fn sqrt(&self) -> Self {
        e(with(|a| a.call(Func::Sqrt, self.id)))
    }
    fn exp(&self) -> Self {
        e(with(|a| a.call(Func::Exp, self.id)))
    }
    fn tanh(&self) -> Self {
        e(with(|a| a.call(Func::Tanh, self.id)))
    }
    fn powi(&self, n: i32) -> Self {
        e(with(|a| a.powi(self.id, n)))
    }
    fn recip(&self) -> Self {
        e(with(|a| {
            let one = a.konst(1.0);
            a.div(one, self.id)
        }))
    }
    #[inline]
    fn add_scaled(&mut self, x: &Self, c: f64) {
        *self = e(with(|a| {
            let t = a.scale(c, x.id);
            a.add(self.id, t)
        }));
    }
    /// `Some` for a constant only: a symbolic expression has no value.
    fn value(&self) -> Option<f64> {
        self.as_const()
    }
}

/// How often each node of `order` (the nodes reachable from `roots`) is an operand, plus one per root
/// that is it: a node used more than once is a shared subexpression (CSE, printing and codegen name it).
pub(crate) fn use_counts(nodes: &[Node], order: &[u32], roots: &[Expr]) -> FastMap<u32, u32> {
    let mut uses: FastMap<u32, u32> = FastMap::default();
    for &i in order {
        match nodes[i as usize] {
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                *uses.entry(a).or_default() += 1;
                *uses.entry(b).or_default() += 1;
            }
            Node::Powi(a, _) | Node::Call(_, a) => *uses.entry(a).or_default() += 1,
            Node::Const(_) | Node::Sym(_) => {}
        }
    }
    for r in roots {
        *uses.entry(r.id).or_default() += 1;
    }
    uses
}

/// The nodes reachable from `roots`, in increasing index (topological) order.
pub(crate) fn reachable(nodes: &[Node], roots: &[Expr]) -> Vec<u32> {
    let mut mark = vec![false; nodes.len()];
    let mut stack: Vec<u32> = roots.iter().map(|r| r.id).collect();
    while let Some(i) = stack.pop() {
        if std::mem::replace(&mut mark[i as usize], true) {
            continue;
        }
        match nodes[i as usize] {
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                stack.push(a);
                stack.push(b);
            }
            Node::Powi(a, _) | Node::Call(_, a) => stack.push(a),
            Node::Const(_) | Node::Sym(_) => {}
        }
    }
    (0..nodes.len() as u32)
        .filter(|&i| mark[i as usize])
        .collect()
}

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
    let nodes = nodes_snapshot();
    let order = reachable(&nodes, roots);
    let mut d: FastMap<u32, Expr> = FastMap::default();
    let zero = Expr::constant(0.0);
    for &i in &order {
        let di = match nodes[i as usize] {
            Node::Const(_) => zero,
            Node::Sym(_) => {
                if i == var.id {
                    Expr::constant(1.0)
                } else {
                    zero
                }
            }
            Node::Add(a, b) => d[&a] + d[&b],
            Node::Mul(a, b) => d[&a] * e(b) + e(a) * d[&b],
            Node::Div(a, b) => (d[&a] - e(i) * d[&b]) / e(b),
            Node::Powi(a, n) => e(a).powi(n - 1) * d[&a] * f64::from(n),
            Node::Call(f, a) => {
                let da = d[&a];
                match f {
                    Func::Sin => e(a).cos() * da,
                    Func::Cos => -(e(a).sin() * da),
                    Func::Sqrt => da / e(i) * 0.5,
                    Func::Exp => e(i) * da,
                    Func::Tanh => (-(e(i) * e(i)) + 1.0) * da,
                }
            }
        };
        d.insert(i, di);
    }
    roots.iter().map(|r| d[&r.id]).collect()
}

/// The same values as `roots`, with every sum rewritten as a collected linear combination: the sum is
/// flattened through its single-use parts (sums and constant multiples of sums that nothing else uses,
/// so that expanding them costs nothing), like terms are collected (cancelling terms dropped), and terms
/// with the same coefficient up to sign share one multiplication, c·x + c·y − c·z → c·(x + y − z).
/// Shared parts stay shared (they are one term of each sum that uses them). This is the generated code's
/// last pass: it changes the order of additions, so results agree with the unoptimised DAG to round-off.
pub fn collect_linear(roots: &[Expr]) -> Vec<Expr> {
    let nodes = nodes_snapshot();
    let order = reachable(&nodes, roots);
    let uses = use_counts(&nodes, &order, roots);
    let constant = |i: u32| match nodes[i as usize] {
        Node::Const(b) => Some(f64::from_bits(b)),
        _ => None,
    };
    // A sum, or a constant multiple of a sum: (c, the sum).
    let scaled_sum = |i: u32| -> Option<(f64, u32)> {
        match nodes[i as usize] {
            Node::Add(..) => Some((1.0, i)),
            Node::Mul(c, x) if matches!(nodes[x as usize], Node::Add(..)) => {
                constant(c).map(|c| (c, x))
            }
            _ => None,
        }
    };
    let mut new: FastMap<u32, Expr> = FastMap::default();
    let mut terms: Vec<(f64, u32)> = Vec::new();
    let mut stack: Vec<(f64, u32)> = Vec::new();
    for &i in &order {
        let n = |x: u32| new[&x];
        let v = match nodes[i as usize] {
            Node::Const(_) | Node::Sym(_) => e(i),
            Node::Add(..) | Node::Mul(..) if scaled_sum(i).is_some() => {
                // Flatten through single-use sums; atoms are the other nodes (already rewritten).
                terms.clear();
                let mut k0 = 0.0;
                stack.clear();
                stack.push((1.0, i));
                while let Some((c, j)) = stack.pop() {
                    let expand = j == i || uses[&j] == 1;
                    match (expand, nodes[j as usize], scaled_sum(j)) {
                        (true, Node::Add(x, y), _) => {
                            stack.push((c, y));
                            stack.push((c, x));
                        }
                        (true, _, Some((k, x))) if j == i || uses[&x] == 1 => {
                            stack.push((c * k, x))
                        }
                        _ => match (constant(j), nodes[j as usize]) {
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
            Node::Call(f, a) => e(with(|ar| ar.call(f, n(a).id))),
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

/// Sizes of a set of expressions: operations written out as trees, and distinct operations in the DAG.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExprSize {
    /// Operations (non-leaf nodes) counted with multiplicity, as if every expression were a tree (before
    /// common-subexpression elimination). An `f64` because it grows exponentially with sharing.
    pub tree_operations: f64,
    /// Distinct operations reachable from the roots (after common-subexpression elimination).
    pub dag_operations: usize,
}

/// The [`ExprSize`] of `roots`.
pub fn size(roots: &[Expr]) -> ExprSize {
    let nodes = nodes_snapshot();
    let order = reachable(&nodes, roots);
    let mut tree: FastMap<u32, f64> = FastMap::default();
    let mut dag = 0;
    for &i in &order {
        let t = match nodes[i as usize] {
            Node::Const(_) | Node::Sym(_) => 0.0,
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => 1.0 + tree[&a] + tree[&b],
            Node::Powi(a, _) | Node::Call(_, a) => 1.0 + tree[&a],
        };
        if t > 0.0 {
            dag += 1;
        }
        tree.insert(i, t);
    }
    ExprSize {
        tree_operations: roots.iter().map(|r| tree[&r.id]).sum(),
        dag_operations: dag,
    }
}

/// A straight-line program that evaluates a set of expressions numerically, compiled once from the DAG.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    slots: usize,
}

#[derive(Clone, Copy, Debug)]
enum Op {
    Const(f64),
    Input(usize),
    Add(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Powi(u32, i32),
    Call(Func, u32),
}

/// A symbol of the roots that is not among a tape's inputs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the expression depends on the symbol `{symbol}`, which is not an input")]
pub struct UnboundSymbol {
    /// The symbol's name.
    pub symbol: String,
}

impl Tape {
    /// Compiles `roots` into a tape whose inputs are the symbols `inputs`, in that order.
    ///
    /// # Errors
    /// [`UnboundSymbol`] if a root depends on a symbol that is not among `inputs`.
    pub fn new(roots: &[Expr], inputs: &[Expr]) -> Result<Self, UnboundSymbol> {
        let nodes = nodes_snapshot();
        let order = reachable(&nodes, roots);
        let mut slot: FastMap<u32, u32> = FastMap::default();
        let mut ops = Vec::with_capacity(order.len());
        for &i in &order {
            let s = |x: u32| slot[&x];
            let op = match nodes[i as usize] {
                Node::Const(b) => Op::Const(f64::from_bits(b)),
                Node::Sym(_) => match inputs.iter().position(|v| v.id == i) {
                    Some(k) => Op::Input(k),
                    None => {
                        return Err(UnboundSymbol {
                            symbol: e(i).as_symbol().map(|s| s.name).unwrap_or_default(),
                        });
                    }
                },
                Node::Add(a, b) => Op::Add(s(a), s(b)),
                Node::Mul(a, b) => Op::Mul(s(a), s(b)),
                Node::Div(a, b) => Op::Div(s(a), s(b)),
                Node::Powi(a, n) => Op::Powi(s(a), n),
                Node::Call(f, a) => Op::Call(f, s(a)),
            };
            slot.insert(i, ops.len() as u32);
            ops.push(op);
        }
        Ok(Self {
            slots: ops.len(),
            outputs: roots.iter().map(|r| slot[&r.id]).collect(),
            inputs: inputs.iter().map(|v| v.id).collect(),
            ops,
        })
    }
    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs.len()
    }
    /// Evaluates the roots at the input values `x` (one per input symbol).
    ///
    /// # Panics
    /// If `x.len()` differs from the number of inputs.
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.inputs.len(), "one value per input symbol");
        let mut v = vec![0.0; self.slots];
        for (k, op) in self.ops.iter().enumerate() {
            let g = |s: u32| v[s as usize];
            v[k] = match *op {
                Op::Const(c) => c,
                Op::Input(i) => x[i],
                Op::Add(a, b) => g(a) + g(b),
                Op::Mul(a, b) => g(a) * g(b),
                Op::Div(a, b) => g(a) / g(b),
                Op::Powi(a, n) => g(a).powi(n),
                Op::Call(f, a) => f.apply(g(a)),
            };
        }
        self.outputs.iter().map(|&s| v[s as usize]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Zero;

    fn x() -> Expr {
        Expr::symbol("x", "x")
    }
    fn y() -> Expr {
        Expr::symbol("y", "y")
    }

    #[test]
    fn hash_consing_shares_equal_nodes() {
        // Reference: the definition of hash-consing: structurally equal nodes are one node.
        let a = x() * y() + x().sin();
        let b = y() * x() + x().sin();
        assert_eq!(a, b);
        assert_eq!(a.id(), b.id());
    }

    #[test]
    fn construction_simplifies() {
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
        // Reference: the identities listed in the module docs; the mass-matrix columns τ(e_j) − τ(0) of
        // `model.rs` rely on them to drop the elastic terms K q, which both sides carry inside their sums.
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
        let err = Tape::new(&[x() + y()], &[x()]).unwrap_err();
        assert_eq!(err.symbol, "y");
    }

    #[test]
    fn size_counts_shared_operations_once() {
        // (x + y)² built as s·s with s = x + y: 1 addition shared, so 2 distinct operations, 2 in the tree;
        // s·t with t = sin s: tree 1 + 1 + (1 + 1) = 4, DAG 3 (add, sin, mul).
        let s = x() + y();
        let t = s.sin() * s;
        let z = size(&[t]);
        assert_eq!(z.dag_operations, 3);
        assert_eq!(z.tree_operations, 4.0);
    }
}
