//! # flexrobot
//!
//! Modelling, simulation and linearization of robots with flexible links. This facade re-exports the
//! workspace's crates:
//!
//! * [`flexlink`]: one flexible link on a rotating and translating hub (the paper's model, corrected);
//! * [`chain`]: links along a kinematic graph from extended URDF;
//! * [`control`]: controller-synthesis numerics (Riccati, LQR, Kalman, LQG, zero-order hold);
//! * [`symbolic`]: the same model code on symbolic expressions.
#![warn(missing_docs)]

pub mod bounds;
pub mod inertials;
pub mod info;
pub mod interrupt;
pub mod output;
pub mod paper;
pub mod plot;
pub mod run;
pub mod study;
mod urdf_edit;

pub use chain;
pub use control;
pub use flexlink;
pub use symbolic;

/// The README's code is compiled and run as a doctest (`cargo test --workspace --doc`), so it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The guide's code is compiled as a doctest too.
#[cfg(doctest)]
#[doc = include_str!("../docs/guide.md")]
pub struct GuideDoctests;
