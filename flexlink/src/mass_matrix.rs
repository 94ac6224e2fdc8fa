//! The mass matrix M(x) of a [`HubLink`] (docs/model.md §4).

use crate::hub::{HubLink, HubWorkspace, update_mass};
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// The joint-space mass matrix M(x), nq × nq, symmetric:
///
/// ```text
/// M = [ J(q,p)   b cᵀ    −a cᵀ ]
///     [ b c      M_qq    0     ]
///     [ −a c     0       M_qq  ]
/// ```
///
/// `x` = [θ_b, q, p] (rad, m), length [`HubLink::nq`]. Only J(q, p) depends on the state; the result is
/// left in `ws.mass` and returned. Performs no heap allocation.
pub fn mass_matrix<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
) -> &'w DMatrix<S> {
    update_mass(model, ws, x);
    &ws.mass
}
