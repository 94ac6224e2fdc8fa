//! Forward-mode automatic differentiation for the exact Jacobians: the [`Jet`] scalar, the one dispatch of
//! a pass over many directions to jet widths ([`width`]), and [`JetPass`], the scratch of one inverse
//! dynamics pass on jets.

// Index loops over the directions read like the derivative rules.
#![allow(clippy::needless_range_loop)]

mod jet;
mod pass;
pub(crate) mod width;

pub use jet::Jet;
pub(crate) use pass::{JetPass, JetPasses};
