//! Printing expressions as plain text and LaTeX, as trees or expanded into collected polynomials.
//!
//! * [`text`] and [`latex`] write an expression out as a tree (shared subexpressions repeated), for small
//!   expressions.
//! * [`Polynomial::expand`] multiplies an expression out into a sum of monomials over *atoms* (symbols,
//!   and the non-polynomial nodes sin, cos, √, exp, tanh, division by a non-constant, negative powers), with
//!   like monomials collected: the readable form of equations of motion, which are polynomial in the modal
//!   coordinates and rates.

use crate::expr::{Arena, Expr, Func, Node, SymbolInfo, reachable, read, use_counts};
use std::collections::BTreeMap;

/// Output style of the tree printer.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Style {
    /// Plain text, constants in full (round-trip) precision: `2*x*sin(y) - x^2/3`.
    Text,
    /// LaTeX, constants to `digits` significant digits: `2 x \sin y - \frac{x^{2}}{3}`.
    Latex {
        /// Significant digits of printed constants.
        digits: usize,
    },
}

/// Precedence levels: sum < product < power/atom.
const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const ATOM: u8 = 3;

struct Printer<'a> {
    nodes: &'a [Node],
    symbols: &'a [SymbolInfo],
    style: Style,
}

/// A number in the given style (LaTeX: `1.234 \cdot 10^{-3}`).
pub fn number(c: f64, style: Style) -> String {
    match style {
        Style::Text => format!("{c:?}"),
        Style::Latex { digits } => {
            if c == 0.0 {
                return "0".into();
            }
            let exp = c.abs().log10().floor() as i32;
            if (-3..=4).contains(&exp) {
                let decimals = (digits as i32 - 1 - exp).max(0) as usize;
                let s = format!("{c:.decimals$}");
                let s = if s.contains('.') {
                    s.trim_end_matches('0').trim_end_matches('.').to_string()
                } else {
                    s
                };
                return s;
            }
            let m = c / 10f64.powi(exp);
            let m = format!("{m:.*}", digits.saturating_sub(1));
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                m
            };
            format!("{m} \\cdot 10^{{{exp}}}")
        }
    }
}

impl Printer<'_> {
    fn latex(&self) -> bool {
        matches!(self.style, Style::Latex { .. })
    }
    fn konst(&self, i: u32) -> Option<f64> {
        match self.nodes[i as usize] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }
    /// (string, precedence) of node i.
    fn print(&self, i: u32) -> (String, u8) {
        let latex = self.latex();
        match self.nodes[i as usize] {
            Node::Const(b) => {
                let c = f64::from_bits(b);
                (number(c, self.style), if c < 0.0 { SUM } else { ATOM })
            }
            Node::Sym(s) => {
                let info = &self.symbols[s as usize];
                (
                    if latex {
                        info.latex.clone()
                    } else {
                        info.name.clone()
                    },
                    ATOM,
                )
            }
            Node::Add(a, b) => {
                let (sa, _) = self.print(a);
                let (neg, sb) = self.negated_term(b);
                (format!("{sa} {} {sb}", if neg { "-" } else { "+" }), SUM)
            }
            Node::Mul(a, b) => {
                if self.konst(a) == Some(-1.0) {
                    let (sb, pb) = self.print(b);
                    return (format!("-{}", self.wrap(sb, pb, PRODUCT + 1)), SUM);
                }
                let sep = if latex { " " } else { "*" };
                if let Some(c) = self.konst(a)
                    && c < 0.0
                {
                    let (sb, pb) = self.print(b);
                    let m = number(-c, self.style);
                    return (format!("-{m}{sep}{}", self.wrap(sb, pb, PRODUCT)), SUM);
                }
                let (sa, pa) = self.print(a);
                let (sb, pb) = self.print(b);
                (
                    format!(
                        "{}{sep}{}",
                        self.wrap(sa, pa, PRODUCT),
                        self.wrap(sb, pb, PRODUCT)
                    ),
                    PRODUCT,
                )
            }
            Node::Div(a, b) => {
                let (sa, pa) = self.print(a);
                let (sb, pb) = self.print(b);
                if latex {
                    (format!("\\frac{{{sa}}}{{{sb}}}"), ATOM)
                } else {
                    (
                        format!("{}/{}", self.wrap(sa, pa, PRODUCT), self.wrap(sb, pb, ATOM)),
                        PRODUCT,
                    )
                }
            }
            Node::Powi(a, n) => {
                let (sa, pa) = self.print(a);
                let base = self.wrap(sa, pa, ATOM);
                if latex {
                    (format!("{{{base}}}^{{{n}}}"), ATOM)
                } else {
                    (format!("{base}^{n}"), ATOM)
                }
            }
            Node::Call(f, a) => {
                let (sa, _) = self.print(a);
                if latex {
                    let s = match f {
                        Func::Sqrt => format!("\\sqrt{{{sa}}}"),
                        Func::Exp => format!("e^{{{sa}}}"),
                        _ => format!("\\{}\\left({sa}\\right)", f.name()),
                    };
                    (s, ATOM)
                } else {
                    (format!("{}({sa})", f.name()), ATOM)
                }
            }
        }
    }
    /// A term printed after a sign: (negative, |term|).
    fn negated_term(&self, b: u32) -> (bool, String) {
        if let Some(c) = self.konst(b)
            && c < 0.0
        {
            return (true, number(-c, self.style));
        }
        if let Node::Mul(c, x) = self.nodes[b as usize]
            && let Some(c) = self.konst(c)
            && c < 0.0
        {
            let (sx, px) = self.print(x);
            if c == -1.0 {
                return (true, self.wrap(sx, px, SUM + 1));
            }
            let sep = if self.latex() { " " } else { "*" };
            return (
                true,
                format!(
                    "{}{sep}{}",
                    number(-c, self.style),
                    self.wrap(sx, px, PRODUCT)
                ),
            );
        }
        let (s, p) = self.print(b);
        (false, self.wrap(s, p, SUM + 1))
    }
    fn wrap(&self, s: String, p: u8, min: u8) -> String {
        if p >= min {
            s
        } else if self.latex() {
            format!("\\left({s}\\right)")
        } else {
            format!("({s})")
        }
    }
}

/// `x` as a plain-text tree.
pub fn text(x: Expr) -> String {
    print(x, Style::Text)
}

/// `x` as a LaTeX tree, constants to 5 significant digits.
pub fn latex(x: Expr) -> String {
    print(x, Style::Latex { digits: 5 })
}

/// `x` as a tree in `style`.
pub fn print(x: Expr, style: Style) -> String {
    read(|a| {
        Printer {
            nodes: a.nodes(),
            symbols: a.symbols(),
            style,
        }
        .print(a.index(x))
        .0
    })
}

impl std::fmt::Display for Expr {
    /// Plain text of the expression written out as a tree (exponential in the depth of sharing: for big
    /// DAGs use [`cse_listing`]).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&text(*self))
    }
}

/// `roots` with their shared subexpressions named: temporaries `t0, t1, …` (each a node used more than once,
/// printed in terms of earlier temporaries) and the roots in terms of them, in `style`. Linear in the DAG's
/// size, for expressions too big to write out as trees.
pub fn cse_listing(roots: &[Expr], style: Style) -> (Vec<(String, String)>, Vec<String>) {
    use flexlink::Scalar;
    let (order, uses) = read(|a| {
        let order = reachable(a, roots);
        let uses = use_counts(a, &order, roots);
        (order, uses)
    });
    // Nodes are read one at a time: the loop builds new ones in the same context.
    let node = |i: u32| read(|a| a.nodes()[i as usize]);
    let mut sub: BTreeMap<u32, Expr> = BTreeMap::new();
    // Nesting depth of each inline expression: deeper than MAX_DEPTH gets a name too, so that printing
    // (recursive) stays shallow.
    const MAX_DEPTH: u32 = 32;
    let mut depth: BTreeMap<u32, u32> = BTreeMap::new();
    let mut temps = Vec::new();
    for &i in &order {
        let s = |x: u32| sub[&x];
        let d = 1 + match node(i) {
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => depth[&a].max(depth[&b]),
            Node::Powi(a, _) | Node::Call(_, a) => depth[&a],
            Node::Const(_) | Node::Sym(_) => 0,
        };
        let rebuilt = match node(i) {
            Node::Const(_) | Node::Sym(_) => {
                sub.insert(i, read(|a| a.handle(i)));
                depth.insert(i, 0);
                continue;
            }
            Node::Add(a, b) => s(a) + s(b),
            Node::Mul(a, b) => s(a) * s(b),
            Node::Div(a, b) => s(a) / s(b),
            Node::Powi(a, n) => s(a).powi(n),
            Node::Call(f, a) => s(a).call(f),
        };
        if uses.get(&i).copied().unwrap_or(0) > 1 || d > MAX_DEPTH {
            let k = temps.len();
            let t = Expr::symbol(&format!("t{k}"), &format!("t_{{{k}}}"));
            temps.push((print(t, style), print(rebuilt, style)));
            sub.insert(i, t);
            depth.insert(i, 0);
        } else {
            sub.insert(i, rebuilt);
            depth.insert(i, d);
        }
    }
    let rows = roots.iter().map(|r| print(sub[&r.id()], style)).collect();
    (temps, rows)
}

/// A monomial: atoms (arena indices) with their positive exponents, sorted by atom.
type Monomial = Vec<(u32, i32)>;

/// An expression multiplied out into collected monomials over atoms (see the module docs). Its atoms are
/// nodes of the expression's context, which [`Polynomial::coefficient`] and [`Polynomial::print`] need
/// entered.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    terms: BTreeMap<Monomial, f64>,
    /// Id of the context of the atoms.
    context: u32,
}

fn mono_mul(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out: Monomial = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1 + b[j].1));
            i += 1;
            j += 1;
        }
    }
    out
}

/// A sum of monomials, the algebra of [`Polynomial::expand`].
struct Sum(BTreeMap<Monomial, f64>);

impl Sum {
    fn constant(c: f64) -> Self {
        let mut terms = BTreeMap::new();
        if c != 0.0 {
            terms.insert(Vec::new(), c);
        }
        Self(terms)
    }
    fn scale(&self, c: f64) -> Self {
        Self(
            self.0
                .iter()
                .map(|(m, v)| (m.clone(), v * c))
                .filter(|(_, v)| *v != 0.0)
                .collect(),
        )
    }
    fn add(&self, o: &Self) -> Self {
        let mut terms = self.0.clone();
        for (m, v) in &o.0 {
            *terms.entry(m.clone()).or_insert(0.0) += v;
        }
        terms.retain(|_, v| *v != 0.0);
        Self(terms)
    }
    fn mul(&self, o: &Self) -> Self {
        let mut terms: BTreeMap<Monomial, f64> = BTreeMap::new();
        for (ma, va) in &self.0 {
            for (mb, vb) in &o.0 {
                *terms.entry(mono_mul(ma, mb)).or_insert(0.0) += va * vb;
            }
        }
        terms.retain(|_, v| *v != 0.0);
        Self(terms)
    }
}

impl Polynomial {
    /// Expands `x` (an expression of the entered context), or `None` if some intermediate polynomial would
    /// exceed `max_terms` terms.
    pub fn expand(x: Expr, max_terms: usize) -> Option<Self> {
        read(|arena| {
            let nodes = arena.nodes();
            let mut memo: BTreeMap<u32, Sum> = BTreeMap::new();
            let order = reachable(arena, &[x]);
            for &i in &order {
                let atom = || Sum(BTreeMap::from([(vec![(i, 1)], 1.0)]));
                let p = match nodes[i as usize] {
                    Node::Const(b) => Sum::constant(f64::from_bits(b)),
                    Node::Sym(_) | Node::Call(..) => atom(),
                    Node::Add(a, b) => memo[&a].add(&memo[&b]),
                    Node::Mul(a, b) => memo[&a].mul(&memo[&b]),
                    Node::Div(a, b) => match nodes[b as usize] {
                        Node::Const(c) => memo[&a].scale(1.0 / f64::from_bits(c)),
                        _ => atom(),
                    },
                    Node::Powi(a, n) if n > 0 => {
                        let mut p = Sum::constant(1.0);
                        for _ in 0..n {
                            p = p.mul(&memo[&a]);
                            if p.0.len() > max_terms {
                                return None;
                            }
                        }
                        p
                    }
                    Node::Powi(..) => atom(),
                };
                if p.0.len() > max_terms {
                    return None;
                }
                memo.insert(i, p);
            }
            memo.remove(&x.id()).map(|p| Polynomial {
                terms: p.0,
                context: arena.id(),
            })
        })
    }
    /// Number of monomials.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether the polynomial is zero.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// The coefficient of the monomial Π atomᵢ^nᵢ (atoms as expressions), 0 if absent.
    ///
    /// # Panics
    /// If the polynomial's context is not the entered one, or an atom is not of it.
    pub fn coefficient(&self, monomial: &[(Expr, i32)]) -> f64 {
        let mut m: Monomial = read(|a| {
            a.ensure(self.context);
            monomial.iter().map(|(x, n)| (a.index(*x), *n)).collect()
        });
        m.sort();
        self.terms.get(&m).copied().unwrap_or(0.0)
    }
    /// Drops the monomials whose coefficient is below `relative` × the largest coefficient in magnitude
    /// (the round-off residue of cancellations, for printing).
    pub fn drop_below(&mut self, relative: f64) {
        let max = self.terms.values().fold(0.0f64, |m, v| m.max(v.abs()));
        self.terms.retain(|_, v| v.abs() > relative * max);
    }
    /// The polynomial in `style`, monomials by total degree then by atom (symbols first, in their order of
    /// creation).
    ///
    /// # Panics
    /// If the polynomial's context is not the entered one.
    pub fn print(&self, style: Style) -> String {
        read(|a| {
            a.ensure(self.context);
            self.print_in(a, style)
        })
    }
    fn print_in(&self, arena: &Arena, style: Style) -> String {
        let printer = Printer {
            nodes: arena.nodes(),
            symbols: arena.symbols(),
            style,
        };
        let latex = matches!(style, Style::Latex { .. });
        let mut monos: Vec<(&Monomial, f64)> = self.terms.iter().map(|(m, v)| (m, *v)).collect();
        monos.sort_by_key(|(m, _)| (m.iter().map(|x| x.1).sum::<i32>(), (*m).clone()));
        if monos.is_empty() {
            return "0".into();
        }
        let mut s = String::new();
        for (k, (m, c)) in monos.iter().enumerate() {
            let neg = *c < 0.0;
            if k == 0 {
                if neg {
                    s.push('-');
                }
            } else {
                s.push_str(if neg { " - " } else { " + " });
            }
            let factors: Vec<String> = m
                .iter()
                .map(|&(a, n)| {
                    let (sa, pa) = printer.print(a);
                    let base = printer.wrap(sa, pa, ATOM);
                    match (n, latex) {
                        (1, _) => base,
                        (_, true) => format!("{{{base}}}^{{{n}}}"),
                        (_, false) => format!("{base}^{n}"),
                    }
                })
                .collect();
            let sep = if latex { " " } else { "*" };
            let mag = c.abs();
            if factors.is_empty() {
                s.push_str(&number(mag, style));
            } else if mag == 1.0 {
                s.push_str(&factors.join(sep));
            } else {
                s.push_str(&number(mag, style));
                s.push_str(sep);
                s.push_str(&factors.join(sep));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexlink::Scalar;

    #[test]
    fn trees_print_with_signs_and_precedence() {
        let context = crate::Context::new();
        let _scope = context.enter();
        // Reference: the expressions written by hand.
        let x = Expr::symbol("x", "x");
        let y = Expr::symbol("y", r"\theta");
        let e = x * 2.0 - (x + y) * y.sin();
        assert_eq!(text(e), "2.0*x - (x + y)*sin(y)");
        assert_eq!(
            latex(e),
            r"2 x - \left(x + \theta\right) \sin\left(\theta\right)"
        );
        assert_eq!(text(x.powi(2) / (y + 1.0)), "x^2/(1.0 + y)");
        assert_eq!(text(x * -0.5 + y), "y - 0.5*x");
        assert_eq!(text(y * (x * -0.5)), "-0.5*x*y");
        assert_eq!(latex(x / y), r"\frac{x}{\theta}");
        assert_eq!(
            number(-1.23456e-7, Style::Latex { digits: 3 }),
            r"-1.23 \cdot 10^{-7}"
        );
    }

    #[test]
    fn shared_subexpressions_are_named_once() {
        let context = crate::Context::new();
        let _scope = context.enter();
        // Reference: s = x + y is used twice in s² + sin s, so it is the one temporary.
        let x = Expr::symbol("x", "x");
        let y = Expr::symbol("y", "y");
        let s = x + y;
        let (temps, rows) = cse_listing(&[s.powi(2) + s.sin()], Style::Text);
        assert_eq!(temps, vec![("t0".to_string(), "x + y".to_string())]);
        assert_eq!(rows, vec!["t0^2 + sin(t0)".to_string()]);
    }

    #[test]
    fn expansion_collects_like_monomials() {
        let context = crate::Context::new();
        let _scope = context.enter();
        // Reference: (x + y)² − (x − y)² = 4xy, and (x + 1)·sin y = x sin y + sin y.
        let x = Expr::symbol("x", "x");
        let y = Expr::symbol("y", "y");
        let p = Polynomial::expand((x + y).powi(2) - (x - y) * (x - y), 100).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(p.coefficient(&[(x, 1), (y, 1)]), 4.0);
        let q = Polynomial::expand((x + 1.0) * y.sin(), 100).unwrap();
        assert_eq!(q.coefficient(&[(x, 1), (y.sin(), 1)]), 1.0);
        assert_eq!(q.coefficient(&[(y.sin(), 1)]), 1.0);
        assert!(Polynomial::expand((x + y).powi(8), 5).is_none());
    }
}
