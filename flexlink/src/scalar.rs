//! The one scalar trait all model code is generic over.
//!
//! Model *parameters* are always `f64`; model *states and inputs* are a [`Scalar`]: `f64` for simulation,
//! num-dual's duals for exact derivatives (a whole Jacobian in one pass with [`DualSVec64`]), and, in the
//! `symbolic` crate, an expression type. The trait is modelled on num-dual's `DualNum`, with two deliberate
//! omissions:
//!
//! * no `PartialOrd`, `max`, `abs` or `signum`: a symbolic expression cannot honestly be ordered, and
//!   num-dual itself warns that `max` drops derivatives. Model code never branches on a scalar's value;
//!   physical validity is checked once, in `f64`, when the model is built.
//! * no `Copy`: dynamic duals ([`DualDVec64`]) and expression handles are not `Copy`.
//!
//! Constants mix with scalars through the `f64` operator bounds (`x * 2.0`, `x + 1.0`), which for duals are
//! cheaper than lifting the constant.

use num_dual::{Dual2_64, Dual64, DualDVec64, DualNum, DualSVec64, HyperDual64};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real-valued scalar that the model equations can be evaluated on.
///
/// Implemented here for `f64`, [`Dual64`], [`DualSVec64`], [`DualDVec64`], [`Dual2_64`] and
/// [`HyperDual64`]. Any type with a ring structure, division and the elementary functions below can
/// implement it (the symbolic expression type does).
pub trait Scalar:
    Clone
    + Debug
    + PartialEq
    + 'static
    + From<f64>
    + num_traits::Zero
    + num_traits::One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + for<'a> Add<&'a Self, Output = Self>
    + for<'a> Sub<&'a Self, Output = Self>
    + for<'a> Mul<&'a Self, Output = Self>
    + for<'a> Div<&'a Self, Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + AddAssign<f64>
    + MulAssign<f64>
{
    /// Sine (argument in radians).
    fn sin(&self) -> Self;
    /// Cosine (argument in radians).
    fn cos(&self) -> Self;
    /// Sine and cosine together.
    fn sin_cos(&self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Square root.
    fn sqrt(&self) -> Self;
    /// Exponential.
    fn exp(&self) -> Self;
    /// Hyperbolic tangent (used for the smooth Coulomb friction law).
    fn tanh(&self) -> Self;
    /// Integer power.
    fn powi(&self, n: i32) -> Self;
    /// Reciprocal `1/x`.
    fn recip(&self) -> Self;
    /// `self += c·x`, the kernel of every constant-matrix product in the model.
    ///
    /// The default clones `x`; types whose values are large (vector duals) override it to update in place,
    /// which for `DualSVec64<N>` with N ≳ 19 is several times faster than moving the temporaries.
    #[inline]
    fn add_scaled(&mut self, x: &Self, c: f64) {
        *self += x.clone() * c;
    }
    /// `self += a·b`, the kernel of the modal bilinear forms.
    ///
    /// The default forms the product and adds it; a type whose values are large (a jet) overrides it to
    /// update in place by the same operations, so with the same bits and without the temporary.
    #[inline]
    fn add_product(&mut self, a: &Self, b: &Self) {
        *self += a.clone() * b;
    }
    /// The numeric value (the real part of a dual), if the scalar has one.
    ///
    /// For run-time guards only (a diverging simulation, a non-finite state); never for a branch in the
    /// model equations. A symbolic expression returns `None` unless it is a constant.
    fn value(&self) -> Option<f64>;
}

impl Scalar for f64 {
    #[inline]
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    #[inline]
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        f64::sin_cos(*self)
    }
    #[inline]
    fn sqrt(&self) -> Self {
        f64::sqrt(*self)
    }
    #[inline]
    fn exp(&self) -> Self {
        f64::exp(*self)
    }
    #[inline]
    fn tanh(&self) -> Self {
        f64::tanh(*self)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        f64::powi(*self, n)
    }
    #[inline]
    fn recip(&self) -> Self {
        f64::recip(*self)
    }
    #[inline]
    fn value(&self) -> Option<f64> {
        Some(*self)
    }
}

/// Implements [`Scalar`] for a num-dual type by forwarding to its `DualNum` methods.
macro_rules! impl_scalar_for_dual {
    ([$($gen:tt)*] $ty:ty) => {
        impl_scalar_for_dual!({} [$($gen)*] $ty);
    };
    ({$($extra:tt)*} [$($gen:tt)*] $ty:ty) => {
        impl<$($gen)*> Scalar for $ty {
            $($extra)*
            #[inline]
            fn sin(&self) -> Self {
                DualNum::sin(self)
            }
            #[inline]
            fn cos(&self) -> Self {
                DualNum::cos(self)
            }
            #[inline]
            fn sin_cos(&self) -> (Self, Self) {
                DualNum::sin_cos(self)
            }
            #[inline]
            fn sqrt(&self) -> Self {
                DualNum::sqrt(self)
            }
            #[inline]
            fn exp(&self) -> Self {
                DualNum::exp(self)
            }
            /// tanh x = −sgn(x)·m/(m + 2) with m = expm1(−2|x|). num-dual's own tanh divides sinh by cosh,
            /// which overflow to inf/inf = NaN for |x| ≳ 710 (a smooth Coulomb law reaches that at a
            /// few rad/s); this form saturates at ±1 with a zero slope, and expm1 keeps it accurate
            /// near 0. The sign is taken from the value part, as the chain rule does.
            #[inline]
            fn tanh(&self) -> Self {
                let s = if num_dual::DualStruct::re(self) < 0.0 { -1.0 } else { 1.0 };
                let m = DualNum::exp_m1(&(self.clone() * (-2.0 * s)));
                -(m.clone() / (m + 2.0)) * s
            }
            #[inline]
            fn powi(&self, n: i32) -> Self {
                DualNum::powi(self, n)
            }
            #[inline]
            fn recip(&self) -> Self {
                DualNum::recip(self)
            }
            #[inline]
            fn value(&self) -> Option<f64> {
                Some(num_dual::DualStruct::re(self))
            }
        }
    };
}

impl_scalar_for_dual!([] Dual64);
impl_scalar_for_dual!(
    {
        #[inline]
        fn add_scaled(&mut self, x: &Self, c: f64) {
            self.re += c * x.re;
            match (&mut self.eps.0, &x.eps.0) {
                (Some(a), Some(e)) => a.axpy(c, e, 1.0),
                (None, Some(e)) => self.eps = num_dual::Derivative::some(e * c),
                _ => {}
            }
        }
    }
    [const N: usize] DualSVec64<N>
);
impl_scalar_for_dual!([] DualDVec64);
impl_scalar_for_dual!([] Dual2_64);
impl_scalar_for_dual!([] HyperDual64);

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use num_dual::{Derivative, first_derivative};

    /// A function written once against [`Scalar`] (a fragment shaped like the model: trig of a state,
    /// products with f64 constants, a division).
    fn model_like<S: Scalar>(x: S) -> S {
        let (s, c) = x.sin_cos();
        (s * 2.0 + c.clone() * &c) / (x.clone() * x + 1.0) + x_tanh(&c)
    }
    fn x_tanh<S: Scalar>(c: &S) -> S {
        c.tanh() * 0.5 - c.exp().recip() + c.powi(3) - (c.clone() * c.clone() + 1.0).sqrt()
    }

    #[test]
    fn dual_derivative_matches_central_difference() {
        // Reference: central finite difference, step 1e-5, error O(h^2) ~ 1e-10.
        let x0 = 0.37;
        let (f0, df) = first_derivative(model_like, x0);
        let h = 1e-5;
        let fd = (model_like(x0 + h) - model_like(x0 - h)) / (2.0 * h);
        assert_relative_eq!(f0, model_like(x0), epsilon = 1e-15);
        assert_relative_eq!(df, fd, epsilon = 1e-8);
    }

    #[test]
    fn dual_tanh_is_finite_and_exact_across_the_range() {
        // Reference: d/dx tanh x = 1 − tanh² x and d²/dx² tanh x = −2 tanh x (1 − tanh² x), with
        // f64::tanh as the value. Beyond |x| ≈ 710 sinh and cosh overflow; tanh saturates at ±1.
        for &x in &[
            -1e6, -800.0, -20.0, -0.37, -1e-9, 0.0, 1e-12, 0.37, 3.0, 20.0, 711.0, 1e6,
        ] {
            let t = f64::tanh(x);
            let (f, df) = first_derivative(|v: Dual64| Scalar::tanh(&v), x);
            assert!(
                f.is_finite() && df.is_finite(),
                "tanh({x}) = {f}, slope {df}"
            );
            assert_relative_eq!(f, t, max_relative = 4.0 * f64::EPSILON);
            assert_relative_eq!(df, 1.0 - t * t, epsilon = 1e-15, max_relative = 1e-14);
            let y2 = Scalar::tanh(&Dual2_64::from_re(x).derivative());
            assert_relative_eq!(
                y2.v2,
                -2.0 * t * (1.0 - t * t),
                epsilon = 1e-15,
                max_relative = 1e-13
            );
        }
    }

    #[test]
    fn every_dual_type_agrees_on_value_and_derivative() {
        let x0 = 0.37;
        let (_, df) = first_derivative(model_like, x0);
        // DualSVec64 with a unit seed in slot 1.
        let mut eps = nalgebra::SVector::<f64, 3>::zeros();
        eps[1] = 1.0;
        let xs = DualSVec64::<3>::new(x0, Derivative::some(eps));
        let ys = model_like(xs);
        assert_relative_eq!(ys.re, model_like(x0), epsilon = 1e-15);
        assert_relative_eq!(
            ys.eps
                .unwrap_generic(nalgebra::Const::<3>, nalgebra::Const::<1>)[1],
            df,
            epsilon = 1e-13
        );
        // DualDVec64 with 2 directions.
        let xd = DualDVec64::new(
            x0,
            Derivative::some(nalgebra::DVector::from_vec(vec![0.0, 1.0])),
        );
        let yd = model_like(xd);
        assert_relative_eq!(yd.value().unwrap(), model_like(x0), epsilon = 1e-15);
        // Second derivative types carry the same first derivative.
        let y2 = model_like(Dual2_64::from_re(x0).derivative());
        assert_relative_eq!(y2.v1, df, epsilon = 1e-13);
        let yh = model_like(HyperDual64::from_re(x0).derivative1().derivative2());
        assert_relative_eq!(yh.eps1, df, epsilon = 1e-13);
        assert_relative_eq!(yh.eps1eps2, y2.v2, epsilon = 1e-12);
    }
}
