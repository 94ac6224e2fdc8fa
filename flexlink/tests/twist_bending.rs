//! The twist's turn of the sections' principal axes in the bending energy (`curvature="nonlinear"`,
//! docs/model.md §2.8), V_tb = (EI_z − EI_y)∫[θ_t w''v'' + ½θ_t²(v''² − w''²)]: the lateral-torsional
//! coupling of a flat cantilever against its closed form, the base-motion rows against the hub link's with
//! the term on, and energy conservation of a free twisting, bending link. Integration: DOP853 of
//! `differential-equations` 0.7.

mod validation_common;

use flexlink::{
    BaseMotion, Corrections, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams,
    Section, TipLoad, kinetic_energy, potential_energy, tip_deflection,
};
use nalgebra::Vector3;
use std::f64::consts::PI;
use validation_common::{
    Rng, TorqueDriven, base_motion_against_hub, dop853_states, linearise_modal, linspace,
};

/// A flat aluminium bar 0.9 m × 20 × 5 mm (E = 70 GPa, G = 26 GPa, ρ = 2700 kg/m³): EI_z = 233 N·m² in
/// the w plane, EI_y = 14.6 N·m² in the v plane, GJ = 18 N·m².
const L: f64 = 0.9;
const G: f64 = 2.6e10;

fn flat_bar(modes: (usize, usize, usize), nonlinear: bool) -> LinkParams {
    let p = LinkParams::new(L, 7e10, 2700.0, Section::rectangle(0.02, 0.005))
        .with_modes(modes.0, modes.1)
        .with_torsion(modes.2, G)
        .with_corrections(Corrections::tip());
    if nonlinear {
        p.with_nonlinear_curvature()
    } else {
        p
    }
}

/// The static equilibrium h_η(η) = 0 of the clamped link (no base motion, no gravity) under a tip load
/// fixed in the undeformed frame, by Newton's method with the exact stiffness ∂h/∂η (duals of
/// `modal_bias_forces`), from the undeformed state.
fn static_equilibrium(link: &FlexibleLink, tip: &TipLoad<f64>) -> Vec<f64> {
    let n = link.modal_coordinates();
    let base = BaseMotion {
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        gravity: Vector3::zeros(),
    };
    let (zero, mut eta) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..30 {
        let (k, _, h) = linearise_modal(link, &base, tip, &eta, &zero);
        let step = k.lu().solve(&h).expect("a regular stiffness");
        for (e, s) in eta.iter_mut().zip(step.iter()) {
            *e -= s;
        }
        if step.amax() <= 1e-15 * eta.iter().fold(0.0f64, |m, x| m.max(x.abs())) {
            return eta;
        }
    }
    panic!("Newton did not converge");
}

/// v(L)/(P T) of the static cantilever under a tip force s·P₀ along y₃ (the w plane) and a tip torque
/// s·T₀ about the axis, and the closed form −(EI_z − EI_y)L⁴/(12 EI_y EI_z GJ).
fn lateral_ratio(link: &FlexibleLink, s: f64) -> (f64, f64) {
    let (force, torque) = (60.0 * s, 6.0 * s);
    let tip = TipLoad {
        force: Vector3::new(0.0, force, 0.0),
        moment: Vector3::new(torque, 0.0, 0.0),
    };
    let eta = static_equilibrium(link, &tip);
    let v_tip = tip_deflection(link, &eta)[1];
    let (ez, ey) = (link.bending_stiffness_w(), link.bending_stiffness_v());
    let gj = link.torsional_stiffness().unwrap();
    let closed = -(ez - ey) * L.powi(4) / (12.0 * ey * ez * gj);
    (v_tip / (force * torque), closed)
}

#[test]
fn a_flat_cantilever_under_a_tip_force_and_torque_bends_out_of_its_plane_by_the_closed_form() {
    // Reference: the static equilibrium of V_tb's cubic term (docs/model.md §2.8). θ = Tx/GJ and
    // w'' = P(L − x)/EI_z to first order; the v plane's equilibrium EI_y v'' = −(EI_z − EI_y)θw'' (the
    // moment of the turned principal axes, zero at the free tip) integrates to
    // v(L) = ∫₀ᴸ (L − x)v'' dx = −(EI_z − EI_y)PTL⁴/(12 EI_y EI_z GJ). The tip correction shapes hold θ and
    // w'' exactly, and they make the Galerkin tip deflection v(L) exact for any load on the v plane
    // (reciprocity: the tip force's static shape is in the set), so the modal truncation does not enter.
    // The model's ratio differs from the closed form by the higher-order terms (θ_t² and V₄), O(s²) at
    // amplitude s: the error falls by 4 per halving, and Richardson extrapolation of the ratio at s and s/2
    // leaves the O(s⁴) remainder, measured 3.5e-6 at s = 0.1 (and 16 times less at half of it). At s = 1
    // the tip twists by 0.3 rad and slopes by 0.1 rad.
    let link = FlexibleLink::new(flat_bar((2, 2, 1), true)).unwrap();
    let (r1, closed) = lateral_ratio(&link, 0.2);
    let (r2, _) = lateral_ratio(&link, 0.1);
    let (r3, _) = lateral_ratio(&link, 0.05);
    let extrapolated = (4.0 * r3 - r2) / 3.0;
    let [e1, e2, e3, ex] = [r1, r2, r3, extrapolated].map(|r| r / closed - 1.0);
    let order = (e1 - e2) / (e2 - e3);
    println!(
        "ratio error at s = 0.2: {e1:.3e}, 0.1: {e2:.3e}, 0.05: {e3:.3e}, extrapolated: {ex:.3e}; \
         difference ratio {order:.3}"
    );
    assert!(
        (3.5..4.5).contains(&order),
        "the amplitude error must fall as s²: {e1:e}, {e2:e}, {e3:e}"
    );
    assert!(
        ex.abs() < 1e-3,
        "extrapolated ratio {ex:e} off the closed form"
    );
}

#[test]
fn without_the_term_the_cantilever_stays_in_its_plane() {
    // Reference: the closed form of the test above. With the linear curvature V_tb is not kept, the planes
    // do not couple through the twist, and the out-of-plane ratio misses the closed form entirely.
    let link = FlexibleLink::new(flat_bar((2, 2, 1), false)).unwrap();
    let (r, closed) = lateral_ratio(&link, 0.05);
    println!("linear curvature: ratio {r:.3e}, closed form {closed:.3e}");
    assert!(
        (r / closed - 1.0).abs() > 0.9,
        "ratio {r:e} against {closed:e}"
    );
}

#[test]
fn base_motion_rows_equal_the_hub_links_modal_rows_with_the_term() {
    // Reference: docs/model.md §6.3: for ω = θ̇_b n and ω̇ = θ̈_b n the base-motion component and the hub link
    // are one Lagrangian, so their modal rows agree to rounding, V_tb's gradient included. The states are
    // large enough for V_tb to exceed 1e-5 of the potential energy, seven orders above the rows' tolerance,
    // so a path without V_tb's gradient fails. The payload has no rotary inertia,
    // whose third-order angles the hub link alone keeps.
    let mut rng = Rng::new(0x7b7b);
    for draw in 0..8 {
        let modes = [(3, 2, 2), (2, 3, 1)][draw % 2];
        let link = FlexibleLink::new(flat_bar(modes, true).with_payload(0.2, 0.0)).unwrap();
        let model = HubLink::new(
            link,
            HubParams {
                inertia: 0.05,
                roll: rng.uniform(-PI, PI),
                gravity: [0.0, 0.0, -9.81],
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let (x, xd) = rng.hub_state(nq, 0.05);
        let input = HubInput {
            torque: 0.0,
            base_acceleration: rng.vec3(3.0),
            tip_force: rng.vec3(2.0),
            tip_moment: rng.vec3(0.5),
        };
        let tb = model.link().twist_bending_energy(&x[1..]).unwrap();
        let v = potential_energy(
            &model,
            &mut HubWorkspace::new(&model),
            &x,
            &Vector3::zeros(),
        );
        assert!(
            tb.abs() > 1e-5 * v.abs(),
            "draw {draw}: V_tb {tb:e} of V {v:e}"
        );
        let d = base_motion_against_hub(&model, &x, &xd, rng.uniform(-5.0, 5.0), &input);
        assert!(d < 1e-12, "draw {draw}: relative difference {d:e}");
    }
}

#[test]
fn a_free_twisting_bending_flat_link_conserves_energy_with_the_term() {
    // Reference: docs/model.md §4.7: V_tb is a potential of the deformation, so with no torque, damping or
    // loads E = T + V (V_tb in V) is conserved along the motion, to the integrator's tolerance. The link
    // starts bent in both planes and twisted, the hub spinning; V_tb swings by far more than the drift
    // allowed, so a gradient that is not V_tb's would show.
    let link = FlexibleLink::new(flat_bar((3, 3, 2), true).with_payload(0.2, 1e-4)).unwrap();
    let model = HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            roll: 0.4,
            ..HubParams::default()
        },
    )
    .unwrap();
    let nq = model.nq();
    let (nw, nv) = (model.link().modes_w(), model.link().modes_v());
    let mut y0 = vec![0.0; 2 * nq];
    y0[nq] = 3.0;
    y0[1] = 0.03;
    y0[1 + nw] = 0.05;
    y0[1 + nw + nv] = 0.2;
    let ode = TorqueDriven::new(&model, |_| 0.0);
    let states = dop853_states(&ode, y0, &linspace(0.3, 150));
    let mut ws = HubWorkspace::<f64>::new(&model);
    let zero = Vector3::zeros();
    let (mut e, mut tb, mut t) = (vec![], vec![], vec![]);
    for y in &states {
        let (x, xd) = (&y[..nq], &y[nq..]);
        let k = kinetic_energy(&model, &mut ws, x, xd);
        e.push(k + potential_energy(&model, &mut ws, x, &zero));
        tb.push(model.link().twist_bending_energy(&x[1..]).unwrap());
        t.push(k);
    }
    let scale = t.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let spread = |f: &[f64]| f.iter().map(|v| (v - f[0]).abs()).fold(0.0, f64::max);
    let (de, dtb) = (spread(&e) / scale, spread(&tb) / scale);
    println!("energy drift {de:.2e} of the kinetic energy; V_tb swings by {dtb:.2e} of it");
    assert!(de < 1e-9, "energy drift {de:e}");
    assert!(dtb > 1e-4, "V_tb must take part: {dtb:e}");
}
