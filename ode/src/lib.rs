//! # ode: one-step integrators for stiff and lightly damped mechanical systems
//!
//! Hand-written methods that the `differential-equations` crate (whose DOP853 flexrobot's simulator also
//! uses) does not have. Each implements that crate's `OrdinaryNumericalMethod` and `Interpolation` traits,
//! so it runs any of its `ODE`s and plugs into a driver of that crate unchanged.
//!
//! * [`rodas`]: RODAS4, the L-stable Rosenbrock method of order 4 (Hairer & Wanner), for stiff runs with an
//!   exact Jacobian every step.
//! * [`rosw`]: ROS34PW2, the L-stable Rosenbrock-W method of order 3 (Rang & Angermann), which keeps its
//!   order with an approximate or stale Jacobian; the matrix comes from a [`rosw::JacobianSource`], which
//!   may be a model's cheap structured approximation (second-order tangent blocks, [`tangent`]) reused
//!   across steps.
//! * [`galpha`]: generalized-α (Chung & Hulbert; HHT-α) for second-order systems M(q) q̈ = f at a fixed step
//!   with chosen numerical damping ρ∞, by a modified Newton iteration; also on the first-order traits.
//! * [`exprb`]: EXPRB43, the exponential Rosenbrock method of order 4 (Hochbruck, Ostermann & Schweitzer),
//!   exact for affine systems whatever the step, for long runs of lightly damped structures.
//! * [`phi`]: the matrix φ-functions φ₀ … φ₄ that EXPRB43 needs, by scaling and modified squaring.
//! * [`tangent`]: the second-order system trait and its tangent blocks M, C_t, K_t.
//!
//! Which to use: RODAS4 when the exact Jacobian is cheap and tight tolerances are wanted; ROS34PW2 with a
//! structured source when many stiff modes (10³-10⁵ rad/s) carry little response and the exact Jacobian
//! is expensive (no derivative of the dynamics at all: the current mass matrix and the constant modal
//! stiffness and damping); generalized-α for a sampled loop at a fixed step, damping what the step does
//! not resolve; EXPRB43 when the linearisation is the stiffness and the motion is mildly nonlinear.
//! Measured side by side in `ode/examples/many_modes.rs`.
//!
//! The crate knows nothing of robots: it depends only on `differential-equations` (and `thiserror`) and is
//! tested on closed forms (`ode/tests/`).
#![warn(missing_docs)]

pub mod exprb;
pub mod galpha;
mod lu;
pub mod phi;
pub mod rodas;
pub mod rosw;
mod stepper;
pub mod tangent;
