//! # ode: one-step integrators for stiff and lightly damped mechanical systems
//!
//! Hand-written methods that the `differential-equations` crate (whose DOP853 flexrobot's simulator also
//! uses) does not have. Each implements that crate's `OrdinaryNumericalMethod` and `Interpolation` traits,
//! so it runs any of its `ODE`s and plugs into a driver of that crate unchanged.
//!
//! * [`rodas`]: RODAS4, the L-stable Rosenbrock method of order 4 (Hairer & Wanner), for stiff runs.
//! * [`exprb`]: EXPRB43, the exponential Rosenbrock method of order 4 (Hochbruck, Ostermann & Schweitzer),
//!   exact for affine systems whatever the step, for long runs of lightly damped structures.
//! * [`phi`]: the matrix φ-functions φ₀ … φ₄ that EXPRB43 needs, by scaling and modified squaring.
//!
//! The crate knows nothing of robots: it depends only on `differential-equations` and is tested on closed
//! forms (`ode/tests/`).
#![warn(missing_docs)]

pub mod exprb;
pub mod galpha;
mod lu;
pub mod phi;
pub mod rodas;
pub mod rosw;
mod stepper;
pub mod tangent;
