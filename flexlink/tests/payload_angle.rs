//! The hub link's payload turning with the sections' third-order angles under the nonlinear curvature
//! (docs/model.md §2.8, `HubLink`'s payload angle): the equations stay Lagrangian and the solves exact.
//!
//! References: the conservation of E = T + V in free motion without damping, friction or inputs, and of
//! the hub momentum p_θ = ∂T/∂θ̇ when θ_b is cyclic (docs/model.md §4.7), at tip slopes of 0.2 rad with a
//! heavy tip body, centred and off the axis; and M ẍ + h = Q between the forward, inverse and prescribed-hub
//! dynamics. Integration: DOP853 of `differential-equations` 0.7 at rtol = atol = 1e-12.

mod validation_common;

use validation_common::TorqueDriven;

use differential_equations::prelude::{ExplicitRungeKutta, IVP};
use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, forward_dynamics,
    hub_angular_momentum, inverse_dynamics, kinetic_energy, mass_matrix, potential_energy,
    prescribed_hub_dynamics,
};
use nalgebra::Vector3;

/// The rig's beam (docs/model.md §5) with three shapes per plane, the nonlinear curvature and a tip body
/// of about the beam's mass, J_p = 5e-3, J_x = 2e-3 kg·m², its centre of mass at `offset` from the tip.
fn heavy_payload_link(offset: [f64; 3]) -> FlexibleLink {
    FlexibleLink::new(
        LinkParams::paper_rig()
            .with_hub_offset(0.05)
            .with_modes(3, 3)
            .with_axisymmetric_payload(0.3, 5e-3, 2e-3)
            .with_payload_offset(offset)
            .with_nonlinear_curvature(),
    )
    .unwrap()
}

/// The hub: without gravity, the clamp rolled by 15°; with gravity, unrolled (the stiff plane vertical)
/// on an axis tilted by 0.05 rad, so that gravity has a moment about it.
fn hub_link(offset: [f64; 3], gravity: bool) -> HubLink {
    let hub = if gravity {
        HubParams {
            tilt: 0.05,
            ..HubParams::default()
        }
    } else {
        HubParams {
            roll: 15f64.to_radians(),
            gravity: [0.0; 3],
            ..HubParams::default()
        }
    };
    let hub = HubParams {
        inertia: 0.05,
        ..hub
    };
    HubLink::new(heavy_payload_link(offset), hub).unwrap()
}

/// A state with tip slopes W = 0.2 rad, V = 0.05 rad in the first shapes, the hub turning at 1 rad/s and
/// modal rates of a few tenths of the slopes per second.
fn large_state(model: &HubLink) -> (Vec<f64>, Vec<f64>) {
    let k = model.link().constants();
    let (dw, dv) = (&k.w.tip_slope, &k.v.tip_slope);
    let mut x = vec![0.0; model.nq()];
    let mut xd = vec![0.0; model.nq()];
    (x[0], xd[0]) = (0.3, 1.0);
    (x[1], x[2]) = (0.2 / dw[0], -0.01 / dw[1]);
    (x[4], x[5]) = (0.05 / dv[0], 0.005 / dv[1]);
    (xd[1], xd[2], xd[4]) = (0.5 / dw[0], 0.2 / dw[1], 0.3 / dv[0]);
    (x, xd)
}

/// Free motion over 2 s: the worst drift of E and of p_θ over the accepted steps, each relative to the
/// energy exchanged between the hub and the deflection (max T − min T) and to p_θ(0), and the largest
/// tip slope W.
fn free_motion_drifts(model: &HubLink) -> (f64, f64, f64) {
    let nq = model.nq();
    let (x, xd) = large_state(model);
    let ode = TorqueDriven::new(model, |_| 0.0);
    let method = ExplicitRungeKutta::dop853()
        .rtol(1e-12)
        .atol(1e-12)
        .max_steps(5_000_000);
    let sol = IVP::ode(&ode, 0.0, 2.0, [x, xd].concat())
        .method(method)
        .solve()
        .expect("DOP853 integration failed");
    let mut ws = HubWorkspace::<f64>::new(model);
    let g0 = Vector3::zeros();
    let dw = &model.link().constants().w.tip_slope;
    let (mut e, mut t, mut p, mut slope) = (vec![], vec![], vec![], 0.0f64);
    for y in &sol.y {
        let (x, xd) = (&y[..nq], &y[nq..]);
        let ke = kinetic_energy(model, &mut ws, x, xd);
        t.push(ke);
        e.push(ke + potential_energy(model, &mut ws, x, &g0));
        p.push(hub_angular_momentum(model, &mut ws, x, xd));
        slope = slope.max(dw.dot(&x[1..4].into()).abs());
    }
    let drift = |f: &[f64]| f.iter().map(|v| (v - f[0]).abs()).fold(0.0, f64::max);
    let exchanged =
        t.iter().copied().fold(f64::MIN, f64::max) - t.iter().copied().fold(f64::MAX, f64::min);
    (drift(&e) / exchanged, drift(&p) / p[0].abs(), slope)
}

#[test]
fn free_motion_with_a_heavy_tip_body_at_large_slopes_conserves_energy_and_hub_momentum() {
    for offset in [[0.0; 3], [0.05, 0.02, -0.03]] {
        // No gravity: E and p_θ.
        let model = hub_link(offset, false);
        let (de, dp, slope) = free_motion_drifts(&model);
        eprintln!(
            "offset {offset:?}, no gravity: drift E {de:.2e} of the exchanged energy, p_θ {dp:.2e}; |W| up to {slope:.3}"
        );
        assert!(slope > 0.15, "the motion must reach large slopes: {slope}");
        assert!(
            de < 1e-9 && dp < 1e-9,
            "offset {offset:?}: E {de:e}, p_θ {dp:e}"
        );
        // Gravity on a tilted axis: E alone (θ_b is not cyclic).
        let model = hub_link(offset, true);
        let (de, _, slope) = free_motion_drifts(&model);
        eprintln!(
            "offset {offset:?}, gravity, tilted axis: drift E {de:.2e}; |W| up to {slope:.3}"
        );
        assert!(de < 1e-9, "offset {offset:?}, gravity: E {de:e}");
    }
}

#[test]
fn forward_inverse_and_prescribed_dynamics_agree_with_the_payload_angle() {
    // M ẍ + h = Q: inverse dynamics of the forward accelerations returns the input torque, the prescribed
    // hub at the forward θ̈ returns the same modal accelerations and torque, and M is symmetric.
    for offset in [[0.0; 3], [0.05, 0.02, -0.03]] {
        let model = hub_link(offset, true);
        let (x, xd) = large_state(&model);
        let input = HubInput::torque(0.7);
        let mut ws = HubWorkspace::<f64>::new(&model);
        let m = mass_matrix(&model, &mut ws, &x).clone();
        let asym = (&m - m.transpose()).amax() / m.amax();
        let xdd = forward_dynamics(&model, &mut ws, &x, &xd, &input).clone();
        let tau = inverse_dynamics(&model, &mut ws, &x, &xd, xdd.as_slice(), &input).clone();
        let scale = tau.amax().max(0.7);
        let mut worst = (tau[0] - 0.7).abs() / scale;
        worst = worst.max(tau.rows(1, model.nq() - 1).amax() / scale);
        let (acc, torque) = prescribed_hub_dynamics(&model, &mut ws, &x, &xd, &xdd[0], &input);
        worst = worst.max((torque - 0.7).abs() / 0.7);
        worst = worst.max((acc - &xdd).amax() / xdd.amax());
        eprintln!("offset {offset:?}: M asymmetry {asym:.1e}, M ẍ + h − Q {worst:.1e}");
        assert!(asym == 0.0, "M is not symmetric: {asym:e}");
        assert!(worst < 1e-12, "offset {offset:?}: {worst:e}");
    }
}
