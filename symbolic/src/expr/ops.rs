//! The arithmetic of [`Expr`]: the operators and [`flexlink::Scalar`], each a call of the innermost entered
//! context's construction rules (`build.rs`) on the operands' node indices.

use super::context::{Arena, with};
use super::{Expr, Func};
use flexlink::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// `rule(a, b)` in the innermost entered context.
#[inline]
fn binary(a: Expr, b: Expr, rule: impl FnOnce(&mut Arena, u32, u32) -> u32) -> Expr {
    with(|ar| {
        let (i, j) = (ar.index(a), ar.index(b));
        let r = rule(ar, i, j);
        ar.handle(r)
    })
}

/// `rule(a, c)` with the constant `c` interned first.
#[inline]
fn with_constant(a: Expr, c: f64, rule: impl FnOnce(&mut Arena, u32, u32) -> u32) -> Expr {
    with(|ar| {
        let i = ar.index(a);
        let k = ar.konst(c);
        let r = rule(ar, i, k);
        ar.handle(r)
    })
}

/// `rule(a)` in the innermost entered context.
#[inline]
pub(super) fn unary(a: Expr, rule: impl FnOnce(&mut Arena, u32) -> u32) -> Expr {
    with(|ar| {
        let i = ar.index(a);
        let r = rule(ar, i);
        ar.handle(r)
    })
}

macro_rules! binop {
    ($tr:ident, $f:ident, $assign_tr:ident, $assign_f:ident) => {
        impl $tr for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: Expr) -> Expr {
                binary(self, o, Arena::$f)
            }
        }
        impl<'a> $tr<&'a Expr> for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: &'a Expr) -> Expr {
                binary(self, *o, Arena::$f)
            }
        }
        impl $tr<f64> for Expr {
            type Output = Expr;
            #[inline]
            fn $f(self, o: f64) -> Expr {
                with_constant(self, o, Arena::$f)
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

binop!(Add, add, AddAssign, add_assign);
binop!(Sub, sub, SubAssign, sub_assign);
binop!(Mul, mul, MulAssign, mul_assign);

impl Div for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: Expr) -> Expr {
        binary(self, o, Arena::div)
    }
}
impl<'a> Div<&'a Expr> for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: &'a Expr) -> Expr {
        binary(self, *o, Arena::div)
    }
}
impl Div<f64> for Expr {
    type Output = Expr;
    #[inline]
    fn div(self, o: f64) -> Expr {
        with_constant(self, o, Arena::div)
    }
}
impl Neg for Expr {
    type Output = Expr;
    #[inline]
    fn neg(self) -> Expr {
        unary(self, |ar, i| ar.scale(-1.0, i))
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

impl Scalar for Expr {
    fn sin(&self) -> Self {
        self.call(Func::Sin)
    }
    fn cos(&self) -> Self {
        self.call(Func::Cos)
    }
    fn sqrt(&self) -> Self {
        self.call(Func::Sqrt)
    }
    fn exp(&self) -> Self {
        self.call(Func::Exp)
    }
    fn tanh(&self) -> Self {
        self.call(Func::Tanh)
    }
    fn powi(&self, n: i32) -> Self {
        unary(*self, |ar, i| ar.powi(i, n))
    }
    fn recip(&self) -> Self {
        unary(*self, |ar, i| {
            let one = ar.konst(1.0);
            ar.div(one, i)
        })
    }
    #[inline]
    fn add_scaled(&mut self, x: &Self, c: f64) {
        *self = binary(*self, *x, |ar, s, x| {
            let t = ar.scale(c, x);
            ar.add(s, t)
        });
    }
    /// `Some` for a constant only: a symbolic expression has no value.
    fn value(&self) -> Option<f64> {
        self.as_const()
    }
}
