//! Laws of the expression type over random programs: simplification by construction preserves values, and
//! symbolic derivatives equal dual-number derivatives.
//!
//! Reference: the same generic program evaluated on f64 and on num-dual's `Dual64` (exact forward-mode
//! derivative). A random program is a sequence of operations on a stack seeded with two variables; it is
//! written once against `Scalar` and run on f64, `Dual64` and `Expr`.

use flexlink::Scalar;
use num_dual::Dual64;
use proptest::prelude::*;
use symbolic::{Context, Expr, Tape, derivatives};

#[derive(Clone, Debug)]
enum Op {
    Add,
    Sub,
    Mul,
    Div,
    AddC(f64),
    MulC(f64),
    Sin,
    Cos,
    Exp,
    Tanh,
    Sqrt,
    Powi(i32),
    Dup,
    Swap,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        Just(Op::Add),
        Just(Op::Sub),
        Just(Op::Mul),
        Just(Op::Div),
        (-3.0..3.0f64).prop_map(Op::AddC),
        prop_oneof![Just(0.0), Just(1.0), Just(-1.0), -3.0..3.0f64].prop_map(Op::MulC),
        Just(Op::Sin),
        Just(Op::Cos),
        Just(Op::Exp),
        Just(Op::Tanh),
        Just(Op::Sqrt),
        (-3..4i32).prop_map(Op::Powi),
        Just(Op::Dup),
        Just(Op::Swap),
    ]
}

/// Runs the program. Every operation is kept finite and well conditioned (division by 1 + y², √ of 1 + y²,
/// products, exp, sin and cos of tanh y), so that the f64 results themselves are accurate to a few ε and a
/// 1e-12 agreement is a fair test; an ill-conditioned program (sin of 10⁶) would differ by its condition
/// number, not by a bug.
fn run<S: Scalar>(x: S, y: S, program: &[Op]) -> S {
    let mut st = vec![x, y];
    for o in program {
        let pop = |st: &mut Vec<S>| st.pop().expect("stack has two entries");
        match o {
            Op::Add | Op::Sub | Op::Mul | Op::Div => {
                let b = pop(&mut st);
                let a = pop(&mut st);
                st.push(match o {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b.tanh(),
                    _ => a / (b.clone() * b + 1.0),
                });
                if st.len() < 2 {
                    st.push(st[0].clone() * 0.5);
                }
            }
            Op::AddC(c) => {
                let a = pop(&mut st);
                st.push(a + *c);
            }
            Op::MulC(c) => {
                let a = pop(&mut st);
                st.push(a * *c);
            }
            Op::Sin | Op::Cos | Op::Exp | Op::Tanh | Op::Sqrt => {
                let a = pop(&mut st);
                st.push(match o {
                    Op::Sin => (a.tanh() * 3.0).sin(),
                    Op::Cos => (a.tanh() * 3.0).cos(),
                    Op::Exp => a.tanh().exp(),
                    Op::Tanh => a.tanh(),
                    _ => (a.clone() * a + 1.0).sqrt(),
                });
            }
            Op::Powi(n) => {
                let a = pop(&mut st);
                st.push((a.tanh() + 2.0).powi(*n));
            }
            Op::Dup => {
                let a = st[st.len() - 1].clone();
                st.push(a);
            }
            Op::Swap => {
                let n = st.len();
                st.swap(n - 1, n - 2);
            }
        }
    }
    st.into_iter().fold(S::zero(), |acc, v| acc + v)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn expressions_evaluate_and_differentiate_like_f64_and_duals(
        program in prop::collection::vec(op(), 1..24),
        x in -2.0..2.0f64,
        y in -2.0..2.0f64,
    ) {
        let want = run(x, y, &program);
        let dual = run(Dual64::from_re(x).derivative(), Dual64::from(y), &program);
        let context = Context::new();
        let _scope = context.enter();
        let (sx, sy) = (Expr::symbol("x", "x"), Expr::symbol("y", "y"));
        let f = run(sx, sy, &program);
        let df = derivatives(&[f], sx)[0];
        let got = Tape::new(&[f, df], &[sx, sy]).unwrap().eval(&[x, y]);
        let tol = |v: f64| 1e-12 * v.abs().max(1.0);
        prop_assert!((got[0] - want).abs() <= tol(want), "value {} vs {}", got[0], want);
        prop_assert!((got[1] - dual.eps).abs() <= tol(dual.eps),
            "derivative {} vs {}", got[1], dual.eps);
    }
}
