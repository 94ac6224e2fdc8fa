//! The chain algorithms: free functions over an immutable [`crate::ChainModel`] and a reusable
//! [`crate::ChainWorkspace`], generic over the scalar.

// Index loops over several coordinate-indexed arrays read like the equations.
#![allow(clippy::needless_range_loop)]

pub mod body_frame_mass_matrix;
pub mod energy;
pub mod forward_dynamics;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod mass_matrix;
pub mod rnea_derivatives;
pub mod static_equilibrium;
