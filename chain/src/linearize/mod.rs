//! Exact linearization of a chain about any operating point: continuous A, B, C, D with named states,
//! inputs and outputs, the second-order form (M, D, K, B), zero-order-hold discretization and state
//! truncation.
//!
//! # The nonlinear system
//!
//! Each moving joint has a [`JointDrive`]: a torque source (the default), its DC motor fed with a voltage, or
//! prescribed motion. With the free coordinates F (every modal coordinate and the joints that are not
//! prescribed) the equations of motion are the free rows of the inverse dynamics,
//!
//! R_F(q, q̇, q̈) = ID_F(q, q̇, q̈) − τ_F(q, q̇, i, u) = 0,
//!
//! where ID = M(q)q̈ + h(q, q̇) ([`crate::inverse_dynamics`]: Coriolis, centrifugal, gravity, elastic,
//! modal-damping and viscous-friction terms, reflected rotor inertia) and τ holds the joint torques, the
//! motor torques N k_t i with L di/dt = u − R i − k_t N θ̇ (the current is algebraic, i = (u − k_t N θ̇)/R,
//! when L = 0), the generalised forces J_Pᵀ F of tip forces, and optionally the smooth Coulomb law
//! −T_c tanh(θ̇/ω_c) (omitted by default: at θ̇ = 0 its slope T_c/ω_c is an artefact of the smoothing scale).
//! A base translational acceleration a enters as the fictive gravity g − a (docs/model.md §6, paper eqs.
//! (11)-(12)). A prescribed joint P follows its operating motion; its acceleration can be an input
//! ([`Input::PrescribedAcceleration`]), and then q_P and q̇_P are states with q̈_P = u.
//!
//! # The state and its ordering
//!
//! x = [q_s; q̇_s; i]: the coordinate states s in coordinate order (free coordinates and prescribed joints
//! with an acceleration input), then their rates, then the currents of voltage-driven motors with L > 0.
//! Names: `q:<coordinate>`, `qd:<coordinate>`, `i:<joint>` (e.g. `q:motor`, `qd:beam.w1`, `i:motor`).
//! Units: rad or m, rad/s or m/s, A. Inputs and outputs are named by [`Input::name`] and [`Output::name`];
//! A is in 1/s (and the unit ratios of the states it connects), B in state-rate units per input unit.
//!
//! # How the Jacobians are computed
//!
//! By the implicit-function theorem on R_F = 0: ∂q̈_F/∂z = −M_FF⁻¹ ∂R_F/∂z with ∂R_F/∂q̈ = M (the inverse
//! dynamics is linear in q̈). The operating accelerations q̈_F0 come from an `f64` forward-dynamics solve
//! (M(q₀) by [`crate::mass_matrix`], Cholesky); then ∂R_F/∂(q_s, q̇_s) and the outputs' ∂y/∂(q_s, q̇_s) come
//! from the inverse dynamics evaluated once on vectorized forward-mode duals ([`Jet`], all 2·n_s directions
//! in one pass up to 40, in chunks of 40 beyond, the narrowest of 4, 8, …, 24, 26, 28, …, 36, 40 that fits:
//! 26 is the elbow-roll arm's 2·13, 30 and 34 its twisting variants'), on dual workspaces built once per
//! [`Linearization`]; no pass allocates. The inputs take no directions: B comes from M_FF⁻¹∂R_F/∂u with
//! ∂R_F/∂u in closed form. The terms that are linear in the
//! inputs and currents (∂τ/∂u, ∂τ/∂i, the motor equation, J_Pᵀ, the gravity map) and the Coulomb law's
//! slope are exact closed forms in `f64`. [`Jet`] replaces num-dual's `DualSVec64` here for speed (its
//! module documentation gives the measurements); the two agree to round-off.

// Index loops over several coordinate-indexed arrays read like the equations.
#![allow(clippy::needless_range_loop)]

mod assemble;
mod channels;
mod dual;
mod error;
mod linearization;
mod operating_point;
mod plan;
mod rigid;
mod system;
mod terms;

pub use channels::{Input, JointDrive, Output};
pub use error::{LinearizeError, NonFiniteQuantity};
pub use linearization::Linearization;
pub use operating_point::OperatingPoint;
pub use system::{DiscreteSystem, LinearSystem, SecondOrderForm};
