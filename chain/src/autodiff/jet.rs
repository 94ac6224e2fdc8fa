//! [`Jet`]: a forward-mode dual number with N derivative directions in a plain `[f64; N]`, `Copy`, every
//! operation an inlined fixed-length loop.
//!
//! Written by hand because num-dual's `DualSVec64<N>` (an `Option` of an nalgebra vector, operations
//! through nalgebra's generic kernels) is several times slower on the chain's inverse dynamics at the
//! linearization's widths (BENCHMARKS.md, "The Jet against num-dual"; `benches/linearize.rs`); this type
//! computes the same derivatives (checked against `DualSVec64` in the tests). It implements
//! [`flexlink::Scalar`], so the model code runs on it unchanged.

use flexlink::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A value and its derivatives along N directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet<const N: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives.
    pub eps: [f64; N],
}

impl<const N: usize> Jet<N> {
    /// A value with unit derivative along direction `k` (no derivative if `k ≥ N`).
    #[inline]
    pub fn seeded(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        if k < N {
            eps[k] = 1.0;
        }
        Self { re, eps }
    }

    /// `self.eps · a + b.eps · c` with value `re` (the chain rule's kernel).
    #[inline]
    fn chain(re: f64, a: &Self, da: f64) -> Self {
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = a.eps[k] * da;
        }
        Self { re, eps }
    }
}

impl<const N: usize> From<f64> for Jet<N> {
    #[inline]
    fn from(re: f64) -> Self {
        Self { re, eps: [0.0; N] }
    }
}

impl<const N: usize> num_traits::Zero for Jet<N> {
    #[inline]
    fn zero() -> Self {
        Self::from(0.0)
    }
    #[inline]
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const N: usize> num_traits::One for Jet<N> {
    #[inline]
    fn one() -> Self {
        Self::from(1.0)
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self += o;
        self
    }
}

impl<const N: usize> Add<&Jet<N>> for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: &Self) -> Self {
        self + *o
    }
}

impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self -= o;
        self
    }
}

impl<const N: usize> Sub<&Jet<N>> for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: &Self) -> Self {
        self - *o
    }
}

impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = self.eps[k] * o.re + o.eps[k] * self.re;
        }
        Self {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const N: usize> Mul<&Jet<N>> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: &Self) -> Self {
        self * *o
    }
}

impl<const N: usize> Div for Jet<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let re = self.re * inv;
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = (self.eps[k] - re * o.eps[k]) * inv;
        }
        Self { re, eps }
    }
}

impl<const N: usize> Div<&Jet<N>> for Jet<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: &Self) -> Self {
        self / *o
    }
}

impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for e in &mut self.eps {
            *e = -*e;
        }
        self
    }
}

impl<const N: usize> Add<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, c: f64) -> Self {
        self.re += c;
        self
    }
}

impl<const N: usize> Sub<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, c: f64) -> Self {
        self.re -= c;
        self
    }
}

impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, c: f64) -> Self {
        self *= c;
        self
    }
}

impl<const N: usize> Div<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn div(self, c: f64) -> Self {
        self * (1.0 / c)
    }
}

impl<const N: usize> AddAssign for Jet<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.re += o.re;
        for k in 0..N {
            self.eps[k] += o.eps[k];
        }
    }
}

impl<const N: usize> SubAssign for Jet<N> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.re -= o.re;
        for k in 0..N {
            self.eps[k] -= o.eps[k];
        }
    }
}

impl<const N: usize> MulAssign for Jet<N> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<const N: usize> AddAssign<f64> for Jet<N> {
    #[inline]
    fn add_assign(&mut self, c: f64) {
        self.re += c;
    }
}

impl<const N: usize> MulAssign<f64> for Jet<N> {
    #[inline]
    fn mul_assign(&mut self, c: f64) {
        self.re *= c;
        for e in &mut self.eps {
            *e *= c;
        }
    }
}

impl<const N: usize> Scalar for Jet<N> {
    #[inline]
    fn sin(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::chain(s, self, c)
    }
    #[inline]
    fn cos(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        Self::chain(c, self, -s)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (Self::chain(s, self, c), Self::chain(c, self, -s))
    }
    #[inline]
    fn sqrt(&self) -> Self {
        let r = self.re.sqrt();
        Self::chain(r, self, 0.5 / r)
    }
    #[inline]
    fn exp(&self) -> Self {
        let e = self.re.exp();
        Self::chain(e, self, e)
    }
    #[inline]
    fn tanh(&self) -> Self {
        let t = self.re.tanh();
        Self::chain(t, self, 1.0 - t * t)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        if n == 0 {
            return Self::from(1.0);
        }
        let p = self.re.powi(n - 1);
        Self::chain(p * self.re, self, f64::from(n) * p)
    }
    #[inline]
    fn recip(&self) -> Self {
        let r = 1.0 / self.re;
        Self::chain(r, self, -r * r)
    }
    #[inline]
    fn add_scaled(&mut self, x: &Self, c: f64) {
        self.re += c * x.re;
        for k in 0..N {
            self.eps[k] += c * x.eps[k];
        }
    }
    /// The operations of `a * b` (`Mul`) then `+=`, in place.
    #[inline]
    fn add_product(&mut self, a: &Self, b: &Self) {
        self.re += a.re * b.re;
        for k in 0..N {
            self.eps[k] += a.eps[k] * b.re + b.eps[k] * a.re;
        }
    }
    #[inline]
    fn value(&self) -> Option<f64> {
        Some(self.re)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Derivative, DualSVec64};

    /// A function written once against [`Scalar`], using every operation.
    fn f<S: Scalar>(x: &S, y: &S) -> S {
        let (s, c) = x.sin_cos();
        let a = (s * y + c.clone() * &c - y.clone()) / (x.clone() * x + 1.0);
        let b = y.tanh() * 0.5 - x.exp().recip() + y.powi(3) + (y.clone() * y + 2.0).sqrt();
        let mut r = a * b + x.cos() - y.sin() / 3.0;
        r += S::from(0.25);
        r -= x.clone();
        r *= y.clone();
        r *= 1.5;
        r += 0.5;
        r.add_scaled(x, -0.7);
        -r - 2.0
    }

    #[test]
    fn derivatives_equal_num_dual() {
        // Reference: num-dual's DualSVec64 (the same chain rule, an independent implementation).
        let (x0, y0) = (0.37, -1.3);
        let xj = Jet::<2>::seeded(x0, 0);
        let yj = Jet::<2>::seeded(y0, 1);
        let r = f(&xj, &yj);
        let e = |k: usize| {
            let mut v = nalgebra::SVector::<f64, 2>::zeros();
            v[k] = 1.0;
            Derivative::some(v)
        };
        let xd = DualSVec64::<2>::new(x0, e(0));
        let yd = DualSVec64::<2>::new(y0, e(1));
        let d = f(&xd, &yd);
        let de = d.eps.0.unwrap();
        assert!((r.re - d.re).abs() < 1e-14 * d.re.abs());
        for k in 0..2 {
            assert!(
                (r.eps[k] - de[k]).abs() < 1e-13 * de[k].abs().max(1.0),
                "{k}"
            );
        }
    }
}
