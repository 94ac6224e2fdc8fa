//! Energies, hub angular momentum and dissipated power of a [`HubLink`] (docs/model.md §4).

use crate::hub::{HubLink, HubWorkspace, link_gravity, update_mass};
use crate::kernels::{block_mul_into, dot, dot_const};
use crate::scalar::Scalar;
use nalgebra::Vector3;

/// Kinetic energy T = ½ẋᵀM(x)ẋ (J) of link, payload and hub. Performs no heap allocation.
pub fn kinetic_energy<S: Scalar>(
    model: &HubLink,
    ws: &mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
) -> S {
    model.check_len("xd", xd.len());
    update_mass(model, ws, x);
    let nq = model.nq();
    let mut t = S::zero();
    for i in 0..nq {
        let mut row = S::zero();
        for k in 0..nq {
            row += ws.mass[(i, k)].clone() * &xd[k];
        }
        t += row * &xd[i];
    }
    t * 0.5
}

/// Potential energy V = ½qᵀK_w q + ½pᵀK_v p (+ V₄ and V_tb, `docs/model.md` §2.8) − g⁽³⁾·∫m r dx (J): bending strain energy plus the potential
/// of the fictive gravity g − a_b, with ∫m r = [∫m(h+x) − ½qᵀK_m q − ½pᵀK_m p, eᵀq, eᵀp] to second order;
/// a twisting link adds ½rᵀK_t r, an offset tip body −g⁽³⁾·σ(η) (`docs/model.md` §9).
/// With a time-varying base acceleration V depends on time, and T + V is not conserved.
/// Performs no heap allocation.
pub fn potential_energy<S: Scalar>(
    model: &HubLink,
    ws: &mut HubWorkspace<S>,
    x: &[S],
    base_acceleration: &Vector3<S>,
) -> S {
    model.check_len("x", x.len());
    let link = model.link();
    let k = link.constants();
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (q, p) = (&x[1..1 + nw], &x[1 + nw..1 + nw + nv]);
    let g = link_gravity(model, &x[0], base_acceleration);
    block_mul_into(&k.w.stiffness, 0, 0, q, &mut ws.km_q);
    block_mul_into(&k.v.stiffness, 0, 0, p, &mut ws.km_p);
    let elastic = (dot(q, &ws.km_q) + dot(p, &ws.km_p)) * 0.5;
    block_mul_into(&k.w.axial_gravity_stiffness, 0, 0, q, &mut ws.km_q);
    block_mul_into(&k.v.axial_gravity_stiffness, 0, 0, p, &mut ws.km_p);
    let r_x = -(dot(q, &ws.km_q) + dot(p, &ws.km_p)) * 0.5 + k.first_moment;
    let r_y = dot_const(k.w.gravity_coupling.as_slice(), q);
    let r_z = dot_const(k.v.gravity_coupling.as_slice(), p);
    let v = elastic + link.curvature_energy(&x[1..1 + nw + nv])
        - (r_x * &g[0] + r_y * &g[1] + r_z * &g[2]);
    let v = match link.twist_bending_energy(&x[1..]) {
        Some(tb) => v + tb,
        None => v,
    };
    let Some(form) = link.coupling() else {
        return v;
    };
    // The twist's strain energy ½rᵀK_t r and the tip body's first moment in gravity, −g·σ(η).
    let mut extra = S::zero();
    if let Some(t) = link.twist_constants() {
        let r = &x[1 + nw + nv..];
        block_mul_into(&t.stiffness, 0, 0, r, &mut ws.tmp_n[..r.len()]);
        extra += dot(r, &ws.tmp_n[..r.len()]) * 0.5;
    }
    if form.has_moment {
        extra -= form.first_moment(&x[1..], &mut ws.tmp_n).dot(&g);
    }
    v + extra
}

/// Angular momentum about the actuator axis, p_θ = ∂T/∂θ̇ = Jθ̇ + c̃ᵀẋ_m (kg·m²/s): conserved when no
/// torque, friction or gravity moment acts (θ_b is cyclic). Performs no heap allocation.
pub fn hub_angular_momentum<S: Scalar>(
    model: &HubLink,
    ws: &mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
) -> S {
    model.check_len("xd", xd.len());
    update_mass(model, ws, x);
    let mut h = ws.j.clone() * &xd[0];
    if model.hub_row_varies() {
        // The hub row c̃(η) is state-dependent; update_mass put it in M.
        for (i, v) in xd[1..].iter().enumerate() {
            h += v.clone() * &ws.mass[(0, 1 + i)];
        }
        return h;
    }
    for (i, v) in xd[1..].iter().enumerate() {
        h += v.clone() * model.coupling[i];
    }
    h
}

/// Power dissipated by modal damping and hub friction, q̇ᵀD_w q̇ + ṗᵀD_v ṗ + ṙᵀD_t ṙ + B_hθ̇² +
/// T_cθ̇ tanh(θ̇/ω_c) (W),
/// so that dE/dt = T_ext θ̇ + (tip-load power) − dissipated_power.
pub fn dissipated_power<S: Scalar>(model: &HubLink, xd: &[S]) -> S {
    model.check_len("xd", xd.len());
    let link = model.link();
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let hub = model.hub();
    let w = &xd[0];
    let mut pw = w.clone() * w * hub.viscous_friction
        + w.clone() * (w.clone() / hub.coulomb_velocity).tanh() * hub.coulomb_friction;
    for (i, v) in xd[1..1 + nw].iter().enumerate() {
        pw += v.clone() * v * link.damping_w()[i];
    }
    for (i, v) in xd[1 + nw..1 + nw + nv].iter().enumerate() {
        pw += v.clone() * v * link.damping_v()[i];
    }
    for (i, v) in xd[1 + nw + nv..].iter().enumerate() {
        pw += v.clone() * v * link.damping_t()[i];
    }
    pw
}
