//! # symbolic: the scalar-generic model code evaluated on symbolic expressions
//!
//! flexrobot as a *generic symbolic model builder*: the same code of `flexlink` and `chain` that runs on
//! `f64` and on dual numbers runs on [`Expr`], a hash-consed expression DAG, and yields the equations of
//! motion of a whole robot from its URDF.
//!
//! * `expr/`: the DAG ([`Expr`], a handle into the arena of a [`Context`]; simplification by
//!   construction), symbolic differentiation ([`derivatives`]), sizes ([`size`]) and numeric evaluation
//!   ([`Tape`]).
//! * `model/`: [`SymbolicRobot`], M(q), h(q, q̇) and q̈ = M⁻¹(τ − h) of a robot, with chosen parameters
//!   kept as symbols, in a context the robot owns.
//! * `print.rs`: text and LaTeX ([`text`], [`latex`]), as trees or as collected polynomials; [`equations`] writes the rows of
//!   M(q)q̈ + h = τ.
//! * `codegen.rs`: allocation-free Rust and C; [`robot_module`] writes `mass_matrix`, `bias` and
//!   `forward_dynamics` for a robot.
//!
//! No existing crate fits (symbolica's license excludes it; the others lack DAGs, CSE or code emission),
//! so the expression type is written here, small and tested.
//!
//! **Contexts.** Expressions live in a [`Context`], which owns their nodes and frees them when dropped.
//! Operators find it through a scope: `let _scope = context.enter();` makes it the context of this
//! thread's expression operations until the guard drops. The entry points that build expressions create
//! their own: [`SymbolicRobot`] owns the context of its equations, and [`equations`], [`robot_module`]
//! and [`robot_sizes`] enter it; a call leaves nothing behind once the robot is dropped. Handles and
//! contexts are bound to their thread. A handle used outside its own context is a programming error and
//! panics with a message saying so (see [`Context`]).
//!
//! Every public item is reached at the crate root only; the modules are private (as in `chain`).
//!
//! ```
//! use symbolic::{Context, Expr, Tape, derivatives};
//! use flexlink::Scalar;
//! let context = Context::new();
//! let _scope = context.enter();
//! let x = Expr::symbol("x", "x");
//! let f = x.sin() * x + 1.0;
//! let df = derivatives(&[f], x)[0]; // cos x · x + sin x
//! let tape = Tape::new(&[f, df], &[x]).unwrap();
//! let v = tape.eval(&[0.5]);
//! assert!((v[1] - (0.5f64.cos() * 0.5 + 0.5f64.sin())).abs() < 1e-15);
//! ```
#![warn(missing_docs)]
#![warn(unnameable_types)]

mod codegen;
mod expr;
mod model;
mod print;

pub use chain;
pub use codegen::{Function, Lang, Module};
pub use expr::{
    Context, Entered, Expr, ExprSize, Func, Node, SymbolInfo, Tape, UnboundSymbol, collect_linear,
    derivatives, size,
};
pub use model::{Basis, Parameter, SymbolicError, SymbolicRobot, mass_matrix_rows};
pub use print::{Polynomial, Style, latex, text};

/// Terms of an expanded equation row above which [`equations`] falls back to the shared-temporaries form.
pub const MAX_EXPANDED_TERMS: usize = 3000;

/// The equations of motion as printed: temporaries (empty when every row could be expanded) and one row
/// per coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Equations {
    /// (name, definition) of the shared subexpressions, in order.
    pub temporaries: Vec<(String, String)>,
    /// `lhs = rhs`, one per coordinate.
    pub rows: Vec<String>,
}

/// The rows of M(q)q̈ + h(q, q̇) = τ, one per coordinate, in `style`.
///
/// Each row Σ_j M_ij q̈_j + h_i is multiplied out and like monomials collected (coefficients below 1e-12 of
/// the row's largest, the round-off residue of cancellations, are not printed). If a row has more than
/// [`MAX_EXPANDED_TERMS`] monomials, all rows are printed instead in terms of named shared
/// subexpressions ([`print::cse_listing`]). Joint rows equal τ_joint, modal rows 0 (no modal forces).
pub fn equations(robot: &SymbolicRobot, style: Style) -> Equations {
    let _scope = robot.context().enter();
    let nq = robot.nq();
    let lhs: Vec<Expr> = (0..nq)
        .map(|i| {
            let mut l = robot.bias[i];
            for j in 0..nq {
                l += robot.mass[i * nq + j] * robot.qdd[j];
            }
            l
        })
        .collect();
    let rhs: Vec<String> = (0..nq)
        .map(|i| {
            if robot.is_joint[i] {
                print::print(robot.tau[i], style)
            } else {
                "0".into()
            }
        })
        .collect();
    let expanded: Option<Vec<String>> = lhs
        .iter()
        .map(|l| {
            print::Polynomial::expand(*l, MAX_EXPANDED_TERMS).map(|mut p| {
                p.drop_below(1e-12);
                p.print(style)
            })
        })
        .collect();
    let (temporaries, left) = match expanded {
        Some(rows) => (Vec::new(), rows),
        None => print::cse_listing(&lhs, style),
    };
    Equations {
        temporaries,
        rows: left
            .into_iter()
            .zip(rhs)
            .map(|(l, r)| format!("{l} = {r}"))
            .collect(),
    }
}

/// Sizes of the generated functions' expressions: (M, h, forward dynamics).
pub fn robot_sizes(robot: &SymbolicRobot) -> [ExprSize; 3] {
    let _scope = robot.context().enter();
    [
        size(&robot.mass),
        size(&robot.bias),
        size(&robot.acceleration),
    ]
}

/// Generated code for `robot`: `mass_matrix(q, out)` (row-major nq × nq), `bias(q, qd, out)` and
/// `forward_dynamics(q, qd, tau, out)`, each taking `params` (the kept parameters, in order) when there are
/// any; constants `NQ` (and `NP`). For C the names are prefixed with `prefix` and the header is
/// `prefix.h`.
pub fn robot_module(robot: &SymbolicRobot, lang: Lang, prefix: &str) -> Module {
    let _scope = robot.context().enter();
    let nq = robot.nq();
    let params = robot.parameter_symbols();
    let with_params = |mut v: Vec<(String, Vec<Expr>)>| {
        if !params.is_empty() {
            v.push(("params".into(), params.clone()));
        }
        v
    };
    let coordinate_list = robot.coordinates.join(", ");
    let parameter_list = if robot.parameters.is_empty() {
        "none (every parameter folded)".to_string()
    } else {
        robot
            .parameters
            .iter()
            .map(|p| format!("{} (nominal {:e})", p.name(), p.nominal))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let functions = vec![
        Function {
            name: "mass_matrix".into(),
            doc: "The mass matrix M(q), row-major (out[i * NQ + j] = M_ij).".into(),
            inputs: with_params(vec![("q".into(), robot.q.clone())]),
            output: ("out".into(), robot.mass.clone()),
        },
        Function {
            name: "bias".into(),
            doc: "The bias h(q, qd): Coriolis, centrifugal, gravity, elastic, damping, friction; M qdd + h = tau."
                .into(),
            inputs: with_params(vec![
                ("q".into(), robot.q.clone()),
                ("qd".into(), robot.qd.clone()),
            ]),
            output: ("out".into(), robot.bias.clone()),
        },
        Function {
            name: "forward_dynamics".into(),
            doc: "The accelerations qdd = M(q)^-1 (tau - h(q, qd)) (Cholesky without pivoting, unrolled)."
                .into(),
            inputs: with_params(vec![
                ("q".into(), robot.q.clone()),
                ("qd".into(), robot.qd.clone()),
                ("tau".into(), robot.tau.clone()),
            ]),
            output: ("out".into(), robot.acceleration.clone()),
        },
    ];
    let header = vec![
        format!(
            "Generated by flexrobot-symbolic from robot `{}`. Do not edit: regenerate with `flexrobot codegen`.",
            robot.name
        ),
        format!("Coordinates (q, qd, tau, in this order): {coordinate_list}."),
        format!("Kept parameters (params): {parameter_list}."),
        "SI units: rad, m, N m, N; modal coordinates in m.".into(),
    ];
    let mut constants = vec![("NQ", nq)];
    if !params.is_empty() {
        constants.push(("NP", params.len()));
    }
    codegen::module(lang, prefix, &header, &constants, &functions)
}
