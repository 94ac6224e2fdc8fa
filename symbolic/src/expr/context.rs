//! [`Context`]: the arena that owns a set of expressions, and the scope in which operators use it.
//!
//! Operators (`a + b`, `x.sin()`, `Expr::from(2.0)`) cannot take an arena argument, so each thread keeps a
//! stack of *entered* contexts and every operation works on the innermost one. [`Context::enter`] pushes a
//! context and returns a guard that pops it when dropped (also on unwinding), so scopes nest and restore
//! what was entered before.
//!
//! Each context has a process-unique id, and every [`Expr`] carries the id of the context that made it.
//! Using a handle whose context is not the innermost entered one (it was dropped, or belongs to another
//! context) panics with a message saying so, instead of reading whatever node has the same index
//! elsewhere. That panic marks a programming error in the caller's scoping; no input data can cause it.

use super::{Expr, FastMap, Node, SymbolInfo};
use std::cell::RefCell;
use std::collections::HashMap;
use std::marker::PhantomData;
use std::rc::Rc;
use std::sync::atomic::{AtomicU32, Ordering};

/// The nodes of one context and the hash-consing tables that keep them unique.
pub(crate) struct Arena {
    /// This context's id (carried by every handle into it).
    pub(super) id: u32,
    pub(super) nodes: Vec<Node>,
    pub(super) index: FastMap<Node, u32>,
    pub(super) symbols: Vec<SymbolInfo>,
    pub(super) symbol_index: HashMap<(String, String), u32>,
    /// Scratch term lists of the addition rule (kept to avoid an allocation per addition).
    pub(super) scratch_a: Vec<(f64, u32)>,
    pub(super) scratch_b: Vec<(f64, u32)>,
}

impl Arena {
    /// Every node, in creation (topological) order.
    pub(crate) fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// Symbol `s` of a [`Node::Sym`].
    pub(crate) fn symbol_info(&self, s: u32) -> &SymbolInfo {
        &self.symbols[s as usize]
    }
    /// The symbol table, in creation order.
    pub(crate) fn symbols(&self) -> &[SymbolInfo] {
        &self.symbols
    }
    /// The node index of `x`, a handle into this arena.
    ///
    /// # Panics
    /// If `x` belongs to another context (see the module docs).
    #[track_caller]
    pub(crate) fn index(&self, x: Expr) -> u32 {
        self.ensure(x.context);
        x.id
    }
    /// This context's id.
    pub(crate) fn id(&self) -> u32 {
        self.id
    }
    /// Checks that something made in the context with id `context` (a polynomial's atoms) is
    /// read in that context.
    ///
    /// # Panics
    /// If `context` is not this context's id.
    #[track_caller]
    pub(crate) fn ensure(&self, context: u32) {
        if context != self.id {
            foreign(context, self.id)
        }
    }
    /// The handle of node `i` of this arena.
    pub(crate) fn handle(&self, i: u32) -> Expr {
        Expr::new(i, self.id)
    }
}

#[cold]
#[track_caller]
fn foreign(theirs: u32, ours: u32) -> ! {
    panic!(
        "symbolic: an expression of context #{theirs} was used while context #{ours} is entered; a handle is \
         valid only while its own Context is the innermost entered one (it may have outlived its Context)"
    )
}

#[cold]
#[track_caller]
fn none_entered() -> ! {
    panic!(
        "symbolic: no Context is entered on this thread; build and read expressions inside \
         `let _scope = context.enter();`"
    )
}

/// Ids handed out so far (0 is never used).
static LAST_ID: AtomicU32 = AtomicU32::new(0);

thread_local! {
    /// The entered contexts of this thread, innermost last.
    static ENTERED: RefCell<Vec<Rc<RefCell<Arena>>>> = const { RefCell::new(Vec::new()) };
}

/// The owner of a set of expressions: their nodes, symbols and hash-consing tables.
///
/// Expressions are built and read while the context is entered ([`Context::enter`]); they are handles
/// ([`Expr`]) that stay valid as long as the context lives. Dropping the last handle to a context frees
/// every node it holds. A `Context` is a reference-counted handle: clones share one arena. It is bound to
/// its thread (neither `Send` nor `Sync`), as are its expressions.
///
/// ```
/// use symbolic::{Context, Expr};
/// let context = Context::new();
/// let _scope = context.enter();
/// let x = Expr::symbol("x", "x");
/// assert_eq!(x + x, x * 2.0);
/// assert!(context.owns(x));
/// ```
pub struct Context {
    arena: Rc<RefCell<Arena>>,
}

impl Context {
    /// An empty context.
    ///
    /// # Panics
    /// After 2³² − 1 contexts in one process (ids are never reused, so that no stale handle can alias).
    pub fn new() -> Self {
        let id = LAST_ID
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |n| n.checked_add(1))
            .map(|n| n + 1)
            .unwrap_or_else(|_| panic!("symbolic: more than 2³² − 1 contexts in one process"));
        Self {
            arena: Rc::new(RefCell::new(Arena {
                id,
                nodes: Vec::new(),
                index: FastMap::default(),
                symbols: Vec::new(),
                symbol_index: HashMap::new(),
                scratch_a: Vec::new(),
                scratch_b: Vec::new(),
            })),
        }
    }

    /// Makes this the context that expression operations on this thread use, until the returned guard is
    /// dropped. Scopes nest: the innermost entered context is the one used.
    pub fn enter(&self) -> Entered<'_> {
        ENTERED.with_borrow_mut(|stack| stack.push(Rc::clone(&self.arena)));
        Entered {
            context: self,
            _thread_bound: PhantomData,
        }
    }

    /// Number of nodes (constants, symbols and operations) built in this context.
    pub fn len(&self) -> usize {
        self.arena.borrow().nodes.len()
    }

    /// Whether no node has been built in this context.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether `x` is an expression of this context.
    pub fn owns(&self, x: Expr) -> bool {
        x.context == self.arena.borrow().id
    }
}

impl Default for Context {
    fn default() -> Self {
        Self::new()
    }
}

impl Clone for Context {
    /// Another handle to the same arena.
    fn clone(&self) -> Self {
        Self {
            arena: Rc::clone(&self.arena),
        }
    }
}

impl std::fmt::Debug for Context {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.arena.try_borrow() {
            Ok(a) => write!(f, "Context(#{}, {} nodes)", a.id, a.nodes.len()),
            Err(_) => f.write_str("Context(in use)"),
        }
    }
}

/// The guard of an entered [`Context`]: while it lives, expression operations on this thread use that
/// context. Dropping it leaves the context (the one entered before is used again).
#[must_use = "the context is entered only while the guard lives: bind it, `let _scope = context.enter();`"]
pub struct Entered<'a> {
    context: &'a Context,
    _thread_bound: PhantomData<*const ()>,
}

impl Drop for Entered<'_> {
    fn drop(&mut self) {
        // The innermost entry of this context (guards dropped out of order still remove their own entry).
        let _ = ENTERED.try_with(|stack| {
            let mut stack = stack.borrow_mut();
            if let Some(k) = stack
                .iter()
                .rposition(|a| Rc::ptr_eq(a, &self.context.arena))
            {
                stack.remove(k);
            }
        });
    }
}

/// Runs `f` on the innermost entered arena, mutably (building nodes).
///
/// # Panics
/// If no context is entered on this thread.
#[track_caller]
pub(super) fn with<R>(f: impl FnOnce(&mut Arena) -> R) -> R {
    ENTERED.with_borrow(|stack| match stack.last() {
        Some(arena) => f(&mut arena.borrow_mut()),
        None => none_entered(),
    })
}

/// Runs `f` on the innermost entered arena, read-only (walking the DAG without copying it).
///
/// # Panics
/// If no context is entered on this thread.
#[track_caller]
pub(crate) fn read<R>(f: impl FnOnce(&Arena) -> R) -> R {
    ENTERED.with_borrow(|stack| match stack.last() {
        Some(arena) => f(&arena.borrow()),
        None => none_entered(),
    })
}

/// As [`read`], `None` when no context is entered or `x` is not of the innermost one (for `Debug`, which
/// must not panic).
pub(super) fn try_read<R>(x: Expr, f: impl FnOnce(&Arena) -> R) -> Option<R> {
    ENTERED
        .try_with(|stack| {
            let stack = stack.try_borrow().ok()?;
            let arena = stack.last()?.try_borrow().ok()?;
            (arena.id == x.context).then(|| f(&arena))
        })
        .ok()
        .flatten()
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexlink::Scalar;

    #[test]
    fn scopes_nest_and_dropping_a_context_frees_its_nodes() {
        // Reference: the contract of the module docs: the innermost entered context is used, leaving a
        // scope restores the outer one, and a context's nodes are its own.
        let outer = Context::new();
        let _outer = outer.enter();
        let x = Expr::symbol("x", "x");
        let before = outer.len();
        {
            let inner = Context::new();
            let _inner = inner.enter();
            let y = Expr::symbol("x", "x") * 2.0;
            assert!(inner.owns(y) && !outer.owns(y));
            assert_eq!(inner.len(), 3, "x, 2 and 2x");
        }
        assert_eq!(
            outer.len(),
            before,
            "the inner scope built nothing in the outer context"
        );
        let s = x.sin();
        assert!(outer.owns(s));
        let weak = Rc::downgrade(&outer.arena);
        drop(_outer);
        drop(outer);
        assert!(
            weak.upgrade().is_none(),
            "the arena is freed with its last handle"
        );
    }

    #[test]
    #[should_panic(expected = "was used while context")]
    fn a_handle_of_another_context_is_refused() {
        let a = Context::new();
        let x = {
            let _scope = a.enter();
            Expr::symbol("x", "x")
        };
        let b = Context::new();
        let _scope = b.enter();
        let _ = x + 1.0;
    }

    #[test]
    #[should_panic(expected = "was used while context")]
    fn a_handle_that_outlived_its_context_is_refused() {
        let x = {
            let a = Context::new();
            let _scope = a.enter();
            Expr::symbol("x", "x")
        };
        let b = Context::new();
        let _scope = b.enter();
        // Node 0 of `b` exists (the same index as `x` in the dropped context): the handle must not read it.
        let _ = Expr::symbol("y", "y");
        let _ = x.node();
    }

    #[test]
    #[should_panic(expected = "no Context is entered")]
    fn building_outside_a_context_is_refused() {
        let _ = Expr::constant(1.0).cos();
    }

    #[test]
    fn debug_formats_without_its_context() {
        let c = Context::new();
        let x = {
            let _scope = c.enter();
            let x = Expr::symbol("x", "x");
            assert_eq!(format!("{x:?}"), "Expr(x)");
            x
        };
        let id = c.arena.borrow().id;
        assert_eq!(format!("{x:?}"), format!("Expr(#0 of context #{id})"));
    }
}
