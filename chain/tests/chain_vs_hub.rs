//! A one-link chain equals flexlink's single-link model to 1e-12, bending and twisting.
//!
//! Reference: flexlink's [`HubLink`], the Lagrangian of docs/model.md §4, built from the same data as the
//! shipped rig files: hub inertia = the hub link's I_zz plus the reflected rotor inertia N²J_r, hub offset =
//! the clamp joint's x, roll ζ_L = the clamp's roll, the same beam, damping and gravity. The chain computes
//! the same equations by a completely different route (recursive Newton-Euler with the beam's momentum).

use chain::{ChainModel, ChainWorkspace, bias_forces, from_file, inverse_dynamics, mass_matrix};
use flexlink::{FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, ModalDamping};
use num_dual::{Dual64, DualNum};
use testkit::SplitMix;

fn rig(file: &str) -> (ChainModel, HubLink) {
    let path = testkit::robots::robot_path(file);
    let robot = from_file(&path).unwrap();
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let hub = robot.link("hub").unwrap();
    let motor = robot.joint("motor").unwrap();
    let clamp = robot.joint("clamp").unwrap();
    let beam = robot.link("beam").unwrap().beam().cloned().unwrap();
    let reflected = match motor.actuator {
        Some(chain::Actuator::DcMotor {
            rotor_inertia,
            gear_ratio,
            ..
        }) => gear_ratio * gear_ratio * rotor_inertia,
        _ => 0.0,
    };
    let params = beam
        .link_params()
        .with_hub_offset(clamp.origin.xyz[0])
        .with_damping(
            ModalDamping::PerMode(beam.damping_w.clone()),
            ModalDamping::PerMode(beam.damping_v.clone()),
        );
    let link = FlexibleLink::new(params).unwrap();
    let hub_params = HubParams {
        inertia: hub.inertial.unwrap().inertia[5] + reflected,
        viscous_friction: motor.viscous_friction,
        roll: clamp.origin.rpy[0],
        ..HubParams::default()
    };
    (model, HubLink::new(link, hub_params).unwrap())
}

/// The worst relative difference between the chain and the hub link, over 20 random states (the hub angle
/// O(1) rad, modal coordinates O(`eps`), rates ten times, accelerations O(1)): of inverse dynamics, of M and
/// of h, each over its own scale.
fn worst_difference(model: &ChainModel, hub: &HubLink, rng: &mut SplitMix, eps: f64) -> f64 {
    let n = model.nq();
    assert_eq!(n, hub.nq());
    let mut cw = ChainWorkspace::<f64>::new(model);
    let mut hw = HubWorkspace::<f64>::new(hub);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let q: Vec<f64> = (0..n)
            .map(|i| rng.symmetric(if i == 0 { 3.0 } else { eps }))
            .collect();
        let qd: Vec<f64> = (0..n)
            .map(|i| rng.symmetric(if i == 0 { 2.0 } else { 10.0 * eps }))
            .collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.symmetric(3.0)).collect();
        let tc = inverse_dynamics(model, &mut cw, &q, &qd, &qdd).clone();
        let th = flexlink::inverse_dynamics(hub, &mut hw, &q, &qd, &qdd, &HubInput::zero()).clone();
        worst = worst.max((&tc - &th).amax() / th.amax().max(1.0));
        let mc = mass_matrix(model, &mut cw, &q).clone();
        let mh = flexlink::mass_matrix(hub, &mut hw, &q).clone();
        worst = worst.max((&mc - &mh).amax() / mh.amax());
        let hc = bias_forces(model, &mut cw, &q, &qd).clone();
        let hh = flexlink::bias_forces(hub, &mut hw, &q, &qd, &HubInput::zero()).clone();
        worst = worst.max((&hc - &hh).amax() / hh.amax().max(1.0));
    }
    worst
}

#[test]
fn one_link_chain_equals_the_hub_link_model() {
    for file in ["paper_rig_roll0.urdf", "paper_rig_roll15.urdf"] {
        let (model, hub) = rig(file);
        assert_eq!(
            model.coordinate_names(),
            ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"]
        );
        let mut rng = SplitMix(0x9e37_79b9_7f4a_7c15);
        let worst = worst_difference(&model, &hub, &mut rng, 0.02);
        eprintln!("{file}: worst relative difference {worst:e}");
        assert!(worst < 1e-12, "{file}: worst relative difference {worst:e}");
    }
}

/// The rig with a rigid payload fixed at the beam's tip (a locked child), with the beam's `curvature`.
fn rig_with_payload(roll: f64, mass: f64, jp: f64, jx: f64, curvature: &str) -> String {
    format!(
        r#"<robot name="rig_payload" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="1.2" modes="3" basis="clamped-free" curvature="{curvature}">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.040"/>
    </flex:beam>
  </link>
  <link name="payload"><inertial><mass value="{mass}"/><inertia ixx="{jx}" ixy="0" ixz="0" iyy="{jp}" iyz="0" izz="{jp}"/></inertial></link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="{roll} 0 0"/></joint>
  <joint name="tip" type="fixed"><parent link="beam"/><child link="payload"/><origin xyz="1.2 0 0"/></joint>
</robot>"#
    )
}

#[test]
fn locked_rigid_child_equals_the_link_with_that_payload() {
    // Reference: flexlink's HubLink with an axisymmetric tip payload (m_p, J_p, J_x) — the second-order
    // Lagrangian T₂ of docs/model.md §4 with the payload terms of flexlink's base_motion docs. The chain
    // moves the locked child with the exact mount map (its kinetic energy is not truncated), so the two
    // agree to the order of T₂: the hub row (∂T/∂θ̇ exact to ε²) to O(ε³), the modal rows (∂T/∂q exact to
    // ε¹) to O(ε²) — the orders of docs/model.md §8.13 for a locked point-mass child. Halving the
    // deflection ε must divide the hub-row difference by ≈ 8 and the modal-row difference by ≈ 4.
    let (mass, jp, jx, roll) = (0.3, 2e-3, 1e-3, 0.3);
    let robot = chain::from_str(&rig_with_payload(roll, mass, jp, jx, "linear")).unwrap();
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let link = FlexibleLink::new(
        flexlink::LinkParams::paper_rig()
            .with_modes(3, 3)
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(mass, jp, jx),
    )
    .unwrap();
    let hub = HubLink::new(
        link,
        HubParams {
            inertia: 0.04,
            roll,
            ..HubParams::default()
        },
    )
    .unwrap();
    let mut cw = ChainWorkspace::<f64>::new(&model);
    let mut hw = HubWorkspace::<f64>::new(&hub);
    let mut diff = |eps: f64| {
        let mut rng = SplitMix(12345);
        let (mut hub_row, mut modal_rows): (f64, f64) = (0.0, 0.0);
        for _ in 0..10 {
            let q: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { eps }))
                .collect();
            let qd: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 2.0 } else { 10.0 * eps }))
                .collect();
            let qdd: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { 100.0 * eps }))
                .collect();
            let tc = inverse_dynamics(&model, &mut cw, &q, &qd, &qdd).clone();
            let th =
                flexlink::inverse_dynamics(&hub, &mut hw, &q, &qd, &qdd, &HubInput::zero()).clone();
            let d = &tc - &th;
            hub_row = hub_row.max(d[0].abs());
            modal_rows = modal_rows.max(d.rows(1, 6).amax());
        }
        (hub_row, modal_rows)
    };
    let (d1, d2, d3) = (diff(4e-3), diff(2e-3), diff(1e-3));
    eprintln!(
        "locked payload: hub row {:e}, {:e}, {:e}; modal rows {:e}, {:e}, {:e} (ε = 4, 2, 1 mm)",
        d1.0, d2.0, d3.0, d1.1, d2.1, d3.1
    );
    for (a, b) in [(d1, d2), (d2, d3)] {
        let (hub_ratio, modal_ratio) = (a.0 / b.0, a.1 / b.1);
        assert!(
            (6.5..9.5).contains(&hub_ratio),
            "hub row does not converge like ε³: ratio {hub_ratio}"
        );
        assert!(
            (3.3..4.7).contains(&modal_ratio),
            "modal rows do not converge like ε²: ratio {modal_ratio}"
        );
    }
}

/// A hub turning about z, and a 0.9 m aluminium strip clamped to it at 5 cm with roll `roll`, bending with
/// 3 shapes per plane and twisting with 2, with the beam's `curvature`.
fn twisting_rig(roll: f64, curvature: &str) -> String {
    format!(
        r#"<robot name="twist_rig" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="0.9" modes="3" modes_t="2" basis="clamped-free" curvature="{curvature}">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:rectangle along_y="0.004" along_z="0.030"/>
      <flex:damping w="0.01" v="0.02" t="0.03"/>
    </flex:beam>
  </link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="{roll} 0 0"/></joint>
</robot>"#
    )
}

#[test]
fn one_twisting_link_in_a_chain_equals_flexlinks_twisting_hub_link() {
    // Reference: flexlink's HubLink with the same twisting link (the Lagrangian of docs/model.md §4 with
    // the sections' canonical form of §9.5, checked there against a finite-element beam), hub inertia the
    // hub link's I_zz, offset and roll from the clamp. The chain computes the same equations by recursive
    // Newton-Euler with the beam's momentum and the sections' I_pol, h_pol (§9.6): equal to round-off. With
    // the nonlinear curvature both take the strip's V₄ and the twist's turn of its principal axes V_tb
    // (§2.8), the chain through flexlink's base-motion rows, and both potential energies hold them.
    for (roll, curvature) in [(0.0, "linear"), (0.3, "linear"), (0.3, "nonlinear")] {
        let robot = chain::from_str(&twisting_rig(roll, curvature)).unwrap();
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let beam = robot.link("beam").unwrap().beam().unwrap();
        let link = FlexibleLink::new(beam.link_params().with_hub_offset(0.05)).unwrap();
        let hub_params = HubParams {
            inertia: 0.04,
            roll,
            ..HubParams::default()
        };
        let hub = HubLink::new(link, hub_params).unwrap();
        let worst = worst_difference(&model, &hub, &mut SplitMix(0x5eed_0f7a), 0.02);
        eprintln!("twisting, roll {roll}, {curvature}: worst relative difference {worst:e}");
        assert!(worst < 1e-12, "roll {roll}, {curvature}: {worst:e}");
        let mut rng = SplitMix(0x7b7b);
        let (mut cw, mut hw) = (
            ChainWorkspace::<f64>::new(&model),
            HubWorkspace::<f64>::new(&hub),
        );
        for _ in 0..5 {
            let q: Vec<f64> = (0..model.nq())
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { 0.05 }))
                .collect();
            let vc = chain::potential_energy(&model, &mut cw, &q);
            let vh = flexlink::potential_energy(&hub, &mut hw, &q, &nalgebra::Vector3::zeros());
            let tb = hub.link().twist_bending_energy(&q[1..]);
            // V_tb far above the comparison's rounding, so a chain without it would fail.
            assert_eq!(tb.is_some(), curvature == "nonlinear");
            assert!(
                tb.is_none_or(|tb| tb.abs() > 1e-6 * vh.abs()),
                "V_tb {tb:?} of V {vh:e}"
            );
            assert!(
                (vc - vh).abs() <= 1e-12 * vh.abs(),
                "roll {roll}, {curvature}: V {vc:e} against {vh:e} (V_tb {tb:?})"
            );
        }
    }
}

/// The beam's tip data the hub link's truncation needs: φ(L), φ'(L) and S(L) by plane (w, v).
struct Tip {
    value: nalgebra::DVector<f64>,
    slope: [nalgebra::DVector<f64>; 2],
    foreshortening: [nalgebra::DMatrix<f64>; 2],
    /// Γ(L) = ∫₀ᴸ φ_w''φ_v'ᵀ: the tip section's turn γ = −qᵀΓp about its tangent with the nonlinear
    /// curvature (docs/model.md §2.8).
    turn: nalgebra::DMatrix<f64>,
}

/// What the hub link's second-order Lagrangian leaves out of a locked tip child of mass m and equal
/// inertias J_p on an unrolled clamp (ζ_L = 0, n = e_z), as the mass matrix ΔM(x) of
/// ΔT = ½m[θ̇²u² + 2θ̇(uẇ − wu̇) + u̇²] + ½J_p(α̇² + β̇² − Ẇ² − V̇²)
/// (r_L = [ℓ + u, w, v], u = −½(qᵀS q + pᵀS p), W = w'(L), V = v'(L); α, β the mount's angles of the
/// tip section, the first-order ones or the third-order ones of docs/model.md §2.8). The chain moves
/// the child exactly: its kinetic energy is ½m|ω × r_L + ṙ_L|² + ½J_p[(θ̇ + α̇)² + β̇²]; the hub link's is
/// its second-order part with the coupling J_pθ̇α̇ kept whole. With the nonlinear curvature the chain's
/// child also turns with the tip section about its tangent e3 by γ = −qᵀΓp, which the hub link leaves
/// out: ω = (θ̇ + α̇)e_z + β̇e2 + γ̇e3 with e_z·e3 = −sin β and e2·e3 = 0 adds ½J_p(γ̇² − 2(θ̇ + α̇)γ̇ sin β).
fn dropped_mass(x: &[Dual64], tip: &Tip, m: f64, jp: f64, nonlinear: bool) -> [[Dual64; 7]; 7] {
    let d = |a: f64| Dual64::from(a);
    let dot = |c: &nalgebra::DVector<f64>, y: &[Dual64]| -> Dual64 {
        y.iter().zip(c.iter()).fold(d(0.0), |s, (y, c)| s + *y * *c)
    };
    let (q, p) = (&x[1..4], &x[4..7]);
    let sq: Vec<Dual64> = (0..3)
        .map(|i| dot(&tip.foreshortening[0].row(i).transpose(), q))
        .collect();
    let sp: Vec<Dual64> = (0..3)
        .map(|i| dot(&tip.foreshortening[1].row(i).transpose(), p))
        .collect();
    let u = -(q.iter().zip(&sq).fold(d(0.0), |s, (a, b)| s + *a * *b)
        + p.iter().zip(&sp).fold(d(0.0), |s, (a, b)| s + *a * *b))
        * 0.5;
    let w_l = dot(&tip.value, q);
    let (tw, tv) = (dot(&tip.slope[0], q), dot(&tip.slope[1], p));
    let (al_w, al_v, be_v) = if nonlinear {
        (
            (tw * tw + tv * tv) * 0.5 + 1.0,
            tw * tv,
            -(tv * tv * 0.5 + 1.0),
        )
    } else {
        (d(1.0), d(0.0), d(-1.0))
    };
    let mut grad_u = [d(0.0); 7];
    let (mut grad_al, mut grad_be, mut grad_w, mut grad_v) =
        ([d(0.0); 7], [d(0.0); 7], [d(0.0); 7], [d(0.0); 7]);
    for i in 0..3 {
        grad_u[1 + i] = -sq[i];
        grad_u[4 + i] = -sp[i];
        grad_al[1 + i] = al_w * tip.slope[0][i];
        grad_al[4 + i] = al_v * tip.slope[1][i];
        grad_be[4 + i] = be_v * tip.slope[1][i];
        grad_w[1 + i] = d(tip.slope[0][i]);
        grad_v[4 + i] = d(tip.slope[1][i]);
    }
    // The turn's gradient: ∂γ/∂q_i = −(Γp)_i, ∂γ/∂p_j = −(Γᵀq)_j; zero with the linear curvature.
    let mut grad_ga = [d(0.0); 7];
    let sin_be = if nonlinear {
        for i in 0..3 {
            for j in 0..3 {
                grad_ga[1 + i] -= p[j] * tip.turn[(i, j)];
                grad_ga[4 + j] -= q[i] * tip.turn[(i, j)];
            }
        }
        (-(tv + tv * tv * tv / 6.0)).sin()
    } else {
        d(0.0)
    };
    let mut dm = [[d(0.0); 7]; 7];
    dm[0][0] = u * u * m;
    for i in 0..3 {
        let c = (u * tip.value[i] + w_l * sq[i]) * m;
        (dm[0][1 + i], dm[1 + i][0]) = (c, c);
        let c = w_l * sp[i] * m;
        (dm[0][4 + i], dm[4 + i][0]) = (c, c);
    }
    for c in 1..7 {
        let t = -sin_be * grad_ga[c] * jp;
        (dm[0][c], dm[c][0]) = (dm[0][c] + t, dm[c][0] + t);
    }
    for r in 1..7 {
        for c in 1..7 {
            dm[r][c] = grad_u[r] * grad_u[c] * m
                + (grad_al[r] * grad_al[c] + grad_be[r] * grad_be[c]
                    - grad_w[r] * grad_w[c]
                    - grad_v[r] * grad_v[c]
                    + grad_ga[r] * grad_ga[c]
                    - sin_be * (grad_al[r] * grad_ga[c] + grad_ga[r] * grad_al[c]))
                    * jp;
        }
    }
    dm
}

#[test]
fn locked_spherical_payload_equals_the_link_with_either_curvature_but_its_dropped_terms() {
    // Reference: flexlink's HubLink with a centred tip payload (m, J_x = J_p) on an unrolled clamp, plus
    // the Lagrange terms of the closed-form ΔT it leaves out (`dropped_mass`): ΔM(x) in M and
    // Δhᵢ = Σⱼₖ(∂ₖΔMᵢⱼ − ½∂ᵢΔMⱼₖ)ẋⱼẋₖ in the bias, the derivatives by dual numbers. Chain = hub link + (ΔM,
    // Δh) to round-off at a general state, for the first-order angles and for the third-order ones: the
    // hub link's payload turns with the same angle as the chain's child. With the first-order payload
    // angle in the hub link under the nonlinear curvature, its hub row would miss J_p(W²/2 + V²/2, WV)φ'(L)
    // and its h_θ the rates' terms (relative 1e-3 here).
    let (mass, jp) = (0.3, 2e-3);
    for curvature in ["linear", "nonlinear"] {
        let nonlinear = curvature == "nonlinear";
        let robot = chain::from_str(&rig_with_payload(0.0, mass, jp, jp, curvature)).unwrap();
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let params = flexlink::LinkParams::paper_rig()
            .with_modes(3, 3)
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(mass, jp, jp);
        let params = if nonlinear {
            params.with_nonlinear_curvature()
        } else {
            params
        };
        let hub_params = HubParams {
            inertia: 0.04,
            ..HubParams::default()
        };
        let hub = HubLink::new(FlexibleLink::new(params).unwrap(), hub_params).unwrap();
        let k = hub.link().constants();
        let tip = Tip {
            value: k.w.tip_value.clone(),
            slope: [k.w.tip_slope.clone(), k.v.tip_slope.clone()],
            foreshortening: [k.w.slope.clone(), k.v.slope.clone()],
            turn: hub.link().frame_turn_integral(hub.link().params().length),
        };
        let mut cw = ChainWorkspace::<f64>::new(&model);
        let mut hw = HubWorkspace::<f64>::new(&hub);
        let mut rng = SplitMix(0x0dd_ba11);
        let (mut worst, mut largest_drop): (f64, f64) = (0.0, 0.0);
        for _ in 0..20 {
            let q: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { 0.03 }))
                .collect();
            let qd: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 2.0 } else { 0.3 }))
                .collect();
            let at = |k: Option<usize>| -> [[Dual64; 7]; 7] {
                let x: Vec<Dual64> = (0..7)
                    .map(|i| Dual64::new(q[i], if Some(i) == k { 1.0 } else { 0.0 }))
                    .collect();
                dropped_mass(&x, &tip, mass, jp, nonlinear)
            };
            let dm = nalgebra::DMatrix::from_fn(7, 7, |r, c| at(None)[r][c].re);
            let partials: Vec<[[Dual64; 7]; 7]> = (0..7).map(|k| at(Some(k))).collect();
            let dh = nalgebra::DVector::from_fn(7, |i, _| {
                let mut h = 0.0;
                for j in 0..7 {
                    for k in 0..7 {
                        h += (partials[k][i][j].eps - 0.5 * partials[i][j][k].eps) * qd[j] * qd[k];
                    }
                }
                h
            });
            let mc = mass_matrix(&model, &mut cw, &q).clone();
            let mh = flexlink::mass_matrix(&hub, &mut hw, &q).clone();
            worst = worst.max((&mc - &mh - &dm).amax() / mh.amax());
            let hc = bias_forces(&model, &mut cw, &q, &qd).clone();
            let hh = flexlink::bias_forces(&hub, &mut hw, &q, &qd, &HubInput::zero()).clone();
            worst = worst.max((&hc - &hh - &dh).amax() / hh.amax().max(1.0));
            largest_drop = largest_drop.max(dm.amax() / mh.amax());
        }
        eprintln!(
            "{curvature}: chain − hub − dropped terms: worst relative {worst:e} (|ΔM|/|M| up to {largest_drop:e})"
        );
        assert!(worst < 1e-12, "{curvature}: {worst:e}");
    }
}
