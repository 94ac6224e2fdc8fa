//! # flexlink: one flexible link on a rotating and translating hub
//!
//! The model of *"Modelling and Experimental Validation of Two-Dimensional Transverse Vibrations in a
//! Flexible Robot Link"*, re-derived and corrected in `docs/model.md`: a homogeneous, inextensible
//! Euler-Bernoulli link clamped to a hub at offset h, bending in two planes (w along y₃, v along z₃),
//! coupled by centrifugal terms and stiffened by the centrifugal tension, with a roll misalignment ζ_L
//! between the actuator axis and the section's principal axes, an actuator tilt ζ_A, a tip payload and tip
//! loads, and base translational acceleration acting as a fictive gravity; reduced to ODEs by assumed modes.
//!
//! * [`LinkParams`] → [`FlexibleLink`] (validated once, immutable): per bending plane a [`ModeBasis`]
//!   (clamped-free or clamped-tip-mass normal modes with a [`TipBody`], optionally with static
//!   [`Corrections`]), its [`ModalIntegrals`] and [`PlaneConstants`], gathered in [`ModalConstants`]
//!   (eqs. (22)-(24), corrected).
//! * [`HubLink`]: the link on its hub joint, x = [θ_b, q, p]; free functions [`mass_matrix`],
//!   [`bias_forces`], [`generalized_forces`], [`forward_dynamics`], [`prescribed_hub_dynamics`],
//!   [`inverse_dynamics`], [`kinetic_energy`], [`potential_energy`], [`hub_angular_momentum`], over a
//!   reusable [`HubWorkspace`].
//! * [`modal_forward_dynamics`]: the link as a component under any 3-D base motion ([`BaseMotion`]),
//!   the building block of chains.
//! * [`PaperModalForm`]: the paper's published eqs. (23)-(24), errors included, for reproduction.
//!
//! Everything that takes a state is generic over [`Scalar`] (f64, num-dual's duals, symbolic expressions);
//! parameters are `f64`. SI units throughout, angles in radians.
//!
//! ```
//! use flexlink::{FlexibleLink, HubLink, HubParams, HubWorkspace, HubInput, LinkParams, forward_dynamics};
//! let link = FlexibleLink::new(LinkParams::paper_rig())?;
//! let rig = HubLink::new(link, HubParams { inertia: 0.05, ..HubParams::default() })?;
//! let mut ws = HubWorkspace::<f64>::new(&rig);
//! let x = vec![0.0; rig.nq()];
//! let xd = vec![0.0; rig.nq()];
//! let xdd = forward_dynamics(&rig, &mut ws, &x, &xd, &HubInput::torque(1.0));
//! assert!(xdd[0] > 0.0);
//! # Ok::<(), flexlink::ParamError>(())
//! ```
#![warn(missing_docs)]
// Index loops over several equally long modal vectors read like the equations; iterator zips of three or
// four slices would not.
#![allow(clippy::needless_range_loop)]

mod base_motion;
mod basis;
mod bias_forces;
mod constants;
mod coupling;
mod curvature;
mod energy;
mod error;
mod forward_dynamics;
mod hub;
mod integrals;
mod inverse_dynamics;
mod kernels;
mod link;
mod mass_matrix;
mod outputs;
mod paper_form;
mod params;
pub mod quadrature;
mod scalar;
mod twist_bending;
mod twist_integrals;

pub use base_motion::{
    BaseMotion, ModalWorkspace, TipLoad, modal_bias_forces, modal_forward_dynamics,
};
pub use basis::{BasisKind, Corrections, MAX_MODES, MAX_STATIONS, ModeBasis, TwistBasis};
pub use bias_forces::{bias_forces, generalized_forces};
pub use constants::{ModalConstants, PlaneConstants, TwistConstants};
pub use coupling::{PolarMomentum, polar_inertia, polar_momentum, polar_rate_column};
pub use energy::{dissipated_power, hub_angular_momentum, kinetic_energy, potential_energy};
pub use error::{BasisError, ParamError};
pub use forward_dynamics::{forward_dynamics, prescribed_hub_dynamics};
pub use hub::{HubInput, HubLink, HubWorkspace};
pub use integrals::ModalIntegrals;
pub use inverse_dynamics::inverse_dynamics;
pub use link::{FlexibleLink, Plane, TipCompliance};
pub use mass_matrix::mass_matrix;
pub use outputs::{
    end_point_angle, strain, tip_deflection, tip_foreshortening, tip_slope, tip_twist, twist,
};
pub use paper_form::PaperModalForm;
pub use params::{HubParams, LinkParams, ModalDamping, Payload, Section, TipBody};
pub use scalar::Scalar;
pub use twist_integrals::TwistIntegrals;

/// Checks shared by the unit tests.
#[cfg(test)]
mod test_support {
    use num_dual::Dual64;

    /// The gradient of `energy` at `eta` by forward-mode dual numbers, one direction at a time: the
    /// reference of the hand-written gradients of the energy terms.
    pub(crate) fn dual_gradient(eta: &[f64], energy: impl Fn(&[Dual64]) -> Dual64) -> Vec<f64> {
        (0..eta.len())
            .map(|m| {
                let d: Vec<Dual64> = eta
                    .iter()
                    .enumerate()
                    .map(|(k, &e)| Dual64::new(e, if k == m { 1.0 } else { 0.0 }))
                    .collect();
                energy(&d).eps
            })
            .collect()
    }

    /// The gradient an energy term adds from zero at `eta`, with its scratch of `scratch_len`:
    /// `add_gradient(eta, scratch, g)` as the curvature and twist-bending terms take it.
    pub(crate) fn added_gradient(
        eta: &[f64],
        scratch_len: usize,
        add_gradient: impl FnOnce(&[f64], &mut [f64], &mut [f64]),
    ) -> Vec<f64> {
        let mut g = vec![0.0; eta.len()];
        let mut scratch = vec![0.0; scratch_len];
        add_gradient(eta, &mut scratch, &mut g);
        g
    }

    /// Asserts that the hand-written gradient `g` equals [`dual_gradient`] of `energy` at `eta`, to `tol`
    /// of its largest entry; `what` names the case.
    pub(crate) fn assert_gradient_is_the_derivative(
        eta: &[f64],
        g: &[f64],
        energy: impl Fn(&[Dual64]) -> Dual64,
        tol: f64,
        what: &str,
    ) {
        let gmax = g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (m, dv) in dual_gradient(eta, energy).into_iter().enumerate() {
            assert!(
                (g[m] - dv).abs() <= tol * gmax,
                "{what}, coordinate {m}: {} against {dv}",
                g[m]
            );
        }
    }
}
