//! Forward-mode automatic differentiation for the exact Jacobians: the [`Jet`] scalar, the one dispatch of
//! a pass over many directions to jet widths ([`width`]), and [`JetPass`], the scratch of one inverse
//! dynamics pass on jets.

mod jet;
mod pass;
pub(crate) mod width;

pub use jet::Jet;
pub(crate) use pass::{JetPass, JetPasses};
