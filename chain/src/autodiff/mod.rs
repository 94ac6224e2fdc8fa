//! Forward-mode automatic differentiation for the exact Jacobians: the [`Jet`] scalar.

mod jet;

pub use jet::Jet;
