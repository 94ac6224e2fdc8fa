//! The bias vector h(x, ẋ, t) and the generalised input forces Q(x, u) of a [`HubLink`].

use crate::hub::{HubInput, HubLink, HubWorkspace, evaluate};
use crate::scalar::Scalar;
use nalgebra::DVector;

/// The bias vector h of M ẍ + h = Q (docs/model.md §4): Coriolis and centrifugal terms (θ̇J̇ in the hub row,
/// the θ̇² softening and stiffening in the modal rows), elastic forces, modal damping, hub friction, and the
/// gravity of g − a_b (the input's base acceleration as fictive gravity).
///
/// `x`, `xd`: [θ_b, q, p] and their rates, length [`HubLink::nq`]. The result is left in `ws.bias`.
/// Performs no heap allocation.
pub fn bias_forces<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    input: &HubInput<S>,
) -> &'w DVector<S> {
    evaluate(model, ws, x, xd, input);
    &ws.bias
}

/// The generalised forces Q of the actuator torque and the tip loads (virtual work, eq. (14) completed):
/// Q_θ = T + n·(r_L × F + M), Q_q = F_yφ(L) + M_zφ'(L) − F_x S q, Q_p = F_zφ(L) − M_yφ'(L) − F_x S p.
/// The result is left in `ws.forces`. Performs no heap allocation.
pub fn generalized_forces<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    input: &HubInput<S>,
) -> &'w DVector<S> {
    evaluate(model, ws, x, xd, input);
    &ws.forces
}
