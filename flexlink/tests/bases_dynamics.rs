//! The hub-link dynamics with the shape sets of `docs/model.md` §3 (bases for what a link carries): random
//! tip bodies and correction stations, and energy conservation by simulation.
//!
//! References: M ẍ + h = Q, so inverse dynamics undoes forward dynamics; M is symmetric positive definite
//! for small deflections (`docs/model.md` §4, "Properties of M"); the equations are Lagrange's of a
//! reduced Lagrangian, so without torque, damping and gravity E = T + V and the hub momentum p_θ are first
//! integrals (`docs/model.md` §4). None of this depends on the basis: the dynamics integrate the actual
//! mass distribution for any admissible shapes.

mod validation_common;

use validation_common::TorqueDriven;

use differential_equations::prelude::{ExplicitRungeKutta, IVP};
use flexlink::{
    BasisKind, Corrections, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams,
    ModalDamping, Section, TipBody, forward_dynamics, hub_angular_momentum, inverse_dynamics,
    kinetic_energy, mass_matrix, potential_energy,
};
use nalgebra::Vector3;
use proptest::prelude::*;

/// A random link with a random basis: kind, tip body (mass, centre-of-mass offset of either sign,
/// inertias about the centre of mass) and correction stations.
fn setup() -> impl Strategy<Value = (LinkParams, HubParams)> {
    (
        (
            0.3f64..2.0,
            0.002f64..0.02,
            0.002f64..0.04,
            0usize..=4,
            0usize..=3,
        ),
        (
            0.0f64..2.0,
            -0.1f64..0.2,
            0.0f64..0.02,
            0.0f64..0.02,
            0.0f64..0.5,
        ),
        (
            any::<bool>(),
            any::<bool>(),
            proptest::collection::vec(0.05f64..0.95, 0..=2),
        ),
        (-1.0f64..1.0, 0.0f64..1.0),
    )
        .prop_map(
            |((l, ty, tz, nw, nv), (mr, off, jw, jv, mp), (tm, tip, st), (roll, jh))| {
                let section = Section::rectangle(ty, tz);
                let rho_a = 2700.0 * section.area;
                let m = mr * rho_a * l;
                let (jw, jv) = (jw * rho_a * l.powi(3), jv * rho_a * l.powi(3));
                let mut stations: Vec<f64> = st.iter().map(|s| s * l).collect();
                stations.dedup_by(|a, b| (*a - *b).abs() < 0.05 * l);
                let corrections = Corrections { tip, stations };
                let mut p = LinkParams::new(l, 7e10, 2700.0, section)
                    .with_modes(nw, nv)
                    .with_payload(mp * rho_a * l, 0.01 * rho_a * l.powi(3))
                    .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.0))
                    .with_corrections(corrections);
                if tm {
                    p = p.with_tip_body(TipBody::from_centre_of_mass(m, off * l, jw, jv));
                }
                let hub = HubParams {
                    inertia: jh * rho_a * l.powi(3),
                    roll,
                    ..HubParams::default()
                };
                (p, hub)
            },
        )
}

/// A small state (tip deflection ~1 % of L) and an input from the unit numbers `r`.
fn state(model: &HubLink, r: &[f64]) -> (Vec<f64>, Vec<f64>, HubInput<f64>) {
    let link = model.link();
    let l = link.params().length;
    let nq = model.nq();
    let mut x = vec![0.0; nq];
    let mut xd = vec![0.0; nq];
    x[0] = r[0];
    xd[0] = 3.0 * r[1];
    let fw = link.basis_frequencies(flexlink::Plane::W);
    let fv = link.basis_frequencies(flexlink::Plane::V);
    let f: Vec<f64> = fw.iter().chain(&fv).copied().collect();
    for k in 1..nq {
        let amp = 0.01 * l / (nq * k) as f64;
        x[k] = amp * r[2 + k % 20];
        xd[k] = amp * f[k - 1] * r[22 + k % 20];
    }
    let w = link.constants().mass * 9.81;
    let input = HubInput {
        torque: w * l * r[42],
        base_acceleration: Vector3::new(r[43], r[44], r[45]),
        tip_force: Vector3::new(r[46], r[47], r[48]) * 0.1 * w,
        tip_moment: Vector3::new(0.0, r[49], r[50]) * 0.1 * w * l,
    };
    (x, xd, input)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mass_matrix_is_spd_and_inverse_dynamics_undoes_forward_dynamics(
        (p, hub) in setup(), r in proptest::collection::vec(-1.0f64..1.0, 51),
    ) {
        let model = HubLink::new(FlexibleLink::new(p).unwrap(), hub).unwrap();
        let (x, xd, input) = state(&model, &r);
        let mut ws = HubWorkspace::<f64>::new(&model);
        // M_qq of each plane, and the full M, are symmetric positive definite.
        for mq in [&model.link().constants().w.modal_mass, &model.link().constants().v.modal_mass] {
            prop_assert!((mq - mq.transpose()).amax() <= 1e-15 * mq.amax());
            prop_assert!(mq.clone().cholesky().is_some() || mq.nrows() == 0);
        }
        let m = mass_matrix(&model, &mut ws, &x).clone();
        prop_assert!(m.clone().cholesky().is_some(), "M not PD: {}", m);
        let xdd: Vec<f64> = forward_dynamics(&model, &mut ws, &x, &xd, &input).iter().copied().collect();
        let tau = inverse_dynamics(&model, &mut ws, &x, &xd, &xdd, &input).clone();
        for i in 0..model.nq() {
            let scale = (0..model.nq()).map(|k| (ws.mass[(i, k)] * xdd[k]).abs()).sum::<f64>()
                + ws.bias[i].abs() + ws.forces[i].abs() + if i == 0 { input.torque.abs() } else { 0.0 };
            let want = if i == 0 { input.torque } else { 0.0 };
            prop_assert!((tau[i] - want).abs() <= 1e-9 * scale, "row {}: {} vs {}", i, tau[i], want);
        }
    }
}

#[test]
fn free_motion_conserves_energy_and_hub_momentum_with_every_basis() {
    // Reference: E and p_θ are first integrals without torque, damping and gravity (module docs); DOP853
    // at rtol = atol = 1e-12 over 3 s keeps them to ~1e-10 (the tolerance below is 1e-8, as in
    // conservation.rs).
    let base = LinkParams::paper_rig()
        .with_hub_offset(0.05)
        .with_axisymmetric_payload(0.1, 2e-4, 0.5e-4)
        .with_modes(3, 2);
    let bases = [
        (
            "clamped-free + tip + station",
            base.clone()
                .with_corrections(Corrections::tip().with_stations([0.5])),
        ),
        (
            "tip-mass (payload)",
            base.clone().with_basis(BasisKind::ClampedTipMass),
        ),
        (
            "tip-mass (offset body) + tip",
            base.clone()
                .with_tip_body(TipBody::from_centre_of_mass(0.3, 0.04, 1e-3, 4e-4))
                .with_corrections(Corrections::tip()),
        ),
        (
            "tip-mass (body behind the tip) + station",
            base.with_tip_body(TipBody::from_centre_of_mass(0.2, -0.03, 2e-4, 2e-4))
                .with_corrections(Corrections::none().with_stations([0.4, 0.9])),
        ),
    ];
    for (name, p) in bases {
        let model = HubLink::new(
            FlexibleLink::new(p).unwrap(),
            HubParams {
                inertia: 0.05,
                roll: 0.26,
                gravity: [0.0; 3],
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let mut y0 = vec![0.0; 2 * nq];
        y0[nq] = 3.0;
        y0[1] = 0.02;
        y0[2] = -0.003;
        y0[nq + 2] = 0.1;
        y0[1 + model.link().modes_w()] = 0.002;
        let ode = TorqueDriven::new(&model, |_| 0.0);
        let method = ExplicitRungeKutta::dop853()
            .rtol(1e-12)
            .atol(1e-12)
            .max_steps(5_000_000);
        let sol = IVP::ode(&ode, 0.0, 3.0, y0)
            .method(method)
            .solve()
            .expect("DOP853 failed");
        let mut ws = HubWorkspace::<f64>::new(&model);
        let (mut e, mut h) = (vec![], vec![]);
        for y in &sol.y {
            let (x, xd) = (&y[..nq], &y[nq..]);
            e.push(
                kinetic_energy(&model, &mut ws, x, xd)
                    + potential_energy(&model, &mut ws, x, &Vector3::zeros()),
            );
            h.push(hub_angular_momentum(&model, &mut ws, x, xd));
        }
        let drift = |f: &[f64]| f.iter().map(|v| (v - f[0]).abs()).fold(0.0, f64::max) / f[0].abs();
        println!(
            "{name}: {} steps, drift E {:.1e}, p_θ {:.1e}",
            sol.t.len(),
            drift(&e),
            drift(&h)
        );
        assert!(drift(&e) < 1e-8 && drift(&h) < 1e-8, "{name}");
    }
}
