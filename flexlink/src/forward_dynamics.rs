//! Forward dynamics of a [`HubLink`]: ẍ = M⁻¹(Q − h), and the prescribed-hub variant.

use crate::hub::{HubInput, HubLink, HubWorkspace, evaluate};
use crate::kernels::block_mul_into;
use crate::scalar::Scalar;
use nalgebra::DVector;

/// The accelerations ẍ = M(x)⁻¹(Q − h) (rad/s², m/s²) under a torque-driven hub.
///
/// M's modal block M_b is constant and inverted once at build time, so the solve is a Schur complement:
/// θ̈ = (r_θ − zᵀr_m)/(J − c̃ᵀM_b⁻¹c̃), ẍ_m = M_b⁻¹r_m − zθ̈ with z = M_b⁻¹c̃ and r = Q − h. The divisor is
/// positive for small deflections (docs/model.md §4, Bessel): the margin J_h + J_0 − c̃ᵀM_b⁻¹c̃ is the hub
/// inertia plus the part of the link's inertia outside the mode span, and the second-order foreshortening
/// terms of J(q,p) must stay below it. With J_h = 0 and many modes that margin is small (≈ 6e-5·ρAL³ for
/// six modes), and high-mode amplitudes of ~0.3 % of L already make M indefinite: the model is then outside
/// its small-deflection range. The result is left in `ws.acceleration`.
/// Performs no heap allocation.
pub fn forward_dynamics<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    input: &HubInput<S>,
) -> &'w DVector<S> {
    evaluate(model, ws, x, xd, input);
    let nq = model.nq();
    for i in 0..nq {
        ws.rhs[i] = ws.forces[i].clone() - &ws.bias[i];
    }
    if model.hub_row_varies() {
        return varying_forward(model, ws, x);
    }
    let mut num = ws.rhs[0].clone();
    for i in 1..nq {
        num -= ws.rhs[i].clone() * model.schur_z[i - 1];
    }
    let theta_dd = num / (ws.j.clone() - model.schur_s0);
    solve_modal(model, ws, &theta_dd);
    ws.acceleration[0] = theta_dd;
    &ws.acceleration
}

/// Dynamics with the hub motion prescribed: given θ̈_b (with θ_b, θ̇_b in `x`, `xd`), returns the modal
/// accelerations (ẍ with ẍ[0] = θ̈_b) and the driving torque T_ext the actuator must supply (N·m).
///
/// The input's `torque` is ignored (it is the unknown). The modal rows are the corrected eqs. (23)-(24) × μ
/// with θ̈_b as an input, as in the paper's cascade; the torque comes from the hub row. The acceleration is
/// left in `ws.acceleration`. Performs no heap allocation.
pub fn prescribed_hub_dynamics<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
    xd: &[S],
    theta_dd: &S,
    input: &HubInput<S>,
) -> (&'w DVector<S>, S) {
    evaluate(model, ws, x, xd, input);
    let nq = model.nq();
    if model.hub_row_varies() {
        // c̃(η) is the hub column of M (update_mass filled it).
        for i in 1..nq {
            ws.rhs[i] = ws.forces[i].clone() - &ws.bias[i] - theta_dd.clone() * &ws.mass[(i, 0)];
        }
        solve_modal_mass(model, ws);
        ws.acceleration[0] = theta_dd.clone();
        let mut torque = ws.j.clone() * theta_dd + &ws.bias[0] - &ws.forces[0] + &input.torque;
        for i in 1..nq {
            torque += ws.acceleration[i].clone() * &ws.mass[(0, i)];
        }
        return (&ws.acceleration, torque);
    }
    for i in 1..nq {
        ws.rhs[i] = ws.forces[i].clone() - &ws.bias[i] - theta_dd.clone() * model.coupling[i - 1];
    }
    // ẍ_m = M_b⁻¹(r_m − c̃θ̈): solve_modal subtracts zθ̈, so pass θ̈ = 0 after folding c̃θ̈ into r_m.
    solve_modal(model, ws, &S::zero());
    ws.acceleration[0] = theta_dd.clone();
    // T = Jθ̈ + c̃ᵀẍ_m + h_θ − (Q_θ − T_input).
    let mut torque = ws.j.clone() * theta_dd + &ws.bias[0] - &ws.forces[0] + &input.torque;
    for i in 1..nq {
        torque += ws.acceleration[i].clone() * model.coupling[i - 1];
    }
    (&ws.acceleration, torque)
}

/// The Schur solve with a state-dependent hub row c̃(η) (a coupled link's c̃₀ + B(n)η, the payload's
/// third-order angles' J_p(g_W, g_V)φ'(L), or both): z(η) = M_b⁻¹c̃(η) = z₀ + (M_b⁻¹B(n))η +
/// J_p(g_W M_b⁻¹[φ'(L); 0] + g_V M_b⁻¹[0; φ'(L)]), θ̈ = (r_θ − zᵀr_m)/(J − c̃ᵀz), η̈ = M_b⁻¹r_m − zθ̈ (M_b the
/// modal mass, coupled or by plane).
fn varying_forward<'w, S: Scalar>(
    model: &HubLink,
    ws: &'w mut HubWorkspace<S>,
    x: &[S],
) -> &'w DVector<S> {
    let nq = model.nq();
    match &model.schur_gyro {
        Some(gyro) => block_mul_into(gyro, 0, 0, &x[1..], &mut ws.tmp_n),
        None => ws.tmp_n.iter_mut().for_each(|t| *t = S::zero()),
    }
    if let Some(angle) = &model.payload_angle {
        let [gw, gv] = &ws.angle_gradient;
        let (gw, gv) = (gw.clone() * angle.inertia, gv.clone() * angle.inertia);
        for (i, t) in ws.tmp_n.iter_mut().enumerate() {
            *t += gw.clone() * angle.inv_slope_w[i] + gv.clone() * angle.inv_slope_v[i];
        }
    }
    let mut num = ws.rhs[0].clone();
    let mut den = ws.j.clone();
    for i in 1..nq {
        let z = ws.tmp_n[i - 1].clone() + model.schur_z[i - 1];
        num -= ws.rhs[i].clone() * &z;
        den -= ws.mass[(0, i)].clone() * &z;
        ws.tmp_n[i - 1] = z;
    }
    let theta_dd = num / den;
    solve_modal_mass(model, ws);
    for i in 1..nq {
        ws.acceleration[i] -= ws.tmp_n[i - 1].clone() * &theta_dd;
    }
    ws.acceleration[0] = theta_dd;
    &ws.acceleration
}

/// η̈ = M_b⁻¹r_m: the modal rows of `ws.rhs` through the coupled modal mass or the planes' blocks, into the
/// modal rows of `ws.acceleration`.
fn solve_modal_mass<S: Scalar>(model: &HubLink, ws: &mut HubWorkspace<S>) {
    let link = model.link();
    if let Some(inv) = link.inv_coupled_mass() {
        block_mul_into(
            inv,
            0,
            0,
            &ws.rhs.as_slice()[1..],
            &mut ws.acceleration.as_mut_slice()[1..],
        );
        return;
    }
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (rw, rv) = ws.rhs.as_slice()[1..].split_at(nw);
    let (aw, av) = ws.acceleration.as_mut_slice()[1..].split_at_mut(nw);
    block_mul_into(link.inv_mass_w(), 0, 0, rw, aw);
    block_mul_into(link.inv_mass_v(), 0, 0, rv, &mut av[..nv]);
}

/// ẍ_m = M_b⁻¹ r_m − z θ̈ into `ws.acceleration[1..]`.
fn solve_modal<S: Scalar>(model: &HubLink, ws: &mut HubWorkspace<S>, theta_dd: &S) {
    let (nw, nv) = (model.link().modes_w(), model.link().modes_v());
    let (rw, rv) = ws.rhs.as_slice()[1..].split_at(nw);
    let (aw, av) = ws.acceleration.as_mut_slice()[1..].split_at_mut(nw);
    block_mul_into(model.link().inv_mass_w(), 0, 0, rw, aw);
    block_mul_into(model.link().inv_mass_v(), 0, 0, rv, &mut av[..nv]);
    for (i, acc) in aw.iter_mut().chain(av.iter_mut()).enumerate() {
        *acc -= theta_dd.clone() * model.schur_z[i];
    }
}
