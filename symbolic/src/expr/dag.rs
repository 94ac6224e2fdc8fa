//! Walks over the DAG of a set of roots: the reachable nodes in topological order, use counts, sizes.
//! They borrow the entered context's nodes; nothing is copied.

use super::context::{Arena, read};
use super::{Expr, FastMap, Node};

/// The nodes reachable from `roots`, in increasing index (topological) order.
///
/// # Panics
/// If a root is not of `arena`'s context.
pub(crate) fn reachable(arena: &Arena, roots: &[Expr]) -> Vec<u32> {
    let nodes = arena.nodes();
    let mut mark = vec![false; nodes.len()];
    let mut stack: Vec<u32> = roots.iter().map(|r| arena.index(*r)).collect();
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

/// How often each node of `order` (the nodes reachable from `roots`) is an operand, plus one per root
/// that is it: a node used more than once is a shared subexpression (CSE, printing and codegen name it).
pub(crate) fn use_counts(arena: &Arena, order: &[u32], roots: &[Expr]) -> FastMap<u32, u32> {
    let nodes = arena.nodes();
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
        *uses.entry(arena.index(*r)).or_default() += 1;
    }
    uses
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

/// The [`ExprSize`] of `roots` (expressions of the entered context).
pub fn size(roots: &[Expr]) -> ExprSize {
    read(|arena| {
        let nodes = arena.nodes();
        let order = reachable(arena, roots);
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
    })
}
