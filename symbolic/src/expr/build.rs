//! Simplification by construction: the rules that every new node goes through before it is interned (see
//! the module docs of [`super`] for the list).

use super::context::Arena;
use super::{Func, Node, SymbolInfo};

/// The base of a flat sum's constant term (no node has this index).
const CONSTANT_TERM: u32 = u32::MAX;
/// Sums with more terms than this are not flattened by [`Arena::add`].
const MAX_FLAT_TERMS: usize = 16;

fn bits(c: f64) -> u64 {
    if c == 0.0 { 0 } else { c.to_bits() }
}

impl Arena {
    pub(super) fn intern(&mut self, n: Node) -> u32 {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = u32::try_from(self.nodes.len()).expect("fewer than 2³² expression nodes");
        self.nodes.push(n);
        self.index.insert(n, id);
        id
    }
    pub(super) fn konst(&mut self, c: f64) -> u32 {
        self.intern(Node::Const(bits(c)))
    }
    pub(super) fn as_const(&self, a: u32) -> Option<f64> {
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
    pub(super) fn scale(&mut self, c: f64, x: u32) -> u32 {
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
    pub(super) fn add(&mut self, a: u32, b: u32) -> u32 {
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
    pub(super) fn mul(&mut self, a: u32, b: u32) -> u32 {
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
    pub(super) fn div(&mut self, a: u32, b: u32) -> u32 {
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
    pub(super) fn powi(&mut self, a: u32, n: i32) -> u32 {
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
    pub(super) fn call(&mut self, f: Func, a: u32) -> u32 {
        if let Some(c) = self.as_const(a) {
            return self.konst(f.apply(c));
        }
        self.intern(Node::Call(f, a))
    }
    pub(super) fn symbol(&mut self, name: &str, latex: &str) -> u32 {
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
    /// a − b = a + (−1)·b.
    pub(super) fn sub(&mut self, a: u32, b: u32) -> u32 {
        let nb = self.scale(-1.0, b);
        self.add(a, nb)
    }
}
