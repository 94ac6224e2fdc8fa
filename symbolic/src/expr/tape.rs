//! [`Tape`]: numeric evaluation of a set of expressions, compiled once into a straight-line program.

use super::context::{Arena, read};
use super::dag::reachable;
use super::{Expr, FastMap, Func, Node};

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
    /// Compiles `roots` into a tape whose inputs are the symbols `inputs`, in that order (expressions of the
    /// entered context; the tape itself does not need the context).
    ///
    /// # Errors
    /// [`UnboundSymbol`] if a root depends on a symbol that is not among `inputs`.
    pub fn new(roots: &[Expr], inputs: &[Expr]) -> Result<Self, UnboundSymbol> {
        read(|arena| Self::compile(arena, roots, inputs))
    }
    fn compile(arena: &Arena, roots: &[Expr], inputs: &[Expr]) -> Result<Self, UnboundSymbol> {
        let order = reachable(arena, roots);
        let input_ids: Vec<u32> = inputs.iter().map(|v| arena.index(*v)).collect();
        let mut slot: FastMap<u32, u32> = FastMap::default();
        let mut ops = Vec::with_capacity(order.len());
        for &i in &order {
            let s = |x: u32| slot[&x];
            let op = match arena.nodes()[i as usize] {
                Node::Const(b) => Op::Const(f64::from_bits(b)),
                Node::Sym(sym) => match input_ids.iter().position(|&v| v == i) {
                    Some(k) => Op::Input(k),
                    None => {
                        return Err(UnboundSymbol {
                            symbol: arena.symbol_info(sym).name.clone(),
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
            inputs: input_ids,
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
